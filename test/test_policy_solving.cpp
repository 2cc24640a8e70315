// Precomputing policies: files per goal, the index, reuse of matching files, re-solving stale or
// corrupted ones, shards and their merge, determinism across thread counts, and bad requests.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/guidance/policy_solving.h"
#include "multi_robot_guidance/guidance/value_iteration.h"
#include "test_files.h"

namespace fs = std::filesystem;
using namespace mrg;

namespace {

using mrg_test::readBytes;
using mrg_test::writeBytes;

std::string withoutTiming(std::string bytes) {
  for (size_t i = kPolicyTimingOffset; i < kPolicyTimingOffset + kPolicyTimingSize && i < bytes.size(); ++i) {
    bytes[i] = 0;
  }
  return bytes;
}

std::string withoutSeconds(const std::string& yaml) {
  return std::regex_replace(yaml, std::regex("seconds: [^\\n]*"), "seconds: X");
}

// A loop of six corridors' junctions around a wall block with a spur, on a 12 m x 12 m map:
//   5 (1,9) ------------- 4 (9,9)
//   |        | wall |     3 (9,5)
//   0 (1,1) - 1 (5,1) --- 2 (9,1)
struct Fixture {
  Graph graph;
  OccupancyGrid grid;
  Fixture() {
    graph.addVertex(1, 1);
    graph.addVertex(5, 1);
    graph.addVertex(9, 1);
    graph.addVertex(9, 5);
    graph.addVertex(9, 9);
    graph.addVertex(1, 9);
    graph.addEdge(0, 1);
    graph.addEdge(1, 2);
    graph.addEdge(2, 3);
    graph.addEdge(3, 4);
    graph.addEdge(4, 5);
    graph.addEdge(5, 0);
    grid.width = 120;
    grid.height = 120;
    grid.resolution = 0.1;
    grid.data.assign(static_cast<size_t>(grid.width * grid.height), kCellFree);
    for (int y = 20; y < 80; ++y) {
      for (int x = 20; x < 80; ++x) grid.data[static_cast<size_t>(grid.index(x, y))] = kCellOccupied;
    }
  }
};

class PolicySolvingTest : public ::testing::Test {
 protected:
  PolicySolvingTest() : model_(f_.graph, f_.grid, ModelParams{}, 2) {}
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("mrg_test_policy_solving_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  PolicySolveOptions options(const std::string& sub, int threads = 2) {
    PolicySolveOptions o;
    o.out_dir = (root_ / sub).string();
    o.threads = threads;
    o.map_file = "maps/test.yaml";
    o.graph_file = "maps/test_graph.yaml";
    o.model_name = "exp1";
    return o;
  }

  Fixture f_;
  GuidanceModel model_;
  fs::path root_;
};

TEST_F(PolicySolvingTest, SolvesEveryGoalIntoItsFileAndTheIndex) {
  std::vector<GoalSolveReport> reports;
  const PolicySolveResult result =
      solvePolicies(model_, options("a"), [&](const GoalSolveReport& r) { reports.push_back(r); });
  EXPECT_EQ(result.solved, 6u);
  EXPECT_EQ(result.reused, 0u);
  EXPECT_EQ(result.threads, 2);
  ASSERT_EQ(reports.size(), 6u);
  std::set<VertexId> goals;
  for (size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].done, i + 1);  // reported one at a time, in completion order
    EXPECT_EQ(reports[i].total, 6u);
    EXPECT_FALSE(reports[i].reused);
    EXPECT_GT(reports[i].sweeps, 0);
    goals.insert(reports[i].goal);
  }
  EXPECT_EQ(goals.size(), 6u);

  EXPECT_EQ(result.index_path, (root_ / "a" / "index.yaml").string());
  const PolicyIndex index = loadPolicyIndex(result.index_path);
  EXPECT_EQ(policyIndexToYaml(index), policyIndexToYaml(result.index));
  EXPECT_EQ(index.graph_hash, f_.graph.hash());
  EXPECT_EQ(index.model_hash, ModelParams{}.hash());
  EXPECT_EQ(index.max_robots, 2);
  EXPECT_EQ(index.num_states, model_.numStates());
  EXPECT_EQ(index.map_file, "maps/test.yaml");
  EXPECT_EQ(index.goals, (std::vector<VertexId>{0, 1, 2, 3, 4, 5}));
  ASSERT_EQ(index.entries.size(), 6u);
  for (VertexId g = 0; g < 6; ++g) {
    const PolicyIndexEntry& e = index.entries[static_cast<size_t>(g)];
    EXPECT_EQ(e.goal, g);  // sorted by goal whatever order the threads finished in
    EXPECT_EQ(e.file, "goal_" + std::to_string(g) + ".policy");
    // The file holds exactly the solve of that goal.
    const ValueIterationSolution loaded = loadPolicyFile(
        (root_ / "a" / e.file).string(), PolicyFileExpectation::forModel(model_, g, {}));
    const ValueIterationSolution direct = solveValueIteration(model_, g);
    EXPECT_EQ(loaded.values, direct.values);
    EXPECT_EQ(loaded.action_index, direct.action_index);
    EXPECT_EQ(e.sweeps, direct.stats.sweeps);
  }
}

