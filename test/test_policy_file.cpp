// Policy files: round trips and every way a file can be wrong (bad magic, unknown version,
// truncated, corrupted, solved for another graph / model / goal / maxRobots / state count).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "multi_robot_guidance/guidance/policy_file.h"
#include "fifo_release.h"

namespace fs = std::filesystem;
using namespace mrg;

namespace {

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

Graph squareGraph(double side) {
  Graph g;
  g.addVertex(0, 0);
  g.addVertex(side, 0);
  g.addVertex(side, side);
  g.addVertex(0, side);
  for (int i = 0; i < 4; ++i) g.addEdge(i, (i + 1) % 4);
  return g;
}

class PolicyFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mrg_test_policy_file_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "goal_2.policy").string();

    const size_t n = 1000;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> value(-500.0f, 0.0f);
    std::uniform_int_distribution<int> action(0, 40);
    solution_.goal = 2;
    solution_.max_robots = 3;
    for (size_t i = 0; i < n; ++i) {
      solution_.values.push_back(value(rng));
      solution_.action_index.push_back(static_cast<uint16_t>(action(rng)));
    }
    solution_.stats.sweeps = 57;
    solution_.stats.final_residual = 0.0431;
    solution_.stats.seconds = 1.25;

    header_.graph_hash = squareGraph(2.0).hash();
    header_.visibility_hash = 0x1234;
    header_.model_hash = 0xabcdef;
    ValueIterationParams vi;
    header_.solver_hash = solverParamsHash(vi);
    header_.gamma = vi.gamma;
    header_.epsilon = vi.epsilon;
    header_.value_floor = vi.value_floor;
    header_.max_sweeps = vi.max_sweeps;
    header_.goal = 2;
    header_.max_robots = 3;
    header_.num_states = n;
    header_.num_vertices = 4;
    header_.sweeps = 57;
    header_.final_residual = 0.0431;
    header_.solve_seconds = 1.25;
    header_.solved_at_unix = 1.7e9;

    expected_.graph_hash = header_.graph_hash;
    expected_.visibility_hash = header_.visibility_hash;
    expected_.model_hash = header_.model_hash;
    expected_.solver_hash = header_.solver_hash;
    expected_.goal = 2;
    expected_.max_robots = 3;
    expected_.num_states = n;
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Loads and returns the error kind (fails the test when loading succeeds).
  PolicyFileError::Kind loadError(const PolicyFileExpectation& expected, std::string* what = nullptr) {
    try {
      loadPolicyFile(path_, expected);
    } catch (const PolicyFileError& e) {
      if (what) *what = e.what();
      EXPECT_EQ(e.path, path_);
      EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
      return e.kind;
    }
    ADD_FAILURE() << "loading " << path_ << " succeeded";
    return PolicyFileError::Kind::Unreadable;
  }

  fs::path dir_;
  std::string path_;
  ValueIterationSolution solution_;
  PolicyFileHeader header_;
  PolicyFileExpectation expected_;
};

TEST_F(PolicyFileTest, RoundTripKeepsValuesActionsAndHeader) {
  savePolicyFile(path_, header_, solution_);
  EXPECT_EQ(fs::file_size(path_), kPolicyHeaderSize + 1000 * 6);
  PolicyFileHeader h;
  const ValueIterationSolution loaded = loadPolicyFile(path_, expected_, &h);
  EXPECT_EQ(loaded.goal, 2);
  EXPECT_EQ(loaded.max_robots, 3);
  EXPECT_EQ(loaded.values, solution_.values);  // float32 kept bit for bit
  EXPECT_EQ(loaded.action_index, solution_.action_index);
  EXPECT_EQ(loaded.stats.sweeps, 57);
  EXPECT_DOUBLE_EQ(loaded.stats.final_residual, 0.0431);
  EXPECT_DOUBLE_EQ(loaded.stats.seconds, 1.25);
  EXPECT_EQ(h.graph_hash, header_.graph_hash);
  EXPECT_EQ(h.model_hash, 0xabcdefu);
  EXPECT_EQ(h.solver, "vi");
  EXPECT_EQ(h.num_vertices, 4u);
  EXPECT_DOUBLE_EQ(h.epsilon, 0.05);
  EXPECT_DOUBLE_EQ(h.solved_at_unix, 1.7e9);
  EXPECT_TRUE(h.converged);

  const PolicyFileHeader only = readPolicyFileHeader(path_);
  EXPECT_EQ(only.payload_checksum, h.payload_checksum);
  EXPECT_EQ(only.num_states, 1000u);
  EXPECT_TRUE(policyFileMismatch(only, expected_, path_).empty());
  EXPECT_TRUE(policyFileIntact(path_));
}

TEST_F(PolicyFileTest, NotConvergedFlagRoundTrips) {
  header_.converged = false;
  savePolicyFile(path_, header_, solution_);
  PolicyFileHeader h;
  loadPolicyFile(path_, expected_, &h);
  EXPECT_FALSE(h.converged);
}

