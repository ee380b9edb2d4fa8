#!/usr/bin/python3
"""scripts/carmen_to_bag.py on a hand-written CARMEN log: stamps, angles, no-return readings, frames, and
its warnings for malformed lines. Runs without a roscore (rosunit writes the JUnit file catkin reads)."""

import contextlib
import importlib.util
import io
import math
import os
import shutil
import sys
import tempfile
import unittest

import rosbag

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "carmen_to_bag.py")


def load_converter():
    spec = importlib.util.spec_from_file_location("carmen_to_bag", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


converter = load_converter()

# Four beams over 180 degrees; line numbers matter for the warnings below.
LOG = """\
# CARMEN Logfile
PARAM robot_frontlaser_offset 0.10 nohost 0
ODOM 0 0 0 0 0 0 0.000246 pippo 0.000246
FLASER 4 1.0 2.0 81.83 3.5 1.0 2.0 0.5 1.0 2.0 0.5 10.0 pippo 10.25
FLASER 4 1.0 2.0 3.0 oops 1.0 2.0 0.5 1.0 2.0 0.5 11.0 pippo 11.0
FLASER 4 1.0 2.0 3.0 1.0 2.0 0.5 1.0 2.0 0.5 12.0 pippo 12.0
FLASER 4 81.83 81.83 0.5 0.6 1.5 2.5 -1.0 1.5 2.5 -1.0 13.0 pippo 13.5
FLASER 4 1.0 1.0 1.0 1.0 1.6 2.6 0.0 1.6 2.6 0.0 13.0 pippo 13.25
RLASER 4 1 1 1 1 0 0 0 0 0 0 1 pippo 1
FLASER 4 1.0 1.0 1.0 1.0 nan 2.6 0.0 1.6 2.6 0.0 13.0 pippo 14.0
"""


class CarmenToBag(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="carmen_to_bag_")
        self.log = os.path.join(self.dir, "hand.log")
        with open(self.log, "w") as f:
            f.write(LOG)
        self.bag = os.path.join(self.dir, "hand.bag")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def run_converter(self, *args):
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            rc = converter.main([self.log, self.bag] + list(args))
        return rc, err.getvalue()

    def messages(self, topic):
        with rosbag.Bag(self.bag) as bag:
            return [(msg, t) for _, msg, t in bag.read_messages(topics=[topic])]

    def test_scans_stamps_angles_and_no_returns(self):
        rc, err = self.run_converter()
        self.assertEqual(rc, 0, err)
        scans = self.messages("/scan")
        self.assertEqual(len(scans), 3)
        # Logger stamps; 13.25 goes backwards after 13.5 and is moved 1 us after it, keeping log order.
        stamps = [m.header.stamp.to_sec() for m, _ in scans]
        self.assertAlmostEqual(stamps[0], 10.25, places=6)
        self.assertAlmostEqual(stamps[1], 13.5, places=6)
        self.assertAlmostEqual(stamps[2], 13.5 + 1e-6, places=6)
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])))
        for m, t in scans:
            self.assertEqual(m.header.frame_id, "laser")
            self.assertEqual(m.header.stamp, t)
            self.assertAlmostEqual(m.angle_min, -math.pi / 2)
            self.assertAlmostEqual(m.angle_increment, math.pi / 4)
            self.assertAlmostEqual(m.angle_max, -math.pi / 2 + 3 * math.pi / 4)
            self.assertEqual(len(m.ranges), 4)
            self.assertAlmostEqual(m.range_max, 81.83, places=5)
        first, second = scans[0][0], scans[1][0]
        self.assertAlmostEqual(first.ranges[0], 1.0, places=6)
        self.assertAlmostEqual(first.ranges[3], 3.5, places=6)
        self.assertTrue(math.isinf(first.ranges[2]) and first.ranges[2] > 0, "81.83 m must be no return (+inf)")
        self.assertTrue(math.isinf(second.ranges[0]) and math.isinf(second.ranges[1]))
        self.assertAlmostEqual(second.ranges[2], 0.5, places=6)
        self.assertIn("3 scans", err)
        self.assertIn("1 stamps moved", err)

    def test_tf_from_the_corrected_pose_and_the_laser_offset(self):
        rc, err = self.run_converter("--laser-height", "0.3")
        self.assertEqual(rc, 0, err)
        static = self.messages("/tf_static")
        self.assertEqual(len(static), 1)
        s = static[0][0].transforms[0]
        self.assertEqual((s.header.frame_id, s.child_frame_id), ("base_link", "laser"))
        self.assertAlmostEqual(s.transform.translation.x, 0.10)  # PARAM robot_frontlaser_offset
        self.assertAlmostEqual(s.transform.translation.z, 0.3)
        tfs = self.messages("/tf")
        self.assertEqual(len(tfs), 3)
        t = tfs[0][0].transforms[0]
        self.assertEqual((t.header.frame_id, t.child_frame_id), ("map", "base_link"))
        self.assertAlmostEqual(t.header.stamp.to_sec(), 10.25, places=6)
        # The laser at (1, 2, yaw 0.5): base_link 0.1 m behind it.
        self.assertAlmostEqual(t.transform.translation.x, 1.0 - 0.1 * math.cos(0.5), places=6)
        self.assertAlmostEqual(t.transform.translation.y, 2.0 - 0.1 * math.sin(0.5), places=6)
        q = t.transform.rotation
        self.assertAlmostEqual(2 * math.atan2(q.z, q.w), 0.5, places=6)
        yaw = tfs[1][0].transforms[0].transform.rotation
        self.assertAlmostEqual(2 * math.atan2(yaw.z, yaw.w), -1.0, places=6)

    def test_malformed_lines_are_named_and_skipped(self):
        rc, err = self.run_converter()
        self.assertEqual(rc, 0)
        self.assertIn("hand.log:5: malformed FLASER line skipped: not a number", err)
        self.assertIn("hand.log:6: malformed FLASER line skipped: 14 fields, but 4 beams need 15", err)
        self.assertIn("hand.log:10: malformed FLASER line skipped: non-finite pose", err)
        self.assertIn("3 malformed lines skipped", err)

    def test_no_return_defaults_to_the_largest_reading(self):
        with open(self.log, "w") as f:
            f.write("FLASER 3 50.0 2.0 49.9 0 0 0 0 0 0 1.0 h 1.0\n")
        rc, err = self.run_converter()
        self.assertEqual(rc, 0, err)
        m = self.messages("/scan")[0][0]
        self.assertTrue(math.isinf(m.ranges[0]))
        self.assertAlmostEqual(m.ranges[2], 49.9, places=4)
        self.assertAlmostEqual(m.range_max, 50.0)
        rc, err = self.run_converter("--no-return", "40")
        self.assertEqual(rc, 0, err)
        m = self.messages("/scan")[0][0]
        self.assertTrue(math.isinf(m.ranges[0]) and math.isinf(m.ranges[2]))
        self.assertAlmostEqual(m.ranges[1], 2.0)

    def test_first_and_count_select_scans(self):
        rc, err = self.run_converter("--first", "1", "--count", "1")
        self.assertEqual(rc, 0, err)
        scans = self.messages("/scan")
        self.assertEqual(len(scans), 1)
        self.assertAlmostEqual(scans[0][0].header.stamp.to_sec(), 13.5, places=6)

    def test_a_log_without_valid_scans_fails_with_one_message(self):
        with open(self.log, "w") as f:
            f.write("FLASER 2 1.0\nODOM 0 0 0 0 0 0 0 h 0\n")
        rc, err = self.run_converter()
        self.assertEqual(rc, 1)
        self.assertIn("hand.log:1: malformed FLASER line", err)
        self.assertIn("no valid FLASER line", err)
        self.assertFalse(os.path.exists(self.bag))

    def test_a_missing_log_fails(self):
        os.remove(self.log)
        rc, err = self.run_converter()
        self.assertEqual(rc, 1)
        self.assertIn("cannot read", err)


if __name__ == "__main__":
    import rosunit
    rosunit.unitrun("online_coverage", "carmen_to_bag", CarmenToBag)
