cmake_minimum_required(VERSION 3.16)
project(vs_nav_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  roscpp rosgraph_msgs std_msgs std_srvs sensor_msgs nav_msgs geometry_msgs
  tf2 tf2_ros tf2_msgs visualization_msgs image_transport vs_nav_msgs vs_nav_common)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(yaml-cpp REQUIRED)
find_package(Bullet REQUIRED)
find_package(mrpt-opengl REQUIRED)
find_package(mrpt-poses REQUIRED)
find_package(mrpt-img REQUIRED)
catkin_python_setup()  # src/vs_nav_sim: world and scenario files, geometry, scoring, the monitor

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES vs_nav_sim_core
  CATKIN_DEPENDS roscpp sensor_msgs nav_msgs geometry_msgs vs_nav_msgs vs_nav_common
)

# ---- ROS-free core -------------------------------------------------------------------
add_library(vs_nav_sim_core
  src/core/world.cpp
  src/core/scenario.cpp
  src/core/faults.cpp
  src/core/geometry.cpp
  src/core/camera.cpp
  src/core/lens_distortion.cpp
  src/core/unicycle.cpp
  src/core/odometry.cpp
  src/core/physics.cpp
  src/core/renderer.cpp
  src/core/simulation.cpp
  src/core/visibility.cpp
)
target_include_directories(vs_nav_sim_core PUBLIC include ${vs_nav_common_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS} ${BULLET_INCLUDE_DIRS})
target_link_libraries(vs_nav_sim_core PUBLIC
  ${OpenCV_LIBS} yaml-cpp ${BULLET_LIBRARIES} mrpt::opengl mrpt::poses mrpt::img)

# ---- ROS node ------------------------------------------------------------------------
add_executable(simulator src/ros/simulator_node.cpp src/ros/sim_params.cpp src/ros/sim_conversions.cpp src/ros/world_markers.cpp)
target_include_directories(simulator PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(simulator vs_nav_sim_core ${catkin_LIBRARIES})
add_dependencies(simulator ${catkin_EXPORTED_TARGETS})

# ---- benchmark -----------------------------------------------------------------------
find_package(Boost REQUIRED COMPONENTS program_options)  # the benchmark's command line (vs_nav_common/cli.h)
add_executable(bench_sim bench/bench_sim.cpp)
target_include_directories(bench_sim PRIVATE ${vs_nav_common_INCLUDE_DIRS})
target_link_libraries(bench_sim vs_nav_sim_core Boost::program_options)

install(TARGETS vs_nav_sim_core simulator
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY config launch worlds scenarios rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# the scripts, and the scenario check that tools/install_check.sh runs against the install space
catkin_install_python(PROGRAMS scripts/nav_monitor.py scripts/bench_node.py scripts/render_reference.py
  scripts/scripted_drive.py test/test_scenario.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/record_bag.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES test/scenarios_install_drive.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test)

# ---- tests ---------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(test_sim_core
    test/main.cpp
    test/test_world.cpp
    test/test_faults.cpp
    test/test_unicycle.cpp
    test/test_laser.cpp
    test/test_camera.cpp
    test/test_lens_distortion.cpp
    test/test_odometry.cpp
    test/test_simulation.cpp
    test/test_visibility.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_compile_definitions(test_sim_core PRIVATE VS_NAV_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(test_sim_core vs_nav_sim_core)
  # the Python package: the file formats against world.h and scenario.h, the scoring, occlusion, the monitor's bookkeeping (no master)
  catkin_run_tests_target("rosunit" "world_format" "rosunit-world_format.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_world_format.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-world_format.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  catkin_run_tests_target("rosunit" "scoring" "rosunit-scoring.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_scoring.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-scoring.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  catkin_run_tests_target("rosunit" "visibility" "rosunit-visibility.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_visibility.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-visibility.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # libFuzzer over the C++ world and scenario parsers (the simulator's), built with clang
  # outside this build and run for a bounded time; writes its own JUnit result
  catkin_run_tests_target("fuzz" "world_files" "fuzz-world_files.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/../tools/run_fuzz.sh world_files vs_nav_sim.fuzz ${CMAKE_CURRENT_BINARY_DIR}/fuzz 8 ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/fuzz-world_files.xml ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/seeds -- ${CMAKE_CURRENT_SOURCE_DIR}/src/core/world.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/core/scenario.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/fuzz_world.cpp -I${CMAKE_CURRENT_SOURCE_DIR}/include -I${CMAKE_CURRENT_SOURCE_DIR}/../vs_nav_common/include -I/usr/include/eigen3 -I/usr/include/opencv4 -lyaml-cpp -lopencv_imgcodecs -lopencv_core"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  catkin_run_tests_target("rosunit" "fuzz_inputs" "rosunit-fuzz_inputs.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_fuzz_inputs.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-fuzz_inputs.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  catkin_run_tests_target("rosunit" "monitor" "rosunit-monitor.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_monitor.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-monitor.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})

  # the scenario benchmark's --jobs, shards and merge (tools/nav_bench.py, nav_shard.py, nav_merge.py), with a stand-in for the runs
  catkin_run_tests_target("rosunit" "nav_bench" "rosunit-nav_bench.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_nav_bench.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-nav_bench.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # the soak benchmark's figures (tools/soak_bench.py): /proc parsing, latency windows, RSS growth and its verdict, the summary
  catkin_run_tests_target("rosunit" "soak" "rosunit-soak.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_soak.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-soak.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})

  add_rostest(test/sim_topics.test)
  add_rostest(test/sim_drive.test)
  # the whole system (needs the other packages' nodelets, built in the same workspace)
  add_rostest(test/nav_hidden_poster.test)
  add_rostest(test/nav_narrow_gap.test)
  add_rostest(test/fault_sensors.test)
  add_rostest(test/fault_no_poster.test)
  add_rostest(test/robot_bringup.test)
  add_rostest(test/goal_action.test)
  add_rostest(test/nav_route.test)
  # the six nodelets in one manager without the simulator: hostile messages, 50 load/unload cycles
  add_rostest(test/hostile_messages.test)
endif()
