#include "multi_robot_guidance/util/yaml_checks.h"

#include <set>
#include <utility>
#include <vector>

namespace mrg {

namespace {

std::string keyText(const YAML::Node& key) { return key.IsScalar() ? key.Scalar() : YAML::Dump(key); }

std::string childPath(const std::string& parent, const std::string& step) {
  if (parent.empty()) return step;
  return step.front() == '[' ? parent + step : parent + "." + step;
}

}  // namespace

std::string duplicateYamlKeyProblem(const YAML::Node& node) {
  // An explicit stack (node, where it is), so a deeply nested document cannot exhaust the
  // call stack.
  std::vector<std::pair<YAML::Node, std::string>> pending{{node, ""}};
  while (!pending.empty()) {
    const YAML::Node current = pending.back().first;
    const std::string path = pending.back().second;
    pending.pop_back();
    if (current.IsMap()) {
      std::set<std::string> seen;
      for (const auto& pair : current) {
        const std::string key = keyText(pair.first);
        if (!seen.insert(key).second) {
          return "duplicate key '" + key + "'" + (path.empty() ? "" : " in " + path) +
                 " (each key may be given once)";
        }
        pending.emplace_back(pair.second, childPath(path, key));
      }
    } else if (current.IsSequence()) {
      for (size_t i = current.size(); i-- > 0;) {
        pending.emplace_back(current[i], childPath(path, "[" + std::to_string(i) + "]"));
      }
    }
  }
  return "";
}

}  // namespace mrg
