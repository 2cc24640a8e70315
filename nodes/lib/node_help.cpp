#include "lib/node_help.h"

#include <cstring>
#include <iostream>

namespace mrg_ros {

bool printHelpIfAsked(int argc, char** argv, const std::string& node, const std::string& summary,
                      const std::string& arguments) {
  bool asked = false;
  for (int i = 1; i < argc; ++i) {
    asked = asked || std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0;
  }
  if (!asked) return false;
  std::cout << "usage: rosrun multi_robot_guidance " << node
            << (arguments.empty() ? "" : " " + arguments) << " [_PARAM:=VALUE ...] [__name:=NAME]\n"
            << summary << "\n"
            << "Private parameters are given as _name:=value (or in a launch file); a parameter "
               "the node does not know is named in a warning.\n"
            << "Topics, services and every parameter with its default: docs/nodes.md#" << node
            << "\n";
  return true;
}

}  // namespace mrg_ros
