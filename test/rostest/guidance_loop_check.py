#!/usr/bin/python3
"""rostest node: the full guidance loop (policy_solver, guidance_controller, simulated_human)
over a fixed list of instances. For every episode:
  - it ends at the goal, or with at least ~distance_cap metres walked;
  - no more robots are placed than the episode has;
  - every robot is placed at a node visible from the person's node at that moment (visibility
    from the Python model, independent of the controller's C++ one), and its placement's pose
    is that node, facing the person's node;
  - the person walks along graph edges, and the controller's states follow the person's nodes;
  - the controller reports the expected policy.
Parameters: ~graph_file, ~map_file, ~instances (list of [start, dir, goal, robots]), ~policy
("vi" or "heuristic"), ~distance_cap (300), ~episode_timeout (60 s).
"""
import unittest

import rospy
import rostest

from multi_robot_guidance.guidance_recorder import (GuidanceRecorder, load_model, placement_origins,
                                                   placement_pose_error)


class GuidanceLoop(unittest.TestCase):
    def test_every_instance(self):
        model = load_model(rospy.get_param("~graph_file"), rospy.get_param("~map_file"))
        graph = model.graph
        instances = rospy.get_param("~instances")
        policy = rospy.get_param("~policy")
        cap = float(rospy.get_param("~distance_cap", 300.0))
        timeout = float(rospy.get_param("~episode_timeout", 60.0))
        self.assertGreater(len(instances), 0)
        reached = capped = placed_total = 0
        for start, direction, goal, robots in instances:
            what = "instance (%d, %d, %d, %d robots)" % (start, direction, goal, robots)
            result, response = RECORDER.run_episode(start, direction, goal, robots, timeout)
            self.assertTrue(response.success, what + ": " + response.message)
            self.assertIsNotNone(result, what + ": no episode result within %.0f s" % timeout)
            self.assertEqual(result.goal, goal)
            self.assertTrue(result.reached_goal or result.distance >= cap,
                            what + ": ended at %.1f m without the goal" % result.distance)
            reached += result.reached_goal
            capped += not result.reached_goal
            # wait until the controller's last state of the episode is in
            RECORDER.wait_for(lambda: any(s.episode == response.episode and
                                          s.locations_processed >= result.steps + 1
                                          for s in RECORDER.states), 5.0)
            placements, states = RECORDER.episode_log(response.episode)
            self.assertTrue(states, what + ": no controller state")
            for s in states:
                self.assertEqual(s.policy, policy, what)
                self.assertGreaterEqual(s.robots_left, 0, what)
                self.assertEqual(s.robots_available, robots, what)
            origins = placement_origins(placements, states)
            self.assertLessEqual(len(origins), robots, what + ": more robots placed than allowed")
            placed_total += len(origins)
            for node, person_node, placement in origins:
                self.assertIsNotNone(person_node, what + ": a placement no state accounts for")
                error = placement_pose_error(graph, placement, person_node)
                self.assertIsNone(error, what + ": " + str(error))
                self.assertTrue(model.visible[person_node, node],
                                what + ": robot placed at %d, not visible from the person at %d"
                                % (node, person_node))
            # the states answering locations walk along edges, from the start to the end
            walked = [s.cur_node for s in states if s.locations_processed >= 1]
            walked = [n for i, n in enumerate(walked) if i == 0 or n != walked[i - 1]]
            self.assertEqual(walked[0], start, what)
            for a, b in zip(walked, walked[1:]):
                self.assertIn(b, graph.adjacent(a), what + ": %d -> %d is not an edge" % (a, b))
            if result.reached_goal:
                self.assertEqual(walked[-1], goal, what)
                self.assertTrue(states[-1].at_goal, what)
        rospy.loginfo("guidance_loop_check (%s): %d episodes, %d reached the goal, %d capped, "
                      "%d robots placed", policy, len(instances), reached, capped, placed_total)
        self.assertGreater(reached, 0)


if __name__ == "__main__":
    rospy.init_node("guidance_loop_check")
    RECORDER = GuidanceRecorder()
    rostest.rosrun("multi_robot_guidance", "guidance_loop_check", GuidanceLoop)
