#!/usr/bin/python3
"""rostest node: faults in the guidance loop.
  - test_a_unknown_node: a PersonLocation for a node the graph does not have is logged (an error
    on /rosout naming it) and ignored: the controller answers it without changing its state and
    keeps working (an episode afterwards runs to its end).
  - test_b_goal_without_policy: policy_solver precomputed only ~precomputed_goal; an episode to
    ~on_demand_goal makes the controller ask for it and the solver solve it then (its file
    appears, with ~policy_files/goal_<id>), and the episode runs to its end.
  - test_c_controller_restart: the controller is killed in the middle of an episode (it respawns);
    the person re-attaches, the new controller takes the state up from the next location (the
    node the person stands at) and the episode runs to its end. The episode is started and
    watched by watch_guidance.py, which follows it to the new controller episode: it prints
    every placement of both controllers' episodes (before, none after the restart).
Parameters: ~graph_file, ~map_file, ~precomputed_goal, ~on_demand_goal, ~instance ([start, dir,
goal, robots] for the restart), ~distance_cap (300).
"""
import os
import subprocess
import unittest

import rosnode
import rospy
import rostest
from rosgraph_msgs.msg import Log

from multi_robot_guidance.msg import PersonLocation, RobotPlacement
from multi_robot_guidance.srv import StartEpisode

from multi_robot_guidance.guidance_recorder import GuidanceRecorder, load_model
from multi_robot_guidance.programs import require_program

LOGS = []


def on_log(msg):
    LOGS.append(msg)


