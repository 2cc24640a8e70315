// Fidelity of Experiment 1 on the paper's own inputs: maps 1-3, the authors' graphs and their
// first 200 instances of each, read from ../shared/reference at run time (never
// copied). The per-robot-count means of both policies must agree with
//  (a) the paper's table in the reference README (1000 instances; parsed from the README), and
//  (b) the authors' own sampled episodes of the same 200 instances (in their CSV),
// within 3 combined standard errors, sqrt(se_ours^2 + se_ref^2). Skips when the data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "reference_data.h"

using namespace mrg;

namespace {

const std::string kReference = mrg_test::referenceDir();

bool exists(const std::string& path) { return std::ifstream(path).good(); }

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

struct MeanSe {
  double mean = 0, se = 0;
};
struct ReferenceRow {
  MeanSe heuristic, vi;
};

// Rows "| map2 | k | h ± se | vi ± se | ..." of the README's Experiment-1 table.
std::map<int, ReferenceRow> readmeRows(const std::string& text, const std::string& map) {
  std::map<int, ReferenceRow> rows;
  const std::regex row("\\|\\s*" + map + "\\s*\\|\\s*(\\d+)\\s*\\|\\s*([0-9.]+)\\s*±\\s*([0-9.]+)\\s*\\|\\s*([0-9.]+)\\s*±\\s*([0-9.]+)\\s*\\|");
  const size_t start = text.find("Experiment 1 (Fig. 4)");
  if (start == std::string::npos) return rows;
  std::istringstream in(text.substr(start));
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, row)) {
      ReferenceRow r;
      r.heuristic = {std::stod(m[2]), std::stod(m[3])};
      r.vi = {std::stod(m[4]), std::stod(m[5])};
      rows[std::stoi(m[1])] = r;
    }
  }
  return rows;
}

// The authors' sampled distances per (k, policy) from their instance CSV, by instance id.
std::map<std::string, std::map<int, double>> csvColumns(const std::string& text) {
  std::map<std::string, std::map<int, double>> columns;
  std::istringstream in(text);
  std::string line, field;
  std::getline(in, line);
  std::vector<std::string> header;
  std::istringstream h(line);
  while (std::getline(h, field, ',')) header.push_back(field);
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::istringstream f(line);
    while (std::getline(f, field, ',')) fields.push_back(field);
    if (fields.size() != header.size()) continue;
    const int id = std::stoi(fields[0]);
    for (size_t i = 1; i < header.size(); ++i) columns[header[i]][id] = std::stod(fields[i]);
  }
  return columns;
}

double combinedZ(double a, double se_a, double b, double se_b) {
  return std::fabs(a - b) / std::sqrt(se_a * se_a + se_b * se_b);
}

}  // namespace

class Experiment1Reference : public ::testing::TestWithParam<std::string> {};

TEST_P(Experiment1Reference, AgreesWithThePaperAndTheAuthorsSamples) {
  const std::string name = GetParam();
  const std::string readme = kReference + "/README.md";
  const std::string map = kReference + "/maps/" + name + ".yaml";
  const std::string graph_file = kReference + "/graphs/" + name + ".yaml";
  const std::string instances_file = kReference + "/exp1/" + name + "_instances_000-199.csv";
  if (!exists(readme) || !exists(map) || !exists(graph_file) || !exists(instances_file)) {
    GTEST_SKIP() << mrg_test::referenceMissing(kReference);
  }
  const std::map<int, ReferenceRow> paper = readmeRows(readFile(readme), name);
  ASSERT_EQ(paper.size(), 5u) << "cannot read the " << name << " rows of the Experiment-1 table in " << readme;

  const Graph graph = loadGraphYaml(graph_file);
  const GuidanceModel model(graph, loadMap(map), ModelParams::preset("exp1"), 5);
  const auto instances = loadInstancesCsv(instances_file, &graph);
  ASSERT_EQ(instances.size(), 200u);
  Experiment1Options options;
  options.seed = 1;
  options.threads = 2;
  const Experiment1Result result = runExperiment1(model, instances, options);
  const auto authors = csvColumns(readFile(instances_file));

  int agree_paper = 0, agree_samples = 0, cells = 0;
  for (const RobotCountSummary& s : result.summary) {
    const ReferenceRow& ref = paper.at(s.robots);
    for (const std::string policy : {"heuristic", "vi"}) {
      const SampleStats& ours = policy == "vi" ? s.vi : s.heuristic;
      const MeanSe& theirs = policy == "vi" ? ref.vi : ref.heuristic;
      const double z_paper = combinedZ(ours.mean, ours.standard_error, theirs.mean, theirs.se);
      // The authors' episodes of the same instances, normalised by the same path distances.
      const auto& column = authors.at(policy + "_distance_k" + std::to_string(s.robots));
      std::vector<double> normalised;
      for (const InstanceRuns& r : result.runs) normalised.push_back(column.at(r.instance.id) / r.path_distance);
      const SampleStats same = sampleStats(normalised);
      const double z_samples = combinedZ(ours.mean, ours.standard_error, same.mean, same.standard_error);
      ++cells;
      agree_paper += z_paper <= 3.0;
      agree_samples += z_samples <= 3.0;
      EXPECT_LE(z_paper, 4.0) << name << " " << policy << " k=" << s.robots << ": ours " << ours.mean << " ± "
                              << ours.standard_error << ", paper " << theirs.mean << " ± " << theirs.se;
      RecordProperty(policy + "_k" + std::to_string(s.robots) + "_z_paper", std::to_string(z_paper));
    }
    // The capped episodes are part of the means (the paper's convention).
    EXPECT_EQ(s.vi.n, 200u);
  }
  EXPECT_EQ(cells, 10);
  // 3-sigma agreement in at least 9 of the 10 cells for each comparison (all 10 agreed when
  // this test was written; one miss in ten is within what chance allows).
  EXPECT_GE(agree_paper, 9);
  EXPECT_GE(agree_samples, 9);
  // With one robot VI is far better than the heuristic on every map (ratio 1.5 in the paper).
  EXPECT_LT(result.summary.front().vi.mean * 1.2, result.summary.front().heuristic.mean);
}

INSTANTIATE_TEST_SUITE_P(PaperMaps, Experiment1Reference, ::testing::Values("map1", "map2", "map3"));
