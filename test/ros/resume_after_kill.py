#!/usr/bin/python3
"""kill -9 the nodelet manager mid-run, relaunch with resume:=true, and check the resumed run (the run state of ~save and the autosave).

Runs demo.launch as a child (against the master of the rostest, or any running roscore), waits until the
coverage has covered ~kill_at of ~reachable tiles, sends SIGKILL to the nodelet manager (which holds the coverage
and the simulated robot), stops the rest of the launch, and relaunches it with resume:=true and the simulated
robot started where it was heading when killed. When the resumed run is complete it checks:
  - the final coverage rate of the known reachable tiles (>= ~min_coverage),
  - that no tile covered in the saved state is uncovered at the end (no covered tile lost),
  - the tiles covered twice because of the restart (covered before the kill, after the last autosave, and again
    after the resume) against ~max_double_share of the reachable tiles,
and prints one "[ measure ]" line with those figures and the extra path length (against ~baseline_length, if
given). Parameters (private): map, kill_at, reachable, output_dir, autosave_period, speed, timeout,
min_coverage, max_double_share, baseline_length, measure_file (appends the line), launch_args (more
demo.launch arguments as "name=value ...").
"""
import json
import os
import signal
import subprocess
import sys
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import std_srvs.srv
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
from online_coverage.msg import CoverageStatus

COVERED = 30  # kGridCovered of visualization.h


def decode_runs(runs):
    tiles = []
    for k in range(0, len(runs), 2):
        tiles.extend([runs[k]] * runs[k + 1])
    return tiles


def world_key(origin_x, origin_y, tile, i, j):
    """A tile by its place in the map frame (its centre in whole tiles): the grid may grow between the kill, the
    save and the end, which changes the tiles' indices but not their places."""
    return (round((origin_x + (i + 0.5) * tile) / tile - 0.5), round((origin_y + (j + 0.5) * tile) / tile - 0.5))


def state_key(state, i, j):
    g = state["grid"]
    return world_key(g["origin"][0], g["origin"][1], g["tile_size"], i, j)


