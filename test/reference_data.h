// Where the tests and benchmarks find the reference data (the authors' maps, graphs and
// instances; read where it is, never copied into the repository): the environment variable
// MRG_REFERENCE_DIR when set, else ../shared/reference beside the checkout (MRG_SOURCE_DIR, the
// real path of the checkout, defined by cmake/core_tests.cmake; without it, relative to the
// working directory). Python: multi_robot_guidance.reference.reference_dir(); shell scripts:
// the same variable with the same default.
#pragma once

#include <cstdlib>
#include <string>

namespace mrg_test {

inline std::string referenceDir() {
  const char* dir = std::getenv("MRG_REFERENCE_DIR");
  if (dir != nullptr && *dir != '\0') return dir;
#ifdef MRG_SOURCE_DIR
  return MRG_SOURCE_DIR "/../shared/reference";
#else
  return "../shared/reference";
#endif
}

// The reason a test gives when it skips because `looked_at` (in the reference folder) is absent.
inline std::string referenceMissing(const std::string& looked_at) {
  return "reference data not found at " + looked_at +
         " (set MRG_REFERENCE_DIR to the reference folder; default ../shared/reference beside "
         "the checkout)";
}

}  // namespace mrg_test
