#!/usr/bin/python3
"""rostest node: replays a real-laser bag (test/data/intel_150.bag, made by scripts/carmen_to_bag.py from the
Intel Research Lab log) twice into the coverage nodelet, with ~reset between the runs, and checks that
  - every scan is inserted both times (none rejected, none dropped: the player starts only when the
    nodelet is subscribed, --wait-for-subscribers),
  - the two OctoMaps written by ~save are the same file byte for byte,
  - every free tile lies within ~max_range (plus a tile's diagonal) of a recorded robot pose.

Parameters: ~bag, ~rate (rosbag play rate), ~scans (scans in the bag), ~max_range [m], ~output_dir (the
nodelet's), ~timeout (wall seconds per run).
"""

import math
import os
import shutil
import subprocess
import sys
import threading
import time
import unittest

import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid
from online_coverage.msg import CoverageStatus
from rosgraph_msgs.msg import Clock, Log
from std_srvs.srv import Trigger
from tf2_msgs.msg import TFMessage

GRID_FREE = 0


class BagReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_bag_replay")
        cls.lock = threading.Lock()
        cls.status = None
        cls.tiles = None
        cls.poses = []
        cls.clock = None
        cls.jumps = 0  # tf2 listeners that logged the clock's jump back (the nodelet's, in run 2)
        rospy.Subscriber("/rosout", Log, cls.on_log)
        rospy.Subscriber("/coverage/status", CoverageStatus, cls.on_status)
        rospy.Subscriber("/coverage/tiles", OccupancyGrid, cls.on_tiles)
        rospy.Subscriber("/tf", TFMessage, cls.on_tf)
        rospy.Subscriber("/clock", Clock, cls.on_clock)
        cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        cls.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=10)

    @classmethod
    def on_status(cls, msg):
        with cls.lock:
            cls.status = msg

    @classmethod
    def on_tiles(cls, msg):
        with cls.lock:
            cls.tiles = msg

    @classmethod
    def on_tf(cls, msg):
        with cls.lock:
            for t in msg.transforms:
                if t.child_frame_id == "base_link":
                    cls.poses.append((t.transform.translation.x, t.transform.translation.y))

    @classmethod
    def on_log(cls, msg):
        if "jump back in time" in msg.msg:  # tf2_ros::TransformListener: "Detected jump back in time ..."
            with cls.lock:
                cls.jumps += 1

    @classmethod
    def on_clock(cls, msg):
        with cls.lock:
            cls.clock = msg.clock

    def counters(self):
        with self.lock:
            s = self.status
        if s is None:
            return None
        return s.scans_inserted, s.scans_rejected, s.scans_dropped, s.scan_queue

    def advance_clock_until(self, done, timeout):
        """After the bag: sim time stands still, so the nodelet's timers (status, tiles) would too; move the
        clock on from where the bag left it until done() holds."""
        with self.lock:
            now = self.clock
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            now = now + rospy.Duration(0.05)
            self.clock_pub.publish(Clock(now))
            if done():
                return True
            time.sleep(0.01)
        return False

    def rewind_clock(self, bag):
        """Before playing the bag again into the same nodelet: set the clock back to just before the bag's
        start and send one tf message, so that tf2's listener sees the jump back and clears its buffer
        now. Otherwise it clears it at the first tf message it gets on the new clock, which may come after
        the bag's first transform: that one would then be lost (tf2 drops data older than its newest by
        more than the buffer, TF_OLD_DATA) and the first scan would wait for it for ever. A fresh
        bag.launch has no such past."""
        with rosbag.Bag(bag) as b:
            start = rospy.Time.from_sec(b.get_start_time()) - rospy.Duration(0.5)
        with self.lock:
            jumps = self.jumps
        for _ in range(10):
            self.clock_pub.publish(Clock(start))
            time.sleep(0.02)
        marker = TransformStamped()
        marker.header.stamp = start
        marker.header.frame_id = "map"
        marker.child_frame_id = "replay_rewind"
        marker.transform.rotation.w = 1.0
        self.tf_pub.publish(TFMessage([marker]))
        # A fixed wait was not always enough on a loaded machine (CI: the second run once inserted 149 of its
        # 150 scans, none waiting): wait until the nodelet's listener says it cleared its buffer (its warning
        # on /rosout), then a little more; at most 15 s, then go on as before.
        end = time.time() + 15.0
        cleared = False
        while not cleared and time.time() < end and not rospy.is_shutdown():
            time.sleep(0.05)
            with self.lock:
                cleared = self.jumps > jumps
        sys.stderr.write("rewind: the nodelet's tf listener %s\n"
                         % ("cleared its buffer" if cleared else "said nothing in 15 s"))
        time.sleep(0.5)

    def replay(self, run):
        bag = rospy.get_param("~bag")
        rate = rospy.get_param("~rate", 20.0)
        scans = rospy.get_param("~scans")
        timeout = rospy.get_param("~timeout", 120.0)
        before = self.counters() or (0, 0, 0, 0)
        with self.lock:
            type(self).tiles = None  # the class attribute the callback sets, not a new instance one
        if run > 1:
            self.rewind_clock(bag)
        cmd = ["rosbag", "play", "--clock", "--wait-for-subscribers", "--rate=%g" % rate, "-q", bag,
               "--topics", "/scan", "/tf", "/tf_static"]
        player = subprocess.run(cmd, timeout=timeout, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        self.assertEqual(player.returncode, 0, player.stdout.decode(errors="replace"))

        def finished():
            c = self.counters()
            with self.lock:
                have_tiles = self.tiles is not None
            return (c is not None and c[0] + c[1] + c[2] - sum(before[:3]) >= scans and c[3] == 0 and have_tiles)

        self.assertTrue(self.advance_clock_until(finished, 30.0),
                        "run %d: the nodelet did not report %d scans (counters before %s, now %s)"
                        % (run, scans, before, self.counters()))
        # A few more status periods, so that the last status counts every scan.
        self.advance_clock_until(lambda: False, 1.0)
        after = self.counters()
        self.assertEqual(after[0] - before[0], scans, "run %d: scans inserted" % run)
        self.assertEqual(after[1] - before[1], 0, "run %d: scans rejected" % run)
        self.assertEqual(after[2] - before[2], 0, "run %d: scans dropped" % run)
        rospy.wait_for_service("/coverage/save", 10.0)
        res = rospy.ServiceProxy("/coverage/save", Trigger)()
        self.assertTrue(res.success, res.message)
        out = os.path.join(rospy.get_param("~output_dir"), "octomap.bt")
        kept = os.path.join(rospy.get_param("~output_dir"), "octomap_run%d.bt" % run)
        shutil.copyfile(out, kept)
        return kept

    def check_free_tiles_within_range(self):
        max_range = rospy.get_param("~max_range")
        with self.lock:
            grid = self.tiles
            poses = list(self.poses)
        self.assertIsNotNone(grid)
        self.assertGreater(len(poses), 0)
        res = grid.info.resolution
        reach = max_range + res * math.sqrt(2.0)
        # Poses thinned to one per 0.2 m keep the check quick.
        thinned = []
        for p in poses:
            if not thinned or math.hypot(p[0] - thinned[-1][0], p[1] - thinned[-1][1]) > 0.2:
                thinned.append(p)
        free = far = 0
        worst = 0.0
        for j in range(grid.info.height):
            for i in range(grid.info.width):
                if grid.data[j * grid.info.width + i] != GRID_FREE:
                    continue
                free += 1
                x = grid.info.origin.position.x + (i + 0.5) * res
                y = grid.info.origin.position.y + (j + 0.5) * res
                d = min(math.hypot(x - p[0], y - p[1]) for p in thinned)
                worst = max(worst, d)
                far += d > reach
        self.assertGreater(free, 1000, "too few free tiles mapped from the real log")
        self.assertEqual(far, 0, "%d of %d free tiles lie beyond ~max_range %.1f m of every pose (farthest %.2f m)"
                         % (far, free, max_range, worst))

    def test_two_replays_give_the_same_octomap(self):
        first = self.replay(1)
        self.check_free_tiles_within_range()
        res = rospy.ServiceProxy("/coverage/reset", Trigger)()
        self.assertTrue(res.success, res.message)
        second = self.replay(2)
        with open(first, "rb") as a, open(second, "rb") as b:
            da, db = a.read(), b.read()
        self.assertGreater(len(da), 1000)
        self.assertEqual(len(da), len(db), "the two replays wrote OctoMaps of different sizes")
        self.assertTrue(da == db, "the two replays wrote different OctoMaps")


if __name__ == "__main__":
    import rostest
    rostest.rosrun("online_coverage", "bag_replay", BagReplay, sys.argv)
