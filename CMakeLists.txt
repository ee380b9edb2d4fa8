cmake_minimum_required(VERSION 3.16)
project(online_coverage)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

## Dependencies

set(OC_ROS_COMPONENTS
  roscpp nodelet pluginlib class_loader tf2 tf2_ros tf2_geometry_msgs message_filters actionlib
  std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs visualization_msgs move_base_msgs rosgraph_msgs)
find_package(catkin REQUIRED COMPONENTS ${OC_ROS_COMPONENTS} message_generation)
find_package(Boost REQUIRED)          # Boost.Geometry (header-only): the coverage polygon
find_package(Eigen3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)           # bounds a PNG's inflated size before stb_image decodes it
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(OC_FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(OC_PNG REQUIRED IMPORTED_TARGET libpng)
find_path(STB_INCLUDE_DIRS stb/stb_image.h REQUIRED)
find_library(STB_LIBRARIES stb REQUIRED)
# rviz is a catkin package; its own find_package keeps the catkin_* variables of the call above untouched.
find_package(rviz REQUIRED)
find_package(Qt5 REQUIRED COMPONENTS Widgets)
find_package(benchmark QUIET)         # Google Benchmark (libbenchmark-dev): the micro-benchmarks are optional
# jemalloc (libjemalloc-dev) for the executables that build the largest OcTrees, coverage_bench and coverage_node.
# OctoMap allocates every node (16 bytes) and every child array (64 bytes) on its own, and glibc's malloc puts
# 8 bytes of header and 8 of rounding on each: a planar laser's one-level tree, which cannot be pruned, then
# takes 1.5x the memory. jemalloc's size classes carry no header (rooms:1000x1000:1 with the laser: 1.11 GiB
# peak with glibc, 0.76 GiB with jemalloc, README "Benchmarks"). Not under a sanitizer, which has its own malloc.
option(OC_JEMALLOC "link jemalloc into coverage_bench and coverage_node" ON)
if(OC_JEMALLOC AND CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(OC_JEMALLOC OFF)
endif()
if(OC_JEMALLOC)
  pkg_check_modules(OC_JEMALLOC_PC REQUIRED IMPORTED_TARGET jemalloc)
endif()
set(YAML_CPP_INCLUDE_DIRS ${YAML_CPP_INCLUDE_DIR})

## Messages and services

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
  LIBRARIES online_coverage_core online_coverage_mapping online_coverage_render online_coverage_params
            online_coverage_ros
  CATKIN_DEPENDS ${OC_ROS_COMPONENTS} message_runtime
  DEPENDS Boost EIGEN3 OCTOMAP STB YAML_CPP ZLIB
)

## Libraries, in layer order (no ROS include below online_coverage_params)

# The ROS-free core: the tile model, map loading, sensing, the coverage loop, the planners, the run records.
add_library(online_coverage_core
  src/core/ascii_map.cpp
  src/core/astar.cpp
  src/core/backtracking_planner.cpp
  src/core/backtracking_points.cpp
  src/core/coverage.cpp
  src/core/coverage_resume.cpp
  src/core/coverage_area.cpp
  src/core/coverage_model.cpp
  src/core/dstar_lite.cpp
  src/core/executor.cpp
  src/core/executor_backtrack.cpp
  src/core/executor_lanes.cpp
  src/core/executor_obstacles.cpp
  src/core/grid_search.cpp
  src/core/ground_truth.cpp
  src/core/limits.cpp
  src/core/map_generator.cpp
  src/core/map_image_checks.cpp
  src/core/map_io.cpp
  src/core/offline_detail.cpp
  src/core/offline_reference.cpp
  src/core/planners.cpp
  src/core/reachability.cpp
  src/core/run.cpp
  src/core/run_json.cpp
  src/core/run_state.cpp
  src/core/run_state_execution.cpp
  src/core/run_state_json.cpp
  src/core/scenario.cpp
  src/core/scenario_motion.cpp
  src/core/sensor.cpp
  src/core/strategy.cpp
  src/core/twps.cpp
)
target_include_directories(online_coverage_core PUBLIC include ${EIGEN3_INCLUDE_DIR} ${STB_INCLUDE_DIRS}
  PRIVATE ${Boost_INCLUDE_DIRS})
target_link_libraries(online_coverage_core PUBLIC ${STB_LIBRARIES} yaml-cpp
  PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)

# Online mapping (ROS-free): the simulated laser, the online OcTree, its projection onto the tiles, OctoMap files.
add_library(online_coverage_mapping
  src/mapping/laser_scanner.cpp
  src/mapping/laser_sensor.cpp
  src/mapping/octomap_io.cpp
  src/mapping/octree_access.cpp
  src/mapping/online_map.cpp
  src/mapping/online_map_beams.cpp
  src/mapping/range_noise.cpp
  src/mapping/scan_mapper.cpp
  src/mapping/tile_projection.cpp
)
target_include_directories(online_coverage_mapping PUBLIC include ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(online_coverage_mapping PUBLIC online_coverage_core ${OCTOMAP_LIBRARIES})

# Offscreen snapshots (ROS-free): a run drawn into an OSMesa context, FreeType text, libpng output.
# libOSMesa is dlopen'ed at run time (src/render/osmesa_api.h): its headers are needed, not its link.
add_library(online_coverage_render
  src/render/labels.cpp
  src/render/osmesa_api.cpp
  src/render/png.cpp
  src/render/raster.cpp
  src/render/snapshot.cpp
  src/render/snapshot_render.cpp
  src/render/text.cpp
)
target_include_directories(online_coverage_render PUBLIC include PRIVATE ${OSMESA_INCLUDE_DIRS})
target_link_libraries(online_coverage_render PUBLIC online_coverage_core
  PRIVATE PkgConfig::OC_FREETYPE PkgConfig::OC_PNG ${CMAKE_DL_LIBS})

# Typed private parameters: a wrong type is an error naming the parameter; unknown names are warned about.
add_library(online_coverage_params src/ros/param_reader.cpp)
target_include_directories(online_coverage_params PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(online_coverage_params PUBLIC ${catkin_LIBRARIES})

# The ROS layer: the coverage and simulated-robot classes and the rviz messages.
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
  online_coverage_params ${catkin_LIBRARIES})
add_dependencies(online_coverage_ros ${PROJECT_NAME}_generate_messages_cpp)

# Plugins: the nodelets, the planners (pluginlib; loaded at run time, linked by nobody) and the rviz panel.
add_library(online_coverage_nodelets src/nodelets/coverage_nodelet.cpp src/nodelets/simulated_robot_nodelet.cpp)
target_link_libraries(online_coverage_nodelets online_coverage_ros)

add_library(online_coverage_planner_plugins src/plugins/planner_plugins.cpp)
target_include_directories(online_coverage_planner_plugins PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(online_coverage_planner_plugins online_coverage_core ${catkin_LIBRARIES})

# coverage_panel.cpp includes the moc output of coverage_panel.h itself.
add_library(online_coverage_rviz src/rviz/coverage_panel.cpp src/rviz/coverage_panel_calls.cpp
  src/rviz/coverage_panel_legend.cpp include/online_coverage/rviz/coverage_panel.h)
set_target_properties(online_coverage_rviz PROPERTIES AUTOMOC ON)
target_include_directories(online_coverage_rviz PRIVATE include ${catkin_INCLUDE_DIRS} ${rviz_INCLUDE_DIRS})
target_link_libraries(online_coverage_rviz online_coverage_core ${rviz_LIBRARIES} Qt5::Widgets ${catkin_LIBRARIES})
add_dependencies(online_coverage_rviz ${PROJECT_NAME}_generate_messages_cpp)

## Executables

# Command-line tools; they run without a ROS master. One argument parser for both (not installed).
add_library(online_coverage_cli STATIC src/tools/cli_args.cpp)
target_include_directories(online_coverage_cli PUBLIC src/tools)

add_executable(coverage_bench
  src/tools/bench_dynamic.cpp
  src/tools/bench_json_stream.cpp
  src/tools/bench_offline.cpp
  src/tools/bench_options.cpp
  src/tools/bench_sensors.cpp
  src/tools/bench_table.cpp
  src/tools/coverage_bench.cpp
)
target_link_libraries(coverage_bench online_coverage_cli online_coverage_mapping online_coverage_render
  nlohmann_json::nlohmann_json)
target_compile_definitions(coverage_bench PRIVATE ONLINE_COVERAGE_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps")
# The process's malloc (see OC_JEMALLOC above); --no-as-needed keeps the library although no symbol of the
# executable itself names it.
function(oc_use_jemalloc target)
  if(OC_JEMALLOC)
    target_link_libraries(${target} -Wl,--push-state,--no-as-needed PkgConfig::OC_JEMALLOC_PC -Wl,--pop-state)
  endif()
endfunction()
oc_use_jemalloc(coverage_bench)

add_executable(coverage_snapshot src/tools/coverage_snapshot.cpp)
target_link_libraries(coverage_snapshot online_coverage_cli online_coverage_render)

# The execution layer against a kinematic robot, in simulated time: lanes against stop and go.
add_executable(execution_bench src/tools/execution_bench.cpp)
target_link_libraries(execution_bench online_coverage_mapping)

if(benchmark_FOUND)
  add_executable(coverage_microbench src/tools/coverage_microbench.cpp)
  target_link_libraries(coverage_microbench online_coverage_core benchmark::benchmark)
  target_compile_definitions(coverage_microbench PRIVATE ONLINE_COVERAGE_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps")

  add_executable(mapping_bench src/tools/mapping_bench.cpp)
  target_link_libraries(mapping_bench online_coverage_mapping benchmark::benchmark)
  target_compile_definitions(mapping_bench PRIVATE ONLINE_COVERAGE_MAPS_DIR="${PROJECT_SOURCE_DIR}/maps")
endif()

# ROS nodes: the nodelets as stand-alone nodes, and the status watcher.
foreach(node coverage_node simulated_robot_node coverage_watch)
  add_executable(${node} src/nodes/${node}.cpp)
  target_link_libraries(${node} online_coverage_ros)
endforeach()
oc_use_jemalloc(coverage_node)

## Install

install(TARGETS
    online_coverage_core online_coverage_mapping online_coverage_render online_coverage_params online_coverage_ros
    online_coverage_nodelets online_coverage_planner_plugins online_coverage_rviz
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS coverage_bench coverage_snapshot execution_bench coverage_node simulated_robot_node coverage_watch
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/carmen_to_bag.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml planner_plugins.xml rviz_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch maps rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

## Tests

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/demo.launch)
  roslaunch_add_file_check(launch/record.launch)
  roslaunch_add_file_check(launch/coverage.launch)
  roslaunch_add_file_check(launch/bag.launch bag:=${PROJECT_SOURCE_DIR}/test/data/u_trap.bag)
  add_subdirectory(test)
endif()
