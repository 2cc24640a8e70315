#!/usr/bin/python3
"""rostest node: the guidance controller driven by a person tracker's noisy poses.

For each walk of ~walks (graph node ids along edges, passing vertices straight on) it starts an
episode from the walk's first node to its last and publishes poses on person_pose as a tracker
would: ~rate Hz, the person at ~speed m/s along the edges, seeded Gaussian noise of ~noise m on
x and y, short dropouts (each pose starts one with ~dropout_probability, up to ~dropout_max s)
and one long dropout per walk (`dropout` s from `dropout_at` m along it, longer than the
controller's ~lost_timeout). It checks that
  - the node sequence the controller reports (GuidanceState cur_node) is the walk's, with no
    node skipped, repeated or added, and the goal reached;
  - during the long dropout the controller says the track is lost (track_lost), and resumes;
  - every RobotPlacement carries its node's pose (a yaw-only unit quaternion) and the arrow's
    angle (towards point_to for POINTED, NaN otherwise);
  - a subscriber that arrives late (during the long dropout) gets the current assignments
    (robot_assignments, latched): the robots placed and not released, as the events say.
Time is simulated: this node publishes /clock (use_sim_time), advancing it by one pose period
per pose and at most ~time_factor times faster than the wall clock, so a loaded machine only
makes the test slower. Parameters: ~graph_file, ~walks, ~noise, ~rate, ~speed,
~dropout_probability, ~dropout_max, ~time_factor, ~seed, ~robots (3).
"""
import math
import random
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from rosgraph_msgs.msg import Clock

from multi_robot_guidance.human_model import load_graph_yaml
from multi_robot_guidance.msg import GuidanceState, RobotAssignments, RobotPlacement
from multi_robot_guidance.srv import StartEpisode

WALL_TIMEOUT = 30.0  # s of wall time to wait for one answer


class SimClock:
    """The simulated time, published on /clock every 20 ms of wall time and on each advance."""

    def __init__(self, start=1.0):
        self.now = start
        self.lock = threading.Lock()
        self.pub = rospy.Publisher("/clock", Clock, queue_size=10)
        threading.Thread(target=self._run, daemon=True).start()

    def _publish(self):
        self.pub.publish(Clock(clock=rospy.Time.from_sec(self.now)))

    def _run(self):
        while not rospy.is_shutdown():
            with self.lock:
                self._publish()
            time.sleep(0.02)

    def advance(self, dt):
        with self.lock:
            self.now += dt
            self._publish()


def wait_for(condition, what):
    deadline = time.time() + WALL_TIMEOUT
    while time.time() < deadline and not rospy.is_shutdown():
        if condition():
            return True
        time.sleep(0.01)
    raise AssertionError("timed out waiting for %s" % what)


def yaw_of(q):
    return 2.0 * math.atan2(q.z, q.w)


def angle_diff(a, b):
    return abs(math.remainder(a - b, 2.0 * math.pi))


