#!/usr/bin/python3
"""rostest node: nodes clean up the parameters they leave.
  - test_a_solver_status_goes_when_it_ends: a policy_solver started with `_name:=value`
    parameters sets ~ready, ~index_file and ~policy_files/goal_<id>; after it ends (SIGINT) none
    of them and none of its command-line parameters is left (also not a stale ~ready set before
    it started).
  - test_b_command_line_parameters_go_when_a_node_ends: guidance_controller (heuristic),
    map_publisher, graph_builder (which also sets the values it uses) and simulated_human,
    started with `_name:=value` parameters and ended by `rosnode kill` or SIGINT, leave nothing
    under their names; so a later start without them is not given an earlier run's bad value.
(Before: every such parameter stayed after the node ended.)
Parameters: ~map_file, ~graph_file, ~policy_dir.
"""
import signal
import subprocess
import time
import unittest

import rosnode
import rospy
import rostest

from multi_robot_guidance.programs import require_program


def params_under(name):
    return sorted(p for p in rospy.get_param_names() if p.startswith(name + "/"))


def wait_until(predicate, timeout):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(0.1)
    return False


class StatusParams(unittest.TestCase):
    def start(self, program, name, params):
        args = [require_program(program), "__name:=" + name.lstrip("/")]
        args += ["_%s:=%s" % (k, v) for k, v in params.items()]
        return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def end(self, proc, how, name):
        if how == "kill":
            rosnode.kill_nodes([name])
        else:
            proc.send_signal(signal.SIGINT)
        try:
            output, _ = proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
        return output

    def test_a_solver_status_goes_when_it_ends(self):
        name = "/status_solver"
        rospy.set_param(name + "/ready", True)  # left by an earlier run
        proc = self.start("policy_solver", name, {
            "map_file": rospy.get_param("~map_file"), "graph_file": rospy.get_param("~graph_file"),
            "policy_dir": rospy.get_param("~policy_dir"), "goals": "3", "max_robots": 2})
        try:
            ready = wait_until(lambda: rospy.get_param(name + "/ready", False) and
                               rospy.has_param(name + "/index_file"), 30.0)
            self.assertTrue(ready, "the solver did not get ready")
            self.assertTrue(rospy.has_param(name + "/policy_files/goal_3"))
        finally:
            output = self.end(proc, "sigint", name)
        self.assertEqual(params_under(name), [], output)

    def test_b_command_line_parameters_go_when_a_node_ends(self):
        map_file, graph_file = rospy.get_param("~map_file"), rospy.get_param("~graph_file")
        nodes = [
            ("guidance_controller", "/status_controller",
             {"policy": "heuristic", "map_file": map_file, "graph_file": graph_file,
              "max_robots": 2}, "/status_controller/start_episode", "kill"),
            ("map_publisher", "/status_map", {"map_file": map_file}, "/static_map", "sigint"),
            ("graph_builder", "/status_graph", {"map_file": map_file, "min_clearance": 0.3},
             "/status_graph/write_graph", "kill"),
            ("simulated_human", "/status_person", {"map_file": map_file, "graph_file": graph_file,
                                                   "seed": 4}, "/status_person/start_episode",
             "sigint"),
        ]
        for program, name, params, service, how in nodes:
            proc = self.start(program, name, params)
            try:
                rospy.wait_for_service(service, timeout=30.0)
                self.assertTrue(params_under(name), "%s set no parameter" % name)
            finally:
                output = self.end(proc, how, name)
            self.assertEqual(params_under(name), [], "%s (ended by %s) left them:\n%s"
                             % (name, how, output))


if __name__ == "__main__":
    rospy.init_node("node_status_params_check")
    rostest.rosrun("multi_robot_guidance", "node_status_params_check", StatusParams)
