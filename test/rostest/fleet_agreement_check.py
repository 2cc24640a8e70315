#!/usr/bin/python3
"""rostest node: the fleet's ROS loop and the batch evaluator agree. The first ~num_episodes
instances of evaluate_fleet's ~seed are run through the ROS nodes (fleet_simulator's
~start_instance puts the fleet and the person at instance i: the same start, heading, goal,
assigned robot, task seed and person seed) and through `evaluate_fleet` (the C++ core's
runFleetEpisode, event-driven) with ~planner; each ROS instance must be the batch's (same start
and goal), and the mean normalised times (the controller's final state.time over the shortest
time) must agree within 3 combined standard errors. The ROS loop drives continuously in
simulated time, so the two agree in distribution, not necessarily episode by episode; with a
deterministic planner (heuristic, single_robot) the same state gives the same decision and the
person the same draws, so at least ~min_same episodes must take the batch's time within 1 %
(this catches a loop whose timing drifts while its mean stays within the standard errors).
Parameters: ~map_file, ~graph_file, ~robots (3), ~planner ("heuristic"), ~rollouts (uct: the
controller's ~rollouts, required), ~num_episodes (100), ~seed (7), ~min_same (0),
~episode_timeout (20 s of wall time).
"""
import csv
import math
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import roslib.packages
import rospy
import rostest

from multi_robot_guidance.msg import FleetGuidanceState
from multi_robot_guidance.sample_stats import mean_se
from multi_robot_guidance.srv import StartFleetInstance


class FleetAgreement(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("fleet_agreement_check")
        cls.lock = threading.Lock()
        cls.state = None
        rospy.Subscriber("/fleet_controller/state", FleetGuidanceState, cls.on_state, queue_size=10)
        rospy.wait_for_service("/fleet_simulator/start_instance", timeout=60.0)
        rospy.wait_for_service("/fleet_controller/start_episode", timeout=60.0)
        cls.start = rospy.ServiceProxy("/fleet_simulator/start_instance", StartFleetInstance)

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.state = msg

    def final_state(self, episode, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                s = self.state
            if s is not None and s.episode == episode and not s.active and (s.at_goal or s.capped):
                return s
            time.sleep(0.002)
        self.fail("episode %d did not end within %.0f s" % (episode, timeout))

    def batch(self, count, seed, planner, robots):
        evaluate = roslib.packages.find_node("multi_robot_guidance", "evaluate_fleet")
        self.assertTrue(evaluate, "the evaluate_fleet tool is not built")
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([evaluate[0], "--map", rospy.get_param("~map_file"), "--graph",
                            rospy.get_param("~graph_file"), "--planners", planner, "--robot-speeds", "0.5",
                            "--utility-weights", "1", "--num-instances", str(count), "--seed", str(seed),
                            "--robots", str(robots), "--out-dir", tmp] +
                           (["--rollouts", str(rospy.get_param("~rollouts"))] if planner == "uct" else []),
                           check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(tmp, "instances.csv")) as f:
                return {int(r["instance"]): r for r in csv.DictReader(f)}

    def test_ros_loop_matches_batch_evaluator(self):
        count = int(rospy.get_param("~num_episodes", 100))
        seed = int(rospy.get_param("~seed", 7))
        planner = rospy.get_param("~planner", "heuristic")
        timeout = float(rospy.get_param("~episode_timeout", 20.0))
        rows = self.batch(count, seed, planner, int(rospy.get_param("~robots", 3)))
        began = time.time()
        ros, same, capped, differ = [], 0, 0, []
        for i in range(count):
            res = self.start(instance=i, seed=seed)
            self.assertTrue(res.success, res.message)
            row = rows[i]
            self.assertEqual((res.start_node, res.goal), (int(row["start_node"]), int(row["goal_node"])),
                             "instance %d is not the batch evaluator's" % i)
            state = self.final_state(res.episode, timeout)
            ros.append(state.time / res.shortest_time)
            capped += state.capped
            if abs(state.time - float(row["time"])) < 0.01 * float(row["time"]):
                same += 1
            else:
                differ.append("%d: %.1f s against %.1f s" % (i, state.time, float(row["time"])))
        wall = time.time() - began
        batch = [float(rows[i]["normalised_time"]) for i in range(count)]
        (m_ros, se_ros), (m_batch, se_batch) = mean_se(ros), mean_se(batch)
        combined = math.sqrt(se_ros ** 2 + se_batch ** 2)
        summary = ("%s, %d instances of seed %d: normalised time ROS %.4f +- %.4f, batch %.4f +- %.4f, "
                   "difference %.4f = %.2f combined s.e.; %d episodes within 1 %% of the batch's time, %d "
                   "capped; %.1f s of wall time" % (planner, count, seed, m_ros, se_ros, m_batch, se_batch,
                                                    m_ros - m_batch, abs(m_ros - m_batch) / max(combined, 1e-12),
                                                    same, capped, wall))
        summary += "; the others (instance: ROS against batch): " + ", ".join(differ)
        print(summary)
        sys.stdout.flush()
        rospy.loginfo("fleet_agreement: %s", summary)
        self.assertLessEqual(abs(m_ros - m_batch), 3.0 * combined, summary)
        self.assertGreaterEqual(same, int(rospy.get_param("~min_same", 0)), summary)


if __name__ == "__main__":
    rostest.rosrun("multi_robot_guidance", "fleet_agreement", FleetAgreement)
