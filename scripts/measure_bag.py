#!/usr/bin/python3
"""Measures a bag.launch replay: run next to `roslaunch online_coverage bag.launch ...` (same master).

Collects from /coverage/status the counters and, for each newly inserted scan seen, the CPU time of the
last scan (so with one status per scan or more, every scan; at 1x with 2 Hz status and a 10 Hz laser only
a sample); from /tf the robot poses; at the end /coverage/tiles. Ends when `--scans` scans are accounted
for (inserted + rejected + dropped) and the queue is empty, or after --timeout wall seconds, then prints
one JSON object: counters, CPU per scan (median, p99, max), the OctoMap's size, the nodelet manager's
peak resident memory (VmHWM), and the share of free tiles farther than --max-range from every pose.
"""

import argparse
import json
import math
import sys
import threading
import time
import xmlrpc.client

import rosgraph
import rospy
from nav_msgs.msg import OccupancyGrid
from online_coverage.msg import CoverageStatus
from tf2_msgs.msg import TFMessage


def percentile(values, q):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(math.ceil(q * len(v))) - 1)]


def manager_peak_kib(name):
    try:
        master = rosgraph.Master("/measure_bag")
        uri = master.lookupNode(name)
        _, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/measure_bag")
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except Exception as e:  # measured best-effort; reported as null
        sys.stderr.write("measure_bag: no peak memory of %s: %s\n" % (name, e))
    return None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--scans", type=int, required=True)
    p.add_argument("--max-range", type=float, default=8.0)
    p.add_argument("--timeout", type=float, default=3600.0)
    p.add_argument("--manager", default="/manager")
    args = p.parse_args(rospy.myargv()[1:])
    rospy.init_node("measure_bag")
    lock = threading.Lock()
    state = {"status": None, "tiles": None, "last_inserted": 0, "cpu": [], "wall": [], "poses": []}

    def on_status(s):
        with lock:
            state["status"] = s
            if s.scans_inserted > state["last_inserted"]:
                state["last_inserted"] = s.scans_inserted
                state["cpu"].append(s.last_scan_seconds)
                state["wall"].append(s.last_scan_wall_seconds)

    def on_tiles(g):
        with lock:
            state["tiles"] = g

    def on_tf(m):
        with lock:
            for t in m.transforms:
                if t.child_frame_id == "base_link":
                    state["poses"].append((t.transform.translation.x, t.transform.translation.y))

    rospy.Subscriber("/coverage/status", CoverageStatus, on_status, queue_size=100)
    rospy.Subscriber("/coverage/tiles", OccupancyGrid, on_tiles, queue_size=1)
    rospy.Subscriber("/tf", TFMessage, on_tf, queue_size=100)
    start = time.time()
    while not rospy.is_shutdown() and time.time() - start < args.timeout:
        with lock:
            s = state["status"]
        if s is not None and s.scans_inserted + s.scans_rejected + s.scans_dropped >= args.scans and s.scan_queue == 0:
            break
        time.sleep(0.2)
    time.sleep(3.0)  # the last status and tiles (the bag's clock has stopped; wall-rate timers are not needed)
    with lock:
        s, grid, poses = state["status"], state["tiles"], list(state["poses"])
        cpu, wall = list(state["cpu"]), list(state["wall"])
    out = {"wall_seconds": time.time() - start, "scans_in_bag": args.scans}
    if s is not None:
        out["scans_unaccounted"] = args.scans - (s.scans_inserted + s.scans_rejected + s.scans_dropped)
        out.update(scans_inserted=s.scans_inserted, scans_rejected=s.scans_rejected, scans_dropped=s.scans_dropped,
                   readings_skipped=s.readings_skipped, max_scan_cpu_ms=1e3 * s.max_scan_seconds,
                   octomap_nodes=s.octomap_nodes, octomap_mib=s.octomap_bytes / 2.0**20,
                   scan_queue_peak=s.scan_queue_peak, free_tiles=s.free_tiles, obstacle_tiles=s.obstacle_tiles)
    out.update(cpu_samples=len(cpu), cpu_ms_median=1e3 * percentile(cpu, 0.5), cpu_ms_p99=1e3 * percentile(cpu, 0.99),
               cpu_ms_max_sampled=1e3 * max(cpu) if cpu else None, wall_ms_median=1e3 * percentile(wall, 0.5),
               wall_ms_p99=1e3 * percentile(wall, 0.99))
    out["manager_peak_rss_mib"] = (lambda k: k / 1024.0 if k else None)(manager_peak_kib(args.manager))
    if grid is not None and poses:
        thinned = []
        for q in poses:
            if not thinned or math.hypot(q[0] - thinned[-1][0], q[1] - thinned[-1][1]) > 0.2:
                thinned.append(q)
        res, free, far = grid.info.resolution, 0, 0
        for j in range(grid.info.height):
            for i in range(grid.info.width):
                if grid.data[j * grid.info.width + i] != 0:
                    continue
                free += 1
                x = grid.info.origin.position.x + (i + 0.5) * res
                y = grid.info.origin.position.y + (j + 0.5) * res
                far += min(math.hypot(x - a, y - b) for a, b in thinned) > args.max_range
        out.update(grid_free_tiles=free, free_tiles_beyond_max_range=far,
                   share_beyond_max_range=(far / free if free else None))
    print(json.dumps(out, sort_keys=True))


if __name__ == "__main__":
    main()
