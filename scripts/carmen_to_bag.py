#!/usr/bin/python3
"""Converts a CARMEN log (FLASER lines with corrected poses) into a ROS 1 bag for bag.launch.

Writes
  /scan        sensor_msgs/LaserScan in frame `laser`: angle_min -pi/2, increment pi/n (the CARMEN and
               GMapping convention for n beams over 180 degrees); a reading at or above --no-return
               becomes +inf (REP 117: no return). By default that is the log's largest reading, the
               sensor's maximum: 81.83 m in the Intel log, 50 m in the ACES log.
  /tf          map -> base_link at each scan's stamp, from the scan's corrected pose (x y theta)
  /tf_static   base_link -> laser: --laser-offset forward (CARMEN's robot_frontlaser_offset, read from
               the log's PARAM line unless given) at --laser-height

Stamps are the logger timestamps; where one goes backwards or repeats (it happens in the standard logs),
it is moved to 1 us after the previous one, so the bag keeps the log's order, and counted.

Bad input: a malformed FLASER line (wrong field count, a non-number, a non-finite pose) is skipped with a
warning naming its line; other message types (ODOM, RLASER, PARAM, SYNC, NEFF, ...) are ignored. The exit
status is 1 when the file cannot be read or holds no valid FLASER line, 2 on bad arguments.

Usage: carmen_to_bag.py LOG[.gz] OUT.bag [--first N] [--count N] [--no-return M] [--laser-height H]
Run it with Debian's /usr/bin/python3 (python3-rosbag, python3-sensor-msgs, python3-tf2-msgs).
"""

import argparse
import gzip
import math
import sys

FRONT_OFFSET_PARAM = "robot_frontlaser_offset"


class Scan(object):
    """One FLASER reading: ranges [m], the laser's corrected pose (x, y, theta) [m, rad], stamp [s]."""

    __slots__ = ("line", "ranges", "pose", "stamp")

    def __init__(self, line, ranges, pose, stamp):
        self.line = line
        self.ranges = ranges
        self.pose = pose
        self.stamp = stamp


def open_log(path):
    if path.endswith(".gz"):
        return gzip.open(path, "rt", encoding="ascii", errors="replace")
    return open(path, "rt", encoding="ascii", errors="replace")


def parse_flaser(fields, line_no):
    """The Scan of one FLASER line split into fields, or raises ValueError saying what is wrong."""
    if len(fields) < 2:
        raise ValueError("no beam count")
    try:
        n = int(fields[1])
    except ValueError:
        raise ValueError("beam count '%s' is not an integer" % fields[1])
    if n < 1 or n > 100000:
        raise ValueError("beam count %d is out of [1, 100000]" % n)
    # FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
    expected = 2 + n + 9
    if len(fields) != expected:
        raise ValueError("%d fields, but %d beams need %d (FLASER n r_1..r_n x y theta odom_x odom_y "
                         "odom_theta ipc_timestamp hostname logger_timestamp)" % (len(fields), n, expected))
    try:
        ranges = [float(v) for v in fields[2:2 + n]]
        x, y, theta = (float(v) for v in fields[2 + n:5 + n])
        stamp = float(fields[-1])
    except ValueError as e:
        raise ValueError("not a number: %s" % e)
    if not all(math.isfinite(v) for v in (x, y, theta, stamp)):
        raise ValueError("non-finite pose or stamp")
    return Scan(line_no, ranges, (x, y, theta), stamp)


def read_log(path, warn):
    """(scans, front laser offset or None, malformed line count) of a CARMEN log."""
    scans, offset, malformed = [], None, 0
    with open_log(path) as f:
        for line_no, text in enumerate(f, start=1):
            fields = text.split()
            if not fields or fields[0].startswith("#"):
                continue
            if fields[0] == "PARAM" and len(fields) >= 3 and fields[1] == FRONT_OFFSET_PARAM:
                try:
                    offset = float(fields[2])
                except ValueError:
                    warn("%s:%d: PARAM %s '%s' is not a number; ignored" % (path, line_no, FRONT_OFFSET_PARAM,
                                                                             fields[2]))
                continue
            if fields[0] != "FLASER":
                continue
            try:
                scans.append(parse_flaser(fields, line_no))
            except ValueError as e:
                malformed += 1
                warn("%s:%d: malformed FLASER line skipped: %s" % (path, line_no, e))
    return scans, offset, malformed


def monotonic_stamps(scans):
    """Moves stamps that do not increase to 1 us after the previous one; returns how many were moved."""
    moved, last = 0, None
    for s in scans:
        if last is not None and s.stamp <= last:
            s.stamp = last + 1e-6
            moved += 1
        last = s.stamp
    return moved


