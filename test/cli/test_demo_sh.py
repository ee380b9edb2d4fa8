#!/usr/bin/python3
"""scripts/demo.sh's argument checking and fail-fast, on the built workspace ($OC_WS) without
installing or building (OC_SKIP_BUILD=1), each on a ROS master port of its own (OC_DEMO_PORT, a free one):
  - an argument that demo.launch does not declare, or that is not NAME:=VALUE, or a map that does not exist:
    exit 2 at once, with a message naming it (and the arguments demo.launch declares);
  - a planner plugin that does not exist: the nodelet's FATAL ends the run within 30 s, exit 1, with the
    FATAL line; a run.json left in output_dir from an earlier run is not reported as this run's;
  - a short run with map:= and output_dir:= given as relative paths: the messages name that map and that
    directory, and the run's files are written there.
"""
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
DEMO = os.path.join(REPO, "scripts", "demo.sh")
FAST_LIMIT = 30.0  # [s] of wall time for a failing demo.sh


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def port_in_use(port):
    with socket.socket() as s:
        return s.connect_ex(("localhost", port)) == 0


class DemoSh(unittest.TestCase):
    def demo(self, *args, timeout=FAST_LIMIT, cwd=REPO):
        """Runs demo.sh ARGS; returns (exit code, stdout + stderr, wall seconds, port)."""
        port = free_port()
        env = dict(os.environ, OC_SKIP_BUILD="1", OC_DEMO_PORT=str(port))
        start = time.time()
        try:
            p = subprocess.run(["bash", DEMO] + list(args), cwd=cwd, env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, universal_newlines=True, timeout=timeout,
                               start_new_session=True)
        except subprocess.TimeoutExpired as e:
            self.fail("demo.sh %s still ran after %.0f s:\n%s" % (" ".join(args), timeout, (e.output or "")[-3000:]))
        return p.returncode, p.stdout, time.time() - start, port

    def test_unknown_argument(self):
        rc, out, _, _ = self.demo("robot_radiu:=0.17")
        self.assertEqual(rc, 2, out)
        self.assertIn("unknown argument 'robot_radiu'", out)
        self.assertIn("robot_radius", out)  # the arguments demo.launch declares
        self.assertIn("grid_origin", out)
        self.assertNotIn("running demo.launch", out)

    def test_not_an_argument(self):
        rc, out, _, _ = self.demo("robot_radius=0.17")
        self.assertEqual(rc, 2, out)
        self.assertIn("'robot_radius=0.17' is not an option", out)

    def test_missing_map(self):
        rc, out, _, _ = self.demo("map:=no/such/map.yaml")
        self.assertEqual(rc, 2, out)
        self.assertIn(os.path.join(REPO, "no/such/map.yaml"), out)

    def test_unknown_planner_fails_fast(self):
        with tempfile.TemporaryDirectory() as out_dir:
            stale = os.path.join(out_dir, "run.json")
            for name in ("run.json", "octomap.bt"):  # an earlier run's files
                with open(os.path.join(out_dir, name), "w") as f:
                    f.write("[]")
                os.utime(os.path.join(out_dir, name), (time.time() - 60, time.time() - 60))
            rc, out, seconds, port = self.demo("planner:=online_coverage/Nope", "output_dir:=" + out_dir)
            self.assertEqual(rc, 1, out)
            self.assertLess(seconds, FAST_LIMIT, out)
            self.assertIn("FATAL", out)
            self.assertIn("online_coverage/Nope", out)
            self.assertIn("the run stopped on a FATAL error", out)
            self.assertNotIn("wrote " + stale, out)
            self.assertFalse(port_in_use(port), "the demo's ROS master still listens on %d" % port)

    def test_short_run_names_its_map_and_output_dir(self):
        with tempfile.TemporaryDirectory() as cwd:
            os.mkdir(os.path.join(cwd, "testmaps"))
            for name in ("empty_room.yaml", "empty_room.pgm"):
                shutil.copy(os.path.join(REPO, "maps", "test", name), os.path.join(cwd, "testmaps"))
            rc, out, _, _ = self.demo("map:=testmaps/empty_room.yaml", "output_dir:=result", "speed:=100",
                                      "robot_radius:=0.15", timeout=240, cwd=cwd)
            self.assertEqual(rc, 0, out)
            out_dir = os.path.join(os.path.realpath(cwd), "result")
            self.assertIn("running demo.launch on %s/testmaps/empty_room.yaml" % os.path.realpath(cwd), out)
            self.assertIn("outputs in " + out_dir, out)
            self.assertIn("wrote %s/run.json and %s/octomap.bt" % (out_dir, out_dir), out)
            self.assertTrue(os.path.getsize(os.path.join(out_dir, "run.json")) > 0)
            # The radius reached the nodelet: tiles of 2 x 0.15 m in the saved run.
            with open(os.path.join(out_dir, "run.json")) as f:
                run = json.load(f)
            run = run[0] if isinstance(run, list) else run
            self.assertAlmostEqual(run["tile_size"], 0.3, places=6)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("online_coverage", "demo_sh", DemoSh)
