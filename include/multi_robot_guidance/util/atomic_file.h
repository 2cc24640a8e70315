#pragma once
// Outputs are written to a temporary file beside the target and renamed into place, so a
// reader never sees a half-written file and a failed write leaves the old file untouched.
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>

namespace mrg {

struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Calls `write` with a stream on a temporary file in the target's directory, then renames it
// to `path`. Throws FileError (naming `path`) if the stream fails or the rename does not work;
// the temporary file is removed on any failure.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary = false);
void writeFileAtomically(const std::string& path, const std::string& contents, bool binary = false);

// Creates a directory and its parents; throws FileError naming it on failure.
void makeDirectories(const std::string& path);

}  // namespace mrg
