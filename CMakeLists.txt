cmake_minimum_required(VERSION 3.16)
project(online_coverage)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

set(OC_ROS_COMPONENTS
  roscpp nodelet pluginlib class_loader tf2 tf2_ros tf2_geometry_msgs message_filters actionlib
  std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs visualization_msgs move_base_msgs rosgraph_msgs)
find_package(catkin REQUIRED COMPONENTS ${OC_ROS_COMPONENTS} message_generation)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)

# Every rostest runs through catkin's cached environment (env_cached.sh), a snapshot of the devel space's
# setup taken by find_package(catkin): it puts the devel space's Python directory on PYTHONPATH only if that
# directory existed then. In a fresh build tree (colcon build, or a first catkin_make) it did not, so the
# Python test nodes could not import the generated online_coverage.msg. Create it and take the snapshot again,
# as catkin_python_setup() does for a package with a setup.py (before generate_messages(), which creates it too).
if(NOT EXISTS "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}")
  file(MAKE_DIRECTORY "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}")
  safe_execute_process(COMMAND ${GENERATE_ENVIRONMENT_CACHE_COMMAND})
endif()
add_message_files(FILES CoverageStatus.msg)
add_service_files(FILES Configure.srv)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES online_coverage_core online_coverage_mapping online_coverage_render online_coverage_ros online_coverage_params
  CATKIN_DEPENDS ${OC_ROS_COMPONENTS} message_runtime
  DEPENDS EIGEN3
)

# ---- The ROS-free core: model, map loading, sensing, coverage loop, planners, run records ----
add_library(online_coverage_core
  src/core/backtracking_points.cpp
  src/core/coverage.cpp
  src/core/coverage_model.cpp
  src/core/grid_search.cpp
  src/core/map_io.cpp
  src/core/ground_truth.cpp
  src/core/ascii_map.cpp
  src/core/reachability.cpp
  src/core/map_generator.cpp
  src/core/backtracking_planner.cpp
  src/core/planners.cpp
  src/core/astar.cpp
  src/core/dstar_lite.cpp
  src/core/twps.cpp
  src/core/run.cpp
  src/core/run_json.cpp
  src/core/executor.cpp
  src/core/executor_obstacles.cpp
  src/core/executor_lanes.cpp
  src/core/executor_backtrack.cpp
  src/core/run_state.cpp
  src/core/run_state_json.cpp
  src/core/sensor.cpp
  src/core/limits.cpp
  src/core/coverage_area.cpp
  src/core/strategy.cpp
  src/core/scenario.cpp
)
find_package(Boost REQUIRED)  # Boost.Geometry (header-only) for the coverage polygon
target_include_directories(online_coverage_core PUBLIC include ${EIGEN3_INCLUDE_DIR} ${STB_INCLUDE_DIR}
                           PRIVATE ${Boost_INCLUDE_DIRS})
find_package(ZLIB REQUIRED)  # bounds a PNG's inflated size before stb_image decodes it
target_link_libraries(online_coverage_core PUBLIC ${STB_LIBRARY} yaml-cpp PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)

