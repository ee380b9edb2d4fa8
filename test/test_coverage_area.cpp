// The coverage area: polygon validation, point containment, and the tiles it takes away from the model, directly
// and through the ScanMapper (tiles outside are never free, so never planned).
#include <online_coverage/core/coverage_area.h>
#include <online_coverage/mapping/scan_mapper.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace oc = online_coverage;
namespace ocm = online_coverage::mapping;
using oc::TileState;

namespace
{
std::vector<Eigen::Vector2d> square(double x0, double y0, double x1, double y1)
{
  return { { x0, y0 }, { x1, y0 }, { x1, y1 }, { x0, y1 } };
}

/// The message of the invalid_argument f throws ("" when it does not throw).
template <typename F>
std::string errorOf(F f)
{
  try
  {
    f();
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CoverageArea, ContainsTheInsideAndTheBoundaryInEitherOrientation)
{
  for (const bool reversed : { false, true })
  {
    auto v = square(0, 0, 2, 1);
    if (reversed)
      std::reverse(v.begin(), v.end());
    const oc::CoverageArea a(v, "test");
    EXPECT_TRUE(a.contains({ 1.0, 0.5 }));
    EXPECT_TRUE(a.contains({ 0.0, 0.5 })) << "the boundary is inside";
    EXPECT_TRUE(a.contains({ 2.0, 1.0 })) << "a vertex is inside";
    EXPECT_FALSE(a.contains({ 2.01, 0.5 }));
    EXPECT_FALSE(a.contains({ 1.0, -0.01 }));
    EXPECT_FALSE(a.contains({ std::nan(""), 0.5 }));
    EXPECT_NEAR(a.area(), 2.0, 1e-12);
  }
  // A concave L: the notch is outside.
  const oc::CoverageArea l({ { 0, 0 }, { 2, 0 }, { 2, 1 }, { 1, 1 }, { 1, 2 }, { 0, 2 } }, "test");
  EXPECT_TRUE(l.contains({ 0.5, 1.5 }));
  EXPECT_FALSE(l.contains({ 1.5, 1.5 }));
  EXPECT_NEAR(l.area(), 3.0, 1e-12);
}

TEST(CoverageArea, BadPolygonsAreOneClearErrorNamingTheirSource)
{
  const std::string name = "parameter ~coverage_polygon";
  EXPECT_NE(
      errorOf([&] { oc::CoverageArea({}, name); }).find(name + ": a coverage polygon needs at least 3 vertices, not 0"),
      std::string::npos);
  EXPECT_NE(errorOf([&] { oc::CoverageArea({ { 0, 0 }, { 1, 0 } }, name); }).find("not 2"), std::string::npos);
  EXPECT_NE(errorOf([&] {
              oc::CoverageArea({ { 0, 0 }, { 1, 1 }, { 2, 2 } }, name);
            }).find("no area"),
            std::string::npos);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(errorOf([&] {
              oc::CoverageArea({ { 0, 0 }, { inf, 0 }, { 1, 1 } }, name);
            }).find("vertex 1 is not finite"),
            std::string::npos);
  // A bow tie: its edges cross.
  const std::string bow = errorOf([&] { oc::CoverageArea({ { 0, 0 }, { 1, 1 }, { 1, 0 }, { 0, 1 } }, name); });
  EXPECT_NE(bow.find(name + ": the coverage polygon is not simple"), std::string::npos) << bow;
}

TEST(CoverageArea, ApplyMakesTheKnownTilesOutsideObstaclesAndKeepsCoveredOnes)
{
  oc::CoverageModel model(10, 10, Eigen::Vector2d::Zero(), 0.2);  // 2 m x 2 m
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i)
      model.observe({ i, j }, oc::Observation::kFree);
  model.markCovered({ 9, 9 });                                  // outside, but covered before the area came
  const oc::CoverageArea area(square(0, 0, 1.0, 2.0), "test");  // the left half: tile columns 0-4
  EXPECT_EQ(area.apply(model), 49u);
  EXPECT_EQ(model.state({ 4, 3 }), TileState::kFree);
  EXPECT_EQ(model.state({ 5, 3 }), TileState::kObstacle);
  EXPECT_EQ(model.state({ 9, 9 }), TileState::kCovered);
  EXPECT_EQ(area.apply(model), 0u) << "idempotent";
}

TEST(CoverageArea, TheMapperNeverMakesATileOutsideFree)
{
  oc::CoverageModel model(20, 20, Eigen::Vector2d::Zero(), 0.2);  // 4 m x 4 m
  ocm::ScanMapperConfig config;
  config.area = oc::CoverageArea(square(0, 0, 2.0, 4.0), "test");  // tile columns 0-9
  ocm::ScanMapper mapper(model, config);
  // A wall at x = 3.01 m seen from (1, 2): the free space in front reaches into columns 10-14.
  std::vector<Eigen::Vector3d> wall;
  for (double y = 0.5; y <= 3.5; y += 0.01)
    wall.emplace_back(3.01, y, 0.15);
  mapper.insertCloud({ 1.0, 2.0, 0.15 }, wall, 8.0, model);
  for (int i = 6; i <= 9; ++i)
    EXPECT_EQ(model.state({ i, 10 }), TileState::kFree) << "tile (" << i << ", 10) is inside";
  for (int i = 10; i <= 15; ++i)
    EXPECT_EQ(model.state({ i, 10 }), TileState::kObstacle) << "tile (" << i << ", 10) is outside";
  EXPECT_GT(mapper.stats().outside_area, 5u);
  // Replacing the area: the tiles the projection changes from now on follow the new one.
  mapper.setArea(std::nullopt);
  oc::CoverageModel fresh(20, 20, Eigen::Vector2d::Zero(), 0.2);
  ocm::ScanMapper unbounded(fresh, ocm::ScanMapperConfig{});
  unbounded.insertCloud({ 1.0, 2.0, 0.15 }, wall, 8.0, fresh);
  EXPECT_EQ(fresh.state({ 12, 10 }), TileState::kFree);
  EXPECT_EQ(unbounded.stats().outside_area, 0u);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
