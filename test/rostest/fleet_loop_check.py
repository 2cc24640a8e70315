#!/usr/bin/python3
"""rostest node: the fleet loop (fleet_simulator with its person, fleet_controller).
  - test_a_episodes: each of ~instances ([start, goal] pairs; start -1: where a robot stands
    then, as the batch evaluator's instances start at a robot) runs to its end: the person's
    EpisodeResult says the goal was reached, or the controller's state says capped (300 s);
    every ASSIGN the controller published sent a robot that arrives no later than the person
    could (robot_time <= person_time), or to the person's own node (catching up with them);
    after every LEAD(robot, n) the person's next node is n (they walked with the robot); no goal
    was aborted, preempted or late (state.replans 0: every robot sent arrived in time).
  - test_b_abort: a move_base goal of an episode is aborted (robot_i/abort_goal; the first
    still active when the call arrives); the controller replans (its state counts a replan naming the robot) and the episode ends.
  - test_c_killed_robot: a robot stops reporting (robot_i/set_alive false: no tf); the
    controller takes it out of the fleet (state.removed) and the next episode still ends.
Parameters: ~instances, ~faults (true: run b and c), ~expect_leads (false: true asserts that
some LEAD was followed, for the single_robot planner, which always leads).
Waits on states (latched topics, counters), never on the order of messages of two topics.
"""
import threading
import time
import unittest

import rospy
import rostest
from std_srvs.srv import SetBool, Trigger

from multi_robot_guidance.msg import EpisodeResult, FleetDecision, FleetGuidanceState, FleetRobotStatus
from multi_robot_guidance.srv import StartSimulatedEpisode


