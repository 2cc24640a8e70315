#include "multi_robot_guidance/util/numbers.h"

#include <charconv>

namespace mrg {

std::string shortestDecimal(double value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

std::string shortestDecimal(float value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

}  // namespace mrg
