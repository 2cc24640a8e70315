#!/usr/bin/python3
"""rostest node: the fleet's ROS loop and the batch evaluator agree. The first ~num_episodes
instances of evaluate_fleet's ~seed are run through the ROS nodes (fleet_simulator's
~start_instance puts the fleet and the person at instance i: the same start, heading, goal,
assigned robot, task seed and person seed) and through `evaluate_fleet` (the C++ core's
runFleetEpisode, event-driven) with ~planner and ~utility_weight; each ROS instance must be the
batch's (same start and goal), and the mean normalised times (the controller's final
state.time over the shortest time), the mean rewards (-(time + w x the utility lost), w the
controller's /fleet_controller/utility_weight, the utility lost fleet_simulator's
EpisodeResult.utility_loss: evaluate_fleet's reward) and the mean utility lost must each agree
within 3 combined standard errors (the log prints both means, their standard errors and the
difference in combined s.e.). The ROS loop drives continuously in simulated time, so the two
agree in distribution, not necessarily episode by episode; with a deterministic planner
(heuristic, single_robot) the same state gives the same decision and the person the same
draws, so at least ~min_same episodes must take the batch's time within 1 % (this catches a
loop whose timing drifts while its mean stays within the standard errors), and the ROS loop
may lose at most ~max_extra_loss more utility per episode than the batch, on average
(negative: not checked): with the episodes the batch's, this difference is what the released
robots' stays cost, which the standard errors, measuring the spread between instances, miss
(robots that stayed for the person's whole edge lost 8.7 per episode more, 2.36 combined s.e.).
A planner that is not deterministic episode by episode (uct: the two loops seed their searches
differently) takes ~min_same 0 and is checked on the means alone.
Parameters: ~map_file, ~graph_file, ~robots (3), ~planner ("heuristic"), ~rollouts (uct: the
controller's ~rollouts, required), ~utility_weight (the batch's; default the controller's, whose
default is FleetParams' 1), ~num_episodes (100), ~seed (7), ~min_same (0), ~max_extra_loss (-1),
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

from multi_robot_guidance.msg import EpisodeResult, FleetGuidanceState
from multi_robot_guidance.sample_stats import mean_se
from multi_robot_guidance.srv import StartFleetInstance


class FleetAgreement(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("fleet_agreement_check")
        cls.lock = threading.Lock()
        cls.state = None
        cls.results = {}  # episode -> fleet_simulator's EpisodeResult
        rospy.Subscriber("/fleet_controller/state", FleetGuidanceState, cls.on_state, queue_size=10)
        rospy.Subscriber("/fleet_simulator/episode_result", EpisodeResult, cls.on_result, queue_size=10)
        rospy.wait_for_service("/fleet_simulator/start_instance", timeout=60.0)
        rospy.wait_for_service("/fleet_controller/start_episode", timeout=60.0)
        cls.start = rospy.ServiceProxy("/fleet_simulator/start_instance", StartFleetInstance)

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.state = msg

    @classmethod
    def on_result(cls, msg):
        with cls.lock:
            cls.results[msg.episode] = msg

    def final_state(self, episode, timeout):
        """The controller's final state of `episode` and the simulator's result of it."""
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                s, r = self.state, self.results.get(episode)
            if s is not None and s.episode == episode and not s.active and (s.at_goal or s.capped) and r:
                return s, r
            time.sleep(0.002)
        self.fail("episode %d did not end (controller state and simulator result) within %.0f s" % (episode, timeout))

    def batch(self, count, seed, planner, robots, weight):
        evaluate = roslib.packages.find_node("multi_robot_guidance", "evaluate_fleet")
        self.assertTrue(evaluate, "the evaluate_fleet tool is not built")
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([evaluate[0], "--map", rospy.get_param("~map_file"), "--graph",
                            rospy.get_param("~graph_file"), "--planners", planner, "--robot-speeds", "0.5",
                            "--utility-weights", repr(weight), "--num-instances", str(count), "--seed", str(seed),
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
        weight = float(rospy.get_param("/fleet_controller/utility_weight", 1.0))  # the ROS planner's
        batch_weight = float(rospy.get_param("~utility_weight", weight))
        rows = self.batch(count, seed, planner, int(rospy.get_param("~robots", 3)), batch_weight)
        began = time.time()
        ros, ros_reward, ros_loss, same, capped, differ = [], [], [], 0, 0, []
        for i in range(count):
            res = self.start(instance=i, seed=seed)
            self.assertTrue(res.success, res.message)
            row = rows[i]
            self.assertEqual((res.start_node, res.goal), (int(row["start_node"]), int(row["goal_node"])),
                             "instance %d is not the batch evaluator's" % i)
            state, result = self.final_state(res.episode, timeout)
            ros.append(state.time / res.shortest_time)
            ros_loss.append(result.utility_loss)
            ros_reward.append(-(state.time + weight * result.utility_loss))
            capped += state.capped
            if abs(state.time - float(row["time"])) < 0.01 * float(row["time"]):
                same += 1
            else:
                differ.append("%d: %.1f s against %.1f s" % (i, state.time, float(row["time"])))
        wall = time.time() - began
        column = lambda name: [float(rows[i][name]) for i in range(count)]
        compared = [compare("normalised time", ros, column("normalised_time")),
                    compare("reward", ros_reward, column("reward")),
                    compare("utility lost", ros_loss, column("utility_loss"))]
        summary = ("%s%s, utility weight %s, %d instances of seed %d: %s; "
                   "%d episodes within 1 %% of the batch's time, %d capped; %.1f s of wall time"
                   % (planner, " (%d rollouts)" % rospy.get_param("~rollouts") if planner == "uct" else "",
                      "%g" % weight if weight == batch_weight else "ROS %g, batch %g" % (weight, batch_weight),
                      count, seed, "; ".join(line for line, _ in compared), same, capped, wall))
        summary += "; the others (instance: ROS against batch): " + ", ".join(differ)
        print(summary)
        sys.stdout.flush()
        rospy.loginfo("fleet_agreement: %s", summary)
        for _, agree in compared:
            self.assertTrue(agree, summary)
        self.assertGreaterEqual(same, int(rospy.get_param("~min_same", 0)), summary)
        max_extra = float(rospy.get_param("~max_extra_loss", -1.0))
        if max_extra >= 0.0:
            extra = (sum(ros_loss) - sum(column("utility_loss"))) / count
            self.assertLessEqual(extra, max_extra, "the ROS loop lost %.2f more utility per episode than the batch, "
                                 "more than ~max_extra_loss %g: %s" % (extra, max_extra, summary))


def compare(name, ros, batch):
    """("name ROS m +- se, batch m +- se, difference d = k combined s.e.", whether k <= 3)."""
    (m_ros, se_ros), (m_batch, se_batch) = mean_se(ros), mean_se(batch)
    combined = math.sqrt(se_ros ** 2 + se_batch ** 2)
    k = abs(m_ros - m_batch) / max(combined, 1e-12)
    return ("%s ROS %.4f +- %.4f, batch %.4f +- %.4f, difference %.4f = %.2f combined s.e."
            % (name, m_ros, se_ros, m_batch, se_batch, m_ros - m_batch, k), k <= 3.0)


if __name__ == "__main__":
    rostest.rosrun("multi_robot_guidance", "fleet_agreement", FleetAgreement)
