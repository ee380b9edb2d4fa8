// PNG output (libpng's simplified API) and the checks on the output folder.
#include <online_coverage/render/snapshot.h>

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace online_coverage
{
namespace render
{
namespace fs = std::filesystem;

namespace
{
fs::path folderOf(const std::string& path)
{
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

void checkFolder(const fs::path& folder, const std::string& what)
{
  std::error_code ec;
  if (!fs::exists(folder, ec))
    throw SnapshotError(what + ": folder " + folder.string() + " does not exist");
  if (!fs::is_directory(folder, ec))
    throw SnapshotError(what + ": " + folder.string() + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw SnapshotError(what + ": folder " + folder.string() + " is not writable (" + std::strerror(errno) + ")");
}
}  // namespace

void checkWritable(const std::string& path)
{
  if (path.empty())
    throw SnapshotError("the snapshot's output file name is empty");
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw SnapshotError(path + ": is a folder, not a PNG file name");
  checkFolder(folderOf(path), path);
}

void prepareOutputFolder(const std::string& folder)
{
  if (folder.empty())
    throw SnapshotError("the snapshot folder name is empty");
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec)
    throw SnapshotError("snapshot folder " + folder + " cannot be created: " + ec.message());
  checkFolder(folder, "snapshot folder " + folder);
  // access() says yes to root on a read-only file system; a probe file tells the truth.
  const fs::path probe = fs::path(folder) / ".online_coverage_write_probe";
  {
    std::ofstream out(probe);
    if (!out)
      throw SnapshotError("snapshot folder " + folder + " is not writable");
  }
  fs::remove(probe, ec);
}

void writePng(const std::string& path, const Image& image)
{
  checkWritable(path);
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw SnapshotError(path + ": the image to write is empty or inconsistent");
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.rgb.data(), 0, nullptr))
  {
    const std::string message = png.message;
    png_image_free(&png);
    throw SnapshotError(path + ": cannot write the PNG (" + message + ")");
  }
}

void writeSnapshot(const std::string& path, const RunRecord& run, const TileGrid& grid, const SnapshotOptions& options)
{
  checkWritable(path);  // before spending time on the rendering
  writePng(path, renderSnapshot(run, grid, options));
}

void writeSnapshot(const std::string& path, const RunRecord& run, const GroundTruth& truth,
                   const SnapshotOptions& options)
{
  writeSnapshot(path, run, gridFromGroundTruth(truth), options);
}

}  // namespace render
}  // namespace online_coverage
