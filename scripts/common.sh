# Shared by scripts/demo.sh and scripts/test.sh: Debian packages, the build workspace, the build.
# Sourced, not run. Needs bash.

OC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OC_WS="${OC_WS:-$OC_ROOT/.build/ws}"   # ignored by git (.gitignore)
OC_BUILD_TYPE="${OC_BUILD_TYPE:-Release}"
# Build trees other than $OC_WS (test.sh --sanitize's, test.sh --colcon's) live outside the repository: rosrun
# looks for an executable everywhere below the package's directory (find -L), and with a second build tree there
# it finds two coverage_bench and asks which one to run. One folder per checkout.
OC_SCRATCH="${OC_SCRATCH:-${TMPDIR:-/tmp}/online_coverage-$(printf '%s' "$OC_ROOT" | md5sum | cut -c1-8)}"

# Everything the package needs from Debian 12 to build, run and test (see docs/ros-setup notes in README).
OC_DEBS=(
  # toolchain and catkin
  g++ cmake make pkg-config python3 python3-catkin-pkg catkin rospack-tools rosbash
  # the ROS-free core, its tests and benchmarks
  libeigen3-dev libyaml-cpp-dev libstb-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev zlib1g-dev
  # online OctoMap mapping
  liboctomap-dev octomap-tools
  # the malloc of coverage_bench and coverage_node (OctoMap's many small nodes; CMakeLists.txt, OC_JEMALLOC)
  libjemalloc-dev
  # offscreen snapshots
  libosmesa6-dev libfreetype-dev fonts-dejavu-core libpng-dev imagemagick
  # the ROS layer: roscpp, nodelet, pluginlib, tf2, messages, actionlib
  ros-core-dev libroscpp-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev libclass-loader-dev
  libtf2-dev libtf2-ros-dev libtf2-geometry-msgs-dev libmessage-filters-dev libactionlib-dev
  libstd-msgs-dev libstd-srvs-dev libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev
  libvisualization-msgs-dev libmove-base-msgs-dev libros-rosgraph-msgs-dev ros-message-generation
  # launch, bags, rostest
  python3-roslaunch python3-rosbag librosbag-dev python3-rostest librostest-dev python3-rostopic python3-rosnode
  python3-rospy python3-std-msgs
  # scripts/carmen_to_bag.py (writes LaserScan and tf messages from Python)
  python3-sensor-msgs python3-geometry-msgs python3-tf2-msgs python3-rosunit
  # test/ros/test_bag_replay.py (the real-bag replay rostest)
  python3-nav-msgs python3-std-srvs
  # the rviz panel (Qt5, librviz) and its Xvfb test
  librviz-dev rviz qtbase5-dev xvfb xauth x11-apps
  # the README's commands: rosservice call, rostopic echo of every published type, rosrun tf tf_echo, octovis
  # (test/cli/test_cli_commands.py runs some of them as a user types them)
  python3-rosservice python3-rosmsg python3-rosparam python3-rosgraph-msgs python3-actionlib-msgs
  python3-visualization-msgs python3-move-base-msgs tf-tools octovis
  # scripts/make_maps.py (the maps and their README; test/test_make_maps.py)
  python3-numpy python3-pil
)

# Only for scripts/check.sh (the formatting check; .clang-format is written for clang-format 14, Debian 12's).
OC_CHECK_DEBS=(clang-format)

# Only for scripts/test.sh --sanitize and scripts/fuzz.sh (libFuzzer and the sanitizer runtimes of clang).
OC_SANITIZE_DEBS=(clang libclang-rt-14-dev)

oc_log() { printf '[online_coverage] %s\n' "$*" >&2; }