TEST_F(PolicySolvingTest, ALoadedPolicyActsAsTheSolvedOne) {
  solvePolicies(model_, options("a"));
  auto loaded = std::make_shared<const ValueIterationSolution>(
      loadPolicyFile((root_ / "a" / "goal_4.policy").string()));
  auto direct = std::make_shared<const ValueIterationSolution>(solveValueIteration(model_, 4));
  const ValueIterationPolicy from_file(model_, loaded), from_solve(model_, direct);
  size_t checked = 0;
  for (size_t i = 0; i < model_.numStates(); ++i) {
    const State s = model_.state(i);
    if (s.cur_node == 4) continue;
    EXPECT_EQ(from_file.act(s), from_solve.act(s)) << toString(s);
    EXPECT_EQ(from_file.expectedDistance(s), from_solve.expectedDistance(s));
    ++checked;
  }
  EXPECT_GT(checked, 100u);
}

TEST_F(PolicySolvingTest, MatchingFilesAreReusedUntouched) {
  solvePolicies(model_, options("a"));
  const std::string index_text = readBytes(root_ / "a" / "index.yaml");
  const std::string file_text = readBytes(root_ / "a" / "goal_3.policy");
  std::vector<GoalSolveReport> reports;
  const PolicySolveResult again =
      solvePolicies(model_, options("a", 1), [&](const GoalSolveReport& r) { reports.push_back(r); });
  EXPECT_EQ(again.reused, 6u);
  EXPECT_EQ(again.solved, 0u);
  for (const auto& r : reports) {
    EXPECT_TRUE(r.reused);
    EXPECT_TRUE(r.resolve_reason.empty());
  }
  EXPECT_EQ(readBytes(root_ / "a" / "goal_3.policy"), file_text);  // timing fields included
  EXPECT_EQ(readBytes(root_ / "a" / "index.yaml"), index_text);
}

TEST_F(PolicySolvingTest, StaleAndCorruptedFilesAreSolvedAgain) {
  solvePolicies(model_, options("a"));
  // Another human model: every file is stale.
  ModelParams other;
  other.gaussian_variance = 0.2;
  const GuidanceModel model2(f_.graph, f_.grid, other, 2);
  std::vector<GoalSolveReport> reports;
  PolicySolveResult r2 =
      solvePolicies(model2, options("a"), [&](const GoalSolveReport& r) { reports.push_back(r); });
  EXPECT_EQ(r2.solved, 6u);
  for (const auto& r : reports) EXPECT_NE(r.resolve_reason.find("model parameters"), std::string::npos) << r.resolve_reason;
  EXPECT_EQ(loadPolicyIndex(r2.index_path).model_hash, other.hash());

  // A flipped payload byte in one file: only that one is solved again.
  std::string bytes = readBytes(root_ / "a" / "goal_2.policy");
  bytes[bytes.size() - 3] ^= 0x40;
  writeBytes(root_ / "a" / "goal_2.policy", bytes);
  reports.clear();
  r2 = solvePolicies(model2, options("a"), [&](const GoalSolveReport& r) { reports.push_back(r); });
  EXPECT_EQ(r2.solved, 1u);
  EXPECT_EQ(r2.reused, 5u);
  for (const auto& r : reports) {
    if (r.goal == 2) {
      EXPECT_FALSE(r.reused);
      EXPECT_NE(r.resolve_reason.find("corrupted"), std::string::npos) << r.resolve_reason;
    } else {
      EXPECT_TRUE(r.reused);
    }
  }
  EXPECT_NO_THROW(loadPolicyFile((root_ / "a" / "goal_2.policy").string()));

  // Other solver parameters make files stale too.
  PolicySolveOptions o = options("a");
  o.solver.epsilon = 0.01;
  r2 = solvePolicies(model2, o);
  EXPECT_EQ(r2.solved, 6u);
  // And --no-reuse solves everything whatever the files.
  o.reuse = false;
  r2 = solvePolicies(model2, o);
  EXPECT_EQ(r2.solved, 6u);
}

