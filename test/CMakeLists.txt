# Tests: gtests (no roscore), Python unit tests, rostests (rostest starts a roscore) and launch-file checks.
# Included from the top-level CMakeLists.txt when CATKIN_ENABLE_TESTING is on.

find_package(rostest REQUIRED)
find_package(roslaunch REQUIRED)
find_package(Threads REQUIRED)

set(OC_TEST_DEFS
  MAPS_DIR="${PROJECT_SOURCE_DIR}/maps"
  TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data"
  COVERAGE_BENCH="$<TARGET_FILE:coverage_bench>"
  COVERAGE_SNAPSHOT="$<TARGET_FILE:coverage_snapshot>")

# oc_add_gtest(name [SOURCE file] [LIBS lib...] [DEPENDS target...]): <name>.cpp (or SOURCE), with the test data
# paths. (catkin_add_gtest ignores a TIMEOUT; run_rviz_xvfb.sh kills rviz after a fixed time itself.)
function(oc_add_gtest name)
  cmake_parse_arguments(arg "" "SOURCE" "LIBS;DEPENDS" ${ARGN})
  if(NOT arg_SOURCE)
    set(arg_SOURCE ${name}.cpp)
  endif()
  catkin_add_gtest(${name} ${arg_SOURCE})
  if(TARGET ${name})
    target_link_libraries(${name} ${arg_LIBS})
    target_compile_definitions(${name} PRIVATE ${OC_TEST_DEFS})
    if(arg_DEPENDS)
      add_dependencies(${name} ${arg_DEPENDS})
    endif()
  endif()
endfunction()

# oc_add_pyunit(name script [DEPENDS target...]): a Python unittest run with Debian's python3; it writes JUnit.
function(oc_add_pyunit name script)
  cmake_parse_arguments(arg "" "ENV" "DEPENDS" ${ARGN})
  catkin_run_tests_target("pyunit" ${name} "pyunit-${name}.xml"
    COMMAND "${arg_ENV} /usr/bin/python3 ${script} --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-${name}.xml"
    DEPENDENCIES ${arg_DEPENDS})
endfunction()

## The ROS-free core

foreach(t test_backtracking_points test_boustrophedon test_coverage test_dynamic_executor test_dynamic_scenario
          test_executor test_grid_growth test_map_io test_planners test_redirect test_resume test_run_json
          test_run_state)
  oc_add_gtest(${t} LIBS online_coverage_core)
endforeach()
# The offline reference, and coverage_bench --offline run as a user runs it.
oc_add_gtest(test_offline_reference LIBS online_coverage_core DEPENDS coverage_bench)
oc_add_gtest(test_plugins LIBS online_coverage_core ${catkin_LIBRARIES} DEPENDS online_coverage_planner_plugins)
if(TARGET test_plugins)
  target_include_directories(test_plugins PRIVATE ${catkin_INCLUDE_DIRS})
endif()

## Mapping

foreach(t test_coverage_area test_dynamic_laser test_mapping_laser test_mapping_projection test_mapping_sensor
          test_planar_ray test_range_noise test_scan_mapper test_strategy)
  oc_add_gtest(${t} LIBS online_coverage_mapping)
endforeach()
oc_add_gtest(test_mapping_coverage LIBS online_coverage_mapping Threads::Threads)

## Rendering

oc_add_gtest(test_render LIBS online_coverage_render DEPENDS coverage_snapshot)

## The command-line tools, run as a user runs them (subprocesses)

foreach(t test_bench_cli test_dynamic_bench)
  oc_add_gtest(${t} LIBS nlohmann_json::nlohmann_json DEPENDS coverage_bench)
  if(TARGET ${t})
    target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/include ${EIGEN3_INCLUDE_DIR})
    # the malloc coverage_bench must report (OC_JEMALLOC in the top CMakeLists.txt)
    target_compile_definitions(${t} PRIVATE OC_BENCH_MALLOC="$<IF:$<BOOL:${OC_JEMALLOC}>,jemalloc,glibc>")
  endif()
