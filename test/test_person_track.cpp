// PersonTrack: poses -> the vertices a person reaches (arrival radius in sight, hysteresis, a
// vertex skipped by a gap filled in, lost-track timeout), on the 3 x 3 grid graph (2 m apart).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "guidance_test_graphs.h"
#include "multi_robot_guidance/guidance/person_track.h"

using namespace mrg;

namespace {

class PersonTrackTest : public ::testing::Test {
 protected:
  PersonTrackTest() : grid_(mrg_test::freeGrid()), graph_(mrg_test::gridGraph()) {}
  PersonTrack track(const PersonTrackParams& p = {}) { return PersonTrack(graph_, grid_, {}, p); }

  // Every vertex entered while walking the straight line a -> b at 1 m/s, 10 Hz, with Gaussian
  // noise of `sigma` m on each pose (seeded).
  std::vector<VertexId> walk(PersonTrack& t, Point2 a, Point2 b, double sigma, unsigned seed,
                             double& time) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<VertexId> entered;
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    for (double s = 0; s <= len; s += 0.1, time += 0.1) {
      const Point2 p{a.x + (b.x - a.x) * s / len + noise(rng), a.y + (b.y - a.y) * s / len + noise(rng)};
      for (VertexId v : t.observe(p, time).entered) entered.push_back(v);
    }
    return entered;
  }

  OccupancyGrid grid_;
  Graph graph_;
};

TEST_F(PersonTrackTest, FirstPoseTakesTheNearestVisibleVertex) {
  PersonTrack t = track();
  t.reset();
  EXPECT_EQ(t.observe({2.8, 3.3}, 0.0).entered, std::vector<VertexId>{4});
  EXPECT_EQ(t.node(), 4);
  EXPECT_TRUE(t.observe({3.1, 3.0}, 0.1).entered.empty());
}

TEST_F(PersonTrackTest, ArrivalNeedsTheRadiusAndTheHysteresis) {
  PersonTrackParams p;
  p.hysteresis = 0.5;
  PersonTrack t = track(p);  // radius 1
  t.reset(0);
  EXPECT_TRUE(t.observe({2.0, 1.0}, 0.0).entered.empty());   // half-way: 1 m from both
  EXPECT_TRUE(t.observe({2.2, 1.0}, 0.1).entered.empty());   // 0.8 from 1, 1.2 from 0
  EXPECT_EQ(t.observe({2.25, 1.0}, 0.2).entered, std::vector<VertexId>{1});
  EXPECT_TRUE(t.observe({1.8, 1.0}, 0.3).entered.empty());   // back over half-way: still at 1
  EXPECT_EQ(t.node(), 1);
  // A hysteresis above half the spacing is capped there (1 m of the 2 m): the person reaches 1
  // from x = 2.5 m on, and would never reach it with 5 m.
  p.hysteresis = 5.0;
  PersonTrack wide = track(p);
  wide.reset(0);
  EXPECT_TRUE(wide.observe({2.4, 1.0}, 0.0).entered.empty());
  EXPECT_EQ(wide.observe({2.6, 1.0}, 0.1).entered, std::vector<VertexId>{1});
}

TEST_F(PersonTrackTest, StandingBetweenTwoVerticesDoesNotFlicker) {
  const std::vector<Point2> poses{{4.05, 1.0}, {3.95, 1.0}, {4.1, 1.0}, {3.9, 1.0}, {4.05, 1.0}};
  PersonTrack with = track();
  with.reset(1);
  PersonTrackParams no_hysteresis;
  no_hysteresis.hysteresis = 0.0;
  PersonTrack without = track(no_hysteresis);
  without.reset(1);
  int changes_with = 0, changes_without = 0;
  double time = 0;
  for (const Point2& p : poses) {
    changes_with += static_cast<int>(with.observe(p, time).entered.size());
    changes_without += static_cast<int>(without.observe(p, time).entered.size());
    time += 0.1;
  }
  EXPECT_EQ(changes_with, 0);
  EXPECT_EQ(changes_without, 5);  // 2, 1, 2, 1, 2: what hysteresis is for
}

TEST_F(PersonTrackTest, NoisyStraightWalksGiveTheTrueSequence) {
  // Straight on through 2 along the bottom row and up the right column, at 0.25 m noise, for
  // 20 seeds (default radius 1 m, hysteresis 1 m); the
  // nearest vertex of each pose (locateVertex, the controller's old rule) changes more often.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    PersonTrack t = track();
    t.reset(0);
    double time = 0;
    std::vector<VertexId> entered = walk(t, {1, 1}, {5, 1}, 0.25, seed, time);
    const std::vector<VertexId> up = walk(t, {5, 1}, {5, 5}, 0.25, seed + 100, time);
    entered.insert(entered.end(), up.begin(), up.end());
    EXPECT_EQ(entered, (std::vector<VertexId>{1, 2, 5, 8})) << "seed " << seed;
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.25);
  int nearest_changes = 0;
  VertexId last = 0;
  for (double x = 1; x <= 5; x += 0.1) {
    const VertexId v = locateVertex(graph_, grid_, {x + noise(rng), 1 + noise(rng)});
    nearest_changes += v != last;
    last = v;
  }
  EXPECT_GT(nearest_changes, 2);
}

