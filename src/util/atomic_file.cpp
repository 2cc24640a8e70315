#include "multi_robot_guidance/util/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

namespace mrg {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw FileError(path + ": directory " + dir.string() + " does not exist");
  }
  std::random_device rd;
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp." +
                              std::to_string(::getpid()) + "." + std::to_string(rd()));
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

}  // namespace mrg
