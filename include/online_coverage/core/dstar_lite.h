// The D* Lite backtracking planner (the paper's "D*" column), which keeps its search between queries.
#pragma once

#include <online_coverage/core/backtracking_planner.h>
#include <online_coverage/core/grid_search.h>

#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <vector>

namespace online_coverage
{
/**
 * D* Lite (Koenig and Likhachev 2002, the optimised version) on the same graph. It searches from the
 * goal towards the start and keeps its search between queries with the same goal: tiles whose
 * traversability changed since the last query (read from the model's journal) are updated and only the
 * affected part is re-planned. A query with another goal, grid or model, or after the grid grew, starts a
 * fresh search.
 * The path is the raw grid path, as in the paper's "D*" column.
 */
class DStarLitePlanner final : public BacktrackingPlanner
{
public:
  DStarLitePlanner() = default;
  std::string name() const override { return "DStarLite"; }
  void reset() override;

  /// Whether the last query reused the previous search (same goal).
  bool lastQueryReused() const { return last_reused_; }

protected:
  void search(const CoverageModel& model, const Tile& start, const Tile& goal, PlanResult& result) override;
  void rejected(PlanStatus status) override;

private:
  struct Key
  {
    double k1, k2;
    bool operator<(const Key& o) const { return k1 < o.k1 || (k1 == o.k1 && k2 < o.k2); }
  };
  struct Entry
  {
    Key key;
    int index;
    bool operator>(const Entry& o) const { return o.key < key || (!(key < o.key) && index > o.index); }
  };

  Key calculateKey(int s) const;
  void updateVertex(int u);
  void computeShortestPath(PlannerStats& stats);
  double g(int s) const { return g_.get(s); }
  double rhs(int s) const { return rhs_.get(s); }
  void startSearch(const CoverageModel& model, const Tile& goal);

  const CoverageModel* model_ = nullptr;
  std::uint64_t model_id_ = 0;     //!< CoverageModel::instanceId() of the model searched
  std::uint64_t model_epoch_ = 0;  //!< CoverageModel::layoutEpoch() of the grid searched
  int goal_ = -1;
  int start_ = -1;
  int last_start_ = -1;
  double km_ = 0.0;
  std::size_t journal_cursor_ = 0;
  bool last_reused_ = false;
  StampedArray<double> g_{ std::numeric_limits<double>::infinity() };
  StampedArray<double> rhs_{ std::numeric_limits<double>::infinity() };
  StampedArray<Key> queued_key_{ Key{ -1.0, -1.0 } };  //!< key of a tile's live queue entry; k1 < 0 when none
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open_;
  std::size_t open_count_ = 0;
  std::size_t touched_ = 0;
};

}  // namespace online_coverage
