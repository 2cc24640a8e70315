#!/usr/bin/python3
"""The browser study in a real browser: headless Chromium (WebGL through SwiftShader) driven by
Selenium opens the page of the study server (a ROS master of its own, a guidance controller per
participant), consents, and checks the first-person view: the canvas draws walls, floor and
sky, a robot the controller placed is drawn where the controller put it, the arrow keys move
the avatar. Then a participant bot steers by arrow keys along the graph's shortest path to the
goal (practice route and one instance), answers the questionnaire by clicking, gets the
completion code, and the database holds the trajectory, the events and the answers. Last, the
preview URL shows the practice route at once and records nothing.

With MRG_STUDY_SCREENSHOT=FILE.png it also saves the first-person view with the robot in sight
(docs/images/study_first_person.png was taken so: the robot with its arrow)."""
import base64
import io
import math
import os
import shutil
import sqlite3
import sys
import tempfile
import time
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_harness as h  # noqa: E402

CHROMEDRIVER = "/usr/bin/chromedriver"
WIDTH, HEIGHT = 800, 600


def classify(image):
    """Shares of the frame (H x W x 3 uint8) by what a flat-shaded scene shows."""
    r, g, b = (image[..., i].astype(int) for i in range(3))
    sky = (abs(r - 0x9f) < 6) & (abs(g - 0xb8) < 6) & (abs(b - 0xd0) < 6)
    grey = (abs(r - g) < 8) & (abs(g - b) < 8)
    wall = (r > b + 20) & (g > b + 10) & (r - g < 40) & ~sky
    robot = (r > 120) & (r > g + 50) & (g > b + 20)
    goal = (g > r + 40) & (g > b + 40)
    arrow = (g > 200) & (r < 110) & (b < 130)  # the screen's arrow, brighter than the goal
    n = float(r.size)
    return {"sky": sky.sum() / n, "floor": (grey & ~sky).sum() / n, "wall": wall.sum() / n,
            "robot": robot.sum() / n, "goal": goal.sum() / n, "robot_mask": robot,
            "arrow_mask": arrow}


