#include "multi_robot_guidance/util/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

namespace mrg {

namespace fs = std::filesystem;

namespace {

fs::path parentOf(const fs::path& target) {
  return target.has_parent_path() ? target.parent_path() : fs::path(".");
}

}  // namespace

std::string temporaryPathFor(const std::string& path) {
  // A trailing slash ("stages/") names the folder itself.
  const fs::path target = fs::path(path).has_filename() ? fs::path(path) : fs::path(path).parent_path();
  std::random_device rd;
  return (parentOf(target) / ("." + target.filename().string() + ".tmp." +
                              std::to_string(::getpid()) + "." + std::to_string(rd())))
      .string();
}

bool parseTemporaryName(const std::string& file_name, std::string* target_name, long* pid) {
  // The random part: decimal digits here, [a-z0-9_] from Python's tempfile.
  static const std::regex pattern(R"(\.(.+)\.tmp\.([0-9]{1,10})\.([A-Za-z0-9_]+))");
  std::smatch m;
  if (!std::regex_match(file_name, m, pattern)) return false;
  if (target_name) *target_name = m[1].str();
  if (pid) *pid = std::stol(m[2].str());
  return true;
}

bool processRunning(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::vector<std::string> removeAbandonedTemporaries(
    const std::string& dir, const std::function<bool(const std::string& target_name)>& is_target) {
  std::vector<std::string> removed;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    std::string target;
    long pid = 0;
    if (!parseTemporaryName(entry.path().filename().string(), &target, &pid)) continue;
    if (!is_target(target) || processRunning(pid)) continue;
    const fs::file_status status = entry.symlink_status(ec);
    if (ec || !(fs::is_regular_file(status) || fs::is_directory(status))) continue;
    std::error_code remove_ec;
    fs::remove_all(entry.path(), remove_ec);
    if (!remove_ec) removed.push_back(entry.path().string());
  }
  return removed;
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary) {
  const fs::path target(path);
  const fs::path dir = parentOf(target);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw FileError(path + ": directory " + dir.string() + " does not exist");
  }
  const fs::path tmp = temporaryPathFor(path);
  try {
    std::ofstream out(tmp, binary ? std::ios::out | std::ios::binary | std::ios::trunc
                                  : std::ios::out | std::ios::trunc);
    if (!out) throw FileError(path + ": cannot create temporary file " + tmp.string());
    write(out);
    out.flush();
    if (!out) throw FileError(path + ": write failed (" + std::strerror(errno) + ")");
    out.close();
    if (!out) throw FileError(path + ": closing the temporary file failed");
    fs::rename(tmp, target, ec);
    if (ec) throw FileError(path + ": cannot rename temporary file into place: " + ec.message());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

void writeFileAtomically(const std::string& path, const std::string& contents, bool binary) {
  writeFileAtomically(path, [&](std::ostream& out) { out << contents; }, binary);
}

void makeDirectories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw FileError(path + ": cannot create directory: " + ec.message());
}

void replaceDirectoryAtomically(const std::string& dir,
                                const std::function<void(const std::string& tmp_dir)>& fill) {
  fs::path target = fs::path(dir).has_filename() ? fs::path(dir) : fs::path(dir).parent_path();
  std::error_code link_ec;
  // A link to a folder stays a link: the folder it leads to is the one replaced.
  if (fs::is_symlink(fs::symlink_status(target, link_ec))) {
    const fs::path real = fs::canonical(target, link_ec);
    if (link_ec) throw FileError(dir + ": cannot follow the link: " + link_ec.message());
    target = real;
  }
  const fs::path parent = parentOf(target);
  makeDirectories(parent.string());
  const std::string name = target.filename().string();
  removeAbandonedTemporaries(parent.string(), [&](const std::string& t) { return t == name; });
  const fs::path tmp = temporaryPathFor(target.string());
  std::error_code ec;
  try {
    fs::create_directory(tmp, ec);
    if (ec) throw FileError(dir + ": cannot create the temporary folder " + tmp.string() + ": " + ec.message());
    fill(tmp.string());
    const fs::file_status status = fs::symlink_status(target, ec);
    if (!fs::exists(status)) {
      fs::rename(tmp, target, ec);
      if (ec) throw FileError(dir + ": cannot rename the temporary folder into place: " + ec.message());
      return;
    }
    if (!fs::is_directory(status)) throw FileError(dir + ": exists and is not a folder");
    // One step where the file system swaps two names; after it `tmp` holds the old set.
    if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
      const fs::path aside = temporaryPathFor(target.string());
      fs::rename(target, aside, ec);
      if (ec) throw FileError(dir + ": cannot move the old folder aside: " + ec.message());
      fs::rename(tmp, target, ec);
      if (ec) {
        std::error_code back;
        fs::rename(aside, target, back);
        throw FileError(dir + ": cannot rename the temporary folder into place: " + ec.message());
      }
      fs::remove_all(aside, ec);
      return;
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(tmp, ec);  // the old set
}

ScratchFile::ScratchFile(const std::string& dir) : dir_(dir) {
  fd_ = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd_ < 0) {
    // No O_TMPFILE on this file system: a named file, unlinked at once.
    const std::string path = temporaryPathFor((fs::path(dir) / "scratch").string());
    fd_ = ::open(path.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, 0600);
    if (fd_ >= 0) ::unlink(path.c_str());
  }
  if (fd_ < 0) throw FileError(dir + ": cannot create a scratch file: " + std::strerror(errno));
}

ScratchFile::~ScratchFile() {
  if (fd_ >= 0) ::close(fd_);
}

void ScratchFile::write(uint64_t offset, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::pwrite(fd_, p, size, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw FileError(dir_ + ": writing the scratch file failed: " + std::strerror(errno));
    p += n;
    size -= static_cast<size_t>(n);
    offset += static_cast<uint64_t>(n);
  }
}

void ScratchFile::read(uint64_t offset, void* data, size_t size) const {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::pread(fd_, p, size, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw FileError(dir_ + ": reading the scratch file failed: " + (n == 0 ? std::string("short file") : std::strerror(errno)));
    p += n;
    size -= static_cast<size_t>(n);
    offset += static_cast<uint64_t>(n);
  }
}

}  // namespace mrg
