#!/usr/bin/python3
"""rostest node: guidance.launch keeps guiding when map_publisher dies.
  - test_controller_keeps_guiding_after_map_publisher_dies: an episode runs to its end; then
    map_publisher is killed; it comes back (respawn: its static_map service answers again), the
    launch did not end (before, map_publisher was required="true": its death ended every node),
    and the same controller (its episode numbers go on) guides another episode to its end.
Parameters: ~instance ([start, dir, goal, robots]), ~distance_cap (300).
"""
import unittest

import rosnode
import rospy
import rostest
from nav_msgs.srv import GetMap

from multi_robot_guidance.guidance_recorder import GuidanceRecorder


class LaunchRespawn(unittest.TestCase):
    def run_to_the_end(self):
        start, direction, goal, robots = rospy.get_param("~instance")
        result, response = RECORDER.run_episode(start, direction, goal, robots, timeout=60.0)
        self.assertTrue(response.success, response.message)
        self.assertIsNotNone(result, "no episode result")
        cap = float(rospy.get_param("~distance_cap", 300.0))
        self.assertTrue(result.reached_goal or result.distance >= cap,
                        "ended at %.1f m without the goal" % result.distance)
        return response

    def map_served(self, timeout):
        try:
            rospy.wait_for_service("/static_map", timeout=timeout)
            return len(rospy.ServiceProxy("/static_map", GetMap)().map.data) > 0
        except (rospy.ROSException, rospy.ServiceException):
            return False

    def test_controller_keeps_guiding_after_map_publisher_dies(self):
        rospy.wait_for_service("simulated_human/start_episode", timeout=60.0)
        self.assertTrue(self.map_served(30.0), "map_publisher did not serve the map")
        before = self.run_to_the_end()
        killed = rosnode.kill_nodes(["/map_publisher"])
        self.assertEqual(killed[0], ["/map_publisher"], "could not kill map_publisher")
        # it respawns (a second after it is gone)
        deadline = rospy.get_time() + 30.0
        while rospy.get_time() < deadline and not rospy.is_shutdown():
            if self.map_served(1.0):
                break
            rospy.sleep(0.2)
        self.assertTrue(self.map_served(1.0), "map_publisher did not come back")
        self.assertIn("/guidance_controller", rosnode.get_node_names())
        after = self.run_to_the_end()
        self.assertGreater(after.episode, before.episode,
                           "the episode numbers started again: the controller was restarted")


if __name__ == "__main__":
    rospy.init_node("guidance_launch_respawn_check")
    RECORDER = GuidanceRecorder()
    rostest.rosrun("multi_robot_guidance", "guidance_launch_respawn_check", LaunchRespawn)