# ---- The pluginlib exports of the planners (loaded by pluginlib, linked by nobody) ----
add_library(online_coverage_planner_plugins src/plugins/planner_plugins.cpp)
target_include_directories(online_coverage_planner_plugins PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(online_coverage_planner_plugins online_coverage_core ${catkin_LIBRARIES})

# ---- The benchmark CLI: runs without a ROS master ----
add_executable(coverage_bench src/tools/coverage_bench.cpp src/tools/bench_table.cpp src/tools/bench_sensors.cpp
  src/tools/bench_dynamic.cpp src/tools/bench_json_stream.cpp src/tools/bench_options.cpp src/tools/cli_args.cpp)
target_link_libraries(coverage_bench online_coverage_core nlohmann_json::nlohmann_json)
target_compile_definitions(coverage_bench PRIVATE ONLINE_COVERAGE_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps")

# Google Benchmark micro-benchmarks (optional: libbenchmark-dev)
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(coverage_microbench src/tools/coverage_microbench.cpp)
  target_link_libraries(coverage_microbench online_coverage_core benchmark::benchmark)
  target_compile_definitions(coverage_microbench PRIVATE ONLINE_COVERAGE_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps")
endif()

install(TARGETS online_coverage_core online_coverage_planner_plugins
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS coverage_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(FILES planner_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY maps DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- The ROS layer: the coverage and simulated-robot classes, their nodelets and nodes ----
add_library(online_coverage_ros
  src/ros/conversions.cpp
  src/ros/coverage_ros.cpp
  src/ros/coverage_ros_goals.cpp
  src/ros/coverage_ros_mapping.cpp
  src/ros/coverage_ros_params.cpp
  src/ros/coverage_ros_services.cpp
  src/ros/simulated_robot.cpp
  src/ros/simulated_robot_goals.cpp
  src/ros/simulated_robot_params.cpp
  src/ros/visualization.cpp
)
target_include_directories(online_coverage_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(online_coverage_ros PUBLIC online_coverage_core online_coverage_mapping online_coverage_render
  ${catkin_LIBRARIES})
add_dependencies(online_coverage_ros ${PROJECT_NAME}_generate_messages_cpp)

add_library(online_coverage_nodelets src/nodelets/coverage_nodelet.cpp src/nodelets/simulated_robot_nodelet.cpp)
target_link_libraries(online_coverage_nodelets online_coverage_ros)

foreach(node coverage_node simulated_robot_node coverage_watch)
  add_executable(${node} src/nodes/${node}.cpp)
  target_link_libraries(${node} online_coverage_ros)
endforeach()

install(TARGETS online_coverage_ros online_coverage_nodelets coverage_node simulated_robot_node coverage_watch
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- Tests (gtest; no roscore needed) ----
if(CATKIN_ENABLE_TESTING)
  set(OC_TEST_DEFS MAPS_DIR="${PROJECT_SOURCE_DIR}/maps" TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data"
      COVERAGE_BENCH="$<TARGET_FILE:coverage_bench>")
  foreach(t test_map_io test_backtracking_points test_boustrophedon test_planners test_coverage test_run_json
            test_redirect test_executor test_run_state test_resume test_grid_growth test_dynamic_scenario
            test_dynamic_executor)
    catkin_add_gtest(${t} test/${t}.cpp)
    if(TARGET ${t})
      target_link_libraries(${t} online_coverage_core)
      target_compile_definitions(${t} PRIVATE ${OC_TEST_DEFS})
    endif()
  endforeach()
  catkin_add_gtest(test_plugins test/test_plugins.cpp)
  if(TARGET test_plugins)
    target_include_directories(test_plugins PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(test_plugins online_coverage_core ${catkin_LIBRARIES})
    add_dependencies(test_plugins online_coverage_planner_plugins)
  endif()
  catkin_add_gtest(test_dynamic_bench test/test_dynamic_bench.cpp)
  if(TARGET test_dynamic_bench)
    target_include_directories(test_dynamic_bench PRIVATE include ${EIGEN3_INCLUDE_DIR})
    target_link_libraries(test_dynamic_bench nlohmann_json::nlohmann_json)
    target_compile_definitions(test_dynamic_bench PRIVATE ${OC_TEST_DEFS})
    add_dependencies(test_dynamic_bench coverage_bench)
  endif()
  catkin_add_gtest(test_bench_cli test/test_bench_cli.cpp)
  if(TARGET test_bench_cli)
    target_include_directories(test_bench_cli PRIVATE include ${EIGEN3_INCLUDE_DIR})
    target_compile_definitions(test_bench_cli PRIVATE ${OC_TEST_DEFS})
    add_dependencies(test_bench_cli coverage_bench)
  endif()
endif()

# ---- Online OctoMap mapping (issue 3) ----
# Simulated laser, online OcTree, incremental OctoMap -> tile projection, OctoMap files (ROS-free).
find_package(octomap REQUIRED)
add_library(online_coverage_mapping
  src/mapping/laser_scanner.cpp
  src/mapping/online_map.cpp
  src/mapping/tile_projection.cpp
  src/mapping/laser_sensor.cpp
  src/mapping/scan_mapper.cpp
  src/mapping/octomap_io.cpp
)
target_include_directories(online_coverage_mapping PUBLIC include ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(online_coverage_mapping PUBLIC online_coverage_core ${OCTOMAP_LIBRARIES})
target_link_libraries(coverage_bench online_coverage_mapping)
install(TARGETS online_coverage_mapping
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  foreach(t test_mapping_laser test_mapping_projection test_mapping_sensor test_mapping_coverage test_scan_mapper
            test_coverage_area test_strategy test_dynamic_laser)
    catkin_add_gtest(${t} test/${t}.cpp)
    if(TARGET ${t})
      target_link_libraries(${t} online_coverage_mapping)
      target_compile_definitions(${t} PRIVATE MAPS_DIR="${PROJECT_SOURCE_DIR}/maps"
                                              TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data")
    endif()
  endforeach()
  if(TARGET test_mapping_coverage)
    find_package(Threads REQUIRED)
    target_link_libraries(test_mapping_coverage Threads::Threads)
  endif()
endif()
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(mapping_bench src/tools/mapping_bench.cpp)
  target_link_libraries(mapping_bench online_coverage_mapping benchmark::benchmark)
  target_compile_definitions(mapping_bench PRIVATE ONLINE_COVERAGE_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps")
endif()
# The execution layer against a kinematic robot, in simulated time (no ROS): lanes against stop and go.
add_executable(execution_bench src/tools/execution_bench.cpp)
target_link_libraries(execution_bench online_coverage_mapping)
install(TARGETS execution_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# ---- end of online OctoMap mapping (issue 3) ----

# ---- Offscreen snapshots (issue 5) ----
# ROS-free rendering of a run into an OSMesa context (no display), FreeType text, libpng output.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(OC_FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(OC_PNG REQUIRED IMPORTED_TARGET libpng)
add_library(online_coverage_render
  src/render/snapshot.cpp
  src/render/snapshot_render.cpp
  src/render/raster.cpp
  src/render/labels.cpp
  src/render/osmesa_api.cpp
  src/render/text.cpp
  src/render/png.cpp
)
# libOSMesa is dlopen'ed at run time (src/render/osmesa_api.h): its headers are needed, not its link.
target_include_directories(online_coverage_render PUBLIC include PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(online_coverage_render PUBLIC online_coverage_core
  PRIVATE PkgConfig::OC_FREETYPE PkgConfig::OC_PNG ${CMAKE_DL_LIBS})
add_executable(coverage_snapshot src/tools/coverage_snapshot.cpp src/tools/cli_args.cpp)
target_link_libraries(coverage_snapshot online_coverage_render)
target_link_libraries(coverage_bench online_coverage_render)
install(TARGETS online_coverage_render
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS coverage_snapshot RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_render test/test_render.cpp)
  if(TARGET test_render)
    target_link_libraries(test_render online_coverage_render)
    target_compile_definitions(test_render PRIVATE MAPS_DIR="${PROJECT_SOURCE_DIR}/maps"
      TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/test/data" COVERAGE_SNAPSHOT="$<TARGET_FILE:coverage_snapshot>")
    add_dependencies(test_render coverage_snapshot)
  endif()
endif()
# ---- end of offscreen snapshots (issue 5) ----

# ---- rostest integration tests of the ROS layer (need a roscore, which rostest starts) ----
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/demo.launch)
  roslaunch_add_file_check(launch/record.launch)
  roslaunch_add_file_check(launch/coverage.launch)
  roslaunch_add_file_check(launch/bag.launch bag:=${PROJECT_SOURCE_DIR}/test/data/u_trap.bag)
  roslaunch_add_file_check(test/rostest USE_TEST_DEPENDENCIES)
  foreach(t test_coverage_run test_bag_mode test_ros_errors test_services test_dynamic_run)
    add_executable(${t} EXCLUDE_FROM_ALL test/ros/${t}.cpp)
    target_link_libraries(${t} online_coverage_ros ${GTEST_LIBRARIES})
    target_include_directories(${t} PRIVATE ${GTEST_INCLUDE_DIRS})
    add_dependencies(tests ${t})
  endforeach()
  foreach(planner AStar AStarSPT DStarLite TWPS)
    add_rostest(test/rostest/demo.test ARGS planner:=online_coverage/${planner} test_name:=coverage_run_${planner}
      DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
  endforeach()
  # The same run driven through the simulated robot's move_base action server instead of the goal topic.
  add_rostest(test/rostest/demo.test ARGS planner:=online_coverage/TWPS use_move_base:=true
    test_name:=coverage_run_TWPS_move_base DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
  # Execution on a robot stack: move_base's tolerance, injected aborts, a robot pushed off its path by
  # someone else's goals, and a pause.
  # A base tolerance (0.25 m) larger than the robot's radius (0.1 m) and even than a tile: the robot stops
  # short of most goals, which are retried and reported unreachable; the run must still end, accounted for.
  add_rostest(test/rostest/demo.test ARGS use_move_base:=true xy_goal_tolerance:=0.25 max_unreachable:=-1
    min_rate:=0.0 test_name:=coverage_run_xy_tolerance DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
  add_rostest(test/rostest/demo.test ARGS use_move_base:=true abort_every:=5
    test_name:=coverage_run_abort_every DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
  add_rostest(test/rostest/demo.test ARGS scenario:=push progress_timeout:=5.0
    test_name:=coverage_run_pushed DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
  add_rostest(test/rostest/demo.test ARGS scenario:=pause
    test_name:=coverage_run_paused DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
  # issue 11: no grid arguments, so the tile grid grows from the robot's tile; every reachable tile of the
  # TurtleBot3 world must be covered (the default 15 m grid at [-1, -1] used to cut it: 227 of 417 tiles).
  add_rostest(test/rostest/demo.test ARGS map:=${PROJECT_SOURCE_DIR}/test/data/turtlebot3_world.yaml min_rate:=1.0
    test_name:=coverage_run_turtlebot3_grow DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
  # issue 10: a coverage polygon on the left two thirds of the map: nothing outside is covered.
  add_rostest(test/rostest/demo.test ARGS scenario:=area min_rate:=1.0
    test_name:=coverage_run_area DEPENDENCIES test_coverage_run online_coverage_nodelets coverage_watch)
  # issue 13: a person walking across the robot's lanes on u_trap: complete, nothing hit, every free tile covered.
  add_rostest(test/rostest/person_crossing.test DEPENDENCIES test_dynamic_run online_coverage_nodelets
    online_coverage_planner_plugins)
  add_rostest(test/rostest/bag.test DEPENDENCIES test_bag_mode online_coverage_nodelets)
  # issue 9: SIGKILL of the manager mid-run, relaunch with resume:=true (the test node runs both launches).
  add_rostest(test/rostest/resume.test DEPENDENCIES online_coverage_nodelets online_coverage_planner_plugins
    online_coverage_generate_messages_py)
  target_compile_definitions(test_ros_errors PRIVATE COVERAGE_NODE="$<TARGET_FILE:coverage_node>"
    SIMULATED_ROBOT_NODE="$<TARGET_FILE:simulated_robot_node>" MAPS_DIR="${PROJECT_SOURCE_DIR}/maps")
  add_rostest(test/rostest/errors.test DEPENDENCIES test_ros_errors coverage_node simulated_robot_node)
  # Every service of the nodelet, with a prior and a cloud fed in, on a robot standing still.
  add_rostest(test/rostest/services.test DEPENDENCIES test_services coverage_node online_coverage_planner_plugins)
endif()

# ---- rviz panel (issue 5) ----
# online_coverage/CoveragePanel: live CoverageStatus and the nodelet's ~configure/~reset/~snapshot in rviz.
# rviz is a catkin package; its own find_package keeps catkin_* of the top-level call untouched.
find_package(rviz REQUIRED)
find_package(Qt5 REQUIRED COMPONENTS Widgets)
# coverage_panel.cpp includes the moc output of coverage_panel.h itself.
add_library(online_coverage_rviz src/rviz/coverage_panel.cpp src/rviz/coverage_panel_calls.cpp
  src/rviz/coverage_panel_legend.cpp include/online_coverage/rviz/coverage_panel.h)
set_target_properties(online_coverage_rviz PROPERTIES AUTOMOC ON)
target_include_directories(online_coverage_rviz PRIVATE include ${catkin_INCLUDE_DIRS} ${rviz_INCLUDE_DIRS})
target_link_libraries(online_coverage_rviz online_coverage_core ${rviz_LIBRARIES} Qt5::Widgets ${catkin_LIBRARIES})
add_dependencies(online_coverage_rviz ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS online_coverage_rviz
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES rviz_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  # rviz with rviz/coverage.rviz under Xvfb and a private roscore (skipped when xvfb-run is missing).
  catkin_add_gtest(test_rviz_panel test/rviz/test_rviz_panel.cpp TIMEOUT 120)
  if(TARGET test_rviz_panel)
    target_link_libraries(test_rviz_panel online_coverage_core)
    target_compile_definitions(test_rviz_panel PRIVATE RVIZ_CONFIG="${PROJECT_SOURCE_DIR}/rviz/coverage.rviz"
      RUN_RVIZ_SCRIPT="${PROJECT_SOURCE_DIR}/test/rviz/run_rviz_xvfb.sh"
      DEVEL_PYTHONPATH="${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}")
    add_dependencies(test_rviz_panel online_coverage_rviz ${PROJECT_NAME}_generate_messages_py)
  endif()
endif()
# ---- end of rviz panel ----

# ---- Real laser data (issue 10) ----
# scripts/carmen_to_bag.py: CARMEN logs -> bags; its unit test runs with Debian's python3 (rosunit writes JUnit).
install(PROGRAMS scripts/carmen_to_bag.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_run_tests_target("pyunit" test_carmen_to_bag "pyunit-test_carmen_to_bag.xml"
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/test_carmen_to_bag.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_carmen_to_bag.xml")
  # scripts/make_maps.py and scripts/oc_maps: shapes, tiling, checks, the README template, --check on a stale copy.
  catkin_run_tests_target("pyunit" test_make_maps "pyunit-test_make_maps.xml"
    COMMAND "/usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/test_make_maps.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_make_maps.xml")
  # The short real bag replayed twice: the same OctoMap, no scan rejected or dropped, free tiles in range.
  add_rostest(test/rostest/bag_replay.test DEPENDENCIES online_coverage_nodelets ${PROJECT_NAME}_generate_messages_py)
endif()
# ---- end of real laser data ----
# ---- Hardening (issue 12): hostile-input fixtures, the loaders' budget ----
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_hostile_inputs test/test_hostile_inputs.cpp)
  if(TARGET test_hostile_inputs)
    target_link_libraries(test_hostile_inputs online_coverage_mapping)
    target_compile_definitions(test_hostile_inputs PRIVATE ${OC_TEST_DEFS})
    add_dependencies(test_hostile_inputs coverage_bench)
  endif()
endif()
# Typed private parameters (a wrong type is an error naming the parameter; unknown names are warned about).
add_library(online_coverage_params src/ros/param_reader.cpp)
target_include_directories(online_coverage_params PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(online_coverage_params PUBLIC ${catkin_LIBRARIES})
target_link_libraries(online_coverage_ros PUBLIC online_coverage_params)
install(TARGETS online_coverage_params
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_param_reader test/test_param_reader.cpp)
  if(TARGET test_param_reader)
    target_link_libraries(test_param_reader online_coverage_params)
  endif()
  # config/*.yaml and the README's parameter table against the params structs' defaults (no master).
  catkin_add_gtest(test_ros_params test/test_ros_params.cpp)
  if(TARGET test_ros_params)
    target_link_libraries(test_ros_params online_coverage_ros)
    target_compile_definitions(test_ros_params PRIVATE SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
endif()
# scripts/test.sh --sanitize passes its list of gtests: one target builds them all in parallel (several
# goals on catkin_make's command line are built one after the other).
if(CATKIN_ENABLE_TESTING AND OC_SANITIZE_TESTS)
  add_custom_target(oc_sanitize_tests)
  add_dependencies(oc_sanitize_tests coverage_bench coverage_snapshot ${OC_SANITIZE_TESTS})
endif()
# ---- end of hardening ----
# ---- rviz messages (issue 11): tile colours, labels, the coverage markers as a handful of lists ----
if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_visualization test/test_visualization.cpp TIMEOUT 300)
  if(TARGET test_visualization)
    target_link_libraries(test_visualization online_coverage_ros)
    target_compile_definitions(test_visualization PRIVATE ${OC_TEST_DEFS})
  endif()
  # Load generator for measuring rviz's frame rate on a large run (README, rviz); not installed.
  add_executable(publish_large_run EXCLUDE_FROM_ALL test/rviz/publish_large_run.cpp)
  target_link_libraries(publish_large_run online_coverage_ros)
endif()
# ---- A new user's first hour (issue 11): the README's commands and scripts/demo.sh ----
if(CATKIN_ENABLE_TESTING)
  # rostopic echo / rosservice call / rospack find / rosrun as a user types them, against a running demo.
  add_rostest(test/rostest/cli.test DEPENDENCIES online_coverage_nodelets coverage_bench
    ${PROJECT_NAME}_generate_messages_py)
  # demo.sh's argument checking and fail-fast, on this build's workspace (OC_SKIP_BUILD: no rebuild).
  get_filename_component(OC_TEST_WS "${CATKIN_DEVEL_PREFIX}" DIRECTORY)
  catkin_run_tests_target("pyunit" test_demo_sh "pyunit-test_demo_sh.xml"
    COMMAND "OC_WS=${OC_TEST_WS} /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/cli/test_demo_sh.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyunit-test_demo_sh.xml"
    DEPENDENCIES online_coverage_nodelets coverage_watch)
endif()
# ---- end of a new user's first hour ----