TEST_F(PolicySolvingTest, ShardsMergeIntoTheIndexOfASingleRun) {
  solvePolicies(model_, options("single"));
  const std::string single_index = readBytes(root_ / "single" / "index.yaml");

  // The same policy files, written by shards (reused): the merged index is the same text.
  fs::create_directories(root_ / "sharded");
  for (VertexId g = 0; g < 6; ++g) {
    fs::copy_file(root_ / "single" / policyFileName(g), root_ / "sharded" / policyFileName(g));
  }
  for (int i = 0; i < 4; ++i) {
    PolicySolveOptions o = options("sharded", 1);
    o.shard = Shard{i, 4};
    const PolicySolveResult r = solvePolicies(model_, o);
    EXPECT_EQ(r.reused, i < 2 ? 2u : 1u);  // 6 goals over 4 shards: 2, 2, 1, 1
    EXPECT_EQ(r.index_path, (root_ / "sharded" / ("index.part-" + std::to_string(i) + "-of-4.yaml")).string());
    EXPECT_EQ(r.index.goals.size(), 6u);  // every part knows the whole goal list
  }
  // Until the merge, index.yaml says that the folder is incomplete (the shards rewrote files).
  EXPECT_THROW(loadPolicyIndex((root_ / "sharded" / "index.yaml").string()), IncompletePolicyIndexError);
  const PolicyIndex merged = mergePolicyIndexPartsInDir((root_ / "sharded").string());
  EXPECT_EQ(readBytes(root_ / "sharded" / "index.yaml"), single_index);
  EXPECT_EQ(merged.entries.size(), 6u);

  // Solved afresh by shards on one thread each: the files are byte for byte those of the
  // two-thread single run apart from the timing fields, the index apart from the seconds.
  for (int i = 0; i < 2; ++i) {
    PolicySolveOptions o = options("fresh", 1);
    o.shard = Shard{i, 2};
    EXPECT_EQ(solvePolicies(model_, o).solved, 3u);
  }
  mergePolicyIndexPartsInDir((root_ / "fresh").string());
  for (VertexId g = 0; g < 6; ++g) {
    EXPECT_EQ(withoutTiming(readBytes(root_ / "fresh" / policyFileName(g))),
              withoutTiming(readBytes(root_ / "single" / policyFileName(g))))
        << "goal " << g;
  }
  EXPECT_EQ(withoutSeconds(readBytes(root_ / "fresh" / "index.yaml")), withoutSeconds(single_index));
}