class FleetLoop(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("fleet_loop_check")
        cls.lock = threading.Lock()
        cls.decisions = []
        cls.results = {}
        cls.state = None
        rospy.Subscriber("/fleet_controller/decisions", FleetDecision, cls.on_decision, queue_size=200)
        rospy.Subscriber("/fleet_controller/state", FleetGuidanceState, cls.on_state, queue_size=10)
        rospy.Subscriber("/fleet_simulator/episode_result", EpisodeResult, cls.on_result, queue_size=10)
        cls.status = {}
        for i in range(rospy.get_param("~robots", 3)):
            rospy.Subscriber("/robot_%d/status" % i, FleetRobotStatus, cls.on_status, queue_size=10)
        rospy.wait_for_service("/fleet_simulator/start_episode", timeout=60.0)
        rospy.wait_for_service("/fleet_controller/start_episode", timeout=60.0)
        cls.start = rospy.ServiceProxy("/fleet_simulator/start_episode", StartSimulatedEpisode)

    @classmethod
    def on_decision(cls, msg):
        with cls.lock:
            cls.decisions.append(msg)

    @classmethod
    def on_status(cls, msg):
        with cls.lock:
            cls.status[msg.robot] = msg

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.state = msg

    @classmethod
    def on_result(cls, msg):
        with cls.lock:
            cls.results[msg.episode] = msg

    def wait_for(self, what, predicate, timeout=40.0):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                value = predicate()
            if value:
                return value
            time.sleep(0.05)
        self.fail("timed out waiting for " + what)

    def standing_robot_node(self, goal):
        """The node where some robot stands now (not the goal), waiting for one."""
        return self.wait_for("a robot standing at a node", lambda: next(
            (st.node for st in self.status.values() if st.node >= 0 and st.node != goal), None))

    def run_episode(self, start, goal, during=None):
        if start < 0:
            start = self.standing_robot_node(goal)
        res = self.start(start_node=start, start_dir=0, goal=goal, robots=0)
        self.assertTrue(res.success, res.message)
        ep = res.episode
        if during:
            during(ep)
        # The end: the person's result, or the controller's state of this episode no longer active.
        self.wait_for("the end of episode %d" % ep, lambda: ep in self.results or (
            self.state is not None and self.state.episode == ep and not self.state.active
            and (self.state.at_goal or self.state.capped)))
        state = self.wait_for("the final state of episode %d" % ep, lambda: self.state if (
            self.state is not None and self.state.episode == ep and not self.state.active) else None)
        self.assertTrue(state.at_goal or state.capped, "episode %d ended neither at the goal nor capped" % ep)
        if state.at_goal:
            self.assertEqual(state.person_node, goal)
        return ep, state

    def check_assigns(self, ep):
        with self.lock:
            assigns = [d for d in self.decisions if d.episode == ep and d.action == "ASSIGN"]
        for d in assigns:
            self.assertTrue(d.node == d.person_node or d.robot_time <= d.person_time + 1e-6,
                            "robot_%d sent to %d: %.1f s away, the person %.1f s" %
                            (d.robot, d.node, d.robot_time, d.person_time))
        return assigns

    def check_leads(self, ep, final_node):
        """Every LEAD(robot, n) at node p is followed by the person's next node being n (the
        node of the next decision at another node, or for the episode's last step the node it
        ended at, final_node)."""
        with self.lock:
            ds = [d for d in self.decisions if d.episode == ep]
        leads = 0
        for k, d in enumerate(ds):
            if d.action != "LEAD":
                continue
            after = next((e.person_node for e in ds[k + 1:] if e.person_node != d.person_node), None)
            if after is None:
                if final_node == d.person_node:
                    continue  # the episode ended (capped) before this step
                after = final_node
            leads += 1
            self.assertEqual(after, d.node, "led by robot_%d from %d to %d, the person went to %d" %
                             (d.robot, d.person_node, d.node, after))
        return leads

    def test_a_episodes(self):
        leads = 0
        for start, goal in rospy.get_param("~instances"):
            ep, state = self.run_episode(start, goal)
            self.check_assigns(ep)
            leads += self.check_leads(ep, state.person_node)
            with self.lock:
                n = len([d for d in self.decisions if d.episode == ep])
            self.assertGreater(n, 0, "no decision published in episode %d" % ep)
            # No fault here: every goal sent was reached in time (none aborted, preempted or late).
            self.assertEqual(state.replans, 0, "episode %d replanned: %s" % (ep, state.last_replan))
        if rospy.get_param("~expect_leads", False):
            self.assertGreater(leads, 0, "no LEAD followed by a step in these instances: the test shows nothing")

    def test_b_abort(self):
        if not rospy.get_param("~faults", True):
            self.skipTest("~faults is false")
        aborted = []

        def abort_a_goal(ep):
            # A goal may be reached before the call arrives (simulated time runs 20 times faster
            # than the wall clock, and slower still for a loaded test process): the episode's
            # goals are tried in turn until one is still active.
            tried = 0

            def next_goal_or_end():
                goals = [d for d in self.decisions if d.episode == ep and d.action in ("ASSIGN", "LEAD")]
                if len(goals) > tried:
                    return goals[tried]
                ended = ep in self.results or (self.state is not None and self.state.episode == ep
                                               and not self.state.active)
                return "end" if ended else None

            while not aborted:
                d = self.wait_for("goal %d of episode %d or its end" % (tried + 1, ep), next_goal_or_end)
                if d == "end":
                    return
                tried += 1
                res = rospy.ServiceProxy("/robot_%d/abort_goal" % d.robot, Trigger)()
                if res.success:
                    aborted.append(d.robot)
                    self.wait_for("a replan", lambda: self.state is not None and self.state.episode == ep
                                  and self.state.replans >= 1)
        ep, state = self.run_episode(0, 48, during=abort_a_goal)
        self.assertTrue(aborted, "no goal was active to abort")
        self.assertGreaterEqual(state.replans, 1)
        self.assertIn("robot_%d" % aborted[0], state.last_replan)
        with self.lock:
            self.assertTrue(any(d.episode == ep and d.reason.startswith("replan") for d in self.decisions))

    def test_c_killed_robot(self):
        if not rospy.get_param("~faults", True):
            self.skipTest("~faults is false")
        res = rospy.ServiceProxy("/robot_2/set_alive", SetBool)(data=False)
        self.assertTrue(res.success)
        self.wait_for("robot_2 removed", lambda: self.state is not None and 2 in self.state.removed)
        ep, state = self.run_episode(42, 6)
        self.assertNotIn(2, state.robots)
        for d in self.check_assigns(ep):
            self.assertNotEqual(d.robot, 2)


if __name__ == "__main__":
    rostest.rosrun("multi_robot_guidance", "fleet_loop", FleetLoop)
