// Interrupted and repeated runs (issue "Hostile input and faults"): a solve killed half way
// leaves an index that says it is incomplete (never the old one beside new files), the
// temporaries a killed writer left are removed by the next run (only those, never another
// file), and a folder written whole (the stage pictures) is the old set or the new one, never
// a mix. The kills are real: a forked child is killed by SIGKILL, or by SIGXFSZ in the middle of
// writing a file (RLIMIT_FSIZE).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <set>

#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/guidance/policy_solving.h"
#include "multi_robot_guidance/util/atomic_file.h"
#include "guidance_test_graphs.h"
#include "test_files.h"

namespace fs = std::filesystem;
using namespace mrg;

namespace {

using mrg_test::readBytes;
using mrg_test::writeBytes;

std::set<std::string> namesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

// The id of a process that has ended (a child that exited at once).
long deadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return static_cast<long>(child);
}

// Runs `body` in a forked child and returns the signal that ended it (0: it exited).
int runInChild(const std::function<void()>& body) {
  const pid_t child = ::fork();
  if (child == 0) {
    // The kills below must not leave core files.
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    ::prctl(PR_SET_DUMPABLE, 0);
    try {
      body();
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFSIGNALED(status) ? WTERMSIG(status) : 0;
}

// The guidance tests' 3 x 3 grid graph on an all-free grid (guidance_test_graphs.h).
struct Problem {
  Graph graph = mrg_test::gridGraph();
  OccupancyGrid grid = mrg_test::freeGrid();
};

class InterruptedRunsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("mrg_test_interrupted_runs_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  PolicySolveOptions options(const std::string& sub) const {
    PolicySolveOptions o;
    o.out_dir = (root_ / sub).string();
    o.threads = 1;
    return o;
  }
  // Every entry of the folder's index names a file that is the policy the index says.
  void expectIndexMatchesFiles(const fs::path& dir) const {
    const PolicyIndex index = loadPolicyIndex((dir / kPolicyIndexFileName).string());
    ASSERT_EQ(index.entries.size(), 9u);
    for (const auto& e : index.entries) {
      const std::string path = (dir / e.file).string();
      const PolicyFileHeader h = readPolicyFileHeader(path);
      checkPolicyFileHeader(h, expectationFromIndex(index, e.goal), path);
      EXPECT_TRUE(indexEntryFromHeader(h, e.goal) == e) << path;
    }
  }
  std::string temporaries(const fs::path& dir) const {
    std::string found;
    for (const std::string& name : namesIn(dir)) {
      if (parseTemporaryName(name)) found += name + " ";
    }
    return found;
  }

  Problem p_;
  fs::path root_;
};

TEST_F(InterruptedRunsTest, AnIncompleteIndexIsRefusedSayingWhyAndWhatToDo) {
  const std::string path = (root_ / "index.yaml").string();
  savePolicyIndexIncomplete(path, "the run of process 42");
  try {
    loadPolicyIndex(path);
    FAIL() << "an incomplete index was loaded";
  } catch (const IncompletePolicyIndexError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path + ": incomplete policy index: the run of process 42 began"),
              std::string::npos) << message;
    EXPECT_NE(message.find("run solve_policies into " + root_.string() + " again"),
              std::string::npos) << message;
  }
}

TEST_F(InterruptedRunsTest, ARunKilledHalfWayLeavesAnIncompleteIndexNotTheOldOne) {
  const GuidanceModel two(p_.graph, p_.grid, ModelParams{}, 2);
  const GuidanceModel three(p_.graph, p_.grid, ModelParams{}, 3);
  const fs::path dir = root_ / "p";
  solvePolicies(two, options("p"));
  expectIndexMatchesFiles(dir);
  // A second run for another maxRobots, killed (SIGKILL) once its first goal's file is written.
  const int signal = runInChild([&] {
    solvePolicies(three, options("p"), [](const GoalSolveReport&) { ::kill(::getpid(), SIGKILL); });
  });
  ASSERT_EQ(signal, SIGKILL);
  EXPECT_EQ(readPolicyFileHeader((dir / "goal_0.policy").string()).max_robots, 3);
  EXPECT_EQ(readPolicyFileHeader((dir / "goal_5.policy").string()).max_robots, 2);
  // The old index (maxRobots 2) would now list a file solved for 3: it must not be there.
  EXPECT_THROW(loadPolicyIndex((dir / kPolicyIndexFileName).string()), IncompletePolicyIndexError);
  // The next run completes the folder, reusing the file the killed one finished.
  const PolicySolveResult again = solvePolicies(three, options("p"));
  EXPECT_EQ(again.reused, 1u);
  EXPECT_EQ(again.solved, 8u);
  expectIndexMatchesFiles(dir);
}