TEST_F(PolicySolvingTest, MergeRefusesIncompleteOrMixedParts) {
  PolicySolveOptions o = options("parts", 1);
  o.shard = Shard{0, 2};
  const PolicyIndex part0 = solvePolicies(model_, o).index;
  try {
    mergePolicyIndexPartsInDir((root_ / "parts").string());
    ADD_FAILURE() << "merged an incomplete set";
  } catch (const PolicyIndexError& e) {
    EXPECT_NE(std::string(e.what()).find("shard 1/2 is missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadPolicyIndex((root_ / "parts" / "index.yaml").string()), IncompletePolicyIndexError);

  o.shard = Shard{1, 3};
  solvePolicies(model_, o);
  EXPECT_THROW(mergePolicyIndexPartsInDir((root_ / "parts").string()), PolicyIndexError);

  // Parts of runs with other parameters do not merge.
  PolicyIndex other = part0;
  other.shard = Shard{1, 2};
  other.entries.clear();
  other.model_hash ^= 1;
  try {
    mergePolicyIndexParts({part0, other});
    ADD_FAILURE();
  } catch (const PolicyIndexError& e) {
    EXPECT_NE(std::string(e.what()).find("model hash"), std::string::npos) << e.what();
  }
  // A part claiming a goal of another shard, and a part missing its goals.
  other = part0;
  other.shard = Shard{1, 2};
  EXPECT_THROW(mergePolicyIndexParts({part0, other}), PolicyIndexError);
  other.entries.clear();
  try {
    mergePolicyIndexParts({part0, other});
    ADD_FAILURE();
  } catch (const PolicyIndexError& e) {
    EXPECT_NE(std::string(e.what()).find("has no policy"), std::string::npos) << e.what();
  }
}

TEST_F(PolicySolvingTest, SomeGoalsOnly) {
  PolicySolveOptions o = options("some");
  o.goals = {4, 1, 4};
  const PolicySolveResult r = solvePolicies(model_, o);
  EXPECT_EQ(r.solved, 2u);
  EXPECT_EQ(r.index.goals, (std::vector<VertexId>{1, 4}));
  EXPECT_TRUE(fs::exists(root_ / "some" / "goal_1.policy"));
  EXPECT_FALSE(fs::exists(root_ / "some" / "goal_0.policy"));
  EXPECT_EQ(r.threads, 2);
}

TEST_F(PolicySolvingTest, BadRequestsFailBeforeWritingAnything) {
  PolicySolveOptions o = options("bad");
  o.goals = {1, 99};
  try {
    solvePolicies(model_, o);
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("goal 99 is not a vertex"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root_ / "bad"));

  o = options("bad");
  o.shard = Shard{2, 2};
  EXPECT_THROW(solvePolicies(model_, o), ParameterError);
  EXPECT_FALSE(fs::exists(root_ / "bad"));

  writeBytes(root_ / "a_file", "x");
  o = options("a_file/sub");
  EXPECT_THROW(solvePolicies(model_, o), FileError);
}

TEST_F(PolicySolvingTest, OnDemandGoalIsAddedToTheIndex) {
  PolicySolveOptions o = options("d");
  o.goals = {0};
  PolicySolveResult r = solvePolicies(model_, o);
  PolicyIndexEntry entry;
  const GoalSolveReport report =
      solveOrReusePolicy(model_, 5, o.out_dir, o.solver, true, &entry);
  EXPECT_FALSE(report.reused);
  addIndexEntry(r.index, entry);
  EXPECT_EQ(r.index.goals, (std::vector<VertexId>{0, 5}));
  ASSERT_NE(r.index.find(5), nullptr);
  EXPECT_EQ(r.index.find(5)->file, "goal_5.policy");
  EXPECT_EQ(r.index.find(3), nullptr);
  // Solving it once more reuses the file.
  EXPECT_TRUE(solveOrReusePolicy(model_, 5, o.out_dir, o.solver, true).reused);
}

TEST(PolicyIndexYaml, RoundTripsAndRejectsOtherFiles) {
  PolicyIndex index;
  index.map_file = "maps/with \"quotes\".yaml";
  index.graph_file = "g.yaml";
  index.graph_hash = 0xfedcba9876543210ULL;
  index.visibility_hash = 1;
  index.model_name = "exp2";
  index.model_hash = 2;
  index.model_params = {{"visibility_range", "30"}, {"goal_attracts", "true"}, {"cone", ".inf"}};
  index.solver_hash = 3;
  index.solver_params = {{"epsilon", "0.05"}};
  index.max_robots = 5;
  index.num_vertices = 49;
  index.num_states = 333424;
  index.goals = {3, 7};
  index.shard = Shard{1, 3};
  index.entries = {PolicyIndexEntry{7, "goal_7.policy", 333424, 52, false, 0.049, 0.2134}};
  const std::string text = policyIndexToYaml(index);
  const PolicyIndex back = parsePolicyIndexYaml(text, "test");
  EXPECT_EQ(policyIndexToYaml(back), text);
  EXPECT_EQ(back.map_file, index.map_file);
  EXPECT_EQ(back.graph_hash, index.graph_hash);
  EXPECT_EQ(back.entries, index.entries);
  EXPECT_EQ(back.shard.index, 1);
  EXPECT_EQ(back.shard.count, 3);
  EXPECT_THROW(parsePolicyIndexYaml("- id: 0\n  x: 1\n", "graph.yaml"), PolicyIndexError);
  EXPECT_THROW(parsePolicyIndexYaml("format: other\n", "x.yaml"), PolicyIndexError);
  try {
    parsePolicyIndexYaml(std::regex_replace(text, std::regex("max_robots: 5\\n"), ""), "idx.yaml");
    ADD_FAILURE();
  } catch (const PolicyIndexError& e) {
    EXPECT_NE(std::string(e.what()).find("idx.yaml: missing 'max_robots'"), std::string::npos) << e.what();
  }
}

TEST(GoalListsAndShards, Parse) {
  EXPECT_EQ(parseGoalList("all", 4), (std::vector<VertexId>{0, 1, 2, 3}));
  EXPECT_EQ(parseGoalList("3,1, 2,3", 4), (std::vector<VertexId>{1, 2, 3}));
  EXPECT_EQ(parseGoalList("[2, 0]", 4), (std::vector<VertexId>{0, 2}));
  EXPECT_THROW(parseGoalList("", 4), ParameterError);
  EXPECT_THROW(parseGoalList("1,x", 4), ParameterError);
  try {
    parseGoalList("1,4", 4, "--goals");
    ADD_FAILURE();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("--goals: goal 4 is not a vertex of the graph (ids 0..3)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parseGoalList("-1", 4), ParameterError);

  const Shard s = parseShard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_EQ(toString(s), "2/5");
  for (const char* bad : {"5/5", "-1/2", "1", "a/b", "1/0", "1/2x"}) {
    EXPECT_THROW(parseShard(bad), ParameterError) << bad;
  }
  const std::vector<VertexId> goals{1, 4, 6, 9, 10};
  EXPECT_EQ(shardGoals(goals, Shard{0, 2}), (std::vector<VertexId>{1, 6, 10}));
  EXPECT_EQ(shardGoals(goals, Shard{1, 2}), (std::vector<VertexId>{4, 9}));
  EXPECT_EQ(shardGoals(goals, Shard{0, 1}), goals);
  EXPECT_EQ(policyIndexPartFileName(Shard{1, 2}), "index.part-1-of-2.yaml");
}

}  // namespace
