#include <online_coverage/mapping/octomap_io.h>

#include <online_coverage/core/limits.h>

#include <octomap/AbstractOcTree.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <sstream>
#include <vector>

namespace online_coverage
{
namespace mapping
{
namespace
{
constexpr const char* kBinaryHeader = "# Octomap OcTree binary file";
constexpr const char* kFullHeader = "# Octomap OcTree file";
constexpr unsigned kMaxDepth = 16;
// OctoMap keys are 16 bits around the centre key 32768; a tree spans +-32768 voxels.
constexpr long kCentreKey = 32768;
constexpr long kMaxKey = 65535;
// Voxel sides accepted from a file [m]: beyond these the key arithmetic of OctoMap leaves the double range.
constexpr double kMinResolution = 1e-4;
constexpr double kMaxResolution = 1e3;

std::string num(double v)
{
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

/// Silences std::cerr while OctoMap parses (it prints its own complaints there), restoring it on scope exit.
/// std::cerr is process-wide: nothing else of the package writes to it while a file is read.
class QuietCerr
{
public:
  QuietCerr() : saved_(std::cerr.rdbuf(nullptr)) {}
  ~QuietCerr() { std::cerr.rdbuf(saved_); }
  QuietCerr(const QuietCerr&) = delete;
  QuietCerr& operator=(const QuietCerr&) = delete;

private:
  std::streambuf* saved_;
};

/// OctoMap's own header parser (a protected static of AbstractOcTree), so that the package checks exactly
/// the bytes OctoMap will read as data: the stream is left where OctoMap's readers start the node data.
struct HeaderReader : octomap::AbstractOcTree
{
  static bool read(std::istream& s, std::string& id, unsigned& size, double& res)
  {
    return AbstractOcTree::readHeader(s, id, size, res);
  }
};

/// Walks a node stream without building anything; false when it ends early or nests too deep.
class StreamCheck
{
public:
  StreamCheck(const std::string& data, std::size_t pos, std::size_t max_nodes)
    : data_(data), pos_(pos), max_nodes_(max_nodes)
  {}

  /// .bt: per node two bytes of 2-bit child codes (11 = has children).
  bool binaryNode(unsigned depth)
  {
    if (depth >= kMaxDepth || pos_ + 2 > data_.size())
      return false;
    const auto lo = static_cast<std::uint8_t>(data_[pos_]), hi = static_cast<std::uint8_t>(data_[pos_ + 1]);
    pos_ += 2;
    const std::uint16_t bits = static_cast<std::uint16_t>(lo | (hi << 8));
    for (unsigned c = 0; c < 8; ++c)
    {
      const unsigned code = (bits >> (2 * c)) & 3u;
      if (code != 0 && ++nodes_ > max_nodes_)
        return false;
      if (code == 3 && !binaryNode(depth + 1))
        return false;
    }
    return true;
  }

  /// .ot: per node a float log-odds and one byte of child bits.
  bool fullNode(unsigned depth)
  {
    if (depth > kMaxDepth || pos_ + sizeof(float) + 1 > data_.size())
      return false;
    pos_ += sizeof(float);
    const auto children = static_cast<std::uint8_t>(data_[pos_++]);
    if (children != 0 && depth == kMaxDepth)
      return false;
    for (unsigned c = 0; c < 8; ++c)
      if (children & (1u << c))
      {
        if (++nodes_ > max_nodes_ || !fullNode(depth + 1))
          return false;
      }
    return true;
  }

  std::size_t nodes() const { return nodes_; }
  bool overBudget() const { return nodes_ > max_nodes_; }

private:
  const std::string& data_;
  std::size_t pos_;
  std::size_t max_nodes_;
  std::size_t nodes_ = 1;  // the root
};

std::string lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
}  // namespace

bool isOctomapPath(const std::string& path)
{
  const std::string l = lower(path);
  auto ends = [&](const char* e) { return l.size() > 3 && l.compare(l.size() - 3, 3, e) == 0; };
  return ends(".bt") || ends(".ot");
}

std::unique_ptr<octomap::OcTree> readOcTree(const std::string& path)
{
  const LoadLimits& limits = loadLimits();
  std::string why;
  const auto file_bytes = regularFileSize(path, why);
  if (!file_bytes)
    throw MapLoadError(path + ": " + why);
  // A node takes at least 2 bytes (.bt, 8 nodes per 2 bytes at most) and at most 5 (.ot): the file size alone
  // bounds what the check below has to read.
  const std::uint64_t max_bytes = 8 * limits.max_octree_nodes + (1u << 20);
  if (*file_bytes > max_bytes)
    throw MapLoadError(path + ": " + std::to_string(*file_bytes) + " bytes is more than an OctoMap of " +
                       std::to_string(limits.max_octree_nodes) + " nodes (the limit) can take");
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw MapLoadError(path + ": cannot open the OctoMap file");
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::istringstream header(bytes);
  std::string line;
  std::getline(header, line);
  // The first line as OctoMap tests it: a prefix comparison.
  const bool binary = line.compare(0, std::string(kBinaryHeader).size(), kBinaryHeader) == 0;
  const bool full = !binary && line.compare(0, std::string(kFullHeader).size(), kFullHeader) == 0;
  if (!binary && !full)
    throw MapLoadError(path + ": not an OctoMap file (the first line is not '" + kBinaryHeader + "' or '" +
                       kFullHeader + "')");
  std::string id;
  unsigned size = 0;
  double res = 0.0;
  bool header_ok = false;
  {
    const QuietCerr quiet;  // the MapLoadError below is the one message
    header_ok = HeaderReader::read(header, id, size, res);
  }
  if (!header_ok)
    throw MapLoadError(path + ": bad OctoMap header (no 'data' line, no 'id', or a resolution that is not positive)");
  if (id != "OcTree")
    throw MapLoadError(path + ": OctoMap tree type '" + id.substr(0, 40) + "' is not supported (only OcTree)");
  if (!(res >= kMinResolution && res <= kMaxResolution))
    throw MapLoadError(path + ": OctoMap resolution " + num(res) + " m is outside [" + num(kMinResolution) + ", " +
                       num(kMaxResolution) + "] m");
  if (size > limits.max_octree_nodes)
    throw MapLoadError(path + ": the OctoMap header says " + std::to_string(size) + " nodes, more than the limit of " +
                       std::to_string(limits.max_octree_nodes));
  // Where OctoMap's readers start reading nodes; the header parser may have run to the end.
  const std::streamoff at = header.tellg();
  const std::size_t payload = at < 0 ? bytes.size() : static_cast<std::size_t>(at);
  // OctoMap reads a binary tree's nodes only when the header's size is not 0, a full tree's nodes always.
  if (size > 0 || full)
  {
    StreamCheck check(bytes, payload, limits.max_octree_nodes);
    const bool ok = binary ? check.binaryNode(0) : check.fullNode(0);
    if (check.overBudget())
      throw MapLoadError(path + ": the OctoMap data holds more than " + std::to_string(limits.max_octree_nodes) +
                         " nodes (the limit)");
    if (!ok)
      throw MapLoadError(path + ": the OctoMap data ends early or nests deeper than 16 levels (truncated or corrupt)");
    if (check.nodes() != static_cast<std::size_t>(size))
      throw MapLoadError(path + ": the OctoMap data holds " + std::to_string(check.nodes()) +
                         " nodes, the header says " + std::to_string(size) + " (truncated or corrupt)");
  }
  std::istringstream in(bytes);
  bytes.clear();
  bytes.shrink_to_fit();
  const QuietCerr quiet;
  if (binary)
  {
    auto tree = std::make_unique<octomap::OcTree>(res);
    if (!tree->readBinary(in))
      throw MapLoadError(path + ": OctoMap could not read the binary tree");
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(in));
  auto* tree = dynamic_cast<octomap::OcTree*>(abstract.get());
  if (!tree)
    throw MapLoadError(path + ": OctoMap could not read the tree as an OcTree");
  abstract.release();
  return std::unique_ptr<octomap::OcTree>(tree);
}

void sliceOcTree(const octomap::OcTree& tree, double z_min, double z_max, const std::string& name,
                 MapMetadata& metadata, OccupancyImage& image, double align)
{
  if (!tree.getRoot() || tree.size() == 0)
    throw MapLoadError(name + ": the OctoMap is empty");
  if (!(z_max >= z_min))
    throw MapLoadError(name + ": the height band is empty");
  const double res = tree.getResolution();
  if (!(res >= kMinResolution && res <= kMaxResolution))
    throw MapLoadError(name + ": OctoMap resolution " + num(res) + " m is outside [" + num(kMinResolution) + ", " +
                       num(kMaxResolution) + "] m");
  // OctoMap's coordToKey, for coordinates within the tree; outside it the key saturates at -1 or 65536
  // (OctoMap's own cast would overflow there).
  const double factor = 1.0 / res;
  auto keyOf = [&](double c) -> long {
    const auto v = floorToInt(factor * c, -static_cast<int>(kCentreKey), static_cast<int>(kMaxKey - kCentreKey));
    if (v)
      return tree.coordToKey(c);
    return factor * c > 0.0 ? kMaxKey + 1 : -1;
  };
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  long kmin[2] = { keyOf(x0 + res / 2), keyOf(y0 + res / 2) };
  const long kmax[2] = { keyOf(x1 - res / 2), keyOf(y1 - res / 2) };
  for (int a = 0; a < 2; ++a)
    if (kmin[a] < 0 || kmax[a] > kMaxKey || kmax[a] < kmin[a])
      throw MapLoadError(name + ": the OctoMap's extent is not a valid key range");
  const double voxels_per_align = align / res;
  if (align > 0.0 && voxels_per_align <= kMaxKey && std::abs(voxels_per_align - std::round(voxels_per_align)) < 1e-6)
  {
    const long n = std::lround(voxels_per_align);
    for (int a = 0; a < 2; ++a)
    {
      const long k = kmin[a] - kCentreKey;  // voxel index of the lower corner
      const long floored = (k >= 0 ? k / n : -((-k + n - 1) / n)) * n;
      kmin[a] = floored + kCentreKey;  // may lie below key 0: the padding is unknown space
    }
  }
  // Band keys by voxel centre, as in TileProjection; only keys the tree has.
  long kz_lo = 1, kz_hi = 0;
  const long kz_from = std::max(0L, keyOf(z_min - 2 * res)), kz_to = std::min(kMaxKey, keyOf(z_max + 2 * res));
  for (long k = kz_from; k <= kz_to; ++k)
  {
    const double z = tree.keyToCoord(static_cast<octomap::key_type>(k));
    if (z < z_min || z > z_max)
      continue;
    if (kz_lo > kz_hi)
      kz_lo = kz_hi = k;
    else
      kz_hi = k;
  }
  if (kz_lo > kz_hi)
    throw MapLoadError(name + ": the height band [" + std::to_string(z_min) + ", " + std::to_string(z_max) +
                       "] m holds no voxel layer");
  const long w = kmax[0] - kmin[0] + 1, h = kmax[1] - kmin[1] + 1;
  const std::uint64_t pixels = static_cast<std::uint64_t>(w) * static_cast<std::uint64_t>(h);
  if (pixels > loadLimits().max_pixels)
    throw MapLoadError(name + ": the OctoMap's slice is " + std::to_string(w) + " x " + std::to_string(h) +
                       " voxels, more than the limit of " + std::to_string(loadLimits().max_pixels) + " pixels");
  std::vector<std::uint8_t> cell(static_cast<std::size_t>(pixels), 0);  // 0 unknown, 1 free, 2 occupied
  const unsigned depth = tree.getTreeDepth();
  const auto key = [](long k) { return static_cast<octomap::key_type>(std::max(0L, k)); };
  const octomap::OcTreeKey lo(key(kmin[0]), key(kmin[1]), key(kz_lo)), hi(key(kmax[0]), key(kmax[1]), key(kz_hi));
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it)
  {
    const long size = 1L << (depth - it.getDepth());
    const octomap::OcTreeKey k = it.getKey();
    const long bx = k[0] & ~(size - 1), by = k[1] & ~(size - 1), bz = k[2] & ~(size - 1);
    if (bz + size - 1 < kz_lo || bz > kz_hi)
      continue;
    const std::uint8_t v = tree.isNodeOccupied(*it) ? 2 : 1;
    for (long ky = std::max(by, kmin[1]); ky <= std::min(by + size - 1, kmax[1]); ++ky)
      for (long kx = std::max(bx, kmin[0]); kx <= std::min(bx + size - 1, kmax[0]); ++kx)
      {
        std::uint8_t& c = cell[static_cast<std::size_t>(ky - kmin[1]) * w + (kx - kmin[0])];
        c = std::max(c, v);
      }
  }
  image.width = static_cast<int>(w);
  image.height = static_cast<int>(h);
  image.cells.assign(cell.size(), -1);
  for (long r = 0; r < h; ++r)
    for (long c = 0; c < w; ++c)
    {
      const std::uint8_t v = cell[static_cast<std::size_t>(r) * w + c];
      image.cells[static_cast<std::size_t>(h - 1 - r) * w + c] = v == 2 ? 100 : (v == 1 ? 0 : -1);
    }
  metadata = MapMetadata();
  metadata.yaml_path = name;
  metadata.image_path = name;
  metadata.resolution = res;
  // keyToCoord(kmin) - res / 2, also for a padded corner below key 0.
  metadata.origin = Eigen::Vector3d((static_cast<double>(kmin[0] - kCentreKey) + 0.5) * res - res / 2,
                                    (static_cast<double>(kmin[1] - kCentreKey) + 0.5) * res - res / 2, 0.0);
}

GroundTruth loadOctomapGroundTruth(const std::string& path, double robot_radius, double z_min, double z_max)
{
  if (!(robot_radius > 0.0) || !std::isfinite(robot_radius))
    throw MapLoadError("robot radius " + std::to_string(robot_radius) + " m must be positive");
  const auto tree = readOcTree(path);
  MapMetadata metadata;
  OccupancyImage image;
  // The least common multiple of voxel and tile side, when it is a whole number of both within 100 voxels.
  const double tile = 2.0 * robot_radius, res = tree->getResolution();
  double align = 0.0;
  for (int n = 1; n <= 100 && align == 0.0; ++n)
  {
    const double tiles = n * res / tile;
    if (std::abs(tiles - std::round(tiles)) < 1e-6 && std::round(tiles) >= 1)
      align = n * res;
  }
  sliceOcTree(*tree, z_min, z_max, path, metadata, image, align);
  return tileMap(metadata, std::move(image), 2.0 * robot_radius);
}

}  // namespace mapping
}  // namespace online_coverage
