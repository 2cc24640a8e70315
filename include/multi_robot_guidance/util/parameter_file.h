#pragma once
// Parameter files: one flat YAML mapping "name: value" of parameter fields (parameters.h), the
// format a user writes once and gives to a tool (`build_graph --config FILE`), to a node
// (`rosparam load`, a launch file's config argument) and to a script alike. The names are the
// fields' names (the flags without "--", '-' as '_'), so a file written for one reader means the
// same to every other; config/graph_builder.yaml and `build_graph --print-params` are such files.
#include <string>
#include <utility>
#include <vector>

#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

struct ParameterFile {
  std::string path;
  // name -> value text, in file order (booleans as "true"/"false", numbers as written).
  std::vector<std::pair<std::string, std::string>> values;

  // The value of `name`, or `fallback` when the file has none.
  std::string value(const std::string& name, const std::string& fallback) const;
};

// Reads `path`. Throws FileError naming the file when it cannot be read, is not YAML or has a
// duplicate key, and ParameterError "PATH: ..." when it is not a mapping of names to scalar
// values (a nested mapping or list names its key). An empty file has no values.
ParameterFile readParameterFile(const std::string& path);

// Sets every field whose name is in the file (all fields of that name) with ParamField::set.
// A name that is neither a field nor in `known_elsewhere` (names that another reader of the same
// file uses, e.g. the sanity rules' fields for build_graph) is refused: ParameterError
// "PATH: unknown parameter 'NAME'", so a misspelt name does not go unnoticed. A bad value is the
// ParameterError of ParamField::set prefixed by the path.
void applyParameterFile(const ParameterFile& file, const std::vector<ParamField>& fields,
                        const std::vector<std::string>& known_elsewhere);

}  // namespace mrg
