// Experiment 1 machinery: instances, seeds, sampling, tables.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <utility>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/guidance/heuristic_policy.h"
#include "multi_robot_guidance/guidance/value_iteration.h"
#include "fifo_release.h"

using namespace mrg;
namespace fs = std::filesystem;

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

// Hostile input: an instance file that is a FIFO (the old reader blocked in open until a writer
// came) or a link to /dev/zero (read until std::bad_alloc) is refused before reading, naming the
// file and what it is.
TEST(Instances, CsvThatIsNoRegularFileIsRefusedBeforeReading) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("mrg_instances_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto message = [](const std::string& path) {
    try {
      loadInstancesCsv(path);
    } catch (const InstanceFormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string fifo = (dir / "fifo.csv").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  {
    mrg_test::ReleaseFifoLater release(fifo);
    EXPECT_EQ(message(fifo), fifo + ": instance file is a FIFO (named pipe), not a regular file");
  }
  const std::string zero = (dir / "zero.csv").string();
  fs::create_symlink("/dev/zero", zero);
  EXPECT_EQ(message(zero), zero + ": instance file is a character device, not a regular file");
  const std::string file = (dir / "ok.csv").string();
  std::ofstream(file) << "id,start_node,start_dir,goal_node\n0,1,3,2\n";
  EXPECT_EQ(loadInstancesCsv(file).size(), 1u);
  EXPECT_EQ(message((dir / "absent.csv").string()), (dir / "absent.csv").string() + ": cannot open the instance file");
  fs::remove_all(dir);
}

// Hostile input: an integer field too large for its type is refused, never narrowed (4294967297
// read as an int was node 1); the message names the file, the line and the column.
TEST(Instances, CsvIntegerFieldsAreRangeChecked) {
  const Graph g = lineGraphWithIsland();
  auto message = [&](const std::string& text, const Graph* graph) {
    try {
      parseInstancesCsv(text, "big.csv", graph);
    } catch (const InstanceFormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string header = "id,start_node,start_dir,goal_node\n";
  for (const Graph* graph : {&g, static_cast<const Graph*>(nullptr)}) {
    const std::string start = message(header + "0,4294967297,3,2\n", graph);
    EXPECT_NE(start.find("big.csv:2: column 2 ('start_node'): node 4294967297"), std::string::npos) << start;
    const std::string goal = message(header + "0,1,3,4294967298\n", graph);
    EXPECT_NE(goal.find("big.csv:2: column 4 ('goal_node'): node 4294967298"), std::string::npos) << goal;
    const std::string id = message(header + "0,1,3,2\n4294967296,2,3,1\n", graph);
    EXPECT_NE(id.find("big.csv:3: column 1 ('id'): id 4294967296 is out of range"), std::string::npos) << id;
    const std::string dir = message(header + "0,1,4294967299,2\n", graph);
    EXPECT_NE(dir.find("big.csv:2: column 3 ('start_dir'): start_dir 4294967299 is not a direction bin"),
              std::string::npos) << dir;
    // beyond 64 bits: out of range too, not "not an integer"
    const std::string huge = message(header + "0,99999999999999999999999,3,2\n", graph);
    EXPECT_NE(huge.find("column 2 ('start_node'): node 99999999999999999999999"), std::string::npos) << huge;
    const std::string negative = message(header + "0,-4294967295,3,2\n", graph);
    EXPECT_NE(negative.find("column 2 ('start_node'): node -4294967295"), std::string::npos) << negative;
  }
  EXPECT_NE(message(header + "0,1,3,9\n", &g).find("(0..4)"), std::string::npos);
}

// Hostile input: encodings and line endings that used to give only "the header has no column
// 'id'", and a header naming a column twice (which was resolved to the first).
TEST(Instances, CsvEncodingLineEndingsAndDuplicateColumns) {
  const Graph g = lineGraphWithIsland();
  auto message = [&](const std::string& text) {
    try {
      parseInstancesCsv(text, "enc.csv", &g);
    } catch (const InstanceFormatError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // a UTF-8 byte-order mark is accepted silently
  const auto bom = parseInstancesCsv("\xEF\xBB\xBFid,start_node,start_dir,goal_node\r\n4,1,3,2\r\n", "bom.csv", &g);
  ASSERT_EQ(bom.size(), 1u);
  EXPECT_EQ(bom[0].id, 4);
  EXPECT_EQ(bom[0].goal_node, 2);
  // CR-only line endings
  const std::string cr = message("id,start_node,start_dir,goal_node\r0,1,3,2\r");
  EXPECT_NE(cr.find("enc.csv: the file has CR-only line endings"), std::string::npos) << cr;
  // UTF-16, little and big endian, with a byte-order mark, and without one (NUL bytes)
  auto utf16 = [](const std::string& ascii, bool little, bool bom_mark) {
    std::string out = bom_mark ? (little ? "\xFF\xFE" : "\xFE\xFF") : "";
    for (char c : ascii) {
      if (little) out += c;
      out += '\0';
      if (!little) out += c;
    }
    return out;
  };
  const std::string text = "id,start_node,start_dir,goal_node\n0,1,3,2\n";
  for (bool little : {true, false}) {
    const std::string with_bom = message(utf16(text, little, true));
    EXPECT_NE(with_bom.find("enc.csv: the file is UTF-16"), std::string::npos) << with_bom;
    const std::string no_bom = message(utf16(text, little, false));
    EXPECT_NE(no_bom.find("enc.csv: the file has NUL bytes (UTF-16"), std::string::npos) << no_bom;
  }
  // a column named twice: refused, whether a required one or another
  const std::string twice = message("id,start_node,start_dir,goal_node,start_node\n0,1,3,2,3\n");
  EXPECT_NE(twice.find("enc.csv:1: the header has column 'start_node' twice (columns 2 and 5)"), std::string::npos)
      << twice;
  const std::string other = message("id,start_node,start_dir,goal_node,note,note\n0,1,3,2,a,b\n");
  EXPECT_NE(other.find("column 'note' twice (columns 5 and 6)"), std::string::npos) << other;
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

namespace {

// Two instances of path length 10 and 20 with one VI episode each: 12 m and 20 m walked.
std::pair<InstanceRuns, InstanceRuns> twoViRuns() {
  InstanceRuns a, b;
  a.path_distance = 10.0;
  b.path_distance = 20.0;
  a.vi = {EpisodeOutcome{12.0, 3, 1, true, false}};
  b.vi = {EpisodeOutcome{20.0, 2, 1, true, false}};
  return {a, b};
}

}  // namespace

TEST(Summary, MeansRatioTTestAndCaps) {
  // Two instances of path length 10 and 20; one robot count.
  auto [a, b] = twoViRuns();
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
  result.first_robot_count = result.last_robot_count = 1;
  result.runs = {a, b};
  result.summary = summary;
  const std::string csv = experiment1InstancesCsv(result);
  EXPECT_NE(csv.find("id,start_node,start_dir,goal_node,path_distance,vi_distance_k1,heuristic_distance_k1,"
                     "vi_expected_k1,vi_capped_k1,heuristic_capped_k1\n"),
            std::string::npos);
  EXPECT_NE(csv.find(",20.000000,301.000000,22.000000,0,1\n"), std::string::npos);
  const std::string md = experiment1SummaryMarkdown(result, "test");
  EXPECT_NE(md.find("| 1 | 9.025 ± 6.025 | 1.100 ± 0.100 | 8.205 | 3.2e-01 | 1/0 |"), std::string::npos) << md;
}

TEST(Summary, TreeSearchGapToValueIterationIsPaired) {
  // Two instances (path 10 and 20): VI normalised {1.2, 1.0}, UCT {1.5, 1.1}: per-instance
  // differences {0.3, 0.1}, mean 0.2 (s.e. 0.1) over VI's mean 1.1.
  auto [a, b] = twoViRuns();
  a.uct = {EpisodeOutcome{15.0, 4, 1, true, false}};
  b.uct = {EpisodeOutcome{22.0, 3, 1, false, true}};
  const auto summary = summarizeExperiment1({a, b}, 1, 1, true, false, true);
  ASSERT_EQ(summary.size(), 1u);
  const RobotCountSummary& s = summary[0];
  EXPECT_NEAR(s.uct.mean, 1.3, 1e-12);
  EXPECT_NEAR(s.uct_gap, 0.2 / 1.1, 1e-12);
  EXPECT_NEAR(s.uct_gap_se, 0.1 / 1.1, 1e-12);
  EXPECT_EQ(s.uct_capped, 1);
  EXPECT_TRUE(std::isnan(summarizeExperiment1({a, b}, 1, 1, true, false, false)[0].uct_gap));

  Experiment1Result result;
  result.first_robot_count = result.last_robot_count = 1;
  result.have_uct = true;
  result.runs = {a, b};
  result.summary = summary;
  const std::string csv = experiment1InstancesCsv(result);
  EXPECT_NE(csv.find("heuristic_capped_k1,uct_distance_k1,uct_capped_k1\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",22.000000,1\n"), std::string::npos) << csv;
  EXPECT_NE(experiment1SummaryCsv(result).find(",uct_mean,uct_se,uct_capped,uct_gap,uct_gap_se\n"), std::string::npos);
  const std::string md = experiment1SummaryMarkdown(result, "test");
  EXPECT_NE(md.find("| 1 | 1.300 ± 0.200 | 1.100 ± 0.100 | 18.18 % ± 9.09 % | 1 |"), std::string::npos) << md;
  result.have_uct = false;
  EXPECT_EQ(experiment1InstancesCsv(result).find("uct"), std::string::npos);
}

TEST(Format, Durations) {
  EXPECT_EQ(formatDuration(12.4), "12s");
  EXPECT_EQ(formatDuration(185), "3m 05s");
  EXPECT_EQ(formatDuration(3725), "1h 02m");
  EXPECT_EQ(formatDuration(std::nan("")), "?");
}

// ---- Episodes and Experiment 1 on small synthetic worlds ------------------------------------------

namespace {

// An all-free grid covering [-1, 7] x [-1, 7] at 0.1 m: every node sees every other.
OccupancyGrid openGrid() {
  OccupancyGrid grid;
  grid.width = 80;
  grid.height = 80;
  grid.resolution = 0.1;
  grid.origin_x = -1.0;
  grid.origin_y = -1.0;
  grid.data.assign(static_cast<size_t>(grid.width * grid.height), kCellFree);
  return grid;
}

// A T: 0 (0,0) - 1 (2,0) - 2 (4,0) along +x, and the branch 1 - 3 (2,2).
Graph teeGraph() {
  Graph g;
  g.addVertex(0, 0);
  g.addVertex(2, 0);
  g.addVertex(4, 0);
  g.addVertex(2, 2);
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  g.addEdge(1, 3);
  return g;
}

// A model in which the person's moves are certain up to ~1e-50: Case 1 gives all its mass to
// the robot's direction, Case 2 is a very narrow Gaussian with no uniform share.
ModelParams certainParams() {
  ModelParams p;
  p.robot_follow_probability = 1.0;
  p.gaussian_share = 1.0;
  p.gaussian_variance = 0.01;
  return p;
}

// 3 x 3 grid of nodes 3 m apart, 4-connected.
Graph gridGraph() {
  Graph g;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) g.addVertex(3.0 * x, 3.0 * y);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      if (x < 2) g.addEdge(3 * y + x, 3 * y + x + 1);
      if (y < 2) g.addEdge(3 * y + x, 3 * (y + 1) + x);
    }
  return g;
}

}  // namespace

TEST(Episode, CertainTeeWithOneRobotWalksTheShortestPath) {
  const GuidanceModel model(teeGraph(), openGrid(), certainParams(), 2);
  const HeuristicPolicy heuristic(model, 3);
  const auto solution = std::make_shared<ValueIterationSolution>(solveValueIteration(model, 3));
  const ValueIterationPolicy vi(model, solution);
  for (const Policy* policy : {static_cast<const Policy*>(&heuristic), static_cast<const Policy*>(&vi)}) {
    for (int robots : {1, 2}) {
      std::mt19937_64 rng(5);
      std::vector<EpisodeEvent> trace;
      const EpisodeOutcome out = simulateEpisode(model, *policy, model.startState(0, 0, robots), rng, {}, &trace);
      EXPECT_TRUE(out.reached_goal) << policy->name();
      EXPECT_FALSE(out.capped);
      EXPECT_DOUBLE_EQ(out.distance, 4.0) << policy->name() << " " << robots;
      EXPECT_EQ(out.steps, 2);
      EXPECT_GE(out.robots_placed, 1);
      // 0 -> 1 -> 3: the last event is the move into the goal
      ASSERT_FALSE(trace.empty());
      EXPECT_EQ(trace.back().moved_to, 3);
      EXPECT_DOUBLE_EQ(trace.back().distance, 4.0);
    }
  }
  // The heuristic's exact sequence: place at 1, wait (to 1), point to 3, wait (to 3).
  std::mt19937_64 rng(5);
  std::vector<EpisodeEvent> trace;
  simulateEpisode(model, heuristic, model.startState(0, 0, 1), rng, {}, &trace);
  ASSERT_EQ(trace.size(), 4u);
  EXPECT_EQ(trace[0].action, (Action{ActionType::PlaceRobot, 1}));
  EXPECT_EQ(trace[1].action.type, ActionType::Wait);
  EXPECT_EQ(trace[1].moved_to, 1);
  EXPECT_EQ(trace[2].action, (Action{ActionType::DirectHuman, 3}));
  EXPECT_EQ(trace[3].moved_to, 3);
}

TEST(Episode, WithoutRobotsThePersonPacesUntilTheCap) {
  // No robot: east to 2, back west to 0, ... 2 m a step; 300 m is reached exactly at step 150.
  const GuidanceModel model(teeGraph(), openGrid(), certainParams(), 1);
  const HeuristicPolicy heuristic(model, 3);
  std::mt19937_64 rng(1);
  EpisodeOutcome out = simulateEpisode(model, heuristic, model.startState(0, 0, 0), rng);
  EXPECT_TRUE(out.capped);
  EXPECT_FALSE(out.reached_goal);
  EXPECT_DOUBLE_EQ(out.distance, 300.0);
  EXPECT_EQ(out.steps, 150);
  // A cap that is not a multiple of the step: the crossing step counts.
  EpisodeOptions options;
  options.distance_cap = 9.0;
  out = simulateEpisode(model, heuristic, model.startState(0, 0, 0), rng, options);
  EXPECT_DOUBLE_EQ(out.distance, 10.0);
  EXPECT_EQ(out.steps, 5);
  EXPECT_TRUE(out.capped);
}

TEST(Episode, PolicyThatNeverWaitsIsAnError) {
  const GuidanceModel model(teeGraph(), openGrid(), certainParams(), 1);
  const HeuristicPolicy heuristic(model, 3);
  EpisodeOptions options;
  options.max_actions_between_moves = 0;  // the heuristic's first placement is already too many
  std::mt19937_64 rng(1);
  EXPECT_THROW(simulateEpisode(model, heuristic, model.startState(0, 0, 1), rng, options), std::logic_error);
}

TEST(Episode, SimulatedMeanMatchesTheValueIterationExpectation) {
  // Default (stochastic) model: the mean distance of many VI episodes is minus V(start) (V is
  // within epsilon = 0.05 m of the fixed point; the 300 m cap is far above these distances).
  const GuidanceModel model(gridGraph(), openGrid(), ModelParams{}, 2);
  const auto solution = std::make_shared<ValueIterationSolution>(solveValueIteration(model, 8));
  const ValueIterationPolicy vi(model, solution);
  for (int robots : {0, 1, 2}) {
    const State start = model.startState(0, 8, robots);  // heading away from the goal
    std::vector<double> distances;
    for (int i = 0; i < 4000; ++i) {
      std::mt19937_64 rng(episodeSeed(11, i, robots, "vi"));
      distances.push_back(simulateEpisode(model, vi, start, rng).distance);
    }
    const SampleStats s = sampleStats(distances);
    const double expected = vi.expectedDistance(start);
    EXPECT_NEAR(s.mean, expected, 4 * s.standard_error + 0.05)
        << robots << " robots: mean " << s.mean << " s.e. " << s.standard_error;
    EXPECT_GT(s.standard_error, 0.0);
  }
}

TEST(Experiment1, DeterministicForASeedWhateverTheThreads) {
  const GuidanceModel model(gridGraph(), openGrid(), ModelParams{}, 3);
  const auto instances = randomInstances(model.graph(), 40, 2024);
  Experiment1Options options;
  options.last_robot_count = 3;
  options.seed = 9;
  options.threads = 1;
  std::vector<Experiment1Progress> reports;
  const Experiment1Result one = runExperiment1(model, instances, options,
                                               [&](const Experiment1Progress& p) { reports.push_back(p); });
  options.threads = 3;
  const Experiment1Result three = runExperiment1(model, instances, options);
  options.seed = 10;
  const Experiment1Result other = runExperiment1(model, instances, options);

  ASSERT_EQ(one.runs.size(), 40u);
  bool other_differs = false;
  for (size_t i = 0; i < one.runs.size(); ++i) {
    EXPECT_EQ(one.runs[i].instance.id, instances[i].id);
    EXPECT_DOUBLE_EQ(one.runs[i].path_distance, pathDist(model.graph(), instances[i].start_node, instances[i].goal_node));
    ASSERT_EQ(one.runs[i].vi.size(), 3u);
    ASSERT_EQ(one.runs[i].heuristic.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(one.runs[i].vi[k].distance, three.runs[i].vi[k].distance);
      EXPECT_EQ(one.runs[i].heuristic[k].distance, three.runs[i].heuristic[k].distance);
      EXPECT_EQ(one.runs[i].vi_expected[k], three.runs[i].vi_expected[k]);
      other_differs |= one.runs[i].vi[k].distance != other.runs[i].vi[k].distance;
    }
  }
  EXPECT_TRUE(other_differs);
  // One solve per goal; progress once per instance, ending at the total.
  std::set<VertexId> goals;
  for (const auto& inst : instances) goals.insert(inst.goal_node);
  EXPECT_EQ(one.goals_solved, goals.size());
  ASSERT_EQ(reports.size(), 40u);
  EXPECT_EQ(reports.back().done, 40u);
  EXPECT_EQ(reports.back().total, 40u);
  EXPECT_DOUBLE_EQ(reports.back().remaining_seconds, 0.0);
  // Summary per robot count; VI is optimal for this very model, so never much worse on average.
  ASSERT_EQ(one.summary.size(), 3u);
  for (const auto& s : one.summary) {
    EXPECT_EQ(s.vi.n, 40u);
    EXPECT_GE(s.vi.mean, 1.0);
    EXPECT_GE(s.heuristic.mean, 1.0);
    EXPECT_LT(s.vi_expected.mean, s.heuristic.mean + 3 * s.heuristic.standard_error);
  }
}

TEST(Experiment1, ExpectedDistancesMatchTheSolver) {
  const GuidanceModel model(gridGraph(), openGrid(), ModelParams{}, 2);
  const auto instances = randomInstances(model.graph(), 12, 3);
  Experiment1Options options;
  options.last_robot_count = 2;
  options.run_heuristic = false;
  const Experiment1Result result = runExperiment1(model, instances, options);
  std::vector<ExpectedDistanceQuery> queries;
  for (const auto& inst : instances) queries.push_back({inst.start_node, inst.start_dir, inst.goal_node});
  const auto expected = expectedDistances(model, queries, ValueIterationParams{}, 1);
  for (size_t i = 0; i < instances.size(); ++i) {
    EXPECT_TRUE(result.runs[i].heuristic.empty());
    for (size_t k = 0; k < 2; ++k) EXPECT_NEAR(result.runs[i].vi_expected[k], expected[i][k], 1e-9);
  }
  EXPECT_TRUE(result.summary[0].heuristic.n == 0 && std::isnan(result.summary[0].ratio));
}

// Hostile input: a goal the start is not connected to has V at the value floor (500 m), which
// is no expected distance: the query is refused, naming it, before any solve.
TEST(Experiment1, ExpectedDistancesRefuseAnUnreachableGoal) {
  Graph g = gridGraph();
  const VertexId island = g.addVertex(1.5, 4.5);  // no edges
  const GuidanceModel model(g, openGrid(), ModelParams{}, 2);
  const std::vector<ExpectedDistanceQuery> queries{{0, 0, 8}, {0, 3, island}};
  try {
    expectedDistances(model, queries, ValueIterationParams{}, 1);
    ADD_FAILURE() << "an unreachable goal gave expected distances";
  } catch (const UnreachableGoalError& e) {
    EXPECT_EQ(e.query, 1u);
    EXPECT_NE(std::string(e.what()).find("query 1: goal node 9 cannot be reached from start node 0"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(expectedDistances(model, {{island, 0, 4}}, ValueIterationParams{}, 1), UnreachableGoalError);
  EXPECT_EQ(expectedDistances(model, {{0, 0, 8}}, ValueIterationParams{}, 1).size(), 1u);
}

TEST(Experiment1, RejectsBadOptionsAndInstances) {
  const GuidanceModel model(gridGraph(), openGrid(), ModelParams{}, 2);
  Experiment1Options options;
  options.last_robot_count = 3;  // more than the model's maxRobots
  EXPECT_THROW(runExperiment1(model, randomInstances(model.graph(), 2, 1), options), std::invalid_argument);
  options.last_robot_count = 2;
  EXPECT_THROW(runExperiment1(model, {ProblemInstance{0, 0, 0, 42}}, options), std::invalid_argument);
  EXPECT_THROW(runExperiment1(model, {ProblemInstance{0, 4, 0, 4}}, options), std::invalid_argument);
}

// The rule for path_distance (the normaliser): infinite means the goal cannot be reached; 0
// (distinct vertices joined by edges of length 0, which the graph reader refuses but a graph
// in memory may have) is its own error, not "cannot be reached". The heuristic's shortest
// paths over such edges end (they once went round a predecessor cycle).
TEST(Experiment1, PathDistanceZeroIsNotReportedAsUnreachable) {
  Graph g;
  g.addVertex(1, 1);
  g.addVertex(1, 1);  // at vertex 0's position
  g.addVertex(3, 1);
  g.addVertex(3, 3);
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  g.addEdge(0, 2);
  g.addEdge(2, 3);
  const GuidanceModel model(g, openGrid(), ModelParams{}, 1);
  Experiment1Options options;
  options.last_robot_count = 1;
  std::string what;
  try {
    runExperiment1(model, {ProblemInstance{0, 0, 0, 1}}, options);
  } catch (const std::invalid_argument& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("path distance 0"), std::string::npos) << what;
  EXPECT_EQ(what.find("cannot be reached"), std::string::npos) << what;
  // The other instances of this graph run.
  const Experiment1Result fine = runExperiment1(model, {ProblemInstance{0, 3, 0, 0}, ProblemInstance{1, 0, 4, 3}}, options);
  EXPECT_EQ(fine.runs.size(), 2u);
}

// evaluate keeps a million instances' runs on disk (InstanceRunsStore) and streams the tables:
// the same bytes and the same summary bits as the runs held in memory, the tree search's runs
// and its paired gap to VI too.
TEST(Experiment1, RunsStoredOnDiskGiveTheTablesOfRunsInMemory) {
  namespace fs = std::filesystem;
  const GuidanceModel model(gridGraph(), openGrid(), ModelParams{}, 3);
  const auto instances = randomInstances(model.graph(), 60, 77);
  const fs::path dir = fs::temp_directory_path() / ("mrg_test_experiment_store_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [heuristic, uct] : {std::pair{true, false}, std::pair{false, false}, std::pair{false, true}}) {
    Experiment1Options options;
    options.first_robot_count = 2;  // the records are per robot count of the sweep
    options.last_robot_count = 3;
    options.seed = 5;
    options.threads = 2;
    options.run_heuristic = heuristic;
    options.run_uct = uct;
    options.uct.rollouts = 20;
    const Experiment1Result memory = runExperiment1(model, instances, options);
    InstanceRunsStore store(dir.string(), instances.size(), 2, 3, uct);
    Experiment1Result streamed = runExperiment1Streaming(
        model, instances, options, [&](size_t i, const InstanceRuns& r) { store.put(i, r); });
    EXPECT_TRUE(streamed.runs.empty());
    EXPECT_TRUE(fs::is_empty(dir)) << "the scratch file has no name";
    streamed.summary = summarizeExperiment1(store.visitor(), 2, 3, true, heuristic, uct);
    std::ostringstream csv;
    writeExperiment1InstancesCsv(csv, store.visitor(), 2, 3, uct);
    EXPECT_EQ(csv.str(), experiment1InstancesCsv(memory));
    EXPECT_EQ(experiment1SummaryCsv(streamed), experiment1SummaryCsv(memory));
    size_t i = 0;
    store.forEach([&](const InstanceRuns& r) {
      const InstanceRuns& m = memory.runs[i++];
      EXPECT_EQ(r.instance.id, m.instance.id);
      EXPECT_EQ(r.instance.start_dir, m.instance.start_dir);
      ASSERT_EQ(r.vi.size(), m.vi.size());
      ASSERT_EQ(r.heuristic.size(), m.heuristic.size());
      ASSERT_EQ(r.uct.size(), uct ? 2u : 0u);
      for (size_t k = 0; k < r.uct.size(); ++k) {
        EXPECT_EQ(r.uct[k].distance, m.uct[k].distance);
        EXPECT_EQ(r.uct[k].steps, m.uct[k].steps);
        EXPECT_EQ(r.uct[k].capped, m.uct[k].capped);
        EXPECT_EQ(r.uct[k].reached_goal, m.uct[k].reached_goal);
      }
      for (size_t k = 0; k < r.vi.size(); ++k) {
        EXPECT_EQ(r.vi[k].steps, m.vi[k].steps);
        EXPECT_EQ(r.vi[k].robots_placed, m.vi[k].robots_placed);
        EXPECT_EQ(r.vi[k].reached_goal, m.vi[k].reached_goal);
        EXPECT_EQ(r.vi_expected[k], m.vi_expected[k]);
      }
    });
    EXPECT_EQ(i, instances.size());
    // The summary's bits are those of the statistics of the held samples.
    ASSERT_EQ(streamed.summary.size(), 2u);
    for (size_t k = 0; k < 2; ++k) {
      std::vector<double> vi, h, u, u_minus_vi;
      for (const auto& r : memory.runs) {
        vi.push_back(r.vi[k].distance / r.path_distance);
        if (heuristic) h.push_back(r.heuristic[k].distance / r.path_distance);
        if (uct) u.push_back(r.uct[k].distance / r.path_distance);
        if (uct) u_minus_vi.push_back(u.back() - vi.back());
      }
      const RobotCountSummary& s = streamed.summary[k];
      EXPECT_EQ(s.robots, static_cast<int>(k) + 2);
      EXPECT_EQ(s.vi.mean, sampleStats(vi).mean);
      EXPECT_EQ(s.vi.standard_error, sampleStats(vi).standard_error);
      if (heuristic) {
        EXPECT_EQ(s.ttest.t, studentTTest(h, vi).t);
      } else {
        EXPECT_EQ(s.heuristic.n, 0u);
        EXPECT_TRUE(std::isnan(s.ttest.p));
      }
      if (uct) {
        EXPECT_EQ(s.uct.mean, sampleStats(u).mean);
        EXPECT_EQ(s.uct.standard_error, sampleStats(u).standard_error);
        EXPECT_EQ(s.uct_gap, sampleStats(u_minus_vi).mean / sampleStats(vi).mean);
        EXPECT_EQ(s.uct_gap_se, sampleStats(u_minus_vi).standard_error / sampleStats(vi).mean);
      } else {
        EXPECT_EQ(s.uct.n, 0u);
        EXPECT_TRUE(std::isnan(s.uct_gap));
      }
    }
  }
  fs::remove_all(dir);
}
