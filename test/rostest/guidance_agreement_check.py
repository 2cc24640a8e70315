#!/usr/bin/python3
"""rostest node: the ROS guidance loop and the batch evaluator agree. ~num_episodes seeded
instances (start != goal uniform, start_dir uniform, the goal from ~goals, ~robots robots) are
walked through the ROS nodes (simulated_human's Python model, guidance_controller's policy), and
the same instances are given to `evaluate` (the C++ core: simulateEpisode); the two mean
distances must agree within 3 combined standard errors. The two use different random streams,
so agreement is statistical, not episode by episode.
Parameters: ~graph_file, ~map_file, ~goals, ~robots (2), ~num_episodes (200), ~seed (3),
~policy ("vi"), ~episode_timeout (30 s).
"""
import csv
import math
import os
import random
import subprocess
import tempfile
import unittest

import roslib.packages
import rospy
import rostest

from multi_robot_guidance.guidance_recorder import GuidanceRecorder, load_model
from multi_robot_guidance.sample_stats import mean_se


class Agreement(unittest.TestCase):
    def test_ros_loop_matches_batch_evaluator(self):
        graph_file = rospy.get_param("~graph_file")
        map_file = rospy.get_param("~map_file")
        goals = list(rospy.get_param("~goals"))
        robots = int(rospy.get_param("~robots", 2))
        count = int(rospy.get_param("~num_episodes", 200))
        policy = rospy.get_param("~policy", "vi")
        timeout = float(rospy.get_param("~episode_timeout", 30.0))
        graph = load_model(graph_file, map_file).graph
        rng = random.Random(int(rospy.get_param("~seed", 3)))
        instances = []
        for i in range(count):
            goal = goals[i % len(goals)]
            start = rng.randrange(graph.num_vertices() - 1)
            start += start >= goal
            instances.append((i, start, rng.randrange(16), goal))

        ros_distances = []
        for i, start, direction, goal in instances:
            result, response = RECORDER.run_episode(start, direction, goal, robots, timeout)
            self.assertTrue(response.success, response.message)
            self.assertIsNotNone(result, "instance %d: no result within %.0f s" % (i, timeout))
            ros_distances.append(result.distance)

        evaluate = roslib.packages.find_node("multi_robot_guidance", "evaluate")
        self.assertTrue(evaluate, "the evaluate tool is not built")
        with tempfile.TemporaryDirectory() as tmp:
            instances_csv = os.path.join(tmp, "instances.csv")
            with open(instances_csv, "w") as f:
                f.write("id,start_node,start_dir,goal_node\n")
                for row in instances:
                    f.write("%d,%d,%d,%d\n" % row)
            out_dir = os.path.join(tmp, "out")
            subprocess.run([evaluate[0], "--map", map_file, "--graph", graph_file, "--instances",
                            instances_csv, "--robots", str(robots), "--policies", policy,
                            "--seed", "11", "--out-dir", out_dir, "--no-plot", "--threads", "2"],
                           check=True, stdout=subprocess.DEVNULL)
            with open(os.path.join(out_dir, "instances.csv"), newline="") as f:
                batch = {int(r["id"]): float(r["%s_distance_k%d" % (policy, robots)])
                         for r in csv.DictReader(f)}
        batch_distances = [batch[i] for i, _, _, _ in instances]
        ros_mean, ros_se = mean_se(ros_distances)
        batch_mean, batch_se = mean_se(batch_distances)
        z = abs(ros_mean - batch_mean) / math.sqrt(ros_se ** 2 + batch_se ** 2)
        rospy.loginfo("guidance_agreement_check: %d episodes, %s, %d robots: ROS %.3f +- %.3f m, "
                      "evaluate %.3f +- %.3f m, z = %.2f", count, policy, robots, ros_mean, ros_se,
                      batch_mean, batch_se, z)
        self.assertLessEqual(z, 3.0, "ROS %.3f +- %.3f vs evaluate %.3f +- %.3f"
                             % (ros_mean, ros_se, batch_mean, batch_se))


if __name__ == "__main__":
    rospy.init_node("guidance_agreement_check")
    RECORDER = GuidanceRecorder()
    rostest.rosrun("multi_robot_guidance", "guidance_agreement_check", Agreement)
