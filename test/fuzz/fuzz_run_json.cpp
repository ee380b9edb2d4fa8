// libFuzzer harness of the run JSON reader (coverage_snapshot --json). Only std::runtime_error (which the
// reader documents) may come out.
#include "fuzz_support.h"

#include <online_coverage/core/run.h>

namespace oc = online_coverage;

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  oc::fuzzing::setFuzzLimits();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = oc::fuzzing::writeInput("input.json", data, size);
  try
  {
    oc::readRunsJson(path);
  }
  catch (const std::runtime_error&)
  {}
  return 0;
}
