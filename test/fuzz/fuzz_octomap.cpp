// libFuzzer harness of the OctoMap loader: the input is a .bt or .ot file (the header decides), read,
// sliced at [0, 0.5] m and tiled at robot radius 0.075 m (tiles of 0.15 m: the origin is aligned, which
// once wrapped below key 0). Only MapLoadError may come out.
#include "fuzz_support.h"

#include <online_coverage/mapping/octomap_io.h>

namespace oc = online_coverage;

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  oc::fuzzing::setFuzzLimits();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = oc::fuzzing::writeInput("input.bt", data, size);
  try
  {
    oc::mapping::loadOctomapGroundTruth(path, 0.075, 0.0, 0.5);
  }
  catch (const oc::MapLoadError&)
  {}
  return 0;
}