TEST_F(PolicyFileTest, EmptySolutionRoundTrips) {
  header_.num_states = 0;
  solution_.values.clear();
  solution_.action_index.clear();
  savePolicyFile(path_, header_, solution_);
  EXPECT_EQ(fs::file_size(path_), kPolicyHeaderSize);
  EXPECT_TRUE(loadPolicyFile(path_).values.empty());
}

TEST_F(PolicyFileTest, OnlyTheTimingRegionDiffersBetweenTwoSolvesOfTheSameProblem) {
  savePolicyFile(path_, header_, solution_);
  const std::string other = (dir_ / "other.policy").string();
  PolicyFileHeader h2 = header_;
  h2.solve_seconds = 9.5;
  h2.solved_at_unix = 1.8e9;
  savePolicyFile(other, h2, solution_);
  std::string a = readBytes(path_), b = readBytes(other);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NE(a, b);
  for (size_t i = kPolicyTimingOffset; i < kPolicyTimingOffset + kPolicyTimingSize; ++i) a[i] = b[i] = 0;
  EXPECT_EQ(a, b);
}

TEST_F(PolicyFileTest, EveryFlippedByteIsDetected) {
  savePolicyFile(path_, header_, solution_);
  const std::string good = readBytes(path_);
  // Every header byte and a spread of payload bytes (values and actions).
  std::vector<size_t> offsets;
  for (size_t i = 0; i < kPolicyHeaderSize; ++i) offsets.push_back(i);
  for (size_t i = kPolicyHeaderSize; i < good.size(); i += 97) offsets.push_back(i);
  offsets.push_back(good.size() - 1);
  for (size_t i : offsets) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    writeBytes(path_, bad);
    bool threw = false;
    try {
      loadPolicyFile(path_);
    } catch (const PolicyFileError& e) {
      threw = true;
      if (i < 8) {
        EXPECT_EQ(e.kind, PolicyFileError::Kind::BadMagic) << "byte " << i;
      } else if (i < 12) {
        EXPECT_EQ(e.kind, PolicyFileError::Kind::UnknownVersion) << "byte " << i;
      } else if (i >= kPolicyHeaderSize) {
        EXPECT_EQ(e.kind, PolicyFileError::Kind::Corrupted) << "byte " << i;
        EXPECT_NE(std::string(e.what()).find("payload checksum"), std::string::npos);
      }
    }
    EXPECT_TRUE(threw) << "flipping byte " << i << " went unnoticed";
  }
}

TEST_F(PolicyFileTest, FlippedPayloadByteSaysCorrupted) {
  savePolicyFile(path_, header_, solution_);
  std::string bytes = readBytes(path_);
  bytes[kPolicyHeaderSize + 4 * 500 + 1] ^= 0x01;
  writeBytes(path_, bytes);
  std::string what;
  EXPECT_EQ(loadError({}, &what), PolicyFileError::Kind::Corrupted);
  EXPECT_NE(what.find("corrupted"), std::string::npos) << what;
  // The header alone is still fine: corruption of the payload needs the full read.
  EXPECT_NO_THROW(readPolicyFileHeader(path_));
  std::string reason;
  EXPECT_FALSE(policyFileIntact(path_, &reason));
  EXPECT_NE(reason.find("checksum"), std::string::npos);
}

TEST_F(PolicyFileTest, TruncatedFilesAreReportedAsTruncated) {
  savePolicyFile(path_, header_, solution_);
  const std::string good = readBytes(path_);
  for (size_t len : {size_t(0), size_t(5), size_t(10), size_t(100), kPolicyHeaderSize,
                     kPolicyHeaderSize + 3, good.size() - 1}) {
    writeBytes(path_, good.substr(0, len));
    std::string what;
    EXPECT_EQ(loadError({}, &what), PolicyFileError::Kind::Truncated) << len << ": " << what;
    EXPECT_NE(what.find("truncated"), std::string::npos) << what;
    EXPECT_THROW(readPolicyFileHeader(path_), PolicyFileError) << len;
  }
}

TEST_F(PolicyFileTest, TrailingBytesAreReported) {
  savePolicyFile(path_, header_, solution_);
  writeBytes(path_, readBytes(path_) + "xx");
  EXPECT_EQ(loadError({}), PolicyFileError::Kind::TrailingData);
}

TEST_F(PolicyFileTest, WrongMagicAndVersion) {
  writeBytes(path_, "this is a text file, not a policy file at all, but long enough........"
                    "................................................................"
                    "................................................................");
  std::string what;
  EXPECT_EQ(loadError({}, &what), PolicyFileError::Kind::BadMagic);
  EXPECT_NE(what.find("not a policy file"), std::string::npos);

  header_.version = 2;
  savePolicyFile(path_, header_, solution_);
  EXPECT_EQ(loadError({}, &what), PolicyFileError::Kind::UnknownVersion);
  EXPECT_NE(what.find("version 2"), std::string::npos) << what;
}

