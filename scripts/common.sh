# Shared by scripts/demo.sh and scripts/test.sh: Debian packages, the build workspace, the build.
# Sourced, not run. Needs bash.

OC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OC_WS="${OC_WS:-$OC_ROOT/.build/ws}"   # ignored by git (.gitignore)
OC_BUILD_TYPE="${OC_BUILD_TYPE:-Release}"

# Everything the package needs from Debian 12 to build, run and test (see docs/ros-setup notes in README).
OC_DEBS=(
  # toolchain and catkin
  g++ cmake make pkg-config python3 python3-catkin-pkg catkin rospack-tools rosbash
  # the ROS-free core, its tests and benchmarks
  libeigen3-dev libyaml-cpp-dev libstb-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev zlib1g-dev
  # online OctoMap mapping
  liboctomap-dev octomap-tools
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
)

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

# Builds the package into $OC_WS (a catkin workspace whose src/ links to the repository).
oc_build() {
  export PATH="/usr/bin:$PATH"   # catkin needs Debian's python3, not another one first on PATH
  mkdir -p "$OC_WS/src"
  ln -sfn "$OC_ROOT" "$OC_WS/src/online_coverage"
  oc_log "building in $OC_WS ($OC_BUILD_TYPE)"
  (cd "$OC_WS" && catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
      -DCMAKE_BUILD_TYPE="$OC_BUILD_TYPE" -j"${OC_JOBS:-2}" "$@")
}