class Browser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        reason = h.skip_reason_without_ros()
        if reason:
            raise unittest.SkipTest(reason)
        try:
            from selenium import webdriver
        except ImportError:
            raise unittest.SkipTest("python3-selenium is not installed")
        if not (shutil.which("chromium") and os.path.isfile(CHROMEDRIVER)):
            raise unittest.SkipTest("chromium and chromium-driver are not installed")
        cls.tmp = tempfile.mkdtemp()
        cls.ros = h.Ros()
        cls.study_file = h.write_study(
            cls.tmp, walking_speed=3.0,
            practice={"map": os.path.join(h.REPO, "maps", "fig1.yaml"),
                      "graph": os.path.join(h.REPO, "maps", "graphs", "fig1.yaml"),
                      "start_node": 0, "start_dir": 0, "goal": 5, "robots": 2},
            instances=[{"start_node": 3, "start_dir": 4, "goal": 8, "robots": 1}])
        cls.graphs = h.load_graphs(cls.study_file)
        cls.db = os.path.join(cls.tmp, "browser.sqlite")
        cls.server = h.Server(cls.ros, cls.study_file, cls.db)
        options = webdriver.ChromeOptions()
        for switch in ("--headless=new", "--no-sandbox", "--use-gl=swiftshader",
                       "--enable-unsafe-swiftshader", "--window-size=%d,%d" % (WIDTH, HEIGHT),
                       "--disable-dev-shm-usage"):
            options.add_argument(switch)
        service = webdriver.chrome.service.Service(CHROMEDRIVER)
        cls.driver = webdriver.Chrome(service=service, options=options)
        cls.driver.set_script_timeout(20)

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()
        cls.server.stop()
        cls.ros.stop()
        shutil.rmtree(cls.tmp)

    # ---- the page -------------------------------------------------------------------------

    def js(self, script, *args):
        return self.driver.execute_script(script, *args)

    def wait(self, script, timeout=30.0, what=None):
        deadline = time.time() + timeout
        while time.time() < deadline:
            value = self.js("return " + script)
            if value:
                return value
            time.sleep(0.1)
        self.fail("timed out waiting for %s\nserver log:\n%s" % (what or script, self.server.output()))

    def frame(self):
        """The canvas as an H x W x 3 array (after one more frame is drawn)."""
        frames = self.js("return window.study.frames")
        self.wait("window.study.frames > %d" % (frames + 1))
        url = self.js("return document.getElementById('view').toDataURL('image/png')")
        from PIL import Image
        image = Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB")
        return np.asarray(image)

    def pose(self):
        return self.js("return window.study.pose")

    def hold(self, key, seconds):
        from selenium.webdriver.common.action_chains import ActionChains
        ActionChains(self.driver).key_down(key).pause(seconds).key_up(key).perform()

    def turn_towards(self, x, y, tolerance=0.12):
        from selenium.webdriver.common.keys import Keys
        for _ in range(30):
            p = self.pose()
            error = math.atan2(math.sin(math.atan2(y - p["y"], x - p["x"]) - p["yaw"]),
                               math.cos(math.atan2(y - p["y"], x - p["x"]) - p["yaw"]))
            if abs(error) < tolerance:
                return
            self.hold(Keys.ARROW_LEFT if error > 0 else Keys.ARROW_RIGHT,
                      min(0.6, abs(error) / 1.6 * 0.8))

    def steer_to_goal(self, trial, at_robot=None, then=None):
        """Walks the graph's shortest path to the goal by arrow keys; returns when the server
        has ended the walk. With at_robot ({node}), calls then() once the avatar has reached
        that node."""
        from selenium.webdriver.common.keys import Keys
        step = self.js("return window.study.step")
        graph = self.graphs["practice" if step["practice"] else "study"]
        p = self.pose()
        near = lambda x, y: min(range(graph.num_vertices()), key=lambda v: math.hypot(
            graph.positions[v][0] - x, graph.positions[v][1] - y))
        path = h.shortest_path(graph, near(p["x"], p["y"]), near(step["goal"]["x"], step["goal"]["y"]))
        deadline = time.time() + 90
        for v in path[1:]:
            if at_robot is not None and v == at_robot["node"]:
                at_robot["reached"] = True
            tx, ty = graph.positions[v]
            while time.time() < deadline:
                if self.js("return !window.study.walking || window.study.trial !== %d" % trial):
                    return
                p = self.pose()
                distance = math.hypot(tx - p["x"], ty - p["y"])
                if distance < 0.5:
                    if at_robot is not None and at_robot.pop("reached", False):
                        then()
                        at_robot = None
                    break
                self.turn_towards(tx, ty)
                self.hold(Keys.ARROW_UP, min(2.0, distance / step["speed"]))
        self.wait("!window.study.walking || window.study.trial !== %d" % trial, 15,
                  "the server to end walk %d at the goal" % trial)

    # ---- the test -------------------------------------------------------------------------

    def test_page_view_keys_bot_and_database(self):
        from selenium.webdriver.common.by import By
        from selenium.webdriver.common.keys import Keys
        d = self.driver
        d.get(self.server.url + "/?pid=browser-1")
        self.wait("!document.getElementById('consent').hidden", 30, "the consent page")
        d.find_element(By.ID, "consent-button").click()
        self.wait("window.study.walking && window.study.frames > 3", 60, "the practice walk")
        self.assertTrue(self.js("return !document.getElementById('hud').hidden && "
                                "document.getElementById('hud-text').textContent.length > 10"))

        # walls, floor, sky drawn
        shares = classify(self.frame())
        print("first frame: " + ", ".join("%s %.3f" % (k, v) for k, v in shares.items() if "mask" not in k))
        self.assertGreater(shares["wall"], 0.05)
        self.assertGreater(shares["floor"], 0.05)
        self.assertGreater(shares["sky"], 0.01)

        # a robot placed by the controller, drawn where it stands
        self.wait("window.study.robots.size > 0", 20, "a robot placement")
        robot = self.js("const r = [...window.study.robots.values()][0]; return {x: r.x, y: r.y, node: r.node}")
        with sqlite3.connect(self.db) as conn:
            deadline = time.time() + 3
            placed = []
            while not placed and time.time() < deadline:
                placed = conn.execute("SELECT node, x, y FROM events WHERE pid = 'browser-1' AND "
                                      "kind = 'placed' AND trial = 0").fetchall()
                time.sleep(0.2)
        self.assertIn((robot["node"], robot["x"], robot["y"]), placed)
        gx, gy = self.graphs["practice"].positions[robot["node"]]
        self.assertAlmostEqual(robot["x"], gx)
        self.assertAlmostEqual(robot["y"], gy)
        self.turn_towards(robot["x"], robot["y"], 0.05)
        image = self.frame()
        shares = classify(image)
        self.assertGreater(shares["robot"], 0.0005, "no robot pixels with the robot straight ahead")
        # the robot's pixels are where the camera projects its position (the screen centre column)
        ndc = self.js("const THREE_V = window.study.camera.position.clone();"
                      "const v = THREE_V.set(arguments[0], 0.5, -arguments[1]).project(window.study.camera);"
                      "return [v.x, v.y, v.z];", robot["x"], robot["y"])
        self.assertLess(abs(ndc[0]), 1.0)
        columns = np.flatnonzero(shares["robot_mask"].any(axis=0))
        expected = (ndc[0] + 1) / 2 * image.shape[1]
        self.assertLess(abs(np.median(columns) - expected), 0.1 * image.shape[1],
                        "robot pixels at column %.0f, the robot projects to %.0f" % (np.median(columns), expected))

        # the keys move the avatar (forward along its heading; turning changes the heading)
        before = self.pose()
        self.hold(Keys.ARROW_UP, 0.4)
        after = self.pose()
        moved = math.hypot(after["x"] - before["x"], after["y"] - before["y"])
        self.assertGreater(moved, 0.3)
        self.assertAlmostEqual(math.atan2(after["y"] - before["y"], after["x"] - before["x"]),
                               before["yaw"], delta=0.05)
        # Left turns counter-clockwise. 0.6 s at 1.6 rad/s is 0.96 rad on an idle machine; under load
        # the page's frames come late and each counts at most 0.1 s (a CI run turned 0.16 rad in
        # 0.3 s), so only the direction and a clear turn are asserted.
        self.hold(Keys.ARROW_LEFT, 0.6)
        self.assertGreater(self.pose()["yaw"], after["yaw"] + 0.1)

        # the bot steers to the goal: practice, then the instance, then the questions
        t0 = time.time()

        def look_back_at_the_robot():
            """At the robot's node the controller gives it an arrow: step back, look at it, and
            find the arrow's green on its screen, above its body."""
            self.wait("[...window.study.robots.values()].some(r => r.node === %d && r.arrow !== null)"
                      % robot["node"], 10, "the robot's arrow")
            self.hold(Keys.ARROW_DOWN, 0.7)
            self.turn_towards(robot["x"], robot["y"], 0.05)
            image = self.frame()
            shares = classify(image)
            rows = np.flatnonzero(shares["robot_mask"].any(axis=1))
            arrow = shares["arrow_mask"][:rows.min()] if rows.size else shares["arrow_mask"]
            self.assertGreater(arrow.mean(), 0.001, "no arrow on the robot's screen")
            if os.environ.get("MRG_STUDY_SCREENSHOT"):
                from PIL import Image
                Image.fromarray(image).save(os.environ["MRG_STUDY_SCREENSHOT"])
        self.steer_to_goal(0, dict(robot), look_back_at_the_robot)
        print("practice route walked by keys in %.1f s" % (time.time() - t0))
        self.wait("window.study.walking && window.study.trial === 1", 30, "the first instance")
        self.steer_to_goal(1)
        print("walked both routes by keys in %.1f s" % (time.time() - t0))
        self.wait("!document.getElementById('questions').hidden", 20, "the questionnaire")
        for q, value in (("sure", 6), ("helpful", 3)):
            d.find_element(By.ID, "q-%s-%d" % (q, value)).click()
        d.find_element(By.ID, "questions-button").click()
        self.wait("!document.getElementById('end').hidden", 20, "the end page")
        code = d.find_element(By.ID, "end-code").text
        time.sleep(1.0)  # committed within the commit period

        with sqlite3.connect(self.db) as conn:
            q = lambda sql: conn.execute(sql).fetchall()
            self.assertEqual(q("SELECT completion_code, step FROM participants WHERE pid = 'browser-1'"),
                             [(code, 4)])
            self.assertEqual(q("SELECT trial, outcome FROM trials WHERE pid = 'browser-1' ORDER BY trial"),
                             [(0, "goal"), (1, "goal")])
            for trial in (0, 1):
                seqs = [r[0] for r in q("SELECT seq FROM samples WHERE pid = 'browser-1' AND trial = %d "
                                        "ORDER BY seq" % trial)]
                self.assertGreater(len(seqs), 20)
                self.assertEqual(seqs, list(range(len(seqs))))  # 10 Hz, none lost
                times = [r[0] for r in q("SELECT t FROM samples WHERE pid = 'browser-1' AND trial = %d "
                                         "ORDER BY seq" % trial)]
                rate = (len(times) - 1) / (times[-1] - times[0])
                print("trial %d: %d samples at %.1f Hz" % (trial, len(seqs), rate))
                # the page samples at 10 Hz; a loaded machine delays the page's timer (SwiftShader
                # draws on the CPU), so only a floor is checked here
                self.assertGreater(rate, 4.0)
                self.assertLess(rate, 11.0)
                kinds = {r[0] for r in q("SELECT kind FROM events WHERE pid = 'browser-1' AND trial = %d" % trial)}
                self.assertTrue({"start", "episode", "node", "placed", "goal"} <= kinds, kinds)
            self.assertEqual(q("SELECT trial, question, value FROM answers WHERE pid = 'browser-1' "
                               "ORDER BY question"), [(1, "helpful", 3), (1, "sure", 6)])


        # the preview: the practice route's first-person view at once, nothing recorded
        self.driver.get(self.server.url + "/preview")
        self.wait("window.study.walking && window.study.frames > 3", 60, "the preview walk")
        self.assertEqual(self.js("return window.study.trial"), 0)
        self.assertGreater(classify(self.frame())["wall"], 0.05)
        self.hold(Keys.ARROW_UP, 0.3)
        time.sleep(1.0)
        with sqlite3.connect(self.db) as conn:
            self.assertEqual(conn.execute("SELECT COUNT(*) FROM participants").fetchone()[0], 1)
            self.assertEqual(conn.execute("SELECT COUNT(*) FROM samples WHERE pid != 'browser-1'")
                             .fetchone()[0], 0)


if __name__ == "__main__":
    unittest.main()
