// libFuzzer target: the policy-file reader (guidance/policy_file.h). The input is written to a
// regular file per run (the reader takes a path) and read twice: the header alone
// (readPolicyFileHeader) and the whole file (loadPolicyFile). A file is refused with
// PolicyFileError or read whole; a file read whole has a header that reads alone too.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_files.h"
#include "multi_robot_guidance/guidance/policy_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = mrg_fuzz::writeScratchFile("fuzz.policy", data, size);
  bool header_ok = true;
  try {
    mrg::readPolicyFileHeader(path);
  } catch (const mrg::PolicyFileError&) {
    header_ok = false;
  }
  try {
    mrg::PolicyFileHeader header;
    const mrg::ValueIterationSolution solution = mrg::loadPolicyFile(path, {}, &header);
    if (!header_ok || solution.values.size() != header.num_states) std::abort();
  } catch (const mrg::PolicyFileError&) {
  }
  return 0;
}
