// The planners through pluginlib (no roscore needed): declared, loadable, named and working.
#include <online_coverage/core/ascii_map.h>
#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/grid_search.h>
#include <online_coverage/core/map_io.h>
#include <online_coverage/core/planners.h>
#include <online_coverage/core/sensor.h>

#include "test_support.h"

#include <gtest/gtest.h>
#include <pluginlib/class_loader.hpp>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

namespace oc = online_coverage;
using oc::Tile;

namespace
{
using Loader = pluginlib::ClassLoader<oc::BacktrackingPlanner>;

class Plugins : public testing::Test
{
protected:
  // One loader for the whole suite: instances must not outlive the loader that made them.
  static void SetUpTestSuite() { loader_ = new Loader("online_coverage", "online_coverage::BacktrackingPlanner"); }
  static void TearDownTestSuite()
  {
    delete loader_;
    loader_ = nullptr;
  }

  /// A straight corridor: S at (1, 1), G at (6, 1), every tile of the model set from the truth.
  static oc::CoverageModel corridor()
  {
    const auto truth = oc::groundTruthFromAscii({ "########", "#S....G#", "########" });
    oc::CoverageModel m = oc::makeModel(truth);
    for (int j = 0; j < truth.rows; ++j)
      for (int i = 0; i < truth.cols; ++i)
        m.setState({ i, j }, truth.isFree({ i, j }) ? oc::TileState::kFree : oc::TileState::kObstacle);
    return m;
  }

  static std::vector<std::string> expectedClasses()
  {
    std::vector<std::string> names;
    for (const std::string& n : oc::allPlannerNames())
      names.push_back(oc::pluginName(n));
    return names;
  }

  static Loader* loader_;
};

Loader* Plugins::loader_ = nullptr;

TEST_F(Plugins, EveryPlannerIsDeclared)
{
  const std::vector<std::string> declared = loader_->getDeclaredClasses();
  for (const std::string name :
       { "online_coverage/AStar", "online_coverage/AStarSPT", "online_coverage/DStarLite", "online_coverage/TWPS" })
    EXPECT_NE(std::find(declared.begin(), declared.end(), name), declared.end()) << name << " is not declared";
  for (const std::string& name : expectedClasses())
  {
    EXPECT_NE(std::find(declared.begin(), declared.end(), name), declared.end()) << name << " is not declared";
    EXPECT_TRUE(loader_->isClassAvailable(name)) << name;
  }
  EXPECT_EQ(loader_->getBaseClassType(), "online_coverage::BacktrackingPlanner");
}

TEST_F(Plugins, UniqueInstancesAreNamedAndPlan)
{
  const oc::CoverageModel m = corridor();
  for (const std::string& short_name : oc::allPlannerNames())
  {
    const std::string name = oc::pluginName(short_name);
    pluginlib::UniquePtr<oc::BacktrackingPlanner> planner;
    ASSERT_NO_THROW(planner = loader_->createUniqueInstance(name)) << name;
    ASSERT_TRUE(planner) << name;
    EXPECT_EQ(planner->name(), short_name);
    const oc::PlanResult r = planner->plan(m, { 1, 1 }, { 6, 1 });
    ASSERT_TRUE(r.solved()) << name << ": " << oc::toString(r.status);
    EXPECT_EQ(r.waypoints.front(), (Tile{ 1, 1 }));
    EXPECT_EQ(r.waypoints.back(), (Tile{ 6, 1 }));
    EXPECT_NEAR(r.length, 5.0, 1e-9) << name;
    const bool raw = short_name == "AStar" || short_name == "DStarLite";
    EXPECT_EQ(r.waypoints.size(), raw ? 6u : 2u) << name;
    EXPECT_GT(r.stats.expanded, 0u) << name;
    // The plugin is the same class the factory makes: it plans the same path.
    EXPECT_EQ(r.waypoints, oc::makePlanner(short_name)->plan(m, { 1, 1 }, { 6, 1 }).waypoints) << name;
    // An obstacle start is reported, not planned around.
    EXPECT_EQ(planner->plan(m, { 0, 0 }, { 6, 1 }).status, oc::PlanStatus::kInvalidStart) << name;
  }
}

TEST_F(Plugins, SharedInstancesWork)
{
  const oc::CoverageModel m = corridor();
  for (const std::string& name : expectedClasses())
  {
    std::shared_ptr<oc::BacktrackingPlanner> planner = loader_->createSharedInstance(name);
    ASSERT_TRUE(planner) << name;
    EXPECT_EQ(oc::pluginName(planner->name()), name);
    EXPECT_TRUE(planner->plan(m, { 6, 1 }, { 1, 1 }).solved()) << name;
  }
}

TEST_F(Plugins, UnknownNameThrowsAPluginlibException)
{
  EXPECT_THROW(loader_->createUniqueInstance("online_coverage/NoSuchPlanner"), pluginlib::PluginlibException);
  EXPECT_THROW(loader_->createSharedInstance("NoSuchPlanner"), pluginlib::PluginlibException);
  EXPECT_FALSE(loader_->isClassAvailable("online_coverage/NoSuchPlanner"));
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
