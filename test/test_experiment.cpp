// Experiment 1 machinery: instances, seeds, sampling, tables.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "multi_robot_guidance/experiment.h"

using namespace mrg;

namespace {

// A path 0 - 1 - 2 - 3 along +x, 2 m apart, plus an isolated vertex 4.
Graph lineGraphWithIsland() {
  Graph g;
  for (int i = 0; i < 4; ++i) g.addVertex(2.0 * i, 0.0);
  g.addVertex(0.0, 10.0);
  for (int i = 0; i < 3; ++i) g.addEdge(i, i + 1);
  return g;
}

}  // namespace

TEST(Instances, RandomAreValidDeterministicAndUniform) {
  Graph g;
  for (int i = 0; i < 5; ++i) g.addVertex(i, 0);
  for (int i = 0; i < 4; ++i) g.addEdge(i, i + 1);
  const auto a = randomInstances(g, 4000, 7);
  const auto b = randomInstances(g, 4000, 7);
  const auto c = randomInstances(g, 4000, 8);
  ASSERT_EQ(a.size(), 4000u);
  std::map<std::pair<int, int>, int> pair_counts;
  std::map<int, int> dir_counts;
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, static_cast<int>(i));
    EXPECT_NE(a[i].start_node, a[i].goal_node);
    EXPECT_TRUE(g.contains(a[i].start_node) && g.contains(a[i].goal_node));
    EXPECT_GE(a[i].start_dir, 0);
    EXPECT_LT(a[i].start_dir, 16);
    EXPECT_EQ(a[i].start_node, b[i].start_node);
    EXPECT_EQ(a[i].goal_node, b[i].goal_node);
    EXPECT_EQ(a[i].start_dir, b[i].start_dir);
    differs |= a[i].start_node != c[i].start_node || a[i].start_dir != c[i].start_dir;
    ++pair_counts[{a[i].start_node, a[i].goal_node}];
    ++dir_counts[a[i].start_dir];
  }
  EXPECT_TRUE(differs) << "another seed must give other instances";
  // 20 ordered pairs, 200 expected each (s.d. about 14); 16 bins, 250 each (s.d. about 15).
  EXPECT_EQ(pair_counts.size(), 20u);
  for (const auto& [pair, count] : pair_counts) EXPECT_NEAR(count, 200, 70);
  EXPECT_EQ(dir_counts.size(), 16u);
  for (const auto& [dir, count] : dir_counts) EXPECT_NEAR(count, 250, 75);
}

TEST(Instances, RandomSkipUnreachableGoals) {
  const Graph g = lineGraphWithIsland();
  for (const auto& inst : randomInstances(g, 500, 3)) {
    EXPECT_NE(inst.start_node, 4);
    EXPECT_NE(inst.goal_node, 4);
  }
  Graph islands;
  islands.addVertex(0, 0);
  islands.addVertex(1, 0);
  EXPECT_THROW(randomInstances(islands, 1, 0), std::invalid_argument);
}

TEST(Instances, CsvReadsColumnsByName) {
  const std::string text =
      "goal_node,id, start_dir,start_node,vi_distance_k1\n"
      "3,0,5,1,12.5\r\n"
      "\n"
      "0,7,15,2,\n";
  const Graph g = lineGraphWithIsland();
  const auto inst = parseInstancesCsv(text, "x.csv", &g);
  ASSERT_EQ(inst.size(), 2u);
  EXPECT_EQ(inst[0].id, 0);
  EXPECT_EQ(inst[0].start_node, 1);
  EXPECT_EQ(inst[0].start_dir, 5);
  EXPECT_EQ(inst[0].goal_node, 3);
  EXPECT_EQ(inst[1].id, 7);
  EXPECT_EQ(inst[1].start_node, 2);
  EXPECT_EQ(inst[1].start_dir, 15);
  EXPECT_EQ(inst[1].goal_node, 0);
}