TEST_F(InterruptedRunsTest, AFailedRunLeavesNoIndexThatCouldBeTakenForComplete) {
  // "A failure while solving leaves only complete policy files and no index" (docs/tools.md).
  const GuidanceModel two(p_.graph, p_.grid, ModelParams{}, 2);
  ModelParams other;
  other.visibility_range = 3.0;
  const GuidanceModel narrow(p_.graph, p_.grid, other, 2);
  solvePolicies(two, options("p"));
  EXPECT_THROW(solvePolicies(narrow, options("p"),
                             [](const GoalSolveReport&) { throw std::runtime_error("stop"); }),
               std::runtime_error);
  EXPECT_THROW(loadPolicyIndex((root_ / "p" / kPolicyIndexFileName).string()), IncompletePolicyIndexError);
}

TEST_F(InterruptedRunsTest, AShardRunMarksItsPartAndTheWholeIndexIncompleteUntilTheMerge) {
  const GuidanceModel two(p_.graph, p_.grid, ModelParams{}, 2);
  const fs::path dir = root_ / "p";
  solvePolicies(two, options("p"));
  PolicySolveOptions shard = options("p");
  shard.reuse = false;
  shard.shard = Shard{1, 2};
  const int signal = runInChild([&] {
    solvePolicies(two, shard, [](const GoalSolveReport&) { ::kill(::getpid(), SIGKILL); });
  });
  ASSERT_EQ(signal, SIGKILL);
  EXPECT_THROW(loadPolicyIndex((dir / kPolicyIndexFileName).string()), IncompletePolicyIndexError);
  EXPECT_THROW(loadPolicyIndex((dir / policyIndexPartFileName(Shard{1, 2})).string()),
               IncompletePolicyIndexError);
  shard.shard = Shard{0, 2};
  solvePolicies(two, shard);
  // The killed shard's part is refused by the merge, naming it.
  try {
    mergePolicyIndexPartsInDir(dir.string());
    FAIL() << "merged an incomplete part";
  } catch (const IncompletePolicyIndexError& e) {
    EXPECT_NE(std::string(e.what()).find("index.part-1-of-2.yaml: incomplete policy index"),
              std::string::npos) << e.what();
  }
  shard.shard = Shard{1, 2};
  solvePolicies(two, shard);
  mergePolicyIndexPartsInDir(dir.string());
  expectIndexMatchesFiles(dir);
}

TEST_F(InterruptedRunsTest, ATemporaryLeftByAKillDuringAWriteIsRemovedByTheNextRun) {
  const GuidanceModel two(p_.graph, p_.grid, ModelParams{}, 2);
  const fs::path dir = root_ / "p";
  // SIGXFSZ once the first policy file passes 2 kB (the incomplete index is smaller).
  ASSERT_GT(160 + 6 * two.numStates(), 4096u);
  const int signal = runInChild([&] {
    const rlimit limit{2048, 2048};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    solvePolicies(two, options("p"));
  });
  ASSERT_EQ(signal, SIGXFSZ);
  const std::string left = temporaries(dir);
  EXPECT_NE(left.find(".policy.tmp."), std::string::npos) << "no temporary left: " << left;
  // Files that only look alike, and the temporary of a writer still running, stay.
  const long dead = deadPid();
  const std::vector<std::string> kept = {
      "goal_3.policy.tmp", ".goal_3.policy.tmp.x.1", ".notes.txt.tmp." + std::to_string(dead) + ".1",
      ".goal_4.policy.tmp." + std::to_string(::getpid()) + ".7", "my.goal_3.policy.tmp." + std::to_string(dead) + ".1"};
  for (const std::string& name : kept) writeBytes(dir / name, "user's\n");
  writeBytes(dir / (".index.yaml.tmp." + std::to_string(dead) + ".99"), "left\n");
  solvePolicies(two, options("p"));
  expectIndexMatchesFiles(dir);
  std::set<std::string> expected(kept.begin(), kept.end());
  expected.insert(kPolicyIndexFileName);
  for (VertexId g = 0; g < 9; ++g) expected.insert(policyFileName(g));
  EXPECT_EQ(namesIn(dir), expected);
}