def yaw_quaternion(yaw):
    from geometry_msgs.msg import Quaternion
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def laser_scan(scan, stamp, frame, no_return, range_min):
    from sensor_msgs.msg import LaserScan
    m = LaserScan()
    m.header.stamp = stamp
    m.header.frame_id = frame
    n = len(scan.ranges)
    m.angle_increment = math.pi / n
    m.angle_min = -math.pi / 2.0
    m.angle_max = m.angle_min + (n - 1) * m.angle_increment
    m.range_min = range_min
    m.range_max = no_return
    m.ranges = [float("inf") if r >= no_return else r for r in scan.ranges]
    return m


def transform(stamp, parent, child, x, y, z, yaw):
    from geometry_msgs.msg import TransformStamped
    t = TransformStamped()
    t.header.stamp = stamp
    t.header.frame_id = parent
    t.child_frame_id = child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
    t.transform.rotation = yaw_quaternion(yaw)
    return t


def write_bag(scans, out, args, offset):
    import rosbag
    import rospy
    from tf2_msgs.msg import TFMessage

    if not scans:
        return 0
    with rosbag.Bag(out, "w", compression=args.compression) as bag:
        t0 = rospy.Time.from_sec(scans[0].stamp)
        static = TFMessage([transform(t0, args.base_frame, args.laser_frame, offset, 0.0, args.laser_height, 0.0)])
        bag.write("/tf_static", static, t0)
        for s in scans:
            stamp = rospy.Time.from_sec(s.stamp)
            x, y, theta = s.pose
            # The log gives the laser's pose; base_link lies offset behind it.
            bx, by = x - offset * math.cos(theta), y - offset * math.sin(theta)
            bag.write("/tf", TFMessage([transform(stamp, args.map_frame, args.base_frame, bx, by, 0.0, theta)]), stamp)
            bag.write("/scan", laser_scan(s, stamp, args.laser_frame, args.no_return, args.range_min), stamp)
    return len(scans)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("log", help="CARMEN log, plain or .gz")
    p.add_argument("bag", help="the bag to write")
    p.add_argument("--first", type=int, default=0, help="skip this many valid scans first (0)")
    p.add_argument("--count", type=int, default=0, help="write at most this many scans (0: all)")
    p.add_argument("--no-return", type=float, default=None,
                   help="a reading at or above this is 'no return' and becomes +inf; also range_max [m] "
                        "(default: the log's largest reading)")
    p.add_argument("--range-min", type=float, default=0.0, help="LaserScan range_min [m] (0)")
    p.add_argument("--laser-height", type=float, default=0.2, help="laser above base_link [m] (0.2)")
    p.add_argument("--laser-offset", type=float, default=None,
                   help="laser ahead of base_link [m] (default: the log's PARAM robot_frontlaser_offset, else 0)")
    p.add_argument("--map-frame", default="map")
    p.add_argument("--base-frame", default="base_link")
    p.add_argument("--laser-frame", default="laser")
    p.add_argument("--compression", choices=["none", "bz2", "lz4"], default="bz2")
    args = p.parse_args(argv)
    if args.first < 0 or args.count < 0:
        p.error("--first and --count must be >= 0")
    if args.no_return is not None and (not (args.no_return > args.range_min >= 0.0) or
                                       not math.isfinite(args.no_return)):
        p.error("--no-return %g must be finite and > --range-min %g >= 0" % (args.no_return, args.range_min))
    if not math.isfinite(args.laser_height):
        p.error("--laser-height must be finite")

    def warn(msg):
        sys.stderr.write("carmen_to_bag: " + msg + "\n")

    try:
        scans, log_offset, malformed = read_log(args.log, warn)
    except (IOError, OSError, EOFError) as e:
        warn("cannot read %s: %s" % (args.log, e))
        return 1
    if not scans:
        warn("%s: no valid FLASER line" % args.log)
        return 1
    if args.no_return is None:
        args.no_return = max(  # over the whole log, not the part written
            r for s in scans for r in s.ranges)
        if not args.no_return > args.range_min:
            warn("%s: every reading is <= --range-min %g" % (args.log, args.range_min))
            return 1
    scans = scans[args.first:]
    if args.count:
        scans = scans[:args.count]
    if not scans:
        warn("%s: --first %d skips every one of the valid scans" % (args.log, args.first))
        return 1
    moved = monotonic_stamps(scans)
    offset = args.laser_offset if args.laser_offset is not None else (log_offset or 0.0)
    written = write_bag(scans, args.bag, args, offset)
    no_returns = sum(1 for s in scans for r in s.ranges if r >= args.no_return)
    beams = sum(len(s.ranges) for s in scans)
    sys.stderr.write("carmen_to_bag: wrote %s: %d scans over %.1f s, %d of %d readings no-return, %d stamps moved "
                     "forward, %d malformed lines skipped, laser offset %.3f m, no return at %g m\n"
                     % (args.bag, written, scans[-1].stamp - scans[0].stamp, no_returns, beams, moved, malformed,
                        offset, args.no_return))
    return 0


if __name__ == "__main__":
    sys.exit(main())