TEST_F(PolicyFileTest, MissingFileIsUnreadable) {
  std::string what;
  EXPECT_EQ(loadError({}, &what), PolicyFileError::Kind::Unreadable);
  try {
    readPolicyFileHeader(path_);
    ADD_FAILURE();
  } catch (const PolicyFileError& e) {
    EXPECT_EQ(e.kind, PolicyFileError::Kind::Unreadable);
  }
}

// A FIFO as the policy file is refused without being opened (opening it would block until a
// writer comes). A writer releases a reader that blocks after 2 s, so the old code fails here
// instead of hanging.
TEST_F(PolicyFileTest, FifoIsRefusedWithoutOpeningIt) {
  ASSERT_EQ(::mkfifo(path_.c_str(), 0600), 0);
  mrg_test::ReleaseFifoLater release(path_);
  const auto t0 = std::chrono::steady_clock::now();
  std::string what;
  EXPECT_EQ(loadError({}, &what), PolicyFileError::Kind::Unreadable);
  EXPECT_NE(what.find("policy file is a FIFO (named pipe), not a regular file"), std::string::npos) << what;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST_F(PolicyFileTest, FileSolvedForAnotherGraphIsRejected) {
  savePolicyFile(path_, header_, solution_);
  PolicyFileExpectation e = expected_;
  e.graph_hash = squareGraph(2.5).hash();  // the same topology, another geometry
  ASSERT_NE(*e.graph_hash, header_.graph_hash);
  std::string what;
  EXPECT_EQ(loadError(e, &what), PolicyFileError::Kind::GraphMismatch);
  EXPECT_NE(what.find("was solved for another graph"), std::string::npos) << what;
  EXPECT_FALSE(policyFileMismatch(readPolicyFileHeader(path_), e, path_).empty());
}

TEST_F(PolicyFileTest, EachExpectationMismatchHasItsOwnError) {
  savePolicyFile(path_, header_, solution_);
  using K = PolicyFileError::Kind;
  {
    PolicyFileExpectation e = expected_;
    e.model_hash = 0xabcdee;
    std::string what;
    EXPECT_EQ(loadError(e, &what), K::ModelMismatch);
    EXPECT_NE(what.find("model parameters"), std::string::npos) << what;
  }
  {
    PolicyFileExpectation e = expected_;
    e.visibility_hash = 1;
    EXPECT_EQ(loadError(e), K::VisibilityMismatch);
  }
  {
    PolicyFileExpectation e = expected_;
    ValueIterationParams vi;
    vi.epsilon = 0.01;
    e.solver_hash = solverParamsHash(vi);
    std::string what;
    EXPECT_EQ(loadError(e, &what), K::SolverMismatch);
    EXPECT_NE(what.find("epsilon 0.05"), std::string::npos) << what;
  }
  {
    PolicyFileExpectation e = expected_;
    e.goal = 3;
    std::string what;
    EXPECT_EQ(loadError(e, &what), K::GoalMismatch);
    EXPECT_NE(what.find("goal 2, expected goal 3"), std::string::npos) << what;
  }
  {
    PolicyFileExpectation e = expected_;
    e.max_robots = 5;
    EXPECT_EQ(loadError(e), K::MaxRobotsMismatch);
  }
  {
    PolicyFileExpectation e = expected_;
    e.num_states = 1001;
    EXPECT_EQ(loadError(e), K::StateCountMismatch);
  }
  // The full expectation passes.
  EXPECT_NO_THROW(loadPolicyFile(path_, expected_));
}

TEST_F(PolicyFileTest, WritingAMismatchedSolutionThrowsAndLeavesNoFile) {
  solution_.values.pop_back();
  EXPECT_THROW(savePolicyFile(path_, header_, solution_), PolicyFileError);
  EXPECT_FALSE(fs::exists(path_));
}

TEST_F(PolicyFileTest, RewriteReplacesTheOldFileWhole) {
  savePolicyFile(path_, header_, solution_);
  header_.num_states = 10;
  solution_.values.resize(10);
  solution_.action_index.resize(10);
  savePolicyFile(path_, header_, solution_);
  EXPECT_EQ(loadPolicyFile(path_).values.size(), 10u);
  // No temporary files left beside it.
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

TEST(PolicyFileHashes, SolverHashFollowsEveryParameter) {
  ValueIterationParams a;
  const uint64_t base = solverParamsHash(a);
  EXPECT_EQ(solverParamsHash(a), base);
  ValueIterationParams b = a;
  b.gamma = 0.99;
  EXPECT_NE(solverParamsHash(b), base);
  b = a;
  b.value_floor = -400;
  EXPECT_NE(solverParamsHash(b), base);
  b = a;
  b.max_sweeps = 10;
  EXPECT_NE(solverParamsHash(b), base);
  b = a;
  b.in_place = !a.in_place;  // same fixed point within epsilon, not the same values
  EXPECT_NE(solverParamsHash(b), base);
  EXPECT_EQ(hashToHex(0x1f), "0x000000000000001f");
}

}  // namespace
