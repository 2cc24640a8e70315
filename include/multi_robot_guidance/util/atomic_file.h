#pragma once
// Outputs are written to a temporary file beside the target and renamed into place, so a
// reader never sees a half-written file and a failed write leaves the old file untouched.
//
// Temporaries are named `.<target name>.tmp.<pid>.<random>` in the target's directory
// (temporaryPathFor; the Python scripts' files.write_with names theirs the same way). A writer
// killed before its rename leaves one behind: removeAbandonedTemporaries() clears those of
// writers that are no longer running, and never touches a name outside that pattern.
#include <cstdint>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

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

// A new temporary path for `path` (a file or a folder): `.<name>.tmp.<pid>.<random>` beside it.
std::string temporaryPathFor(const std::string& path);
// Whether `file_name` (no directory part) is a temporary of temporaryPathFor; sets the name of
// its target and the id of the process that made it.
bool parseTemporaryName(const std::string& file_name, std::string* target_name = nullptr,
                        long* pid = nullptr);
// Whether process `pid` is running on this machine.
bool processRunning(long pid);
// Removes from `dir` every temporary (file or folder, not a link) of temporaryPathFor whose
// target name `is_target` accepts and whose process is no longer running on this machine: what
// a killed writer left. Returns the removed paths; a missing `dir` removes nothing.
std::vector<std::string> removeAbandonedTemporaries(
    const std::string& dir, const std::function<bool(const std::string& target_name)>& is_target);

// Writes the folder `dir` whole: `fill` writes its contents into a new temporary folder beside
// it (temporaryPathFor(dir)), which then takes the place of `dir` in one step (an exchange of
// the two names where the file system has it, else rename the old folder aside, rename the new
// one in), and the old folder is removed. A reader sees the old set or the new one, never a
// mix; a failure in `fill` removes the temporary folder and leaves `dir` as it was. Abandoned
// temporary folders of `dir` (killed earlier runs) are removed first. Throws FileError naming
// `dir`.
void replaceDirectoryAtomically(const std::string& dir,
                                const std::function<void(const std::string& tmp_dir)>& fill);

// A file without a name, in `dir` (O_TMPFILE, or created and unlinked at once where the file
// system lacks it): scratch space that disappears when it is closed or its process dies.
// Blocks are written and read at byte offsets, from several threads at once. Throws FileError
// naming `dir`.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& dir);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  void write(uint64_t offset, const void* data, size_t size);
  void read(uint64_t offset, void* data, size_t size) const;

 private:
  std::string dir_;
  int fd_ = -1;
};

}  // namespace mrg
