#include "multi_robot_guidance/util/files.h"

#include <filesystem>
#include <fstream>
#include <new>

namespace mrg {

namespace {

namespace fs = std::filesystem;

const char* typeName(fs::file_type type) {
  switch (type) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::fifo: return "a FIFO (named pipe)";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::socket: return "a socket";
    default: return "not a file";
  }
}

}  // namespace

void requireRegularFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);  // follows links
  if (!fs::exists(status)) throw FileReadError(FileReadError::Problem::CannotOpen, path);
  if (!fs::is_regular_file(status)) {
    throw FileReadError(FileReadError::Problem::NotRegularFile, path,
                        std::string("is ") + typeName(status.type()) + ", not a regular file");
  }
}

std::string readWholeFile(const std::string& path, uint64_t max_bytes) {
  requireRegularFile(path);
  std::error_code ec;
  const uint64_t size = fs::file_size(path, ec);
  if (ec) throw FileReadError(FileReadError::Problem::ReadFailed, path);
  const auto tooLarge = [&](const std::string& size_text) {
    return FileReadError(FileReadError::Problem::TooLarge, path,
                         "is " + size_text + " bytes, above the limit of " +
                             std::to_string(max_bytes) + " bytes");
  };
  if (size > max_bytes) throw tooLarge(std::to_string(size));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileReadError(FileReadError::Problem::CannotOpen, path);
  std::string bytes;
  try {
    // In pieces, so that a file that grows while it is read (or that reports no size, as
    // /proc files do) still stops at the bound.
    bytes.reserve(static_cast<size_t>(size));
    char piece[65536];
    while (in) {
      in.read(piece, sizeof piece);
      const auto got = static_cast<size_t>(in.gcount());
      if (bytes.size() + got > max_bytes) throw tooLarge("more than " + std::to_string(max_bytes));
      bytes.append(piece, got);
    }
  } catch (const std::bad_alloc&) {
    throw FileReadError(FileReadError::Problem::OutOfMemory, path,
                        "out of memory reading " + std::to_string(size) + " bytes");
  }
  if (in.bad()) throw FileReadError(FileReadError::Problem::ReadFailed, path);
  return bytes;
}

}  // namespace mrg