endforeach()
oc_add_gtest(test_hostile_inputs LIBS online_coverage_mapping DEPENDS coverage_bench)
oc_add_pyunit(test_carmen_to_bag ${PROJECT_SOURCE_DIR}/test/test_carmen_to_bag.py)
# scripts/make_maps.py and scripts/oc_maps: shapes, tiling, checks, the README template, --check on a stale copy.
oc_add_pyunit(test_make_maps ${PROJECT_SOURCE_DIR}/test/test_make_maps.py)
# scripts/check.sh (formatting, generated maps, file sizes) on a copy of the tree, clean and broken.
oc_add_pyunit(test_check_sh ${PROJECT_SOURCE_DIR}/test/test_check_sh.py)
get_filename_component(OC_TEST_WS "${CATKIN_DEVEL_PREFIX}" DIRECTORY)
oc_add_pyunit(test_demo_sh ${PROJECT_SOURCE_DIR}/test/cli/test_demo_sh.py ENV "OC_WS=${OC_TEST_WS}"
  DEPENDS online_coverage_nodelets coverage_watch)

## The ROS layer without a master

oc_add_gtest(test_param_reader LIBS online_coverage_params)
oc_add_gtest(test_visualization LIBS online_coverage_ros)
# config/*.yaml and the README's parameter table against the params structs' defaults.
oc_add_gtest(test_ros_params LIBS online_coverage_ros)
if(TARGET test_ros_params)
  target_compile_definitions(test_ros_params PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

## rviz: the panel with rviz/coverage.rviz under Xvfb and a private roscore (skipped when xvfb-run is missing)

oc_add_gtest(test_rviz_panel SOURCE rviz/test_rviz_panel.cpp LIBS online_coverage_core
  DEPENDS online_coverage_rviz ${PROJECT_NAME}_generate_messages_py)
if(TARGET test_rviz_panel)
  target_compile_definitions(test_rviz_panel PRIVATE RVIZ_CONFIG="${PROJECT_SOURCE_DIR}/rviz/coverage.rviz"
    RUN_RVIZ_SCRIPT="${PROJECT_SOURCE_DIR}/test/rviz/run_rviz_xvfb.sh"
    DEVEL_PYTHONPATH="${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}")
endif()
# Load generator for measuring rviz's frame rate on a large run (README, rviz); not installed.
add_executable(publish_large_run EXCLUDE_FROM_ALL rviz/publish_large_run.cpp)
target_link_libraries(publish_large_run online_coverage_ros)

## Launch files: the package's own are checked from the top-level CMakeLists.txt (the check's name is its path)

roslaunch_add_file_check(rostest USE_TEST_DEPENDENCIES)

## rostests

foreach(t test_coverage_run test_bag_mode test_ros_errors test_services test_dynamic_run)
  add_executable(${t} EXCLUDE_FROM_ALL ros/${t}.cpp)
  target_link_libraries(${t} online_coverage_ros ${GTEST_LIBRARIES})
  target_include_directories(${t} PRIVATE ${GTEST_INCLUDE_DIRS})
  add_dependencies(tests ${t})
endforeach()
target_compile_definitions(test_ros_errors PRIVATE COVERAGE_NODE="$<TARGET_FILE:coverage_node>"
  SIMULATED_ROBOT_NODE="$<TARGET_FILE:simulated_robot_node>" MAPS_DIR="${PROJECT_SOURCE_DIR}/maps")

# oc_add_demo_test(name arg...): rostest/demo.test (the simulated robot and the coverage nodelet) with args.
function(oc_add_demo_test name)
  add_rostest(rostest/demo.test ARGS ${ARGN} test_name:=${name}
    DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
endfunction()

foreach(planner AStar AStarSPT DStarLite TWPS)
  oc_add_demo_test(coverage_run_${planner} planner:=online_coverage/${planner})
endforeach()
# The same run driven through the simulated robot's move_base action server instead of the goal topic.
oc_add_demo_test(coverage_run_TWPS_move_base planner:=online_coverage/TWPS use_move_base:=true)
# A base tolerance (0.25 m) larger than the robot's radius (0.1 m) and even than a tile: the robot stops
# short of most goals, which are retried and reported unreachable; the run must still end, accounted for.
oc_add_demo_test(coverage_run_xy_tolerance use_move_base:=true xy_goal_tolerance:=0.25 max_unreachable:=-1
  min_rate:=0.0)
# Through move_base at 100x (scripts/demo.sh's speed): the simulated clock steps 0.5 s per update, and a success
# judged on the tf pose of before the step looked like a lane's end not swept ("stopped short"): the map1 demo drove
# 2.4 times as far. A success now waits for a pose newer than itself, so no try may fail.
# (0.25 m driven per update there, more than a tile: the driven path has 284-285 poses for 290 tiles.)
oc_add_demo_test(coverage_run_move_base_100x use_move_base:=true speed:=100 max_goal_failures:=0
  path_poses_per_tile:=0.8)
# Injected aborts, a robot pushed off its path by someone else's goals, and a pause.
oc_add_demo_test(coverage_run_abort_every use_move_base:=true abort_every:=5)
oc_add_demo_test(coverage_run_pushed scenario:=push progress_timeout:=5.0)
oc_add_demo_test(coverage_run_paused scenario:=pause)
# The laser 8 cm ahead of base_link and 3 cm to the right, as on many robots: the scans' origin comes from the
# tf base_link -> laser that the simulated robot publishes, and the coverage must be as complete as at the centre.
oc_add_demo_test(coverage_run_laser_offset mount_x:=0.08 mount_y:=-0.03)
# No grid arguments: the tile grid grows from the robot's tile, and every reachable tile of the TurtleBot3
# world must be covered (a fixed 15 m grid at [-1, -1] would cut it: 227 of 417 tiles).
oc_add_demo_test(coverage_run_turtlebot3_grow map:=${PROJECT_SOURCE_DIR}/test/data/turtlebot3_world.yaml
  min_rate:=1.0)
# A coverage polygon on the left two thirds of the map: nothing outside is covered, and (almost) every reachable
# tile inside is. Not all: a beam grazing a wall's corner can put a hit in the free voxel beside it, and with
# ~clear_obstacles false that tile stays an obstacle. It happened in 1 or 2 of 195 tiles in about half of the runs
# on a loaded machine (the failure message lists the tiles: all beside a corner), so 0.98 as the other
# scenarios' 0.97, not 1.0.
oc_add_demo_test(coverage_run_area scenario:=area min_rate:=0.98)

add_rostest(rostest/bag.test DEPENDENCIES test_bag_mode online_coverage_nodelets)
# The short real bag replayed twice: the same OctoMap, no scan rejected or dropped, free tiles in range.
add_rostest(rostest/bag_replay.test DEPENDENCIES online_coverage_nodelets ${PROJECT_NAME}_generate_messages_py)
# A person walking across the robot's lanes on the u-trap: complete, nothing hit, every free tile covered.
add_rostest(rostest/person_crossing.test DEPENDENCIES test_dynamic_run online_coverage_nodelets
  online_coverage_planner_plugins)
# SIGKILL of the manager mid-run, relaunch with resume:=true (the test node runs both launches).
add_rostest(rostest/resume.test DEPENDENCIES online_coverage_nodelets online_coverage_planner_plugins
  ${PROJECT_NAME}_generate_messages_py)
add_rostest(rostest/errors.test DEPENDENCIES test_ros_errors coverage_node simulated_robot_node)
# Every service of the nodelet, with a prior and a cloud fed in, on a robot standing still.
add_rostest(rostest/services.test DEPENDENCIES test_services coverage_node online_coverage_planner_plugins)
# rostopic echo / rosservice call / rospack find / rosrun as a user types them, against a running demo.
add_rostest(rostest/cli.test DEPENDENCIES online_coverage_nodelets coverage_bench ${PROJECT_NAME}_generate_messages_py)

## The sanitizer build: scripts/test.sh --sanitize passes its list of gtests; one target builds them all in
## parallel (several goals on catkin_make's command line are built one after the other).

if(OC_SANITIZE_TESTS)
  add_custom_target(oc_sanitize_tests)
  add_dependencies(oc_sanitize_tests coverage_bench coverage_snapshot ${OC_SANITIZE_TESTS})
endif()
