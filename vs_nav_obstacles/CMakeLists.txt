cmake_minimum_required(VERSION 3.16)
project(vs_nav_obstacles)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib sensor_msgs nav_msgs geometry_msgs visualization_msgs tf2 tf2_ros rosbag vs_nav_msgs vs_nav_common)
find_package(Eigen3 REQUIRED)
find_package(Boost REQUIRED COMPONENTS program_options)  # the tools' command line (vs_nav_common/cli.h)
# rawlog_to_scans only (real scans from Debian's mrpt-common's rawlogs): optional
find_package(mrpt-obs QUIET)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES vs_nav_obstacles_core
  CATKIN_DEPENDS roscpp nodelet sensor_msgs nav_msgs geometry_msgs visualization_msgs vs_nav_msgs vs_nav_common
)

# ---- ROS-free core -------------------------------------------------------------------
set(CORE_SOURCES
  src/core/scan.cpp
  src/core/scan_text.cpp
  src/core/laser_mounting.cpp
  src/core/segmentation.cpp
  src/core/chains.cpp
  src/core/bspline.cpp
  src/core/collision.cpp
  src/core/pipeline.cpp
  src/core/laser_odometry.cpp)
add_library(vs_nav_obstacles_core ${CORE_SOURCES})
target_include_directories(vs_nav_obstacles_core PUBLIC include ${vs_nav_common_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# ---- nodelet and offline tool ----------------------------------------------------------
add_library(vs_nav_obstacles_nodelets src/ros/laser_obstacles_nodelet.cpp src/ros/laser_odometry_nodelet.cpp src/ros/conversions.cpp)
target_include_directories(vs_nav_obstacles_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(vs_nav_obstacles_nodelets vs_nav_obstacles_core ${catkin_LIBRARIES})
add_dependencies(vs_nav_obstacles_nodelets ${catkin_EXPORTED_TARGETS})

add_executable(obstacles_offline tools/obstacles_offline.cpp src/ros/conversions.cpp)
target_include_directories(obstacles_offline PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(obstacles_offline vs_nav_obstacles_core ${catkin_LIBRARIES} Boost::program_options)
add_dependencies(obstacles_offline ${catkin_EXPORTED_TARGETS})

set(INSTALLED_TOOLS obstacles_offline)
if(mrpt-obs_FOUND)
  add_executable(rawlog_to_scans tools/rawlog_to_scans.cpp)
  target_include_directories(rawlog_to_scans PRIVATE ${vs_nav_common_INCLUDE_DIRS})
  target_link_libraries(rawlog_to_scans mrpt::obs Boost::program_options)
  list(APPEND INSTALLED_TOOLS rawlog_to_scans)
else()
  message(STATUS "vs_nav_obstacles: no mrpt-obs, rawlog_to_scans is not built")
endif()

install(TARGETS vs_nav_obstacles_core vs_nav_obstacles_nodelets ${INSTALLED_TOOLS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---- benchmark and tests: realistic scans cast by the simulator's core (a test_depend: a
# robot without the simulator builds the core tests only, or none with CATKIN_ENABLE_TESTING=OFF)
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(vs_nav_sim QUIET)
  if(vs_nav_sim_FOUND)
    add_executable(bench_obstacles bench/bench_obstacles.cpp)
    target_include_directories(bench_obstacles PRIVATE ${catkin_INCLUDE_DIRS} ${vs_nav_sim_INCLUDE_DIRS})
    target_link_libraries(bench_obstacles vs_nav_obstacles_core ${vs_nav_sim_LIBRARIES} Boost::program_options)
    add_rostest(test/obstacles_sim.test)
    add_rostest(test/laser_odometry_sim.test)
  else()
    message(STATUS "vs_nav_obstacles: no vs_nav_sim: bench_obstacles and the simulator's rostests are not built")
  endif()

  catkin_add_gtest(test_obstacles_core
    test/main.cpp
    test/test_scan.cpp
    test/test_laser_mounting.cpp
    test/test_chains.cpp
    test/test_bspline.cpp
    test/test_collision.cpp
    test/test_pipeline.cpp
    test/test_laser_odometry.cpp)
  target_link_libraries(test_obstacles_core vs_nav_obstacles_core)

  catkin_add_gtest(test_obstacles_ros test/main.cpp test/test_conversions.cpp test/test_offline.cpp src/ros/conversions.cpp)
  target_compile_definitions(test_obstacles_ros PRIVATE VS_NAV_OBSTACLES_BIN="${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}")
  add_dependencies(test_obstacles_ros obstacles_offline)
  if(TARGET rawlog_to_scans)
    add_dependencies(test_obstacles_ros rawlog_to_scans)
  endif()
  target_include_directories(test_obstacles_ros PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_obstacles_ros vs_nav_obstacles_core ${catkin_LIBRARIES})
  add_dependencies(test_obstacles_ros ${catkin_EXPORTED_TARGETS})

  # libFuzzer over the whole core pipeline, built with clang outside this (gcc) build
  # and run for a bounded time; writes its own JUnit result
  # (the first byte's bit 32: a line of text for scan_text.h, seeded from test/fuzz/seeds)
  file(GLOB FUZZ_CORE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
  string(REPLACE ";" " " FUZZ_CORE_SOURCES "${FUZZ_CORE_SOURCES}")
  catkin_run_tests_target("fuzz" "obstacles_pipeline" "fuzz-obstacles_pipeline.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/../tools/run_fuzz.sh obstacles_pipeline vs_nav_obstacles.fuzz ${CMAKE_CURRENT_BINARY_DIR}/fuzz 10 ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/fuzz-obstacles_pipeline.xml ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/seeds -- ${FUZZ_CORE_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/fuzz_pipeline.cpp -I${CMAKE_CURRENT_SOURCE_DIR}/include -I${CMAKE_CURRENT_SOURCE_DIR}/../vs_nav_common/include -I/usr/include/eigen3"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
