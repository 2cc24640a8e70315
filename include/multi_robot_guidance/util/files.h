#pragma once
// Reading a whole file, once for every reader (maps, graphs, policy files); each reader turns the
// failure into its own error type with its own wording.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace mrg {

class FileReadError : public std::runtime_error {
 public:
  enum class Problem {
    CannotOpen,      // missing, or cannot be opened
    ReadFailed,      // the read itself failed
    NotRegularFile,  // a FIFO, a device, a socket or a directory (after following links)
    TooLarge,        // larger than the reader's bound
    OutOfMemory,     // std::bad_alloc while reading
  };
  // what() is "PATH: DETAIL"; DETAIL defaults to "cannot open" / "error while reading".
  FileReadError(Problem problem, const std::string& path, const std::string& detail = "")
      : std::runtime_error(path + ": " + (detail.empty() ? defaultDetail(problem) : detail)),
        problem(problem),
        detail(detail.empty() ? defaultDetail(problem) : detail) {}
  const Problem problem;
  // What is wrong, without the path: "is a FIFO, not a regular file", "is 2000 bytes, above the
  // limit of 1000 bytes", ...
  const std::string detail;

 private:
  static std::string defaultDetail(Problem problem) {
    return problem == Problem::CannotOpen ? "cannot open" : "error while reading";
  }
};

// The default bound of readWholeFile: far above any map YAML or graph this project reads.
constexpr uint64_t kMaxWholeFileBytes = uint64_t(1) << 30;  // 1 GiB

// Throws FileReadError NotRegularFile ("is a FIFO, not a regular file", ...) unless `path` is a
// regular file after following links, CannotOpen when it does not exist. Opening a FIFO would
// block until a writer comes, reading a device may never end: readers check this first.
void requireRegularFile(const std::string& path);

// The file's bytes (binary mode): only a regular file (requireRegularFile), of at most
// `max_bytes` bytes (TooLarge, giving the size found and the limit, checked before reading);
// std::bad_alloc becomes OutOfMemory naming the file. Throws FileReadError.
std::string readWholeFile(const std::string& path, uint64_t max_bytes = kMaxWholeFileBytes);

}  // namespace mrg
