#pragma once
// The graph presets: named sets of parameter values for map preprocessing (PreprocessParams),
// graph building (GraphBuilderParams) and the sanity rules (GraphSanityParams), the one home of
// what `--preset NAME` means to build_graph and check_graph, `~preset` to the graph_builder
// node and `--preset` to scripts/real_map_pipeline.sh.
//
//   paper  the paper's algorithm and values (the struct defaults): the reproduction of the
//          authors' graphs and of Experiment 1 uses it, and it is the default of every tool and
//          node, so that a graph built before presets existed is built again byte for byte.
//   slam   for a SLAM-made map the project has never seen: preprocessing that is safe on an
//          unknown map, the builder's fixes for SLAM maps (merge any close pair, repeat, keep
//          separation, repair blocked edges), every free part of min_part_area covered and the
//          crossing edges of open halls removed where a short detour is left.
//
// docs/real_maps.md ("Presets") gives the values, why each is safe, and the measurements.
#include <string>
#include <utility>
#include <vector>

#include "multi_robot_guidance/util/parameter_file.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

struct GraphPreset {
  std::string name;
  std::string description;  // one line
  // Field name -> value text (ParamField::set). Every preset names the same fields, so that
  // applying one after another leaves no value of the first behind.
  std::vector<std::pair<std::string, std::string>> values;
};

// paper, then slam.
const std::vector<GraphPreset>& graphPresets();

// The preset of that name; ParameterError "unknown graph preset 'X' (paper, slam)".
const GraphPreset& graphPreset(const std::string& name);

// Sets each of the preset's values on every field of that name in `fields` (a name shared by a
// builder and a sanity field, e.g. min_part_area, sets both); names without a field are skipped.
void applyGraphPreset(const GraphPreset& preset, const std::vector<ParamField>& fields);

// Every field name a graph parameter file may hold (PreprocessParams, GraphBuilderParams,
// GraphSanityParams) and "preset": what one reader of such a file accepts without setting it
// because another reader uses it (applyParameterFile's known_elsewhere).
std::vector<std::string> graphParameterNames();

// The parameters of a graph tool or node, in the order they apply: the preset (`preset_name`
// when not empty, else the file's `preset:` value, else paper), then the file's values (when
// `file` is given), to be followed by the command line's or parameter server's own values.
// Returns the preset's name.
std::string applyGraphPresetAndFile(const std::string& preset_name, const ParameterFile* file,
                                    const std::vector<ParamField>& fields);

}  // namespace mrg