class NoisyTracker(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.graph = load_graph_yaml(rospy.get_param("~graph_file"))
        cls.clock = SimClock()
        cls.states, cls.placements = [], []
        rospy.Subscriber("guidance_controller/guidance_state", GuidanceState, cls.states.append,
                         queue_size=1000)
        rospy.Subscriber("robot_placements", RobotPlacement, cls.placements.append, queue_size=1000)
        cls.pose_pub = rospy.Publisher("person_pose", PoseStamped, queue_size=100)
        rospy.wait_for_service("guidance_controller/start_episode", timeout=60.0)
        cls.start = rospy.ServiceProxy("guidance_controller/start_episode", StartEpisode)
        wait_for(lambda: cls.pose_pub.get_num_connections() > 0, "the controller's person_pose subscription")

    def publish_pose(self, x, y, heading):
        msg = PoseStamped()
        msg.header.stamp = rospy.Time.from_sec(self.clock.now)
        msg.header.frame_id = "map"
        msg.pose.position.x, msg.pose.position.y = x, y
        msg.pose.orientation.z, msg.pose.orientation.w = math.sin(heading / 2), math.cos(heading / 2)
        self.pose_pub.publish(msg)

    def episode_states(self, episode):
        return [s for s in list(self.states) if s.episode == episode]

    def replayed_assignments(self, episode):
        """The robots placed and not released, from the episode's RobotPlacement events."""
        robots = {}
        for p in list(self.placements):
            if p.episode != episode:
                continue
            if p.event == RobotPlacement.RELEASED:
                robots.pop(p.robot_id, None)
            else:
                robots[p.robot_id] = (p.node, p.point_to)
        return robots

    def check_late_subscriber(self, episode):
        got = []
        sub = rospy.Subscriber("robot_assignments", RobotAssignments, got.append, queue_size=10)
        try:
            wait_for(lambda: any(m.episode == episode for m in got), "the latched robot_assignments")
        finally:
            sub.unregister()
        last = [m for m in got if m.episode == episode][-1]
        expected = self.replayed_assignments(episode)
        self.assertEqual({p.robot_id: (p.node, p.point_to) for p in last.placements}, expected)
        for p in last.placements:
            self.check_placement(p)
        return len(expected)

    def check_placement(self, p):
        x, y = self.graph.positions[p.node]
        self.assertAlmostEqual(p.pose.position.x, x, places=6)
        self.assertAlmostEqual(p.pose.position.y, y, places=6)
        q = p.pose.orientation
        self.assertAlmostEqual(q.x, 0.0)
        self.assertAlmostEqual(q.y, 0.0)
        self.assertAlmostEqual(q.z * q.z + q.w * q.w, 1.0, places=9)
        if p.point_to >= 0:
            self.assertLess(angle_diff(p.arrow_angle, self.graph.node_angle(p.node, p.point_to)), 1e-9)
        else:
            self.assertTrue(math.isnan(p.arrow_angle), p)

    def walk(self, index, spec, rng):
        nodes = list(spec["nodes"])
        for a, b in zip(nodes, nodes[1:]):
            self.assertIn(b, self.graph.adjacent(a), "walk %d: %d-%d is not an edge" % (index, a, b))
        rate = float(rospy.get_param("~rate", 10.0))
        speed = float(rospy.get_param("~speed", 1.0))
        sigma = float(rospy.get_param("~noise", 0.3))
        p_drop = float(rospy.get_param("~dropout_probability", 0.02))
        drop_max = float(rospy.get_param("~dropout_max", 1.0))
        factor = float(rospy.get_param("~time_factor", 4.0))
        period = 1.0 / rate
        heading0 = self.graph.node_angle(nodes[0], nodes[1])
        started = self.start(goal=nodes[-1], robots=int(rospy.get_param("~robots", 3)),
                             start_node=nodes[0], start_dir=int(round(heading0 / (math.pi / 8))) % 16)
        self.assertTrue(started.success, started.message)
        episode = started.episode
        wait_for(lambda: self.episode_states(episode), "the state of episode %d" % episode)

        # The walk as (x, y, heading) every `period` at `speed`, then 1 s standing at the goal.
        points = []
        for a, b in zip(nodes, nodes[1:]):
            (ax, ay), (bx, by) = self.graph.positions[a], self.graph.positions[b]
            length = math.hypot(bx - ax, by - ay)
            steps = int(length / (speed * period))
            heading = math.atan2(by - ay, bx - ax)
            points += [(ax + (bx - ax) * k / steps, ay + (by - ay) * k / steps, heading) for k in range(steps)]
        points += [(self.graph.positions[nodes[-1]] + (points[-1][2],))] * int(rate)
        long_from = int(spec["dropout_at"] / (speed * period))
        long_to = long_from + int(spec["dropout"] / period)
        dropout_until = -1
        late_checked = None
        for k, (x, y, heading) in enumerate(points):
            self.clock.advance(period)
            time.sleep(period / factor)
            if long_from <= k < long_to:
                if k == long_to - 1:  # the end of the long dropout: paused, and a late subscriber
                    wait_for(lambda: any(s.track_lost for s in self.episode_states(episode)),
                             "track_lost during the %.1f s dropout" % spec["dropout"])
                    late_checked = self.check_late_subscriber(episode)
                continue
            if k <= dropout_until:
                continue
            if rng.random() < p_drop:
                dropout_until = k + int(rng.uniform(period, drop_max) / period)
                continue
            self.publish_pose(x + rng.gauss(0.0, sigma), y + rng.gauss(0.0, sigma), heading)
        # The walks are chosen so that the heuristic has a robot out then (the check is not empty).
        self.assertGreater(late_checked or 0, 0, "no robot placed during the long dropout")
        rospy.loginfo("noisy_tracker_check: walk %d: %d poses, %d robots placed during the long dropout",
                      index, len(points), late_checked)
        wait_for(lambda: any(s.at_goal for s in self.episode_states(episode)),
                 "episode %d to reach the goal %d" % (episode, nodes[-1]))

        states = self.episode_states(episode)
        reported = [states[0].cur_node]
        for s in states[1:]:
            if s.cur_node != reported[-1]:
                reported.append(s.cur_node)
        self.assertEqual(reported, nodes, "walk %d: the controller reported %s" % (index, reported))
        lost = [i for i, s in enumerate(states) if s.track_lost]
        self.assertTrue(lost)
        self.assertFalse(states[-1].track_lost, "not resumed after the dropout")
        for p in list(self.placements):
            if p.episode == episode:
                self.check_placement(p)

    def test_walks(self):
        rng = random.Random("noisy_tracker:%s" % rospy.get_param("~seed", 0))
        walks = rospy.get_param("~walks")
        self.assertTrue(walks)
        for i, spec in enumerate(walks):
            self.walk(i, spec, rng)


if __name__ == "__main__":
    rospy.init_node("noisy_tracker_check")
    rostest.rosrun("multi_robot_guidance", "noisy_tracker_check", NoisyTracker)
