#include "multi_robot_guidance/util/files.h"

#include <fstream>
#include <sstream>

namespace mrg {

std::string readWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileReadError(FileReadError::Problem::CannotOpen, path);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw FileReadError(FileReadError::Problem::ReadFailed, path);
  return bytes.str();
}

}  // namespace mrg