# Installs the packages of OC_DEBS (or the packages given) that are missing (as root, from Debian's archive).
oc_install_deps() {
  local missing=() p
  [ $# -gt 0 ] || set -- "${OC_DEBS[@]}"
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    oc_log "missing Debian packages: ${missing[*]}"
    oc_log "install them as root: apt-get install --no-install-recommends ${missing[*]}"
    return 1
  fi
  oc_log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q >/dev/null || { oc_log "apt-get update failed"; return 1; }
  apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null || { oc_log "apt-get install failed"; return 1; }
}

# Builds the package into $OC_WS with catkin_make, the repository itself as the source space (catkin_make
# --source), so the workspace holds no link back to the repository: a link there made rosrun's `find -L`
# report "File system loop detected". Arguments go to catkin_make (targets, -D options).
# The full output goes to $OC_BUILD_LOG (default $OC_WS/build.log); stderr gets the log's name, a line per
# stage (configure, generate, compile) and the progress every 10 %, and on failure the errors and the log's tail.
oc_build() {
  export PATH="/usr/bin:$PATH"   # catkin needs Debian's python3, not another one first on PATH
  mkdir -p "$OC_WS"
  oc_ws_migrate
  local log="${OC_BUILD_LOG:-$OC_WS/build.log}" rc
  oc_log "building in $OC_WS ($OC_BUILD_TYPE${*:+; $*}); full log: $log"
  # PYTHONUNBUFFERED: catkin_make (Python) would otherwise pass make's lines on in 4 KiB blocks.
  (cd "$OC_WS" && PYTHONUNBUFFERED=1 catkin_make --source "$OC_ROOT" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
      -DPython3_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE="$OC_BUILD_TYPE" -j"${OC_JOBS:-2}" "$@") 2>&1 \
    | tee "$log" | oc_build_progress
  rc=${PIPESTATUS[0]}
  if [ "$rc" -ne 0 ]; then
    grep -E 'error:|Error [0-9]+|CMake Error' "$log" | head -n 20 >&2
    tail -n 30 "$log" >&2
    oc_log "build failed (exit $rc); full log: $log"
  fi
  return "$rc"
}

# Filters catkin_make's output (stdin) to a few lines on stderr: the stages and make's [NN%] every 10 %.
# (bash rather than awk: mawk reads a pipe in blocks, so its lines came late.)
oc_build_progress() {
  local line pct next=0 start=$SECONDS re='^\[ *([0-9]+)%\]'
  while IFS= read -r line; do
    case "$line" in
      "-- Configuring done"*) oc_log "build: configured ($((SECONDS - start)) s)" ;;
      "-- Generating done"*) oc_log "build: makefiles generated ($((SECONDS - start)) s)" ;;
      '#### Running command: "make cmake_check_build_system'*) ;;
      '#### Running command: "make'*) oc_log "build: compiling ($((SECONDS - start)) s)" ;;
    esac
    if [[ "$line" =~ $re ]]; then
      pct=$((10#${BASH_REMATCH[1]}))
      if [ "$pct" -ge "$next" ]; then
        oc_log "build: $pct % ($((SECONDS - start)) s)"
        next=$(((pct / 10 + 1) * 10))
      fi
    fi
  done
}

# A workspace made by an earlier oc_build had src/online_coverage -> the repository (the loop above): drop the
# link, and the build and devel spaces when CMake's cache names another source directory (a full rebuild, once).
oc_ws_migrate() {
  local old
  for old in "$OC_ROOT/.build/ws-sanitize" "$OC_ROOT/.build/colcon"; do   # now under $OC_SCRATCH
    if [ -d "$old" ] && [ "$(realpath -m "$old")" != "$(realpath -m "$OC_WS")" ]; then
      oc_log "removing the build tree $old (now in $OC_SCRATCH: inside the repository it made rosrun ambiguous)"
      rm -rf "$old"
    fi
  done
  if [ -L "$OC_WS/src/online_coverage" ]; then
    rm -f "$OC_WS/src/online_coverage"
    rmdir "$OC_WS/src" 2>/dev/null || true
  fi
  local cache="$OC_WS/build/CMakeCache.txt" home
  [ -f "$cache" ] || return 0
  home="$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$cache")"
  if [ -n "$home" ] && [ "$(realpath -m "$home")" != "$(realpath -m "$OC_ROOT")" ]; then
    oc_log "$OC_WS was configured for the source $home, not $OC_ROOT: rebuilding it from scratch"
    rm -rf "$OC_WS/build" "$OC_WS/devel"
  fi
}
