#!/usr/bin/env bash
# Reproduces rviz's crash on Ctrl-C while a large run is published: a roscore on port 11418,
# publish_large_run 1000 1000 2, then N times rviz with $CONFIG under gdb and Xvfb, SIGINT after SECS seconds;
# prints CRASH (gdb saw a signal; the log has every thread's backtrace) or how rviz exited, per run.
#   PUBLISH_LARGE_RUN=... CONFIG=rviz/coverage.rviz test/rviz/repeat_sigint.sh OUTDIR N SECS
# Needs a sourced workspace, gdb, xvfb-run. Not a test: a measurement tool (README, rviz).
set -u
OUT=$1; N=$2; SECS=$3
mkdir -p $OUT
export ROS_MASTER_URI=http://127.0.0.1:11418 ROS_HOSTNAME=127.0.0.1 ROS_HOME=$OUT/ros_home ROS_LOG_DIR=$OUT/ros_home/log
roscore -p 11418 > $OUT/roscore.log 2>&1 & CORE=$!
sleep 4
stdbuf -oL $PUBLISH_LARGE_RUN 1000 1000 2 > $OUT/pub.log 2>&1 & PUB=$!
for _ in $(seq 60); do grep -q "publishing at" $OUT/pub.log && break; sleep 1; done
for i in $(seq 1 $N); do
  xvfb-run -a -s "-screen 0 1280x720x24" bash -c '
    gdb -q -batch -ex "handle SIGINT nostop noprint pass" -ex "handle SIGPIPE nostop noprint pass" -ex run -ex "info signals SIGSEGV" -ex "thread apply all bt 30" --args rviz -d "$1" > "$2" 2>&1 &
    G=$!
    sleep "$3"
    RV=$(pgrep -P $G -x rviz)
    kill -INT $RV
    for _ in $(seq 1 60); do kill -0 $G 2>/dev/null || break; sleep 0.5; done
    kill -0 $G 2>/dev/null && { echo HANG >> "$2"; kill -KILL $RV; }
    wait $G' _ "$CONFIG" "$OUT/run$i.log" "$SECS"
  if grep -q 'received signal' $OUT/run$i.log; then echo "run $i: CRASH"; else echo "run $i: $(grep -o 'exited.*' $OUT/run$i.log | tail -1)"; fi
done
kill -INT $PUB; wait $PUB; kill -INT $CORE; wait $CORE
