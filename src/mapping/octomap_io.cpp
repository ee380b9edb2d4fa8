#include <online_coverage/mapping/octomap_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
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

/// Walks a node stream without building anything; false when it ends early or nests too deep.
class StreamCheck
{
public:
  StreamCheck(const std::string& data, std::size_t pos) : data_(data), pos_(pos) {}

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
      if (code != 0)
        ++nodes_;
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
        ++nodes_;
        if (!fullNode(depth + 1))
          return false;
      }
    return true;
  }

  std::size_t nodes() const { return nodes_; }

private:
  const std::string& data_;
  std::size_t pos_;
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
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw MapLoadError(path + ": cannot open the OctoMap file");
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::istringstream header(bytes);
  std::string line;
  std::getline(header, line);
  if (!line.empty() && line.back() == '\r')
    line.pop_back();
  const bool binary = line.rfind(kBinaryHeader, 0) == 0;
  const bool full = !binary && line.rfind(kFullHeader, 0) == 0;
  if (!binary && !full)
    throw MapLoadError(path + ": not an OctoMap file (the first line is not '" + kBinaryHeader + "' or '" +
                       kFullHeader + "')");
  std::string id;
  double res = 0.0;
  long long size = -1;
  bool data = false;
  while (std::getline(header, line))
  {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream kv(line);
    std::string key;
    kv >> key;
    if (key == "data")
    {
      data = true;
      break;
    }
    if (key == "id")
      kv >> id;
    else if (key == "size")
      kv >> size;
    else if (key == "res")
      kv >> res;
    else
      throw MapLoadError(path + ": unknown OctoMap header line '" + line.substr(0, 60) + "'");
    if (!kv)
      throw MapLoadError(path + ": bad value in the OctoMap header line '" + line.substr(0, 60) + "'");
  }
  if (!data)
    throw MapLoadError(path + ": the OctoMap header has no 'data' line (truncated?)");
  if (id != "OcTree")
    throw MapLoadError(path + ": OctoMap tree type '" + id + "' is not supported (only OcTree)");
  if (!(res > 0.0) || !std::isfinite(res))
    throw MapLoadError(path + ": OctoMap resolution " + std::to_string(res) + " m is not positive");
  if (size < 0)
    throw MapLoadError(path + ": the OctoMap header has no valid 'size'");
  const std::size_t payload = static_cast<std::size_t>(header.tellg());
  if (size > 0)
  {
    StreamCheck check(bytes, payload);
    const bool ok = binary ? check.binaryNode(0) : check.fullNode(0);
    if (!ok)
      throw MapLoadError(path + ": the OctoMap data ends early or nests deeper than 16 levels (truncated or corrupt)");
    if (check.nodes() != static_cast<std::size_t>(size))
      throw MapLoadError(path + ": the OctoMap data holds " + std::to_string(check.nodes()) + " nodes, the header says " +
                         std::to_string(size) + " (truncated or corrupt)");
  }
  std::istringstream in(bytes);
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

void sliceOcTree(const octomap::OcTree& tree, double z_min, double z_max, const std::string& name, MapMetadata& metadata,
                 OccupancyImage& image, double align)
{
  if (!tree.getRoot() || tree.size() == 0)
    throw MapLoadError(name + ": the OctoMap is empty");
  if (!(z_max >= z_min))
    throw MapLoadError(name + ": the height band is empty");
  double x0, y0, z0, x1, y1, z1;
  tree.getMetricMin(x0, y0, z0);
  tree.getMetricMax(x1, y1, z1);
  const double res = tree.getResolution();
  octomap::OcTreeKey kmin = tree.coordToKey(x0 + res / 2, y0 + res / 2, std::max(z0, z_min) + 0.0);
  const double voxels_per_align = align / res;
  if (align > 0.0 && std::abs(voxels_per_align - std::round(voxels_per_align)) < 1e-6)
  {
    const long n = std::lround(voxels_per_align);
    for (int a = 0; a < 2; ++a)
    {
      const long k = static_cast<long>(kmin[a]) - 32768;  // voxel index of the lower corner
      const long floored = (k >= 0 ? k / n : -((-k + n - 1) / n)) * n;
      kmin[a] = static_cast<octomap::key_type>(floored + 32768);
    }
  }
  const octomap::OcTreeKey kmax = tree.coordToKey(x1 - res / 2, y1 - res / 2, std::min(z1, z_max));
  // Band keys by voxel centre, as in TileProjection.
  unsigned kz_lo = 1, kz_hi = 0;
  for (unsigned k = tree.coordToKey(z_min - 2 * res); k <= tree.coordToKey(z_max + 2 * res); ++k)
  {
    const double z = tree.keyToCoord(k);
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
  const unsigned w = kmax[0] - kmin[0] + 1, h = kmax[1] - kmin[1] + 1;
  std::vector<std::uint8_t> cell(static_cast<std::size_t>(w) * h, 0);  // 0 unknown, 1 free, 2 occupied
  const unsigned depth = tree.getTreeDepth();
  const octomap::OcTreeKey lo(kmin[0], kmin[1], kz_lo), hi(kmax[0], kmax[1], kz_hi);
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it)
  {
    const unsigned size = 1u << (depth - it.getDepth());
    const octomap::OcTreeKey k = it.getKey();
    const unsigned bx = k[0] & ~(size - 1), by = k[1] & ~(size - 1), bz = k[2] & ~(size - 1);
    if (bz + size - 1 < kz_lo || bz > kz_hi)
      continue;
    const std::uint8_t v = tree.isNodeOccupied(*it) ? 2 : 1;
    for (unsigned ky = std::max(by, static_cast<unsigned>(kmin[1])); ky <= std::min(by + size - 1, static_cast<unsigned>(kmax[1])); ++ky)
      for (unsigned kx = std::max(bx, static_cast<unsigned>(kmin[0])); kx <= std::min(bx + size - 1, static_cast<unsigned>(kmax[0])); ++kx)
      {
        std::uint8_t& c = cell[static_cast<std::size_t>(ky - kmin[1]) * w + (kx - kmin[0])];
        c = std::max(c, v);
      }
  }
  image.width = static_cast<int>(w);
  image.height = static_cast<int>(h);
  image.cells.assign(cell.size(), -1);
  for (unsigned r = 0; r < h; ++r)
    for (unsigned c = 0; c < w; ++c)
    {
      const std::uint8_t v = cell[static_cast<std::size_t>(r) * w + c];
      image.cells[static_cast<std::size_t>(h - 1 - r) * w + c] = v == 2 ? 100 : (v == 1 ? 0 : -1);
    }
  metadata = MapMetadata();
  metadata.yaml_path = name;
  metadata.image_path = name;
  metadata.resolution = res;
  metadata.origin = Eigen::Vector3d(tree.keyToCoord(kmin[0]) - res / 2, tree.keyToCoord(kmin[1]) - res / 2, 0.0);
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
