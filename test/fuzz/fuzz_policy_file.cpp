// libFuzzer target: the policy-file reader (guidance/policy_file.h). The input is written to a
// regular file per run (the reader takes a path) and read twice: the header alone
// (readPolicyFileHeader) and the whole file (loadPolicyFile). A file is refused with
// PolicyFileError or read whole; a file read whole has a header that reads alone too.
// Mutations rarely keep the three checksums right, so each input of at least a header is also
// read with its checksums recomputed (payload, timing, header; offsets of docs/policy_files.md):
// that reaches the checks behind them (state count, sizes, payload).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_files.h"
#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/util/hash.h"

namespace {

void readBothWays(const std::string& bytes) {
  const std::string path =
      mrg_fuzz::writeScratchFile("fuzz.policy", reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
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
}

void putU64(std::string& bytes, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) bytes[at + static_cast<size_t>(i)] = static_cast<char>(v >> (8 * i));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  readBothWays(bytes);
  if (size >= mrg::kPolicyHeaderSize) {
    const size_t header = mrg::kPolicyHeaderSize, timing = mrg::kPolicyTimingOffset;
    putU64(bytes, 120, mrg::fnv1a64(bytes.data() + header, size - header));
    putU64(bytes, 144, mrg::fnv1a64(bytes.data() + timing, 16));
    putU64(bytes, 152, mrg::fnv1a64(bytes.data(), timing));
    readBothWays(bytes);
  }
  return 0;
}