class Faults(unittest.TestCase):
    def ended_properly(self, result):
        cap = float(rospy.get_param("~distance_cap", 300.0))
        self.assertIsNotNone(result, "no episode result")
        self.assertTrue(result.reached_goal or result.distance >= cap,
                        "ended at %.1f m without the goal" % result.distance)

    def test_a_unknown_node(self):
        graph = load_model(rospy.get_param("~graph_file"), rospy.get_param("~map_file")).graph
        bad_node = graph.num_vertices() + 1000
        start, direction, goal, robots = rospy.get_param("~instance")
        # an episode of the controller alone (the person stays idle), standing at `start`
        rospy.wait_for_service("guidance_controller/start_episode", timeout=30.0)
        started = rospy.ServiceProxy("guidance_controller/start_episode", StartEpisode)(
            goal=goal, robots=robots, start_node=start, start_dir=direction)
        self.assertTrue(started.success, started.message)

        def send(seq, node):
            msg = PersonLocation()
            msg.seq_in_episode = seq
            msg.node = node
            with RECORDER.cv:
                before = len(RECORDER.states)
            for _ in range(50):  # until the controller is connected and answers
                LOCATION_PUB.publish(msg)
                answer = RECORDER.wait_for(lambda: next((s for s in RECORDER.states[before:]
                                                         if s.episode == started.episode and
                                                         s.location_seq == seq), None), 0.2)
                if answer:
                    return answer
            return None

        first = send(0, start)
        self.assertIsNotNone(first, "the controller did not answer a location")
        answer = send(4242, bad_node)
        self.assertIsNotNone(answer, "the controller did not answer the bad location")
        self.assertEqual(answer.cur_node, first.cur_node)
        self.assertEqual(answer.robots_left, first.robots_left)
        self.assertTrue(answer.active)
        logged = RECORDER.wait_for(lambda: [m for m in LOGS if m.level >= Log.WARN and
                                            str(bad_node) in m.msg and "controller" in m.name], 5.0)
        self.assertTrue(logged, "no warning or error naming node %d on /rosout" % bad_node)
        # a good location afterwards is taken
        neighbour = graph.adjacent(start)[0]
        moved = send(1, neighbour)
        self.assertIsNotNone(moved)
        self.assertEqual(moved.cur_node, neighbour)
        # and a whole episode still runs
        result, response = RECORDER.run_episode(start, direction, goal, robots)
        self.assertTrue(response.success, response.message)
        self.ended_properly(result)

    def test_b_goal_without_policy(self):
        goal = int(rospy.get_param("~on_demand_goal"))
        precomputed = int(rospy.get_param("~precomputed_goal"))
        rospy.wait_for_service("simulated_human/start_episode", timeout=30.0)
        ready = RECORDER.wait_for(lambda: rospy.has_param("/policy_solver/ready"), 30.0)
        self.assertTrue(ready, "policy_solver did not get ready")
        self.assertTrue(rospy.has_param("/policy_solver/policy_files/goal_%d" % precomputed))
        self.assertFalse(rospy.has_param("/policy_solver/policy_files/goal_%d" % goal),
                         "goal %d was precomputed; the test needs a goal without a policy" % goal)
        start = 0 if goal != 0 else 1
        result, response = RECORDER.run_episode(start, 0, goal, 2, timeout=120.0)
        self.assertTrue(response.success, response.message)
        self.ended_properly(result)
        path = rospy.get_param("/policy_solver/policy_files/goal_%d" % goal, "")
        self.assertTrue(path and os.path.exists(path), "no policy file for goal %d after the episode" % goal)

    def test_c_controller_restart(self):
        start, direction, goal, robots = rospy.get_param("~instance")
        rospy.wait_for_service("simulated_human/start_episode", timeout=30.0)
        with RECORDER.cv:
            first_result = len(RECORDER.results)
            first_location = len(RECORDER.locations)
            first_announced = len(RECORDER.controller_episodes)
        watch = subprocess.Popen([require_program("watch_guidance.py"), "--start", str(start),
                                  "--dir", str(direction), "--goal", str(goal), "--robots",
                                  str(robots), "--timeout", "90"],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        started = RECORDER.wait_for(lambda: RECORDER.controller_episodes[first_announced:], 30.0)
        self.assertTrue(started, "watch_guidance.py started no episode")
        first_episode = started[0]
        # let the person walk three steps, then kill the controller (roslaunch respawns it)
        walked = RECORDER.wait_for(lambda: len(RECORDER.locations) - first_location >= 4, 30.0)
        self.assertTrue(walked, "the person did not walk")
        with RECORDER.cv:
            states_before_kill = len(RECORDER.states)
        killed = rosnode.kill_nodes(["/guidance_controller"])
        self.assertEqual(killed[0], ["/guidance_controller"], "could not kill the controller")
        with RECORDER.cv:
            placements_at_kill = len(RECORDER.placements)
            node_at_kill = RECORDER.locations[-1].node
            kill_location = len(RECORDER.locations) - 1  # the location being answered
        result = RECORDER.wait_for(lambda: next((r for r in RECORDER.results[first_result:]), None), 90.0)
        self.ended_properly(result)
        self.assertNotEqual(result.episode, first_episode,
                            "the episode should have continued under a new controller episode")
        # the new controller took the state up from a location: its first answered state is at a
        # node the person stood at after the kill (the node of the kill or later)
        # (episode numbers start again at 1 in the new controller: only its states count)
        # The person's result and the controller's last state come on different topics, in either
        # order: wait for the state at the goal before comparing the two.
        if result.reached_goal:
            RECORDER.wait_for(lambda: any(s.episode == result.episode and s.at_goal
                                          for s in RECORDER.states[states_before_kill:]), 10.0)
        with RECORDER.cv:
            states = [s for s in RECORDER.states[states_before_kill:] if s.episode == result.episode]
        answered = [s for s in states if s.locations_processed >= 1]
        self.assertTrue(answered, "the new controller answered no location")
        with RECORDER.cv:
            after_kill = RECORDER.locations[kill_location:]
        # the person re-attached where it stood: its first location of the new episode (seq 0)
        # repeats the node of its last location to the old controller, and the new controller
        # started there
        restart = next(i for i, loc in enumerate(after_kill) if i > 0 and loc.seq_in_episode == 0)
        self.assertEqual(after_kill[restart].node, after_kill[restart - 1].node)
        self.assertEqual(answered[0].location_seq, 0)
        self.assertEqual(answered[0].cur_node, after_kill[restart].node,
                         "the new controller did not start where the person stood")
        self.assertEqual(answered[0].goal, goal)
        self.assertTrue(result.reached_goal == answered[-1].at_goal)
        # watch_guidance.py showed the placements of both controllers' episodes
        try:
            watched, _ = watch.communicate(timeout=30)
        finally:
            if watch.poll() is None:
                watch.kill()
        # (its placements after the restart come under the new number; the new controller
        # places the robot not placed before the kill soon after the person re-attached, long
        # before the end, so the watch has it before the result makes it exit)
        with RECORDER.cv:
            placed_after = [p for p in RECORDER.placements[placements_at_kill:]
                            if p.episode == result.episode and p.event == RobotPlacement.PLACED]
        self.assertTrue(placed_after, "the new controller placed no robot: nothing to watch")
        placed = "robot %d placed at node %d" % (placed_after[0].robot_id, placed_after[0].node)
        self.assertIn(placed, watched, "watch_guidance.py did not show the new controller's "
                      "placement")
        announced = "continues as controller episode %d" % result.episode
        self.assertIn(announced, watched)
        self.assertIn(placed, watched.split(announced, 1)[1], watched)
        rospy.loginfo("guidance_faults_check: controller killed with the person at %d; episode %d "
                      "continued as %d from node %d and ended after %.1f m (%s)", node_at_kill,
                      first_episode, result.episode, answered[0].cur_node, result.distance,
                      "goal" if result.reached_goal else "cap")


if __name__ == "__main__":
    rospy.init_node("guidance_faults_check")
    rospy.Subscriber("/rosout", Log, on_log, queue_size=1000)
    LOCATION_PUB = rospy.Publisher("person_location", PersonLocation, queue_size=10)
    RECORDER = GuidanceRecorder()
    rostest.rosrun("multi_robot_guidance", "guidance_faults_check", Faults)
