// print_motion: the C++ human motion model's distribution for every wait state of a graph, as
// CSV (cur_node,cur_dir,vis_robot,point_to,next,probability), so that an independent
// implementation (src/multi_robot_guidance/human_model.py, test/python/test_human_model.py) can be compared
// with it. vis_robot -1 = NONE, point_to -2 = NONE; UNASSIGNED states (never waited in) are left
// out.
//
//   print_motion --map MAP.yaml --graph GRAPH.yaml [--goal G] [--model exp1|exp2|FILE] [model flags]
//
// Exit codes: 0 done, 1 the map or graph could not be read, 2 bad command line.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "command_line.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"

using namespace mrg;

namespace {
void usage(std::ostream& out) {
  out << "usage: print_motion --map MAP.yaml --graph GRAPH.yaml [--goal G] [--model exp1|exp2|FILE]"
         " [model flags]\n"
         "  --model FILE: a model parameter file (preset: NAME and fields name: value)\n";
  ModelParams params;
  out << "model flags:\n" << describeFields(params.fields());
}

int run(const std::vector<std::string>& args) {
  if (wantsHelp(args)) {
    usage(std::cout);
    return 0;
  }
  std::string map_path, graph_path, preset;
  VertexId goal = kNoVertex;
  GuidanceProblemParams params = problemParamsFromPreset(args);
  // One robot: level robotsLeft = 0 holds every (visRobotLoc, pointToDir) combination, so only
  // the model's fields are flags here.
  params.max_robots = 1;
  CommandLine command_line;
  command_line.params(params.model.fields())
      .option("--map", &map_path)
      .option("--graph", &graph_path)
      .option("--model", &preset)
      .option("--goal", [&](const std::string& text) { goal = parseInteger("--goal", text); });
  command_line.parse(args);
  if (map_path.empty() || graph_path.empty()) throw UsageError("--map and --graph are required (see --help)");
  const GuidanceProblem problem(map_path, graph_path, params);
  for (const std::string& warning : problem.graphWarnings()) std::cerr << "print_motion: warning: " << warning << "\n";
  const Graph& graph = problem.graph();
  const GuidanceModel& model = problem.model();
  if (goal != kNoVertex && !graph.contains(goal)) {
    throw UsageError("--goal " + std::to_string(goal) + " is not a vertex of " + graph_path);
  }
  const std::string model_name =
      params.model_file.empty() ? params.preset : params.preset + " + " + params.model_file;
  std::printf("# model %s, goal %d\ncur_node,cur_dir,vis_robot,point_to,next,probability\n",
              model_name.c_str(), goal);
  for (VertexId v = 0; v < static_cast<VertexId>(graph.numVertices()); ++v) {
    if (v == goal) continue;
    std::vector<VertexId> vis{kNoVertex};
    for (VertexId u : model.visibility().visibleNodes(v)) {
      if (u != v) vis.push_back(u);
    }
    std::vector<int> points{kPointNone};
    for (VertexId a : graph.adjacentNodes(v)) points.push_back(a);
    for (DirectionBin d = 0; d < kNumDirections; ++d) {
      for (VertexId r : vis) {
        for (int p : points) {
          State s;
          s.cur_node = v;
          s.cur_dir = d;
          s.vis_robot = r;
          s.point_to = p;
          s.robots_left = 0;
          if (!model.isValid(s)) continue;
          for (const MotionOutcome& o : model.humanMotion(s, goal)) {
            std::printf("%d,%d,%d,%d,%d,%.12g\n", v, d, r, p, o.next, o.probability);
          }
        }
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runTool(argc, argv, "print_motion", run); }
