#!/usr/bin/python3
"""Execution benchmark: how long the simulated robot takes to cover a map, against the ideal time.

For each map it runs demo.launch headless (its own ROS master port), follows /coverage/status and
/clock, and when the coverage is complete reads the run's JSON. It prints one row per map:

  simulated seconds from the first motion to `complete`,
  ideal = length x tile / max_speed + turns x (pi/2) / max_turn_rate   (of the same run),
  their ratio, the coverage rate, unreachable tiles, collisions, and the wall time.

  scripts/execution_bench.py [--maps maps/map1.yaml ...] [--speed 100] [--port 11711]
                             [--csv out.csv] [-- extra roslaunch args, e.g. use_move_base:=true]

Needs a built workspace (scripts/test.sh or scripts/demo.sh build it) and its devel/setup.bash sourced,
or OC_WS pointing at it. This is a benchmark, not a test: the machine's load moves the wall time.
"""
import argparse
import json
import math
import os
import pathlib
import re
import signal
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def probe(args):
    """Runs as a ROS node inside one benchmark run: prints one JSON line when the coverage ends."""
    import rospy
    from online_coverage.msg import CoverageStatus
    from std_msgs.msg import UInt32

    rospy.init_node("execution_probe", anonymous=True)
    state = {"start": None, "end": None, "last": None, "collisions": 0}

    def on_status(msg):
        now = rospy.Time.now().to_sec()
        state["last"] = msg
        if state["start"] is None and msg.state not in (CoverageStatus.WAITING, ""):
            state["start"] = now
        if msg.state == CoverageStatus.COMPLETE and state["end"] is None:
            state["end"] = now

    def on_collisions(msg):
        state["collisions"] = msg.data

    rospy.Subscriber("/coverage/status", CoverageStatus, on_status, queue_size=50)
    rospy.Subscriber("/simulated_robot/collisions", UInt32, on_collisions, queue_size=5)
    deadline = time.time() + args.timeout
    while not rospy.is_shutdown() and state["end"] is None and time.time() < deadline:
        time.sleep(0.05)
    last = state["last"]
    out = {
        "sim_seconds": (state["end"] - state["start"]) if state["end"] and state["start"] else None,
        "complete": state["end"] is not None,
        "coverage_rate": last.coverage_rate if last else 0.0,
        "covered": last.covered_tiles if last else 0,
        "unreachable": getattr(last, "unreachable_tiles", 0) if last else 0,
        "collisions": state["collisions"],
    }
    print("PROBE " + json.dumps(out), flush=True)


def run_one(map_path, args, extra):
    env = dict(os.environ)
    env["ROS_MASTER_URI"] = "http://localhost:%d" % args.port
    outdir = tempfile.mkdtemp(prefix="oc_exec_")
    cmd = ["roslaunch", "--port", str(args.port), "online_coverage", "demo.launch", "map:=" + str(map_path),
           "speed:=%g" % args.speed, "watch:=true", "output_dir:=" + outdir, "timeout:=%d" % args.timeout] + extra
    t0 = time.time()
    log_path = pathlib.Path(outdir) / "launch.log"
    # The probe first: it waits for the master, so it sees the whole run.
    probe_proc = subprocess.Popen([sys.executable, __file__, "--probe", "--timeout", str(args.timeout)], env=env,
                                  stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    with open(log_path, "w") as log:
        launch = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        out, _ = probe_proc.communicate()
        try:
            launch.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGINT)
            launch.wait(timeout=30)
    wall = time.time() - t0
    row = {"map": pathlib.Path(map_path).stem, "wall_seconds": wall}
    for line in out.splitlines():
        if line.startswith("PROBE "):
            row.update(json.loads(line[6:]))
    # The nodelet's own log lines carry the ROS (simulated) time: "[ INFO] [wall, sim]: coverage started ..."
    stamps = {}
    for line in log_path.read_text(errors="replace").splitlines():
        m = re.search(r"\[\s*[\d.]+,\s*([\d.]+)\]: (coverage started|coverage complete)", line)
        if m and m.group(2) not in stamps:
            stamps[m.group(2)] = float(m.group(1))
    if "coverage started" in stamps and "coverage complete" in stamps:
        row["sim_seconds"] = stamps["coverage complete"] - stamps["coverage started"]
    run_json = pathlib.Path(outdir) / "run.json"
    if run_json.exists():
        runs = json.loads(run_json.read_text())
        if runs:
            r = runs[0]
            m = r["metrics"]
            tile = r.get("tile_size", 2 * r.get("robot_radius", 0.1))
            row["length_tiles"] = m["coverage_length"]
            row["turns"] = m.get("turns", 0)
            row["ideal_seconds"] = (m["coverage_length"] * tile / args.max_speed +
                                    m.get("turns", 0) * (math.pi / 2) / args.max_turn_rate)
    if row.get("sim_seconds") and row.get("ideal_seconds"):
        row["ratio"] = row["sim_seconds"] / row["ideal_seconds"]
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--probe", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--maps", nargs="*", default=[str(ROOT / "maps" / ("map%d.yaml" % k)) for k in range(1, 9)])
    ap.add_argument("--speed", type=float, default=100.0, help="simulated seconds per wall second")
    ap.add_argument("--port", type=int, default=11711)
    ap.add_argument("--timeout", type=int, default=900, help="per map [s of wall time]")
    ap.add_argument("--max-speed", type=float, default=0.5, help="the simulated robot's ~max_speed [m/s]")
    ap.add_argument("--max-turn-rate", type=float, default=2.0, help="its ~max_turn_rate [rad/s]")
    ap.add_argument("--csv", help="also write the rows to this CSV file")
    ap.add_argument("extra", nargs="*", help="roslaunch arguments passed on (after --)")
    args = ap.parse_args()
    if args.probe:
        return probe(args)
    rows = []
    cols = ["map", "complete", "sim_seconds", "ideal_seconds", "ratio", "coverage_rate", "unreachable",
            "collisions", "length_tiles", "turns", "wall_seconds"]
    print(" ".join("%14s" % c for c in cols), flush=True)
    for m in args.maps:
        row = run_one(m, args, args.extra)
        rows.append(row)
        print(" ".join("%14s" % (("%.3f" % row[c]) if isinstance(row.get(c), float) else row.get(c, "-"))
                       for c in cols), flush=True)
    if args.csv:
        with open(args.csv, "w") as f:
            f.write(",".join(cols) + "\n")
            for row in rows:
                f.write(",".join(str(row.get(c, "")) for c in cols) + "\n")
    return 0 if all(r.get("complete") for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main() or 0)
