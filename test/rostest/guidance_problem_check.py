#!/usr/bin/python3
"""rostest node: the guidance controller's problem comes from the policy solver's index.
  - test_a_takes_the_problem_from_the_index: a controller given only ~policy (vi) starts,
    reports the solver's max_robots (4) and refuses an episode with 5 robots.
  - test_b_refuses_a_disagreeing_max_robots / test_c_... model field / test_c2_... preset: a
    controller given ~max_robots 3 (or ~gaussian_variance 0.1, or ~model exp2) exits with status
    1 before it offers any service, and its message names the parameter and both values; it
    leaves none of its command-line parameters on the server.
  - test_d_warns_about_an_unknown_parameter: ~max_robot (misspelt) is named in a warning.
Each controller runs as a child process under its own name, so its output can be read."""
import os
import subprocess
import time
import unittest

import rospy
import rostest

from multi_robot_guidance.programs import require_program
from multi_robot_guidance.srv import StartEpisode




def wait_for_solver(timeout=30.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if rospy.has_param("/policy_solver/ready") and rospy.get_param("/policy_solver/ready"):
            return
        time.sleep(0.1)
    raise AssertionError("the policy solver did not become ready")


class ControllerProblem(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("guidance_problem_check")
        wait_for_solver()
        cls.controller = require_program("guidance_controller")

    def start_controller(self, name, params):
        args = [self.controller, "__name:=" + name, "_policy:=vi", "_policy_timeout:=20.0"]
        args += ["_%s:=%s" % (k, v) for k, v in params.items()]
        return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def expect_refusal(self, name, params, words):
        proc = self.start_controller(name, params)
        try:
            output, _ = proc.communicate(timeout=40)
        finally:
            if proc.poll() is None:
                proc.kill()
        self.assertEqual(proc.returncode, 1, output)
        for word in words:
            self.assertIn(word, output)
        # the refused `_name:=value` parameters went with the node: a later start under the
        # same name without them is not refused for them
        left = [p for p in rospy.get_param_names() if p.startswith("/%s/" % name)]
        self.assertEqual(left, [], "the refused controller left its parameters")
        return output

    def test_a_takes_the_problem_from_the_index(self):
        proc = self.start_controller("ctl_from_index", {})
        try:
            service = "/ctl_from_index/start_episode"
            rospy.wait_for_service(service, timeout=30.0)
            start = rospy.ServiceProxy(service, StartEpisode)
            too_many = start(start_node=0, start_dir=0, goal=3, robots=5)
            self.assertFalse(too_many.success)
            self.assertIn("1..4", too_many.message)
            ok = start(start_node=0, start_dir=0, goal=3, robots=4)
            self.assertTrue(ok.success, ok.message)
        finally:
            proc.terminate()
            proc.communicate(timeout=20)

    def test_b_refuses_a_disagreeing_max_robots(self):
        self.expect_refusal("ctl_robots", {"max_robots": 3},
                            ["/ctl_robots/max_robots", "max_robots is 3 here", "max_robots 4"])

    def test_c_refuses_a_disagreeing_model_field(self):
        self.expect_refusal("ctl_variance", {"gaussian_variance": 0.1},
                            ["/ctl_variance/gaussian_variance", "gaussian_variance is 0.1 here",
                             "gaussian_variance 0.2"])

    def test_c2_refuses_a_preset_whose_fields_disagree(self):
        # The solver ran exp1 with gaussian_variance 0.2: exp2 here differs in that field and more.
        self.expect_refusal("ctl_preset", {"model": "exp2", "gaussian_variance": 0.2},
                            ["/ctl_preset/model", "(from ~model exp2)"])

    def test_d_warns_about_an_unknown_parameter(self):
        proc = self.start_controller("ctl_typo", {"max_robot": 4})
        try:
            rospy.wait_for_service("/ctl_typo/start_episode", timeout=30.0)
        finally:
            proc.terminate()
            output, _ = proc.communicate(timeout=20)
        self.assertIn("/ctl_typo/max_robot is not a parameter of this node", output)


if __name__ == "__main__":
    rostest.rosrun("multi_robot_guidance", "guidance_problem", ControllerProblem)
