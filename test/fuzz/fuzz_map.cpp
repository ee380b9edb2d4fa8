// libFuzzer harness of the map_server loader: an input starting like a PNG or binary PGM/PPM is the image
// of a fixed YAML, anything else is the YAML (whose image names resolve among copies of the seed images).
// Only MapLoadError may come out; anything else (and every sanitizer report) is a finding.
#include "fuzz_support.h"

#include <online_coverage/core/map_io.h>

#include <cstring>

namespace oc = online_coverage;
namespace fs = std::filesystem;

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  oc::fuzzing::setFuzzLimits();
  // Images the seed YAMLs name, beside the YAML the harness writes.
  for (const char* dir : { OC_FUZZ_MAPS_DIR "/test", OC_FUZZ_TEST_DATA_DIR })
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".pgm" || e.path().extension() == ".png")
        fs::copy_file(e.path(), oc::fuzzing::workDir() / e.path().filename(), fs::copy_options::overwrite_existing);
  std::ofstream((oc::fuzzing::workDir() / "image.yaml").string())
      << "image: input.img\nresolution: 0.02\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
         "free_thresh: 0.196\nmode: trinary\n";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const bool image = (size >= 2 && data[0] == 'P' && (data[1] == '5' || data[1] == '6')) ||
                     (size >= 4 && std::memcmp(data, "\x89PNG", 4) == 0);
  const std::string yaml =
      image ? (oc::fuzzing::workDir() / "image.yaml").string() : oc::fuzzing::writeInput("input.yaml", data, size);
  if (image)
    oc::fuzzing::writeInput("input.img", data, size);
  try
  {
    oc::loadGroundTruth(yaml, 0.1);
  }
  catch (const oc::MapLoadError&)
  {}
  return 0;
}
