#!/usr/bin/python3
"""rostest node: damaged policy files and requests the controller must refuse.
  - test_a_corrupted_policy_file / test_b_deleted_policy_file: a precomputed goal's file gets a
    flipped payload byte (or is deleted) after the solver named it; an episode to that goal still
    starts: the controller cannot load the file, asks the solver (get_policy), which checks the
    file, solves the goal again and names an intact file; get_policy never answers "precomputed"
    for a damaged file. (Before: every such episode failed, for ever.)
  - test_c_start_at_the_goal_is_refused: start_episode with start_node = goal is refused, naming
    the rule (evaluate refuses such instances too).
  - test_d_pose_outside_the_map_is_refused: a person_pose at (1e12, 1e12) changes nothing and is
    named in a warning (before: mapped to the nearest vertex); a pose on the map afterwards is
    taken.
Parameters: ~graph_file, ~map_file, ~corrupted_goal, ~deleted_goal, ~goal.
"""
import os
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from rosgraph_msgs.msg import Log

from multi_robot_guidance.guidance_recorder import GuidanceRecorder, load_model
from multi_robot_guidance.srv import GetPolicy, StartEpisode

LOGS = []


def on_log(msg):
    with RECORDER.cv:
        LOGS.append(msg)
        RECORDER.cv.notify_all()


def policy_file(goal):
    return rospy.get_param("/policy_solver/policy_files/goal_%d" % goal)


class PolicyFiles(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ready = RECORDER.wait_for(lambda: rospy.has_param("/policy_solver/ready"), 60.0)
        assert ready, "policy_solver did not get ready"
        rospy.wait_for_service("guidance_controller/start_episode", timeout=60.0)
        cls.start = rospy.ServiceProxy("guidance_controller/start_episode", StartEpisode)
        cls.get_policy = rospy.ServiceProxy("policy_solver/get_policy", GetPolicy)
        cls.model = load_model(rospy.get_param("~graph_file"), rospy.get_param("~map_file"))

    def start_towards(self, goal):
        start = 0 if goal != 0 else 1
        return self.start(goal=goal, robots=2, start_node=start, start_dir=0)

    def logged(self, words, timeout=10.0):
        return RECORDER.wait_for(lambda: [m for m in LOGS if m.level >= Log.WARN and
                                          all(w in m.msg for w in words)], timeout)

    def check_solved_again(self, goal, damage):
        path = policy_file(goal)
        self.assertTrue(os.path.isfile(path), path)
        damage(path)
        started = self.start_towards(goal)
        self.assertTrue(started.success, started.message)
        self.assertTrue(self.logged(["goal %d" % goal, "cannot be used"]),
                        "no warning about the damaged file of goal %d" % goal)
        # the solver's file is intact again, and get_policy names it as precomputed now
        answer = self.get_policy(goal=goal)
        self.assertTrue(answer.success, answer.message)
        self.assertEqual(answer.message, "precomputed")
        self.assertTrue(os.path.isfile(answer.policy_file))

    def test_a_corrupted_policy_file(self):
        def flip_a_payload_byte(path):
            with open(path, "r+b") as f:
                f.seek(os.path.getsize(path) - 3)
                byte = f.read(1)
                f.seek(-1, os.SEEK_CUR)
                f.write(bytes([byte[0] ^ 0x5A]))
        goal = int(rospy.get_param("~corrupted_goal"))
        self.check_solved_again(goal, flip_a_payload_byte)

    def test_b_deleted_policy_file(self):
        goal = int(rospy.get_param("~deleted_goal"))
        self.check_solved_again(goal, os.remove)
        # a damaged file is never answered as "precomputed": delete it again and ask directly
        os.remove(policy_file(goal))
        answer = self.get_policy(goal=goal)
        self.assertTrue(answer.success, answer.message)
        self.assertNotEqual(answer.message, "precomputed")
        self.assertTrue(os.path.isfile(answer.policy_file))

    def test_c_start_at_the_goal_is_refused(self):
        goal = int(rospy.get_param("~goal"))
        refused = self.start(goal=goal, robots=1, start_node=goal, start_dir=0)
        self.assertFalse(refused.success, "an episode that starts at its goal was accepted")
        self.assertIn("start_node %d is the goal" % goal, refused.message)
        # start_node -1 (from the next location) is not refused
        self.assertTrue(self.start(goal=goal, robots=1, start_node=-1, start_dir=0).success)

    def test_d_pose_outside_the_map_is_refused(self):
        goal = int(rospy.get_param("~goal"))
        start = 0
        started = self.start(goal=goal, robots=1, start_node=start, start_dir=0)
        self.assertTrue(started.success, started.message)
        neighbour = self.model.graph.adjacent(start)[0]

        def pose_at(x, y):
            msg = PoseStamped()
            msg.header.frame_id = "map"
            msg.pose.position.x, msg.pose.position.y = x, y
            msg.pose.orientation.w = 1.0
            return msg

        def state_count():
            with RECORDER.cv:
                return len(RECORDER.states)
        before = state_count()
        for _ in range(100):  # until the controller's subscription is connected and warns
            POSE_PUB.publish(pose_at(1e12, 1e12))
            if self.logged(["person_pose", "outside the map"], 0.1):
                break
        self.assertTrue(self.logged(["person_pose", "outside the map"], 1.0),
                        "no warning about the pose outside the map")
        x, y = self.model.graph.positions[neighbour]
        POSE_PUB.publish(pose_at(x, y))
        moved = RECORDER.wait_for(lambda: next((s for s in RECORDER.states[before:]
                                                if s.episode == started.episode and
                                                s.locations_processed > 0), None), 10.0)
        self.assertIsNotNone(moved, "the controller took no pose after the one outside the map")
        self.assertEqual(moved.cur_node, neighbour,
                         "the pose outside the map was taken as a location")
        self.assertEqual(moved.locations_processed, 1)


if __name__ == "__main__":
    rospy.init_node("guidance_policy_files_check")
    RECORDER = GuidanceRecorder()
    rospy.Subscriber("/rosout", Log, on_log, queue_size=1000)
    POSE_PUB = rospy.Publisher("person_pose", PoseStamped, queue_size=10)
    rostest.rosrun("multi_robot_guidance", "guidance_policy_files_check", PolicyFiles)