TEST_F(InterruptedRunsTest, TemporaryNamesAreTheWritersOwn) {
  const fs::path tmp = temporaryPathFor((root_ / "goal_7.policy").string());
  std::string target;
  long pid = 0;
  EXPECT_EQ(tmp.parent_path(), root_);
  ASSERT_TRUE(parseTemporaryName(tmp.filename().string(), &target, &pid));
  EXPECT_EQ(target, "goal_7.policy");
  EXPECT_EQ(pid, static_cast<long>(::getpid()));
  EXPECT_TRUE(parseTemporaryName(".index.yaml.tmp.12.ab_9x", &target, &pid));  // Python's files.py
  EXPECT_EQ(target, "index.yaml");
  for (const char* other : {"index.yaml", ".index.yaml", ".index.yaml.tmp", ".index.yaml.tmp.12",
                            ".index.yaml.tmp.a.1", "index.yaml.tmp.12.1", ".x.tmp.12.1.2/"}) {
    EXPECT_FALSE(parseTemporaryName(other)) << other;
  }
  EXPECT_TRUE(processRunning(::getpid()));
  EXPECT_FALSE(processRunning(deadPid()));
}

// ---- a folder written whole -----------------------------------------------------------------

class FolderReplaceTest : public InterruptedRunsTest {
 protected:
  void SetUp() override {
    InterruptedRunsTest::SetUp();
    dir_ = root_ / "stages";
    fs::create_directories(dir_);
    for (const char* name : {"00_preprocessing.png", "01_voronoi.png", "02_critical.png"}) {
      writeBytes(dir_ / name, std::string("old ") + name);
    }
  }
  void writeNewSet(const std::string& tmp) const {
    for (const char* name : {"01_voronoi.png", "02_critical.png", "03_g0.png"}) {
      writeFileAtomically((fs::path(tmp) / name).string(), std::string(4096, 'n'), true);
    }
  }
  void expectOldSet() const {
    EXPECT_EQ(namesIn(dir_), (std::set<std::string>{"00_preprocessing.png", "01_voronoi.png", "02_critical.png"}));
    for (const std::string& name : namesIn(dir_)) EXPECT_EQ(readBytes(dir_ / name), "old " + name);
  }
  fs::path dir_;
};

TEST_F(FolderReplaceTest, ANormalRunReplacesTheOldSetWhole) {
  replaceDirectoryAtomically(dir_.string(), [&](const std::string& tmp) { writeNewSet(tmp); });
  EXPECT_EQ(namesIn(dir_), (std::set<std::string>{"01_voronoi.png", "02_critical.png", "03_g0.png"}));
  EXPECT_EQ(readBytes(dir_ / "01_voronoi.png"), std::string(4096, 'n'));
  EXPECT_EQ(namesIn(root_), std::set<std::string>{"stages"});
  // Into a folder that does not exist yet.
  replaceDirectoryAtomically((root_ / "new").string(), [&](const std::string& tmp) { writeNewSet(tmp); });
  EXPECT_EQ(namesIn(root_ / "new").size(), 3u);
}

TEST_F(FolderReplaceTest, ALinkToTheFolderStaysALink) {
  fs::create_directory_symlink("stages", root_ / "link");
  replaceDirectoryAtomically((root_ / "link").string(), [&](const std::string& tmp) { writeNewSet(tmp); });
  EXPECT_TRUE(fs::is_symlink(root_ / "link"));
  EXPECT_EQ(namesIn(dir_), (std::set<std::string>{"01_voronoi.png", "02_critical.png", "03_g0.png"}));
  EXPECT_EQ(namesIn(root_), (std::set<std::string>{"link", "stages"}));
}

TEST_F(FolderReplaceTest, AFailureOrAKillHalfWayLeavesTheOldSet) {
  EXPECT_THROW(replaceDirectoryAtomically(dir_.string(),
                                          [&](const std::string& tmp) {
                                            writeNewSet(tmp);
                                            throw FileError("disk full");
                                          }),
               FileError);
  expectOldSet();
  EXPECT_EQ(namesIn(root_), std::set<std::string>{"stages"});
  // Killed (SIGXFSZ) in the middle of the new set's second picture.
  const int signal = runInChild([&] {
    const rlimit limit{5000, 5000};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    replaceDirectoryAtomically(dir_.string(), [&](const std::string& tmp) {
      writeFileAtomically((fs::path(tmp) / "01_voronoi.png").string(), std::string(4096, 'n'), true);
      writeFileAtomically((fs::path(tmp) / "02_critical.png").string(), std::string(8192, 'n'), true);
    });
  });
  ASSERT_EQ(signal, SIGXFSZ);
  expectOldSet();
  EXPECT_EQ(namesIn(root_).size(), 2u) << "the killed run's temporary folder";
  // The next run removes it.
  replaceDirectoryAtomically(dir_.string(), [&](const std::string& tmp) { writeNewSet(tmp); });
  EXPECT_EQ(namesIn(root_), std::set<std::string>{"stages"});
}

}  // namespace
