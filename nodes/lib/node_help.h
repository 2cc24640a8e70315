#pragma once
// `NODE --help` / `-h` for every node: a ROS node reads its settings from private parameters, so
// without this a node takes --help for a file name or ignores it and starts.
#include <string>

namespace mrg_ros {

// When argv holds --help or -h (before any ROS argument is looked at), prints the usage of
// `node` (what it does, how parameters are given, where its reference is) to stdout and returns
// true: main() then returns 0 without initialising ROS.
bool printHelpIfAsked(int argc, char** argv, const std::string& node, const std::string& summary,
                      const std::string& arguments = "");

}  // namespace mrg_ros
