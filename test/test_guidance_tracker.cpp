// GuidanceTracker: state tracking with Alg. 1, taking the policy's actions until it waits, and the
// robot events (placed, pointed, released) on a small map with a wall, with a scripted policy.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "multi_robot_guidance/guidance/guidance_tracker.h"

using namespace mrg;

namespace {

// An L-shaped route 0-1-2-3-4 around a wall block x in [2, 8] m, y in [2, 10] m, and a spur
// 0-5 up the left side. From 1 the wall hides 3 and 4; from 5 it hides 2.
//
//   5 (1,5)      |wall|   4 (9,9)
//                |    |   3 (9,5)
//   0 (1,1) ---- 1 (5,1) ---- 2 (9,1)
struct Fixture {
  Graph graph;
  OccupancyGrid grid;
  Fixture() {
    graph.addVertex(1, 1);  // 0
    graph.addVertex(5, 1);  // 1
    graph.addVertex(9, 1);  // 2
    graph.addVertex(9, 5);  // 3
    graph.addVertex(9, 9);  // 4
    graph.addVertex(1, 5);  // 5
    graph.addEdge(0, 1);
    graph.addEdge(1, 2);
    graph.addEdge(2, 3);
    graph.addEdge(3, 4);
    graph.addEdge(0, 5);
    grid.width = 120;
    grid.height = 120;
    grid.resolution = 0.1;
    grid.data.assign(static_cast<size_t>(grid.width * grid.height), kCellFree);
    for (int y = 20; y < 100; ++y) {
      for (int x = 20; x < 80; ++x) grid.data[static_cast<size_t>(grid.index(x, y))] = kCellOccupied;
    }
  }
};

class ScriptedPolicy : public Policy {
 public:
  ScriptedPolicy(VertexId goal, std::function<Action(const State&)> script)
      : goal_(goal), script_(std::move(script)) {}
  Action act(const State& s) const override { return script_(s); }
  std::string name() const override { return "scripted"; }
  VertexId goal() const override { return goal_; }

 private:
  VertexId goal_;
  std::function<Action(const State&)> script_;
};

Action place(VertexId v) { return Action{ActionType::PlaceRobot, v}; }
Action direct(VertexId v) { return Action{ActionType::DirectHuman, v}; }
Action wait() { return Action{}; }

RobotEvent placed(int id, VertexId node) { return {RobotEvent::Type::Placed, id, node, kNoVertex}; }
RobotEvent pointed(int id, VertexId node, VertexId to) { return {RobotEvent::Type::Pointed, id, node, to}; }
RobotEvent released(int id, VertexId node, VertexId to = kNoVertex) {
  return {RobotEvent::Type::Released, id, node, to};
}

class GuidanceTrackerTest : public ::testing::Test {
 protected:
  GuidanceTrackerTest() : model_(f_.graph, f_.grid, ModelParams{}, 2), tracker_(model_) {}
  Fixture f_;
  GuidanceModel model_;
  GuidanceTracker tracker_;
};

TEST_F(GuidanceTrackerTest, FixtureVisibilityIsAsDrawn) {
  EXPECT_TRUE(model_.visibility().visible(0, 2));
  EXPECT_FALSE(model_.visibility().visible(1, 3));
  EXPECT_FALSE(model_.visibility().visible(5, 2));
  EXPECT_TRUE(model_.visibility().visible(2, 4));
}

// The paper's cycle: a robot placed ahead, reached, given an arrow, passed; the next one at the
// goal; the goal ends the episode and releases it.
TEST_F(GuidanceTrackerTest, FullEpisodeEvents) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State& s) {
    if (s.point_to == kPointUnassigned) return direct(3);
    if (s.cur_node == 0 && s.vis_robot == kNoVertex && s.robots_left == 2) return place(2);
    if (s.cur_node == 3 && s.vis_robot == kNoVertex && s.robots_left == 1) return place(4);
    return wait();
  });
  TrackerUpdate u = tracker_.start(policy, 2, 0, 0);
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{placed(0, 2)}));
  EXPECT_EQ(tracker_.state().vis_robot, 2);
  EXPECT_EQ(tracker_.state().robots_left, 1);
  EXPECT_TRUE(tracker_.episodeActive());

  u = tracker_.observe(1);  // robot 2 still visible: kept, nothing happens
  EXPECT_TRUE(u.moved);
  EXPECT_TRUE(u.events.empty());
  EXPECT_EQ(tracker_.state().vis_robot, 2);
  EXPECT_EQ(tracker_.state().cur_dir, 0);

  u = tracker_.observe(2);  // reached: UNASSIGNED, the policy gives the arrow
  EXPECT_EQ(u.actions, (std::vector<Action>{direct(3)}));
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{pointed(0, 2, 3)}));
  EXPECT_EQ(tracker_.state().point_to, 3);
  ASSERT_EQ(tracker_.robots().size(), 1u);
  EXPECT_TRUE(tracker_.robots()[0].at_person);

  u = tracker_.observe(3);  // passed robot 0; the last robot goes to the goal
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{released(0, 2, 3), placed(1, 4)}));
  EXPECT_EQ(tracker_.state().cur_dir, 4);  // walked +y
  EXPECT_EQ(tracker_.state().robots_left, 0);

  u = tracker_.observe(4);
  EXPECT_TRUE(u.episode_over);
  EXPECT_TRUE(tracker_.atGoal());
  EXPECT_FALSE(tracker_.episodeActive());
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{released(1, 4)}));
  EXPECT_TRUE(tracker_.robots().empty());

  u = tracker_.observe(3);  // after the episode: ignored, no warning
  EXPECT_TRUE(u.ignored);
  EXPECT_TRUE(u.warning.empty());
  EXPECT_EQ(tracker_.state().cur_node, 4);
}

