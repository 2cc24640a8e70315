#include "multi_robot_guidance/topology/graph_presets.h"

#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/topology/graph_sanity.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace mrg {

const std::vector<GraphPreset>& graphPresets() {
  // The same names in both, in the same order; paper's values are the struct defaults
  // (test_graph_presets checks it). Why each slam value: docs/real_maps.md, "Presets".
  static const std::vector<GraphPreset> presets = {
      {"paper",
       "the paper's algorithm and values (the defaults): the authors' graphs, Experiment 1",
       {{"min_obstacle_area", "0"},
        {"min_free_area", "0"},
        {"close_gap_width", "0"},
        {"merge_along_edges_only", "true"},
        {"merge_repeat", "false"},
        {"nudge_keep_separation", "false"},
        {"repair_blocked_edges", "false"},
        {"min_part_area", "inf"},
        {"crossing_edge_factor", "0"}}},
      {"slam",
       "a SLAM-made map never seen before: safe preprocessing, the builder's SLAM fixes, every free "
       "part of 40 m^2 covered, no crossing edges in open halls",
       {{"min_obstacle_area", "0.1"},
        {"min_free_area", "2"},
        {"close_gap_width", "0.3"},
        {"merge_along_edges_only", "false"},
        {"merge_repeat", "true"},
        {"nudge_keep_separation", "true"},
        {"repair_blocked_edges", "true"},
        {"min_part_area", "40"},
        {"crossing_edge_factor", "1.4"}}},
  };
  return presets;
}

const GraphPreset& graphPreset(const std::string& name) {
  std::string names;
  for (const GraphPreset& p : graphPresets()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  throw ParameterError("unknown graph preset '" + name + "' (" + names + ")");
}

void applyGraphPreset(const GraphPreset& preset, const std::vector<ParamField>& fields) {
  for (const auto& [name, text] : preset.values) {
    for (const ParamField& f : fields) {
      if (f.name == name) f.set(text);
    }
  }
}

std::vector<std::string> graphParameterNames() {
  PreprocessParams preprocess;
  GraphBuilderParams builder;
  GraphSanityParams sanity;
  std::vector<std::string> names = {"preset"};
  for (const auto& list : {preprocess.fields(), builder.fields(), sanity.fields()}) {
    for (const ParamField& f : list) names.push_back(f.name);
  }
  return names;
}

std::string applyGraphPresetAndFile(const std::string& preset_name, const ParameterFile* file,
                                    const std::vector<ParamField>& fields) {
  std::string name = preset_name;
  if (name.empty() && file) name = file->value("preset", "");
  if (name.empty()) name = "paper";
  try {
    applyGraphPreset(graphPreset(name), fields);
  } catch (const ParameterError& e) {
    // A bad name in the file names the file.
    if (preset_name.empty() && file) throw ParameterError(file->path + ": " + e.what());
    throw;
  }
  if (file) applyParameterFile(*file, fields, graphParameterNames());
  return name;
}

}  // namespace mrg
