// libFuzzer harness of the generated-map specs (coverage_bench --generate, "generated:" maps of run JSON).
// Only MapLoadError may come out.
#include "fuzz_support.h"

#include <online_coverage/core/map_generator.h>

namespace oc = online_coverage;

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  oc::fuzzing::setFuzzLimits();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try
  {
    oc::generateFromSpec(std::string(reinterpret_cast<const char*>(data), size), 0.2);
  }
  catch (const oc::MapLoadError&)
  {}
  return 0;
}