// Where a robot faces: towards the person's node when placed ahead, against the person's
// heading when placed at the person's node; the arrow's angle towards its target.
TEST_F(GuidanceTrackerTest, RobotsFaceThePersonsApproach) {
  auto ahead = std::make_shared<ScriptedPolicy>(4, [](const State& s) {
    if (s.point_to == kPointUnassigned) return direct(3);
    if (s.cur_node == 0 && s.robots_left == 2 && s.vis_robot == kNoVertex) return place(2);
    return wait();
  });
  TrackerUpdate u = tracker_.start(ahead, 2, 0, 0);
  ASSERT_EQ(u.events.size(), 1u);
  EXPECT_NEAR(u.events[0].yaw, kPi, 1e-12);  // at (9, 1), the person at (1, 1): facing -x
  tracker_.observe(1);
  u = tracker_.observe(2);
  ASSERT_EQ(u.events.size(), 1u);  // pointed: the same stance
  EXPECT_NEAR(u.events[0].yaw, kPi, 1e-12);
  EXPECT_NEAR(arrowAngle(f_.graph, 2, 3), kPi / 2, 1e-12);  // (9, 1) -> (9, 5)
  EXPECT_TRUE(std::isnan(arrowAngle(f_.graph, 2, kNoVertex)));

  auto here = std::make_shared<ScriptedPolicy>(4, [](const State& s) {
    if (s.cur_node == 0 && s.robots_left == 2 && s.point_to == kPointNone) return place(0);
    return wait();
  });
  u = tracker_.start(here, 2, 0, 4);  // heading +y: the robot faces -y, where the person came from
  ASSERT_FALSE(u.events.empty());
  EXPECT_EQ(u.events.back().type, RobotEvent::Type::Placed);
  EXPECT_NEAR(u.events.back().yaw, -kPi / 2, 1e-12);
  EXPECT_NEAR(tracker_.robots().at(0).yaw, -kPi / 2, 1e-12);
}

TEST_F(GuidanceTrackerTest, RobotOutOfSightIsReleased) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State& s) {
    if (s.cur_node == 0 && s.robots_left == 2 && s.vis_robot == kNoVertex) return place(2);
    return wait();
  });
  tracker_.start(policy, 2, 0, 8);
  const TrackerUpdate u = tracker_.observe(5);  // the wall hides node 2 from node 5
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{released(0, 2)}));
  EXPECT_EQ(tracker_.state().vis_robot, kNoVertex);
  EXPECT_EQ(tracker_.state().robots_left, 1);  // a released robot is not given back
}