def covered_of_state(state):
    cols = state["grid"]["size"][0]
    return {state_key(state, k % cols, k // cols) for k, s in enumerate(decode_runs(state["tiles"]["runs"]))
            if s == 2}


def region_tiles(region):
    """The tiles of a saved region (first + N/S/E/W moves, or a flat list)."""
    if "tiles" in region:
        flat = region["tiles"]
        return [(flat[k], flat[k + 1]) for k in range(0, len(flat), 2)]
    if region["first"] is None:
        return []
    i, j = region["first"]
    out = [(i, j)]
    step = {"N": (0, 1), "S": (0, -1), "E": (1, 0), "W": (-1, 0)}
    for c in region["moves"]:
        i, j = i + step[c][0], j + step[c][1]
        out.append((i, j))
    return out


class Launch:
    def __init__(self, args, log):
        self.log = open(log, "w")
        self.proc = subprocess.Popen(["roslaunch", "online_coverage", "demo.launch"] + args, stdout=self.log,
                                     stderr=subprocess.STDOUT, start_new_session=True)

    def stop(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        self.log.close()


def node_pid(name):
    master = rosgraph.Master("/resume_after_kill")
    uri = master.lookupNode(name)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/resume_after_kill")
    if code != 1:
        raise RuntimeError("getPid of %s failed" % name)
    return pid


class ResumeAfterKill(unittest.TestCase):
    def setUp(self):
        self.status = None
        self.tiles = None
        self.goal = None
        rospy.Subscriber("/coverage/status", CoverageStatus, self.on_status)
        rospy.Subscriber("/coverage/tiles", OccupancyGrid, self.on_tiles)
        rospy.Subscriber("/coverage/goal", PoseStamped, self.on_goal)

    def on_status(self, msg):
        self.status = msg

    def on_tiles(self, msg):
        self.tiles = msg

    def on_goal(self, msg):
        self.goal = msg

    def wait_for(self, what, condition, timeout):
        deadline = time.time() + timeout
        while not condition():
            if time.time() > deadline:
                self.fail("timed out after %.0f s waiting for %s" % (timeout, what))
            time.sleep(0.05)

    def test_resume_after_sigkill(self):
        p = lambda name, default: rospy.get_param("~" + name, default)
        map_yaml = p("map", "")
        kill_at = float(p("kill_at", 0.5))
        reachable = int(p("reachable", 0))
        out = p("output_dir", "/tmp/online_coverage_resume_test")
        timeout = float(p("timeout", 300.0))
        common = ["map:=" + map_yaml, "output_dir:=" + out, "speed:=" + str(p("speed", 20.0)),
                  "autosave_period:=" + str(p("autosave_period", 2.0))] + [
                      a.replace("=", ":=", 1) for a in str(p("launch_args", "")).split()]
        subprocess.call(["rm", "-rf", out])
        self.assertGreater(reachable, 0, "~reachable must be given")

        # The first run, killed at kill_at.
        first = Launch(common, out + ".first.log")
        try:
            self.wait_for("%.0f %% coverage" % (100 * kill_at),
                          lambda: self.status is not None and self.status.covered_tiles >= kill_at * reachable,
                          timeout)
            self.wait_for("a tile map", lambda: self.tiles is not None, 10)
            manager = node_pid("/manager")
            before = self.status
            info = self.tiles.info
            covered_at_kill = {world_key(info.origin.position.x, info.origin.position.y, info.resolution,
                                         k % info.width, k // info.width)
                               for k, v in enumerate(self.tiles.data) if v == COVERED}
            goal = self.goal
            os.kill(manager, signal.SIGKILL)
        finally:
            first.stop()
        with open(os.path.join(out, "state.json")) as f:
            saved = json.load(f)["state"]
        saved_covered = covered_of_state(saved)
        lost = covered_at_kill - saved_covered

        # The restart: resume:=true, the robot where it was heading when killed.
        self.status = None
        start = "[%f, %f]" % (goal.pose.position.x, goal.pose.position.y)
        second = Launch(common + ["resume:=true", "start:=" + start], out + ".second.log")
        try:
            self.wait_for("the resumed coverage to complete",
                          lambda: self.status is not None and self.status.state == CoverageStatus.COMPLETE, timeout)
            rospy.wait_for_service("/coverage/save", 10)
            reply = rospy.ServiceProxy("/coverage/save", std_srvs.srv.Trigger)()
            self.assertTrue(reply.success, reply.message)
            final_status = self.status
        finally:
            second.stop()
        with open(os.path.join(out, "state.json")) as f:
            final = json.load(f)["state"]
        final_covered = covered_of_state(final)
        again = set()
        for region in final["regions"][len(saved["regions"]):]:
            again.update(state_key(final, i, j) for i, j in region_tiles(region) if state_key(final, i, j) in lost)
        m = final["metrics"]
        length = before.coverage_length + (m["coverage_length"] - saved["metrics"]["coverage_length"])
        baseline = float(p("baseline_length", 0.0))
        extra = "" if baseline <= 0 else ", extra length %+.1f tiles (%+.2f %%) against %.1f uninterrupted" % (
            length - baseline, 100.0 * (length - baseline) / baseline, baseline)
        line = "[ measure ] %s killed at %.0f %% (%d covered, %d in the last autosave, %d lost): final coverage " \
               "%.2f %% of %d known reachable, %d tiles covered twice (%.2f %% of %d), path %.1f tiles%s" % (
                   os.path.basename(map_yaml), 100.0 * len(covered_at_kill) / reachable, len(covered_at_kill),
                   len(saved_covered), len(lost), 100.0 * m["coverage_rate"], m["reachable_tiles"], len(again),
                   100.0 * len(again) / reachable, reachable, length, extra)
        sys.stderr.write(line + "\n")
        if p("measure_file", ""):
            with open(p("measure_file", ""), "a") as f:
                f.write(line + "\n")
        self.assertGreaterEqual(m["coverage_rate"], float(p("min_coverage", 0.99)))
        self.assertEqual(final_status.state, CoverageStatus.COMPLETE)
        self.assertEqual(saved_covered - final_covered, set(), "covered tiles of the saved state were lost")
        self.assertLessEqual(len(again), float(p("max_double_share", 0.01)) * reachable)


if __name__ == "__main__":
    import rostest

    rospy.init_node("resume_after_kill")
    rostest.rosrun("online_coverage", "resume_after_kill", ResumeAfterKill, sys.argv)
