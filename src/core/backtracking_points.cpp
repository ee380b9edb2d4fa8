#include <online_coverage/core/backtracking_points.h>

#include <algorithm>
#include <limits>

namespace online_coverage
{
const char* toString(Criterion c) { return c == Criterion::kEq2 ? "eq2" : "eq5"; }

std::optional<Criterion> parseCriterion(const std::string& s)
{
  if (s == "eq2")
    return Criterion::kEq2;
  if (s == "eq5")
    return Criterion::kEq5;
  return std::nullopt;
}

int cornerSum(const CoverageModel& model, const Tile& v, Criterion criterion)
{
  // n[k] is the state of v_k (1-based, as in the paper); n[0] is unused.
  std::array<TileState, 9> n{};
  for (int k = 1; k <= 8; ++k)
    n[k] = model.state(v + kNeighbourOffsets[k - 1]);
  int sum = tau(n[1], n[8]) + tau(n[1], n[2]) + tau(n[5], n[6]) + tau(n[5], n[4]) + tau(n[7], n[6]) + tau(n[7], n[8]);
  if (criterion == Criterion::kEq5)
    sum += tau(n[5], n[7]) + tau(n[5], n[3]) + tau(n[1], n[7]) + tau(n[1], n[3]);
  return sum;
}

bool isBacktrackingPoint(const CoverageModel& model, const Tile& v, Criterion criterion)
{
  return model.state(v) == TileState::kCovered && cornerSum(model, v, criterion) >= 1;
}

bool bordersFreeTile(const CoverageModel& model, const Tile& v)
{
  if (model.state(v) != TileState::kCovered)
    return false;
  for (const Tile& d : kBoustrophedonOrder)
    if (model.state(v + d) == TileState::kFree)
      return true;
  return false;
}

TileSet::TileSet(int cols, int rows, int bucket_side)
  : cols_(cols),
    rows_(rows),
    side_(std::max(1, bucket_side)),
    bucket_cols_((cols + side_ - 1) / side_),
    bucket_rows_((rows + side_ - 1) / side_),
    buckets_(static_cast<std::size_t>(bucket_cols_) * bucket_rows_),
    slot_(static_cast<std::size_t>(cols) * rows, -1)
{}

bool TileSet::insert(int index)
{
  if (slot_[index] >= 0)
    return false;
  const int i = index % cols_, j = index / cols_;
  auto& bucket = buckets_[static_cast<std::size_t>(j / side_) * bucket_cols_ + i / side_];
  slot_[index] = static_cast<int>(bucket.size());
  bucket.push_back(index);
  ++size_;
  return true;
}

bool TileSet::erase(int index)
{
  const int pos = slot_[index];
  if (pos < 0)
    return false;
  const int i = index % cols_, j = index / cols_;
  auto& bucket = buckets_[static_cast<std::size_t>(j / side_) * bucket_cols_ + i / side_];
  const int last = bucket.back();
  bucket[pos] = last;
  slot_[last] = pos;
  bucket.pop_back();
  slot_[index] = -1;
  --size_;
  return true;
}

std::optional<Tile> TileSet::nearest(const Tile& from) const
{
  if (size_ == 0)
    return std::nullopt;
  const int bx = std::clamp(from.i / side_, 0, bucket_cols_ - 1);
  const int by = std::clamp(from.j / side_, 0, bucket_rows_ - 1);
  long long best_d = std::numeric_limits<long long>::max();
  Tile best{ -1, -1 };
  auto consider = [&](int bucket_x, int bucket_y) {
    for (int index : buckets_[static_cast<std::size_t>(bucket_y) * bucket_cols_ + bucket_x])
    {
      const Tile t{ index % cols_, index / cols_ };
      const long long d = squaredDistance(t, from);
      if (d < best_d || (d == best_d && (t.j < best.j || (t.j == best.j && t.i < best.i))))
      {
        best_d = d;
        best = t;
      }
    }
  };
  const int max_ring = std::max({ bx, by, bucket_cols_ - 1 - bx, bucket_rows_ - 1 - by });
  for (int r = 0; r <= max_ring; ++r)
  {
    if (r >= 1 && best_d != std::numeric_limits<long long>::max())
    {
      // Every tile in ring r is at least (r - 1) * side + 1 tiles away along one axis (when `from` lies in
      // its own bucket); a tie must still be seen, so stop only when the bound is strictly larger.
      const long long gap = static_cast<long long>(r - 1) * side_ + 1;
      const bool inside = from.i >= 0 && from.j >= 0 && from.i < cols_ && from.j < rows_;
      if (inside && gap * gap > best_d)
        break;
    }
    for (int x = bx - r; x <= bx + r; ++x)
    {
      if (x < 0 || x >= bucket_cols_)
        continue;
      if (r == 0)
      {
        consider(x, by);
        continue;
      }
      if (by - r >= 0)
        consider(x, by - r);
      if (by + r < bucket_rows_)
        consider(x, by + r);
    }
    for (int y = by - r + 1; y <= by + r - 1; ++y)
    {
      if (r == 0 || y < 0 || y >= bucket_rows_)
        continue;
      if (bx - r >= 0)
        consider(bx - r, y);
      if (bx + r < bucket_cols_)
        consider(bx + r, y);
    }
  }
  return best;
}

std::vector<Tile> TileSet::members() const
{
  std::vector<Tile> out;
  out.reserve(size_);
  for (const auto& bucket : buckets_)
    for (int index : bucket)
      out.push_back({ index % cols_, index / cols_ });
  return out;
}

void TileSet::gridShifted(const GridShift& shift)
{
  const std::vector<Tile> kept = members();
  TileSet grown(shift.cols, shift.rows, side_);
  for (const Tile& t : kept)
  {
    const Tile n = shift.apply(t);
    if (n.i >= 0 && n.j >= 0 && n.i < shift.cols && n.j < shift.rows)
      grown.insert(n.j * shift.cols + n.i);
  }
  *this = std::move(grown);
}

BacktrackingList::BacktrackingList(const CoverageModel& model, Criterion criterion)
  : model_(model), criterion_(criterion), corners_(model.cols(), model.rows()), fallback_(model.cols(), model.rows())
{
  model_.addListener(this);
}

BacktrackingList::~BacktrackingList() { model_.removeListener(this); }

void BacktrackingList::gridShifted(const GridShift& shift)
{
  corners_.gridShifted(shift);
  fallback_.gridShifted(shift);
}

void BacktrackingList::evaluate(const Tile& v)
{
  if (!model_.contains(v))
    return;
  const int index = model_.index(v);
  if (isBacktrackingPoint(model_, v, criterion_))
    corners_.insert(index);
  else
    corners_.erase(index);
  if (bordersFreeTile(model_, v))
    fallback_.insert(index);
  else
    fallback_.erase(index);
}

void BacktrackingList::discard(const Tile& v)
{
  if (!model_.contains(v))
    return;
  corners_.erase(model_.index(v));
  fallback_.erase(model_.index(v));
}

std::size_t BacktrackingList::reconsiderAll()
{
  update();
  const std::size_t before = corners_.size() + fallback_.size();
  for (std::size_t k = 0; k < model_.size(); ++k)
    evaluate(model_.tileAt(static_cast<int>(k)));
  return corners_.size() + fallback_.size() - before;
}

std::size_t BacktrackingList::update()
{
  const auto& journal = model_.journal();
  std::size_t work = 0;
  for (; cursor_ < journal.size(); ++cursor_)
  {
    const Tile c = model_.tileAt(journal[cursor_].index);
    evaluate(c);
    for (const Tile& d : kNeighbourOffsets)
      evaluate(c + d);
    work += 9;
  }
  return work;
}

}  // namespace online_coverage
