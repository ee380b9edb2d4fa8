// Backtracking-point detection (the paper's Eq. 1-5) and the incremental backtracking list.
#pragma once

#include <online_coverage/core/coverage_model.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace online_coverage
{
/// Which sum function detects backtracking points.
enum class Criterion
{
  kEq2,  //!< Viet et al.'s six corner conditions (Eq. 2)
  kEq5,  //!< the paper's ten conditions: Eq. 2 plus four new ones (Eq. 5)
};

const char* toString(Criterion c);
/// "eq2" or "eq5"; std::nullopt for anything else.
std::optional<Criterion> parseCriterion(const std::string& s);

/// Eq. 1: tau(a, b) = 1 when a is free and b is blocked (obstacle or covered).
constexpr int tau(TileState a, TileState b) { return (a == TileState::kFree && isBlockedForTau(b)) ? 1 : 0; }

/// The sum of Eq. 2 or Eq. 5 over the 8 neighbours of v (neighbours numbered as in types.h).
int cornerSum(const CoverageModel& model, const Tile& v, Criterion criterion);

/// Eq. 3: v is a backtracking point when it is covered and its sum is at least 1.
bool isBacktrackingPoint(const CoverageModel& model, const Tile& v, Criterion criterion);

/// The completeness fallback: v is covered and one of its 4 neighbours is free.
bool bordersFreeTile(const CoverageModel& model, const Tile& v);

/**
 * A set of tiles with a nearest-tile query, bucketed on a coarse grid so that a query looks at the
 * buckets around the query point only. Insert and erase are O(1).
 */
class TileSet
{
public:
  /// @param bucket_side side of a bucket [tiles], > 0
  TileSet(int cols, int rows, int bucket_side = 16);

  bool insert(int index);
  bool erase(int index);
  bool contains(int index) const { return slot_[index] >= 0; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  /// The member nearest to `from` (Eq. 4): least Euclidean distance between tile centres; ties go to the
  /// smallest row, then the smallest column, so the choice is deterministic.
  std::optional<Tile> nearest(const Tile& from) const;

  /// All members, in no particular order.
  std::vector<Tile> members() const;

  /// The same members on a grown grid (CoverageModel::grow): O(members + buckets of the new grid).
  void gridShifted(const GridShift& shift);

private:
  int cols_;
  int rows_;
  int side_;
  int bucket_cols_;
  int bucket_rows_;
  std::vector<std::vector<int>> buckets_;
  std::vector<int> slot_;  //!< position of a tile in its bucket, -1 when absent
  std::size_t size_ = 0;
};

/**
 * The backtracking list BL (Eq. 3), kept incrementally. update() reads the model's journal from where
 * it last stopped and re-evaluates only the 3x3 neighbourhood of each changed tile, so the work at a
 * critical point is proportional to the tiles that changed since the previous one, not to the map size.
 * It also keeps the fallback set: covered tiles that border a free tile.
 */
class BacktrackingList final : public GridListener
{
public:
  /// Follows the model's growth (GridListener) while it lives; the model must outlive it.
  BacktrackingList(const CoverageModel& model, Criterion criterion);
  ~BacktrackingList() override;
  BacktrackingList(const BacktrackingList&) = delete;
  BacktrackingList& operator=(const BacktrackingList&) = delete;

  /// Re-indexes both sets for the grown grid; the journal cursor stays valid (the model re-indexes it).
  void gridShifted(const GridShift& shift) override;

  /// Brings both sets up to date with the model. @return tiles evaluated (the work done).
  std::size_t update();

  /// Takes a tile out of both sets until a change near it re-evaluates it (an unreachable candidate).
  void discard(const Tile& v);
  /// Evaluates every tile again, so that candidates discard() took out come back wherever they still qualify (a
  /// way to them that was blocked for a while is open again: no change near them would re-evaluate them).
  /// @return the candidates (corner and fallback points) that came back; O(tiles)
  std::size_t reconsiderAll();

  const TileSet& corners() const { return corners_; }
  const TileSet& fallback() const { return fallback_; }
  Criterion criterion() const { return criterion_; }

private:
  void evaluate(const Tile& v);

  const CoverageModel& model_;
  Criterion criterion_;
  std::size_t cursor_ = 0;
  TileSet corners_;
  TileSet fallback_;
};

}  // namespace online_coverage
