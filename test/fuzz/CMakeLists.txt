# libFuzzer harnesses of the package's loaders, a standalone CMake project (no catkin) built with Debian's
# clang by scripts/fuzz.sh:  CC=clang CXX=clang++ cmake -S test/fuzz -B .build/fuzz && cmake --build .build/fuzz
# The core and octomap_io sources are compiled here with -fsanitize=fuzzer-no-link,address,undefined (with
# float-cast-overflow), so that libFuzzer sees their coverage.
cmake_minimum_required(VERSION 3.16)
project(online_coverage_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): CXX=clang++")
endif()
get_filename_component(OC_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(octomap REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
find_package(ZLIB REQUIRED)

set(OC_SAN -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=undefined,float-cast-overflow
    -fno-omit-frame-pointer -g -O1)
file(GLOB OC_CORE_SOURCES "${OC_ROOT}/src/core/*.cpp")
add_library(oc_fuzz_core STATIC ${OC_CORE_SOURCES} "${OC_ROOT}/src/mapping/octomap_io.cpp")
target_include_directories(oc_fuzz_core PUBLIC "${OC_ROOT}/include" ${EIGEN3_INCLUDE_DIR} ${OCTOMAP_INCLUDE_DIRS})
target_compile_options(oc_fuzz_core PUBLIC ${OC_SAN} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(oc_fuzz_core PUBLIC ${STB_LIBRARY} yaml-cpp ${OCTOMAP_LIBRARIES} nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_link_options(oc_fuzz_core PUBLIC -fsanitize=address,undefined,float-cast-overflow)

foreach(target map octomap run_json map_spec)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} oc_fuzz_core)
  target_compile_definitions(fuzz_${target} PRIVATE OC_FUZZ_MAPS_DIR="${OC_ROOT}/maps"
    OC_FUZZ_TEST_DATA_DIR="${OC_ROOT}/test/data")
endforeach()
