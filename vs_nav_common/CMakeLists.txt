cmake_minimum_required(VERSION 3.16)
project(vs_nav_common)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS roscpp diagnostic_updater diagnostic_msgs nav_msgs)
find_package(Eigen3 REQUIRED)  # the header-only primitives (pose2d.h, pinhole.h, ...)
catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES vs_nav_common_core
  CATKIN_DEPENDS roscpp diagnostic_updater diagnostic_msgs nav_msgs
  DEPENDS EIGEN3
)

# ---- ROS-free core ---------------------------------------------------------------------
add_library(vs_nav_common_core src/input_stats.cpp)
target_include_directories(vs_nav_common_core PUBLIC include)

install(TARGETS vs_nav_common_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_param_reader test/param_reader.test test/test_param_reader.cpp)
  target_include_directories(test_param_reader PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_param_reader ${catkin_LIBRARIES})
  catkin_add_gtest(test_common_core test/test_input_stats.cpp test/test_pose2d.cpp test/test_unicycle.cpp
    test/test_stamped_buffer.cpp test/test_reference_format.cpp test/test_pinhole.cpp test/test_clock_jump.cpp)
  target_include_directories(test_common_core PRIVATE ${EIGEN3_INCLUDE_DIRS})
  target_link_libraries(test_common_core vs_nav_common_core gtest_main)
  catkin_add_gtest(test_common_ros test/test_odometry_check.cpp)
  target_include_directories(test_common_ros PRIVATE include ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_common_ros gtest_main)
  catkin_run_tests_target("rosunit" "reference" "rosunit-reference.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_reference.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-reference.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  catkin_run_tests_target("rosunit" "route" "rosunit-route.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_route.py --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-route.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  add_rostest(test/route_client.test)
  # every offline tool and benchmark of the workspace (built before the tests run)
  catkin_run_tests_target("rosunit" "cli" "rosunit-cli.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_cli.py ${CATKIN_DEVEL_PREFIX}/lib --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-cli.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  # the libraries a robot loads link nothing of the simulator (MRPT, Bullet, EGL, ViSP)
  catkin_run_tests_target("rosunit" "robot_libraries" "rosunit-robot_libraries.xml"
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_robot_libraries.py ${CATKIN_DEVEL_PREFIX}/lib --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/rosunit-robot_libraries.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
endif()