TEST_F(GuidanceTrackerTest, PlacementAtTheCurrentNodeThenArrow) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State& s) {
    if (s.point_to == kPointUnassigned) return direct(2);
    if (s.cur_node == 1 && s.point_to == kPointNone && s.robots_left == 2) return place(1);
    return wait();
  });
  TrackerUpdate u = tracker_.start(policy, 2, 1, 8);
  EXPECT_EQ(u.actions, (std::vector<Action>{place(1), direct(2)}));
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{placed(0, 1), pointed(0, 1, 2)}));
  u = tracker_.observe(0);  // walked away from the arrow: the robot is passed all the same
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{released(0, 1, 2)}));
}

TEST_F(GuidanceTrackerTest, OddLocations) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State& s) {
    if (s.cur_node == 0 && s.robots_left == 2 && s.vis_robot == kNoVertex) return place(1);
    return wait();
  });
  tracker_.start(policy, 2, 0, 0);
  const State before = tracker_.state();

  TrackerUpdate u = tracker_.observe(0);  // the same node again: no move
  EXPECT_FALSE(u.moved);
  EXPECT_TRUE(u.events.empty());
  EXPECT_TRUE(u.warning.empty());
  EXPECT_EQ(tracker_.state(), before);

  u = tracker_.observe(17);  // not a vertex
  EXPECT_TRUE(u.ignored);
  EXPECT_NE(u.warning.find("not a vertex"), std::string::npos);
  EXPECT_EQ(tracker_.state(), before);
  u = tracker_.observe(-3);
  EXPECT_TRUE(u.ignored);

  // 0 -> 3 is no edge: re-synchronised at 3, direction of the jump, the robot at 1 is hidden
  // from 3 by the wall and released.
  u = tracker_.observe(3);
  EXPECT_TRUE(u.resynchronised);
  EXPECT_TRUE(u.moved);
  EXPECT_NE(u.warning.find("not adjacent"), std::string::npos);
  EXPECT_EQ(tracker_.state().cur_node, 3);
  EXPECT_EQ(tracker_.state().cur_dir, discretizeAngle(std::atan2(4.0, 8.0)));
  EXPECT_EQ(tracker_.state().vis_robot, kNoVertex);
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{released(0, 1)}));
  EXPECT_TRUE(model_.isValid(tracker_.state()));
}

TEST_F(GuidanceTrackerTest, JumpOntoTheTrackedRobotCountsAsReachingIt) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State& s) {
    if (s.point_to == kPointUnassigned) return direct(3);
    if (s.cur_node == 0 && s.robots_left == 2 && s.vis_robot == kNoVertex) return place(2);
    return wait();
  });
  tracker_.start(policy, 2, 0, 0);
  const TrackerUpdate u = tracker_.observe(2);  // skipped node 1
  EXPECT_TRUE(u.resynchronised);
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{pointed(0, 2, 3)}));
  EXPECT_EQ(tracker_.state().point_to, 3);
}

TEST_F(GuidanceTrackerTest, StartFromTheFirstLocation) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State&) { return wait(); });
  TrackerUpdate u = tracker_.start(policy, 1, kNoVertex, 3);
  EXPECT_FALSE(tracker_.hasState());
  EXPECT_TRUE(tracker_.episodeActive());
  u = tracker_.observe(1, 6);
  EXPECT_TRUE(tracker_.hasState());
  EXPECT_EQ(tracker_.state(), model_.startState(1, 6, 1));
  // Without a direction the one given to start() is used.
  tracker_.start(policy, 1, kNoVertex, 3);
  tracker_.observe(2);
  EXPECT_EQ(tracker_.state(), model_.startState(2, 3, 1));
}

