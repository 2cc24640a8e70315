#pragma once
// Reading a whole file, once for every reader (maps, graphs, policy files); each reader turns the
// failure into its own error type with its own wording.
#include <stdexcept>
#include <string>

namespace mrg {

class FileReadError : public std::runtime_error {
 public:
  enum class Problem { CannotOpen, ReadFailed };
  FileReadError(Problem problem, const std::string& path)
      : std::runtime_error(path + (problem == Problem::CannotOpen ? ": cannot open"
                                                                  : ": error while reading")),
        problem(problem) {}
  const Problem problem;
};

// The file's bytes (binary mode); throws FileReadError.
std::string readWholeFile(const std::string& path);

}  // namespace mrg