TEST_F(PersonTrackTest, AVertexOutOfSightIsNotReached) {
  // A wall at x in [4.0, 4.2) m; the pose (3.95, 3) is 0.75 m from vertex 1 behind it.
  OccupancyGrid walled = grid_;
  for (int y = 0; y < walled.height; ++y) {
    for (int x = 40; x < 42; ++x) walled.data[static_cast<size_t>(walled.index(x, y))] = kCellOccupied;
  }
  Graph g;
  g.addVertex(1, 3);    // 0
  g.addVertex(4.7, 3);  // 1, behind the wall
  g.addEdge(0, 1);
  PersonTrack behind(g, walled, {}, {});
  behind.reset(0);
  EXPECT_TRUE(behind.observe({3.95, 3.0}, 0.0).entered.empty());  // 0.75 m from 1, wall between
  PersonTrack open(g, grid_, {}, {});
  open.reset(0);
  EXPECT_EQ(open.observe({3.95, 3.0}, 0.0).entered, std::vector<VertexId>{1});
}

TEST_F(PersonTrackTest, AVertexSkippedByAGapIsFilledIn) {
  PersonTrack t = track();
  t.reset(0);
  t.observe({1.2, 1.0}, 0.0);
  // Two seconds without poses; the next is at 2: 1 lies on the line between the two poses.
  EXPECT_EQ(t.observe({4.9, 1.1}, 2.0).entered, (std::vector<VertexId>{1, 2}));
  // A jump with no common neighbour near the line: only the vertex reached (the guidance
  // tracker re-synchronises there).
  EXPECT_EQ(t.observe({1.0, 5.1}, 4.0).entered, std::vector<VertexId>{6});
}

TEST_F(PersonTrackTest, AVertexSkippedByAGapIsFilledInAfterLaterPoses) {
  // 0 (1, 5) - 1 (6, 5) - 2 (11, 5) on a free 15 m map: the gap hides 1's arrival zone, and
  // several poses follow before 2 is reached.
  const OccupancyGrid grid = mrg_test::freeGrid(150);
  Graph g;
  for (int i = 0; i < 3; ++i) g.addVertex(1 + 5 * i, 5);
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  PersonTrack t(g, grid, {}, {});
  t.reset(0);
  EXPECT_TRUE(t.observe({3.0, 5.0}, 0.0).entered.empty());
  double time = 3.0;
  for (double x = 7.5; x < 9.9; x += 0.5, time += 0.1) {
    EXPECT_TRUE(t.observe({x, 5.1}, time).entered.empty()) << x;
  }
  EXPECT_EQ(t.observe({10.1, 5.0}, time).entered, (std::vector<VertexId>{1, 2}));
}

TEST_F(PersonTrackTest, TrackIsLostAfterTheTimeoutAndResumesWithTheNextPose) {
  PersonTrackParams p;
  p.lost_timeout = 2.0;
  PersonTrack t = track(p);
  t.reset(0);
  EXPECT_FALSE(t.checkLost(100.0));  // no pose yet: nothing to lose
  t.observe({1.0, 1.0}, 10.0);
  EXPECT_FALSE(t.checkLost(11.9));
  EXPECT_TRUE(t.checkLost(12.0));
  EXPECT_TRUE(t.lost());
  EXPECT_FALSE(t.checkLost(13.0));  // reported once
  const PoseUpdate back = t.observe({1.1, 1.0}, 14.5);
  EXPECT_TRUE(back.resumed);
  EXPECT_DOUBLE_EQ(back.gap, 4.5);
  EXPECT_FALSE(t.lost());
  EXPECT_FALSE(t.observe({1.2, 1.0}, 14.6).resumed);

  p.lost_timeout = 0.0;  // never lost
  PersonTrack never = track(p);
  never.reset(0);
  never.observe({1.0, 1.0}, 0.0);
  EXPECT_FALSE(never.checkLost(1e6));
}

TEST_F(PersonTrackTest, ResetForgetsThePoses) {
  PersonTrack t = track();
  t.reset(0);
  t.observe({1.0, 1.0}, 0.0);
  ASSERT_TRUE(t.checkLost(5.0));
  t.reset(4);
  EXPECT_FALSE(t.lost());
  EXPECT_FALSE(t.hasPose());
  EXPECT_EQ(t.node(), 4);
  t.reset(99);  // not a vertex: the first pose decides
  EXPECT_EQ(t.node(), kNoVertex);
}

TEST(PersonTrackParams, FieldsAreBounded) {
  PersonTrackParams p;
  const auto fields = p.fields();
  ASSERT_EQ(fields.size(), 3u);
  EXPECT_THROW(fields[0].set("0"), ParameterError);   // arrival_radius > 0
  EXPECT_THROW(fields[1].set("-1"), ParameterError);  // hysteresis >= 0
  fields[2].set("0");
  EXPECT_EQ(p.lost_timeout, 0.0);
}

}  // namespace
