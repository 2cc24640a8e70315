// Fidelity to the authors' code on their own maps and graphs (read from ../shared/reference,
// never copied here): the state counts their code had, and vi_expected_k (minus the VI value of
// the start state with k robots) for Experiment-1 instances: at least 95% of the values within
// 1% (or 0.1 m) on each map. Skips where the reference folder is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/guidance/value_iteration.h"
#include "reference_data.h"

using namespace mrg;

namespace {

const std::string kReference = mrg_test::referenceDir();

bool haveReference() { return std::filesystem::is_directory(kReference + "/graphs"); }

GuidanceModel referenceModel(const std::string& map, const ModelParams& params, int robots) {
  const OccupancyGrid grid = loadMap(kReference + "/maps/" + map + ".yaml");
  const Graph graph = loadGraphYaml(kReference + "/graphs/" + map + ".yaml");
  return GuidanceModel(graph, grid, params, robots);
}

std::vector<std::string> splitCsv(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

// The authors' vi_expected_k1..k5 per instance id.
std::map<int, std::vector<double>> referenceExpected(const std::string& path) {
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);
  const std::vector<std::string> header = splitCsv(line);
  std::vector<size_t> columns;
  size_t id_column = 0;
  for (int k = 1; k <= 5; ++k) {
    const auto it = std::find(header.begin(), header.end(), "vi_expected_k" + std::to_string(k));
    if (it == header.end()) throw std::runtime_error(path + ": no column vi_expected_k" + std::to_string(k));
    columns.push_back(static_cast<size_t>(it - header.begin()));
  }
  id_column = static_cast<size_t>(std::find(header.begin(), header.end(), "id") - header.begin());
  std::map<int, std::vector<double>> result;
  while (std::getline(file, line)) {
    const std::vector<std::string> cells = splitCsv(line);
    if (cells.size() < header.size()) continue;
    std::vector<double>& values = result[std::stoi(cells[id_column])];
    for (size_t c : columns) values.push_back(std::stod(cells[c]));
  }
  return result;
}

}  // namespace

TEST(ReferenceExpected, StateCountsOfTheAuthorsCode) {
  if (!haveReference()) GTEST_SKIP() << mrg_test::referenceMissing(kReference + "/graphs");
  const std::map<std::string, size_t> counts{{"map1", 277424}, {"map2", 97536}, {"map3", 333424}, {"fig1", 44544}};
  for (const auto& [map, count] : counts) {
    EXPECT_EQ(referenceModel(map, ModelParams{}, 5).numStates(), count) << map;
  }
  ModelParams ranged;
  ranged.visibility_range = 30.0;
  EXPECT_EQ(referenceModel("map3", ranged, 5).numStates(), 302224u);
}

TEST(ReferenceExpected, ViExpectedDistancesMatchTheAuthors) {
  if (!haveReference()) GTEST_SKIP() << mrg_test::referenceMissing(kReference + "/graphs");
  for (const std::string map : {"map1", "map2", "map3"}) {
    SCOPED_TRACE(map);
    const std::string csv = kReference + "/exp1/" + map + "_instances_000-199.csv";
    const GuidanceModel model = referenceModel(map, ModelParams{}, 5);
    const std::vector<ProblemInstance> all = loadInstancesCsv(csv, &model.graph());
    const std::map<int, std::vector<double>> reference = referenceExpected(csv);
    // A subset to keep the test short: all instances of the goals with the most instances
    // (ties: lower id), until at least 60 instances.
    std::map<VertexId, int> per_goal;
    for (const auto& inst : all) ++per_goal[inst.goal_node];
    std::vector<std::pair<int, VertexId>> by_count;
    for (const auto& [goal, n] : per_goal) by_count.push_back({-n, goal});
    std::sort(by_count.begin(), by_count.end());
    std::set<VertexId> goals;
    size_t covered = 0;
    for (const auto& [minus_n, goal] : by_count) {
      if (covered >= 60) break;
      goals.insert(goal);
      covered += static_cast<size_t>(-minus_n);
    }
    std::vector<ProblemInstance> subset;
    for (const auto& inst : all) {
      if (goals.count(inst.goal_node)) subset.push_back(inst);
    }
    ASSERT_GE(subset.size(), 50u);
    std::vector<ExpectedDistanceQuery> queries;
    for (const auto& inst : subset) queries.push_back({inst.start_node, inst.start_dir, inst.goal_node});
    const auto mine = expectedDistances(model, queries, ValueIterationParams{}, 2);
    int within = 0, total = 0;
    double worst = 0.0;
    for (size_t i = 0; i < subset.size(); ++i) {
      const std::vector<double>& theirs = reference.at(subset[i].id);
      for (size_t k = 0; k < 5; ++k) {
        const double d = std::fabs(mine[i][k] - theirs[k]);
        ++total;
        if (d <= 0.1 || d <= 0.01 * std::fabs(theirs[k])) ++within;
        worst = std::max(worst, d / std::max(1.0, std::fabs(theirs[k])));
      }
    }
    const double share = static_cast<double>(within) / total;
    std::printf("%s: %zu instances, %zu goals: %d/%d values (%.1f%%) within 1%% or 0.1 m, worst relative %.5f\n",
                map.c_str(), subset.size(), goals.size(), within, total, 100.0 * share, worst);
    EXPECT_GE(share, 0.95);
  }
}