TEST(Instances, CsvErrorsNameFileLineAndProblem) {
  const Graph g = lineGraphWithIsland();
  auto message = [&](const std::string& text) {
    try {
      parseInstancesCsv(text, "bad.csv", &g);
    } catch (const InstanceFormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("id,start_node,goal_node\n0,1,2\n").find("'start_dir'"), std::string::npos);
  EXPECT_NE(message("id,start_node,start_dir,goal_node\n0,1,x,2\n").find("bad.csv:2"), std::string::npos);
  EXPECT_NE(message("id,start_node,start_dir,goal_node\n0,1,16,2\n").find("direction"), std::string::npos);
  EXPECT_NE(message("id,start_node,start_dir,goal_node\n0,1,3,9\n").find("node 9"), std::string::npos);
  EXPECT_NE(message("id,start_node,start_dir,goal_node\n0,2,3,2\n").find("equals"), std::string::npos);
  EXPECT_NE(message("id,start_node,start_dir,goal_node\n0,1,3,2\n0,2,3,1\n").find("bad.csv:3: duplicate"),
            std::string::npos);
  EXPECT_NE(message("").find("empty"), std::string::npos);
  EXPECT_THROW(loadInstancesCsv("/nonexistent/instances.csv"), InstanceFormatError);
}

TEST(Sampling, UniformUnitAndMotionFrequencies) {
  std::mt19937_64 rng(42);
  for (int i = 0; i < 1000; ++i) {
    const double u = uniformUnit(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  const std::vector<MotionOutcome> dist{{5, 0.2}, {6, 0.0}, {7, 0.5}, {8, 0.3}};
  std::map<VertexId, int> counts;
  const int n = 100000;
  for (int i = 0; i < n; ++i) ++counts[sampleMotion(dist, rng)];
  EXPECT_EQ(counts[6], 0);
  EXPECT_NEAR(counts[5] / double(n), 0.2, 0.006);  // s.d. 0.0013
  EXPECT_NEAR(counts[7] / double(n), 0.5, 0.006);
  EXPECT_NEAR(counts[8] / double(n), 0.3, 0.006);
  // A sum that falls short of 1 still returns a positive outcome.
  std::vector<MotionOutcome> short_sum{{1, 0.3}, {2, 0.3}, {3, 0.0}};
  for (int i = 0; i < 200; ++i) EXPECT_NE(sampleMotion(short_sum, rng), 3);
  EXPECT_THROW(sampleMotion({}, rng), std::invalid_argument);
  EXPECT_THROW(sampleMotion({{1, 0.0}}, rng), std::invalid_argument);
}

TEST(Seeds, DependOnEveryInput) {
  const uint64_t base = episodeSeed(1, 2, 3, "vi");
  EXPECT_EQ(base, episodeSeed(1, 2, 3, "vi"));
  std::set<uint64_t> seeds{base, episodeSeed(0, 2, 3, "vi"), episodeSeed(1, 3, 3, "vi"),
                           episodeSeed(1, 2, 4, "vi"), episodeSeed(1, 2, 3, "heuristic")};
  EXPECT_EQ(seeds.size(), 5u);
}

TEST(Summary, MeansRatioTTestAndCaps) {
  // Two instances of path length 10 and 20; one robot count.
  InstanceRuns a, b;
  a.path_distance = 10.0;
  b.path_distance = 20.0;
  a.vi = {EpisodeOutcome{12.0, 3, 1, true, false}};
  b.vi = {EpisodeOutcome{20.0, 2, 1, true, false}};
  a.heuristic = {EpisodeOutcome{30.0, 9, 1, true, false}};
  b.heuristic = {EpisodeOutcome{301.0, 99, 1, false, true}};
  a.vi_expected = {15.0};
  b.vi_expected = {22.0};
  const auto summary = summarizeExperiment1({a, b}, 1, 1);
  ASSERT_EQ(summary.size(), 1u);
  const RobotCountSummary& s = summary[0];
  EXPECT_EQ(s.robots, 1);
  EXPECT_NEAR(s.vi.mean, 1.1, 1e-12);          // (1.2 + 1.0) / 2
  EXPECT_NEAR(s.heuristic.mean, 9.025, 1e-12);  // (3 + 15.05) / 2
  EXPECT_NEAR(s.vi_expected.mean, 1.3, 1e-12);  // (1.5 + 1.1) / 2
  EXPECT_NEAR(s.ratio, 9.025 / 1.1, 1e-12);
  EXPECT_EQ(s.heuristic_capped, 1);
  EXPECT_EQ(s.vi_capped, 0);
  // t-test of {3, 15.05} vs {1.2, 1.0}: scipy.stats.ttest_ind gives t = 1.31517..., p = 0.31900...
  EXPECT_NEAR(s.ttest.t, 1.3151715595809907, 1e-9);
  EXPECT_NEAR(s.ttest.p, 0.3190004227503701, 1e-9);

  Experiment1Result result;
  result.min_robots = result.max_robots = 1;
  result.runs = {a, b};
  result.summary = summary;
  const std::string csv = experiment1InstancesCsv(result);
  EXPECT_NE(csv.find("id,start_node,start_dir,goal_node,path_distance,vi_distance_1,heuristic_distance_1,"
                     "vi_expected_1,vi_capped_1,heuristic_capped_1\n"),
            std::string::npos);
  EXPECT_NE(csv.find(",20.000000,301.000000,22.000000,0,1\n"), std::string::npos);
  const std::string md = experiment1SummaryMarkdown(result, "test");
  EXPECT_NE(md.find("| 1 | 9.025 ± 6.025 | 1.100 ± 0.100 | 8.205 | 3.2e-01 | 1/0 |"), std::string::npos) << md;
}

TEST(Format, Durations) {
  EXPECT_EQ(formatDuration(12.4), "12s");
  EXPECT_EQ(formatDuration(185), "3m 05s");
  EXPECT_EQ(formatDuration(3725), "1h 02m");
  EXPECT_EQ(formatDuration(std::nan("")), "?");
}
