#pragma once
// Numbers written once: pi, and the shortest decimal text that reads back to the same value
// (graph files, logs and YAML outputs must round-trip exactly).
#include <string>

namespace mrg {

constexpr double kPi = 3.14159265358979323846;

// The shortest decimal form that parses back to exactly `value` ("0.05", "1e-07", "inf", "nan").
std::string shortestDecimal(double value);
// The same for a float (a ROS message field): "0.05" rather than "0.0500000007".
std::string shortestDecimal(float value);

}  // namespace mrg
