"""rviz_view fits the package's rviz configs to the map given: the view is centred on the map
and scaled so the whole map fits the view, whatever its extent; the rest of the config is kept."""
import os
import re
import subprocess
import sys
import tempfile
import unittest

import yaml

from multi_robot_guidance import rviz_view

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def write_map(folder, width, height, resolution, origin):
    with open(os.path.join(folder, "m.pgm"), "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (width, height) + bytes([254]) * (width * height))
    path = os.path.join(folder, "m.yaml")
    with open(path, "w") as f:
        yaml.safe_dump({"image": "m.pgm", "resolution": resolution, "origin": origin, "negate": 0,
                        "occupied_thresh": 0.65, "free_thresh": 0.196}, f)
    return path


class RvizView(unittest.TestCase):
    def fitted(self, map_file, config="guidance.rviz"):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "view.rviz")
            self.assertEqual(rviz_view.main(["--map", map_file, "--config",
                                             os.path.join(REPO, "rviz", config), "--out", out,
                                             "--no-start", "__name:=rviz"]), 0)
            with open(out) as f:
                return yaml.safe_load(f)

    def test_view_is_centred_and_fits_any_map(self):
        with tempfile.TemporaryDirectory() as tmp:
            # A wide building far from the origin: 200 m x 40 m from (-50, 300).
            wide = write_map(tmp, 400, 80, 0.5, [-50.0, 300.0, 0.0])
            view = self.fitted(wide)["Visualization Manager"]["Views"]["Current"]
            self.assertAlmostEqual(view["X"], 50.0)
            self.assertAlmostEqual(view["Y"], 320.0)
            self.assertLessEqual(view["Scale"] * 200.0, rviz_view.VIEW_PIXELS[0])
            self.assertGreater(view["Scale"] * 200.0, 0.8 * rviz_view.VIEW_PIXELS[0])
        grid = os.path.join(REPO, "maps", "grid.yaml")
        view = self.fitted(grid, "graph.rviz")["Visualization Manager"]["Views"]["Current"]
        extent = rviz_view.map_extent(rviz_view.hm.load_map_yaml(grid))
        self.assertAlmostEqual(view["X"], (extent[0] + extent[2]) / 2, places=2)
        self.assertLessEqual(view["Scale"] * (extent[3] - extent[1]), rviz_view.VIEW_PIXELS[1])

    def test_the_rest_of_the_config_is_kept(self):
        with open(os.path.join(REPO, "rviz", "guidance.rviz")) as f:
            template = yaml.safe_load(f)
        config = self.fitted(os.path.join(REPO, "maps", "grid.yaml"))
        self.assertEqual(config["Visualization Manager"]["Displays"],
                         template["Visualization Manager"]["Displays"])
        self.assertEqual(config["Window Geometry"], template["Window Geometry"])

    def test_fleet_config_shows_the_map_graph_robots_screens_person_and_goal(self):
        """rviz/fleet.rviz (fleet.launch rviz:=true) has the map, the graph and the fleet markers,
        with every namespace fleet_simulator publishes (robots, their task and help destinations,
        labels, screens, person, goal) enabled, and no namespace it does not publish."""
        with open(os.path.join(REPO, "rviz", "fleet.rviz")) as f:
            displays = yaml.safe_load(f)["Visualization Manager"]["Displays"]
        by_topic = {d.get("Topic", d.get("Marker Topic")): d for d in displays}
        self.assertEqual(by_topic["/map"]["Class"], "rviz/Map")
        self.assertEqual(by_topic["/fleet_simulator/graph_markers"]["Class"], "rviz/MarkerArray")
        self.assertTrue(all(by_topic["/fleet_simulator/graph_markers"]["Namespaces"].values()))
        fleet = by_topic["/fleet_simulator/markers"]
        self.assertEqual(fleet["Class"], "rviz/MarkerArray")
        self.assertTrue(fleet["Enabled"])
        with open(os.path.join(REPO, "nodes", "fleet_simulator.cpp")) as f:
            published = set(re.findall(r'makeMarker\(frame_id_, "(fleet_[a-z_]+)"', f.read()))
        self.assertEqual(published, {"fleet_robots", "fleet_labels", "fleet_destinations", "fleet_screens",
                                     "fleet_person", "fleet_goal"})
        self.assertEqual(set(fleet["Namespaces"]), published)
        self.assertTrue(all(fleet["Namespaces"].values()), fleet["Namespaces"])
        self.assertTrue(all(d["Enabled"] for d in displays))
        self.assertEqual(by_topic[None]["Class"], "rviz/TF")  # the robots' and the person's frames

    def test_a_map_that_cannot_be_read_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            done = subprocess.run([sys.executable, "-c", "import sys; from multi_robot_guidance."
                                   "rviz_view import main; sys.exit(main())", "--map",
                                   os.path.join(tmp, "none.yaml"), "--config",
                                   os.path.join(REPO, "rviz", "guidance.rviz"), "--no-start"],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            self.assertEqual(done.returncode, 2)
            self.assertIn("none.yaml", done.stderr)


if __name__ == "__main__":
    unittest.main()
