#pragma once
// For the fuzz targets (test/fuzz/*.cpp, docs/fuzzing.md) whose reader takes a file path: one
// temporary folder per fuzzing process, in which each run writes its input as a regular file.
// The folder is removed when the process exits.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace mrg_fuzz {

inline const std::filesystem::path& scratchFolder() {
  static const std::filesystem::path folder = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/mrg_fuzz_XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed: " + pattern);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratchFolder(), ec);
    });
    return std::filesystem::path(pattern);
  }();
  return folder;
}

// Writes `size` bytes to `name` in the scratch folder (replacing what a previous run wrote).
inline std::string writeScratchFile(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = (scratchFolder() / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw std::runtime_error("cannot write the fuzz input " + path);
  return path;
}

}  // namespace mrg_fuzz
