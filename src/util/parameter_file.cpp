#include "multi_robot_guidance/util/parameter_file.h"

#include <algorithm>

#include <yaml-cpp/yaml.h>

#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/yaml_checks.h"

namespace mrg {

std::string ParameterFile::value(const std::string& name, const std::string& fallback) const {
  for (const auto& [key, text] : values) {
    if (key == name) return text;
  }
  return fallback;
}

ParameterFile readParameterFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw FileError(path + ": cannot read the parameter file");
  } catch (const YAML::Exception& e) {
    throw FileError(path + ": not a YAML file (" + e.what() + ")");
  }
  const std::string duplicate = duplicateYamlKeyProblem(root);
  if (!duplicate.empty()) throw FileError(path + ": " + duplicate);
  ParameterFile file;
  file.path = path;
  if (!root || root.IsNull()) return file;
  if (!root.IsMap()) {
    throw ParameterError(path + ": a parameter file is a mapping of names to values (name: value per line)");
  }
  for (const auto& entry : root) {
    const std::string name = entry.first.as<std::string>();
    if (!entry.second.IsScalar()) {
      throw ParameterError(path + ": parameter '" + name +
                           "' has a nested value; a parameter file is flat (name: value per line)");
    }
    std::string text = entry.second.as<std::string>();
    if (text == ".inf" || text == ".Inf" || text == ".INF") text = "inf";  // YAML's infinity
    file.values.emplace_back(name, text);
  }
  return file;
}

void applyParameterFile(const ParameterFile& file, const std::vector<ParamField>& fields,
                        const std::vector<std::string>& known_elsewhere) {
  for (const auto& [name, text] : file.values) {
    bool found = false;
    for (const ParamField& f : fields) {
      if (f.name != name) continue;
      found = true;
      try {
        f.set(text);
      } catch (const ParameterError& e) {
        throw ParameterError(file.path + ": " + e.what());
      }
    }
    if (!found && std::find(known_elsewhere.begin(), known_elsewhere.end(), name) == known_elsewhere.end()) {
      throw ParameterError(file.path + ": unknown parameter '" + name + "'");
    }
  }
}

}  // namespace mrg
