#!/usr/bin/python3
"""rostest node (test/rostest/cli.test): the README's commands, run through bash as a user types them, against
a running demo.launch. Each must exit 0, print nothing on stderr (no "Unable to load type", no "File system
loop detected"), and print what the README says:
  rostopic echo -n 1 /coverage/status, /coverage/markers and /coverage/goal: one message of the topic's type,
  rosservice call /coverage/save: success, and state.json, octomap.bt and run.json new in ~output_dir,
  rosservice call /coverage/configure "{backtracking_planner: ..., criterion: ...}": success, and the status
  names the new planner,
  rospack find online_coverage and rosrun online_coverage coverage_bench --help.
Parameters (private): output_dir (the nodelet's), timeout (wall seconds to wait for the coverage to start).
"""
import json
import os
import subprocess
import time
import unittest

import rospy
import yaml
from online_coverage.msg import CoverageStatus

# The states of a coverage that has started driving.
DRIVING = (CoverageStatus.EXPLORING, CoverageStatus.BACKTRACKING, CoverageStatus.COMPLETE)


def sh(command, timeout=60):
    """Runs one command line in bash, as typed in a terminal; returns (exit code, stdout, stderr)."""
    p = subprocess.run(["bash", "-c", command], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def first_message(stdout):
    """The YAML of the first message `rostopic echo -n 1` printed (it ends with a line '---')."""
    text = stdout.split("\n---", 1)[0]
    return yaml.safe_load(text)


class CliCommands(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_cli_commands")
        cls.output_dir = rospy.get_param("~output_dir")
        timeout = rospy.get_param("~timeout", 120.0)
        # Wait (in wall time) until the coverage drives: then every topic has had something to publish.
        deadline = time.time() + timeout
        cls.status = None
        while time.time() < deadline and not rospy.is_shutdown():
            try:
                s = rospy.wait_for_message("/coverage/status", CoverageStatus, timeout=5.0)
            except rospy.ROSException:
                continue
            if s.state in DRIVING and s.covered_tiles > 0:
                cls.status = s
                break
            time.sleep(0.5)

    def setUp(self):
        self.assertIsNotNone(self.status, "the demo's coverage did not start: no /coverage/status with covered tiles")

    def run_ok(self, command, timeout=60):
        rc, out, err = sh(command, timeout)
        self.assertEqual(rc, 0, "`%s` exited %d\nstdout: %s\nstderr: %s" % (command, rc, out[-2000:], err[-2000:]))
        self.assertEqual(err.strip(), "", "`%s` printed on stderr: %s" % (command, err[-2000:]))
        return out

    def test_echo_status(self):
        msg = first_message(self.run_ok("rostopic echo -n 1 /coverage/status"))
        self.assertIn(msg["state"], DRIVING)
        self.assertGreater(msg["covered_tiles"], 0)
        self.assertGreaterEqual(msg["known_reachable_tiles"], msg["covered_tiles"])
        self.assertTrue(msg["planner"].startswith("online_coverage/"), msg["planner"])

    def test_echo_markers(self):
        msg = first_message(self.run_ok("rostopic echo -n 1 /coverage/markers"))
        markers = msg["markers"]
        self.assertGreater(len(markers), 0, "an empty MarkerArray")
        for m in markers:
            # the robot's footprint follows base_link; everything else is drawn in the map frame
            expected = "base_link" if m["ns"] == "footprint" else "map"
            if m["action"] == 0:  # ADD (the clear-all marker carries no frame of its own)
                self.assertEqual(m["header"]["frame_id"], expected, m["ns"])
        self.assertTrue(any(m["header"]["frame_id"] == "map" and m["action"] == 0 for m in markers),
                        "no marker in the map frame")

    def test_echo_goal(self):
        msg = first_message(self.run_ok("rostopic echo -n 1 /coverage/goal"))
        self.assertEqual(msg["header"]["frame_id"], "map")
        self.assertIn("position", msg["pose"])

    def test_save(self):
        before = time.time()
        out = self.run_ok("rosservice call /coverage/save")
        reply = yaml.safe_load(out)
        self.assertIs(reply["success"], True, out)
        for name in ("state.json", "octomap.bt", "run.json"):
            path = os.path.join(self.output_dir, name)
            self.assertTrue(os.path.isfile(path), path + " is missing after ~save")
            self.assertGreaterEqual(os.path.getmtime(path), before - 1.0, path + " is older than the call")
        with open(os.path.join(self.output_dir, "run.json")) as f:
            run = json.load(f)
        run = run[0] if isinstance(run, list) else run
        self.assertGreater(run["metrics"]["covered_tiles"], 0)

    def test_zz_configure(self):  # last: it changes the planner of the run
        out = self.run_ok("rosservice call /coverage/configure "
                          "\"{backtracking_planner: 'online_coverage/DStarLite', criterion: 'eq2'}\"")
        self.assertIs(yaml.safe_load(out)["success"], True, out)
        deadline = time.time() + 30.0
        planner = None
        while time.time() < deadline and planner != "online_coverage/DStarLite":
            planner = first_message(self.run_ok("rostopic echo -n 1 /coverage/status"))["planner"]
        self.assertEqual(planner, "online_coverage/DStarLite")

    def test_rospack_find(self):
        out = self.run_ok("rospack find online_coverage")
        self.assertTrue(os.path.isfile(os.path.join(out.strip(), "package.xml")), out)

    def test_rosrun(self):
        out = self.run_ok("rosrun online_coverage coverage_bench --help")
        self.assertIn("--map", out)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("online_coverage", "cli_commands", CliCommands)