TEST_F(GuidanceTrackerTest, StartAtTheGoalEndsAtOnce) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State&) { return place(3); });
  const TrackerUpdate u = tracker_.start(policy, 2, 4, 0);
  EXPECT_TRUE(u.episode_over);
  EXPECT_TRUE(u.actions.empty());
  EXPECT_FALSE(tracker_.episodeActive());
}

TEST_F(GuidanceTrackerTest, NewEpisodeAndStopReleaseTheRobots) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State& s) {
    if (s.vis_robot == kNoVertex && s.robots_left > 0 && s.cur_node == 0) return place(2);
    return wait();
  });
  tracker_.start(policy, 2, 0, 0);
  TrackerUpdate u = tracker_.start(policy, 2, 0, 0);
  // The old robot is released first; ids start again at 0.
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{released(0, 2), placed(0, 2)}));
  u = tracker_.stop();
  EXPECT_TRUE(u.episode_over);
  EXPECT_EQ(u.events, (std::vector<RobotEvent>{released(0, 2)}));
  EXPECT_FALSE(tracker_.episodeActive());
  EXPECT_TRUE(tracker_.observe(1).ignored);
}

TEST_F(GuidanceTrackerTest, BadStartArgumentsThrow) {
  auto policy = std::make_shared<ScriptedPolicy>(4, [](const State&) { return wait(); });
  EXPECT_THROW(tracker_.start(policy, 0, 0, 0), std::invalid_argument);
  EXPECT_THROW(tracker_.start(policy, 3, 0, 0), std::invalid_argument);  // maxRobots is 2
  EXPECT_THROW(tracker_.start(policy, 1, 9, 0), std::invalid_argument);
  EXPECT_THROW(tracker_.start(policy, 1, 0, 16), std::invalid_argument);
  EXPECT_THROW(tracker_.start(nullptr, 1, 0, 0), std::invalid_argument);
  auto bad_goal = std::make_shared<ScriptedPolicy>(10, [](const State&) { return wait(); });
  EXPECT_THROW(tracker_.start(bad_goal, 1, 0, 0), std::invalid_argument);
}

TEST_F(GuidanceTrackerTest, NoEpisodeMeansIgnoredWithWarning) {
  const TrackerUpdate u = tracker_.observe(0);
  EXPECT_TRUE(u.ignored);
  EXPECT_FALSE(u.warning.empty());
}

}  // namespace

// A graph of two parts (a wing the map does not join): guidance works within one. A start in
// the other part is refused with a message saying so; a first location there is ignored, and the
// episode starts at the first location in the goal's part.
TEST(GuidanceTrackerParts, StartAndGoalInDifferentPartsAreRefused) {
  Fixture f;
  const VertexId wing_a = f.graph.addVertex(11, 1);  // 6
  const VertexId wing_b = f.graph.addVertex(11, 5);  // 7
  f.graph.addEdge(wing_a, wing_b);
  const GuidanceModel model(f.graph, f.grid, ModelParams{}, 2);
  GuidanceTracker tracker(model);
  const auto policy = std::make_shared<ScriptedPolicy>(4, [](const State&) { return wait(); });
  try {
    tracker.start(policy, 1, wing_a, 0);
    ADD_FAILURE() << "a start in the other part was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "GuidanceTracker::start: start node 6 and goal node 4 are in different parts of the graph "
                 "(connected components of 2 and 6 vertices, of 2): guidance works within one part");
  }
  EXPECT_EQ(unreachableReason(f.graph, 0, 4), "");
  tracker.start(policy, 1, kNoVertex, 0);
  const TrackerUpdate away = tracker.observe(wing_b, 0);
  EXPECT_TRUE(away.ignored);
  EXPECT_NE(away.warning.find("start node 7 and goal node 4 are in different parts"), std::string::npos) << away.warning;
  EXPECT_FALSE(tracker.hasState());
  const TrackerUpdate here = tracker.observe(0, 0);
  EXPECT_FALSE(here.ignored);
  EXPECT_TRUE(tracker.hasState());
  EXPECT_EQ(tracker.state().cur_node, 0);
}
