#pragma once
// Checks on a parsed YAML document that yaml-cpp does not make: it keeps the first of two equal
// keys of a mapping and drops the second silently, so every reader (maps, graphs, policy
// indexes) walks the document once with this and refuses a repeated key.
#include <yaml-cpp/yaml.h>

#include <string>

namespace mrg {

// "" when no mapping anywhere in `node` (nested ones included) has a key twice; otherwise the
// problem as text for the reader to prefix with the file name, e.g. "duplicate key 'x' in [3]"
// or "duplicate key 'image'" (top level). Keys are compared as scalars (their text; a
// non-scalar key by its YAML form).
std::string duplicateYamlKeyProblem(const YAML::Node& node);

}  // namespace mrg
