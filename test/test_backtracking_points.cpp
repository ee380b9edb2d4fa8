// Backtracking-point detection (Eq. 1-5), the TileSet nearest query and the incremental BacktrackingList.
#include <online_coverage/core/backtracking_points.h>
#include <online_coverage/core/coverage_model.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace oc = online_coverage;
using oc::Criterion;
using oc::Tile;
using oc::TileState;

namespace
{
/// The offset of v_k (1-based), written out independently of kNeighbourOffsets:
///   v4 v3 v2
///   v5 v  v1
///   v6 v7 v8
Tile offsetOf(int k)
{
  static const Tile offsets[9] = { { 0, 0 },  { 1, 0 },   { 1, 1 },  { 0, 1 }, { -1, 1 },
                                   { -1, 0 }, { -1, -1 }, { 0, -1 }, { 1, -1 } };
  return offsets[k];
}

TEST(Neighbourhood, NumberingIsCounterClockwiseFromEast)
{
  for (int k = 1; k <= 8; ++k)
    EXPECT_EQ(oc::kNeighbourOffsets[k - 1], offsetOf(k)) << "v" << k;
  EXPECT_EQ(oc::kBoustrophedonOrder[0], (Tile{ 0, 1 }));   // north
  EXPECT_EQ(oc::kBoustrophedonOrder[1], (Tile{ 0, -1 }));  // south
  EXPECT_EQ(oc::kBoustrophedonOrder[2], (Tile{ 1, 0 }));   // east
  EXPECT_EQ(oc::kBoustrophedonOrder[3], (Tile{ -1, 0 }));  // west
}

TEST(Tau, UnknownIsNeitherFreeNorBlocked)
{
  const TileState all[] = { TileState::kUnknown, TileState::kFree, TileState::kCovered, TileState::kObstacle };
  for (TileState a : all)
    for (TileState b : all)
    {
      const int expected = (a == TileState::kFree && (b == TileState::kObstacle || b == TileState::kCovered)) ? 1 : 0;
      EXPECT_EQ(oc::tau(a, b), expected) << oc::toString(a) << ", " << oc::toString(b);
    }
  EXPECT_FALSE(oc::isBlockedForTau(TileState::kUnknown));
  EXPECT_FALSE(oc::isBlockedForTau(TileState::kFree));
  EXPECT_TRUE(oc::isBlockedForTau(TileState::kCovered));
  EXPECT_TRUE(oc::isBlockedForTau(TileState::kObstacle));
}

TEST(Criteria, ParseAndPrint)
{
  EXPECT_EQ(oc::parseCriterion("eq2"), Criterion::kEq2);
  EXPECT_EQ(oc::parseCriterion("eq5"), Criterion::kEq5);
  EXPECT_FALSE(oc::parseCriterion("Eq5").has_value());
  EXPECT_FALSE(oc::parseCriterion("").has_value());
  EXPECT_STREQ(oc::toString(Criterion::kEq2), "eq2");
  EXPECT_STREQ(oc::toString(Criterion::kEq5), "eq5");
}

// ---------------------------------------------------------------- the ten conditions, one at a time

struct Condition
{
  int first;    //!< v_k that must be free
  int second;   //!< v_k that must be blocked
  bool in_eq2;  //!< one of Viet et al.'s six
};

std::string conditionName(const testing::TestParamInfo<Condition>& info)
{
  return "v" + std::to_string(info.param.first) + "_v" + std::to_string(info.param.second);
}

class SingleCondition : public testing::TestWithParam<Condition>
{
protected:
  /// A 5 x 5 model, every tile unknown but the centre (2, 2) covered; v_first free, v_second `blocked`.
  oc::CoverageModel pattern(TileState blocked, TileState centre = TileState::kCovered) const
  {
    oc::CoverageModel m(5, 5, Eigen::Vector2d::Zero(), 0.2);
    m.setState(kCentre, centre);
    m.setState(kCentre + offsetOf(GetParam().first), TileState::kFree);
    m.setState(kCentre + offsetOf(GetParam().second), blocked);
    return m;
  }
  static constexpr Tile kCentre{ 2, 2 };
};

TEST_P(SingleCondition, Eq5CountsItOnce)
{
  for (TileState blocked : { TileState::kObstacle, TileState::kCovered })
  {
    const auto m = pattern(blocked);
    EXPECT_EQ(oc::cornerSum(m, kCentre, Criterion::kEq5), 1) << oc::toString(blocked);
    EXPECT_TRUE(oc::isBacktrackingPoint(m, kCentre, Criterion::kEq5)) << oc::toString(blocked);
  }
}

TEST_P(SingleCondition, Eq2CountsOnlyTheSixOriginalConditions)
{
  const int expected = GetParam().in_eq2 ? 1 : 0;
  for (TileState blocked : { TileState::kObstacle, TileState::kCovered })
  {
    const auto m = pattern(blocked);
    EXPECT_EQ(oc::cornerSum(m, kCentre, Criterion::kEq2), expected) << oc::toString(blocked);
    EXPECT_EQ(oc::isBacktrackingPoint(m, kCentre, Criterion::kEq2), GetParam().in_eq2) << oc::toString(blocked);
  }
}

TEST_P(SingleCondition, UnknownSecondTileIsNotBlocked)
{
  const auto m = pattern(TileState::kUnknown);
  EXPECT_EQ(oc::cornerSum(m, kCentre, Criterion::kEq5), 0);
  EXPECT_EQ(oc::cornerSum(m, kCentre, Criterion::kEq2), 0);
}

TEST_P(SingleCondition, FirstTileMustBeFree)
{
  for (TileState first : { TileState::kUnknown, TileState::kCovered, TileState::kObstacle })
  {
    auto m = pattern(TileState::kObstacle);
    m.setState(kCentre + offsetOf(GetParam().first), first);
    EXPECT_EQ(oc::cornerSum(m, kCentre, Criterion::kEq5), 0) << oc::toString(first);
  }
}

TEST_P(SingleCondition, ReversedPairCountsNothing)
{
  oc::CoverageModel m(5, 5, Eigen::Vector2d::Zero(), 0.2);
  m.setState(kCentre, TileState::kCovered);
  m.setState(kCentre + offsetOf(GetParam().first), TileState::kObstacle);
  m.setState(kCentre + offsetOf(GetParam().second), TileState::kFree);
  EXPECT_EQ(oc::cornerSum(m, kCentre, Criterion::kEq5), 0);
}

TEST_P(SingleCondition, NonCoveredCentreIsNeverABacktrackingPoint)
{
  for (TileState centre : { TileState::kUnknown, TileState::kFree, TileState::kObstacle })
  {
    const auto m = pattern(TileState::kObstacle, centre);
    EXPECT_EQ(oc::cornerSum(m, kCentre, Criterion::kEq5), 1) << oc::toString(centre);
    EXPECT_FALSE(oc::isBacktrackingPoint(m, kCentre, Criterion::kEq5)) << oc::toString(centre);
    EXPECT_FALSE(oc::isBacktrackingPoint(m, kCentre, Criterion::kEq2)) << oc::toString(centre);
  }
}

INSTANTIATE_TEST_SUITE_P(Eq5, SingleCondition,
                         testing::Values(Condition{ 1, 8, true }, Condition{ 1, 2, true }, Condition{ 5, 6, true },
                                         Condition{ 5, 4, true }, Condition{ 7, 6, true }, Condition{ 7, 8, true },
                                         Condition{ 5, 7, false }, Condition{ 5, 3, false }, Condition{ 1, 7, false },
                                         Condition{ 1, 3, false }),
                         conditionName);

// ---------------------------------------------------------------- whole neighbourhoods

TEST(CornerSum, AllTermsTogether)
{
  // v1 and v5 free, everything else an obstacle: Eq. 2 counts (1,8) (1,2) (5,6) (5,4) = 4; Eq. 5 adds
  // (5,7) (5,3) (1,7) (1,3) = 8.
  oc::CoverageModel m(3, 3, Eigen::Vector2d::Zero(), 0.2);
  for (int k = 1; k <= 8; ++k)
    m.setState(Tile{ 1, 1 } + offsetOf(k), TileState::kObstacle);
  m.setState({ 1, 1 }, TileState::kCovered);
  m.setState(Tile{ 1, 1 } + offsetOf(1), TileState::kFree);
  m.setState(Tile{ 1, 1 } + offsetOf(5), TileState::kFree);
  EXPECT_EQ(oc::cornerSum(m, { 1, 1 }, Criterion::kEq2), 4);
  EXPECT_EQ(oc::cornerSum(m, { 1, 1 }, Criterion::kEq5), 8);
  // v7 free too: (7,6) and (7,8) join Eq. 2, and v7 is no longer blocked for (5,7) and (1,7).
  m.setState(Tile{ 1, 1 } + offsetOf(7), TileState::kFree);
  EXPECT_EQ(oc::cornerSum(m, { 1, 1 }, Criterion::kEq2), 6);
  EXPECT_EQ(oc::cornerSum(m, { 1, 1 }, Criterion::kEq5), 8);
}

TEST(CornerSum, TilesOutsideTheGridAreBlocked)
{
  // Corner tile (0, 0): v5..v8 lie outside and read as obstacles. v1 free, v2 and v3 unknown:
  // Eq. 2 sees tau(v1, v8) = 1; Eq. 5 adds tau(v1, v7) = 1.
  oc::CoverageModel m(3, 3, Eigen::Vector2d::Zero(), 0.2);
  m.setState({ 0, 0 }, TileState::kCovered);
  m.setState({ 1, 0 }, TileState::kFree);
  EXPECT_EQ(oc::cornerSum(m, { 0, 0 }, Criterion::kEq2), 1);
  EXPECT_EQ(oc::cornerSum(m, { 0, 0 }, Criterion::kEq5), 2);
}

TEST(CornerSum, NorthOnlyNeighbourIsInvisibleToBothCriteria)
{
  // v3 never appears first in any term: a covered tile whose only free neighbour is north is no
  // backtracking point, even with every other neighbour blocked.
  oc::CoverageModel m(3, 3, Eigen::Vector2d::Zero(), 0.2);
  for (int k = 1; k <= 8; ++k)
    m.setState(Tile{ 1, 1 } + offsetOf(k), TileState::kObstacle);
  m.setState({ 1, 1 }, TileState::kCovered);
  m.setState({ 1, 2 }, TileState::kFree);
  EXPECT_EQ(oc::cornerSum(m, { 1, 1 }, Criterion::kEq5), 0);
  EXPECT_FALSE(oc::isBacktrackingPoint(m, { 1, 1 }, Criterion::kEq5));
  EXPECT_TRUE(oc::bordersFreeTile(m, { 1, 1 }));
}

TEST(BordersFreeTile, FourNeighboursOfACoveredTileOnly)
{
  oc::CoverageModel m(3, 3, Eigen::Vector2d::Zero(), 0.2);
  m.setState({ 1, 1 }, TileState::kCovered);
  m.setState({ 2, 2 }, TileState::kFree);  // diagonal: does not count
  EXPECT_FALSE(oc::bordersFreeTile(m, { 1, 1 }));
  for (const Tile& d : oc::kBoustrophedonOrder)
  {
    oc::CoverageModel n = m;
    n.setState(Tile{ 1, 1 } + d, TileState::kFree);
    EXPECT_TRUE(oc::bordersFreeTile(n, { 1, 1 })) << d.i << "," << d.j;
    n.setState({ 1, 1 }, TileState::kFree);
    EXPECT_FALSE(oc::bordersFreeTile(n, { 1, 1 }));
  }
}

// ---------------------------------------------------------------- TileSet

TEST(TileSetBasics, InsertEraseContains)
{
  oc::TileSet set(10, 7, 3);
  EXPECT_TRUE(set.empty());
  EXPECT_FALSE(set.nearest({ 0, 0 }).has_value());
  EXPECT_TRUE(set.insert(12));
  EXPECT_FALSE(set.insert(12));
  EXPECT_TRUE(set.insert(69));
  EXPECT_EQ(set.size(), 2u);
  EXPECT_TRUE(set.contains(12));
  EXPECT_FALSE(set.contains(13));
  EXPECT_TRUE(set.erase(12));
  EXPECT_FALSE(set.erase(12));
  EXPECT_FALSE(set.contains(12));
  EXPECT_EQ(set.size(), 1u);
  const auto members = set.members();
  ASSERT_EQ(members.size(), 1u);
  EXPECT_EQ(members[0], (Tile{ 9, 6 }));
  EXPECT_EQ(set.nearest({ 0, 0 }), (Tile{ 9, 6 }));
}

TEST(TileSetBasics, TiesGoToSmallestRowThenColumn)
{
  for (int side : { 1, 2, 4, 16 })
  {
    oc::TileSet set(12, 12, side);
    auto idx = [](int i, int j) { return j * 12 + i; };
    // Four tiles at distance 2 from (5, 5).
    set.insert(idx(5, 7));
    set.insert(idx(7, 5));
    set.insert(idx(3, 5));
    set.insert(idx(5, 3));
    EXPECT_EQ(set.nearest({ 5, 5 }), (Tile{ 5, 3 })) << "side " << side;
    set.erase(idx(5, 3));
    EXPECT_EQ(set.nearest({ 5, 5 }), (Tile{ 3, 5 })) << "side " << side;
    set.erase(idx(3, 5));
    EXPECT_EQ(set.nearest({ 5, 5 }), (Tile{ 7, 5 })) << "side " << side;
    // Distance sqrt 5 ties among (4, 7), (6, 3), (3, 6): row 3 wins.
    set.insert(idx(4, 7));
    set.insert(idx(6, 3));
    set.insert(idx(3, 6));
    set.erase(idx(7, 5));
    set.erase(idx(5, 7));
    EXPECT_EQ(set.nearest({ 5, 5 }), (Tile{ 6, 3 })) << "side " << side;
  }
}

std::optional<Tile> bruteNearest(const std::set<int>& members, int cols, const Tile& from)
{
  std::optional<Tile> best;
  long long best_d = std::numeric_limits<long long>::max();
  for (int index : members)  // ascending index = ascending row, then column
  {
    const Tile t{ index % cols, index / cols };
    const long long d = oc::squaredDistance(t, from);
    if (d < best_d)
    {
      best_d = d;
      best = t;
    }
  }
  return best;
}

TEST(TileSetRandomized, NearestMatchesBruteForce)
{
  std::mt19937 rng(20170417);
  for (int side : { 1, 3, 5, 16, 64 })
  {
    const int cols = 37, rows = 23;
    oc::TileSet set(cols, rows, side);
    std::set<int> reference;
    std::uniform_int_distribution<int> any_index(0, cols * rows - 1);
    std::uniform_int_distribution<int> op(0, 9);
    std::uniform_int_distribution<int> qi(-6, cols + 5), qj(-6, rows + 5);
    for (int step = 0; step < 3000; ++step)
    {
      const int o = op(rng);
      if (o < 4)
      {
        const int k = any_index(rng);
        EXPECT_EQ(set.insert(k), reference.insert(k).second);
      }
      else if (o < 7 && !reference.empty())
      {
        // Erase a member half of the time, a random index otherwise.
        int k = any_index(rng);
        if (o < 6)
        {
          auto it = reference.begin();
          std::advance(it, std::uniform_int_distribution<int>(0, static_cast<int>(reference.size()) - 1)(rng));
          k = *it;
        }
        EXPECT_EQ(set.erase(k), reference.erase(k) == 1);
      }
      ASSERT_EQ(set.size(), reference.size());
      // Queries inside and outside the grid.
      const Tile from{ qi(rng), qj(rng) };
      ASSERT_EQ(set.nearest(from), bruteNearest(reference, cols, from))
          << "side " << side << " step " << step << " from " << from.i << "," << from.j;
    }
    std::set<int> listed;
    for (const Tile& t : set.members())
      listed.insert(t.j * cols + t.i);
    EXPECT_EQ(listed, reference);
  }
}

TEST(TileSetRandomized, SparseFarMembers)
{
  // Few members far apart on a large grid: the ring search must go many rings out.
  std::mt19937 rng(99);
  const int cols = 300, rows = 200;
  oc::TileSet set(cols, rows, 8);
  std::set<int> reference;
  for (int round = 0; round < 200; ++round)
  {
    const int k = std::uniform_int_distribution<int>(0, cols * rows - 1)(rng);
    if (reference.size() < 3 || round % 3)
    {
      set.insert(k);
      reference.insert(k);
    }
    else
    {
      const int victim = *reference.begin();
      set.erase(victim);
      reference.erase(victim);
    }
    for (int q = 0; q < 5; ++q)
    {
      const Tile from{ std::uniform_int_distribution<int>(0, cols - 1)(rng),
                       std::uniform_int_distribution<int>(0, rows - 1)(rng) };
      ASSERT_EQ(set.nearest(from), bruteNearest(reference, cols, from));
    }
  }
}

// ---------------------------------------------------------------- BacktrackingList

class BacktrackingListTest : public testing::TestWithParam<Criterion>
{
protected:
  static std::set<int> bruteCorners(const oc::CoverageModel& m, Criterion c)
  {
    std::set<int> out;
    for (int k = 0; k < static_cast<int>(m.size()); ++k)
      if (oc::isBacktrackingPoint(m, m.tileAt(k), c))
        out.insert(k);
    return out;
  }
  static std::set<int> bruteFallback(const oc::CoverageModel& m)
  {
    std::set<int> out;
    for (int k = 0; k < static_cast<int>(m.size()); ++k)
      if (oc::bordersFreeTile(m, m.tileAt(k)))
        out.insert(k);
    return out;
  }
  static std::set<int> indices(const oc::TileSet& s, int cols)
  {
    std::set<int> out;
    for (const Tile& t : s.members())
      out.insert(t.j * cols + t.i);
    return out;
  }
};

TEST_P(BacktrackingListTest, IncrementalUpdateMatchesBruteForce)
{
  std::mt19937 rng(4242);
  const int cols = 31, rows = 19;
  oc::CoverageModel m(cols, rows, Eigen::Vector2d::Zero(), 0.2);
  oc::BacktrackingList list(m, GetParam());
  EXPECT_EQ(list.criterion(), GetParam());
  EXPECT_EQ(list.update(), 0u);  // empty journal: no work
  const TileState states[] = { TileState::kUnknown, TileState::kFree, TileState::kCovered, TileState::kObstacle };
  for (int round = 0; round < 60; ++round)
  {
    const std::size_t before = m.journal().size();
    const int changes = std::uniform_int_distribution<int>(0, 25)(rng);
    for (int c = 0; c < changes; ++c)
    {
      // Edge tiles often, to exercise out-of-grid neighbours.
      Tile t{ std::uniform_int_distribution<int>(0, cols - 1)(rng),
              std::uniform_int_distribution<int>(0, rows - 1)(rng) };
      if (c % 5 == 0)
        t.i = 0;
      m.setState(t, states[std::uniform_int_distribution<int>(0, 3)(rng)]);
    }
    const std::size_t n = m.journal().size() - before;
    const std::size_t work = list.update();
    EXPECT_LE(work, 9 * n) << "round " << round;
    ASSERT_EQ(indices(list.corners(), cols), bruteCorners(m, GetParam())) << "round " << round;
    ASSERT_EQ(indices(list.fallback(), cols), bruteFallback(m)) << "round " << round;
    EXPECT_EQ(list.update(), 0u);  // nothing changed since
  }
}

TEST_P(BacktrackingListTest, WorkDoesNotGrowWithTheMap)
{
  oc::CoverageModel m(1000, 1000, Eigen::Vector2d::Zero(), 0.2);
  oc::BacktrackingList list(m, GetParam());
  m.setState({ 500, 500 }, TileState::kCovered);
  m.setState({ 501, 500 }, TileState::kFree);
  m.setState({ 501, 499 }, TileState::kObstacle);
  m.setState({ 501, 501 }, TileState::kFree);
  m.setState({ 501, 501 }, TileState::kFree);  // no change: not in the journal
  const std::size_t work = list.update();
  EXPECT_LE(work, 9u * 4u);
  EXPECT_GT(work, 0u);
  // (500, 500): v1 free, v8 blocked -> a point under both criteria; v1 free borders it -> fallback too.
  EXPECT_TRUE(list.corners().contains(m.index({ 500, 500 })));
  EXPECT_TRUE(list.fallback().contains(m.index({ 500, 500 })));
  EXPECT_EQ(list.corners().size(), 1u);
  EXPECT_EQ(list.fallback().size(), 1u);
}

TEST_P(BacktrackingListTest, DiscardUntilANearbyChange)
{
  oc::CoverageModel m(9, 9, Eigen::Vector2d::Zero(), 0.2);
  oc::BacktrackingList list(m, GetParam());
  m.setState({ 4, 4 }, TileState::kCovered);
  m.setState({ 5, 4 }, TileState::kFree);
  m.setState({ 5, 3 }, TileState::kObstacle);
  list.update();
  ASSERT_TRUE(list.corners().contains(m.index({ 4, 4 })));
  list.discard({ 4, 4 });
  EXPECT_FALSE(list.corners().contains(m.index({ 4, 4 })));
  EXPECT_FALSE(list.fallback().contains(m.index({ 4, 4 })));
  list.update();  // nothing changed: stays discarded
  EXPECT_FALSE(list.corners().contains(m.index({ 4, 4 })));
  m.setState({ 8, 8 }, TileState::kFree);  // far away: stays discarded
  list.update();
  EXPECT_FALSE(list.corners().contains(m.index({ 4, 4 })));
  m.setState({ 3, 5 }, TileState::kObstacle);  // a neighbour: re-evaluated
  list.update();
  EXPECT_TRUE(list.corners().contains(m.index({ 4, 4 })));
  EXPECT_TRUE(list.fallback().contains(m.index({ 4, 4 })));
  list.discard({ -1, 3 });  // outside: ignored
}

// A point dropped while the way to it was blocked: no change near it would bring it back (the way is open again far
// from it); reconsiderAll() does, and only what still qualifies.
TEST_P(BacktrackingListTest, ReconsiderAllBringsBackDiscardedPointsThatStillQualify)
{
  oc::CoverageModel m(9, 9, Eigen::Vector2d::Zero(), 0.2);
  oc::BacktrackingList list(m, GetParam());
  m.setState({ 4, 4 }, TileState::kCovered);
  m.setState({ 5, 4 }, TileState::kFree);
  m.setState({ 5, 3 }, TileState::kObstacle);
  m.setState({ 1, 1 }, TileState::kCovered);
  m.setState({ 2, 1 }, TileState::kFree);
  m.setState({ 2, 0 }, TileState::kObstacle);
  list.update();
  const std::set<int> corners = indices(list.corners(), 9), fallback = indices(list.fallback(), 9);
  ASSERT_TRUE(corners.count(m.index({ 4, 4 })) && corners.count(m.index({ 1, 1 })));
  list.discard({ 4, 4 });
  list.discard({ 1, 1 });
  m.setState({ 2, 1 }, TileState::kCovered);   // (1, 1) no longer borders a free tile
  m.setState({ 8, 8 }, TileState::kObstacle);  // a change far from (4, 4)
  list.update();
  EXPECT_FALSE(list.corners().contains(m.index({ 4, 4 })));
  EXPECT_GE(list.reconsiderAll(), 1u);
  EXPECT_TRUE(list.corners().contains(m.index({ 4, 4 })));
  EXPECT_TRUE(list.fallback().contains(m.index({ 4, 4 })));
  EXPECT_FALSE(list.fallback().contains(m.index({ 1, 1 })));
  EXPECT_EQ(indices(list.corners(), 9), bruteCorners(m, GetParam()));
  EXPECT_EQ(indices(list.fallback(), 9), bruteFallback(m));
  EXPECT_EQ(list.reconsiderAll(), 0u);  // nothing left out: nothing comes back
}

INSTANTIATE_TEST_SUITE_P(BothCriteria, BacktrackingListTest, testing::Values(Criterion::kEq2, Criterion::kEq5),
                         [](const testing::TestParamInfo<Criterion>& info) {
                           return std::string(oc::toString(info.param));
                         });

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
