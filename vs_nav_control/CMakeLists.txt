cmake_minimum_required(VERSION 3.16)
project(vs_nav_control)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib std_msgs nav_msgs geometry_msgs visualization_msgs tf2 tf2_ros tf2_eigen actionlib
  vs_nav_msgs vs_nav_common vs_nav_obstacles)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core calib3d)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES vs_nav_control_core
  CATKIN_DEPENDS roscpp nodelet nav_msgs geometry_msgs visualization_msgs actionlib vs_nav_msgs vs_nav_obstacles
)

# ---- ROS-free core -------------------------------------------------------------------
add_library(vs_nav_control_core
  src/core/robot_model.cpp
  src/core/visual_servo.cpp
  src/core/spherical.cpp
  src/core/positioning.cpp
  src/core/avoidance.cpp
  src/core/avoidance_supervisor.cpp
  src/core/model_free.cpp
  src/core/safety.cpp
  src/core/reacquisition.cpp
  src/core/laser_memory.cpp
  src/core/visual_prediction.cpp
  src/core/search.cpp
  src/core/navigator.cpp
  src/core/navigator_goal_driven.cpp
  src/core/navigator_goal_check.cpp
  src/core/navigator_looking.cpp
  src/core/navigator_leg.cpp
  src/core/navigator_passage.cpp
  src/core/passage.cpp
  src/core/odometric_leg.cpp
  src/core/route_session.cpp
  src/core/odometry_continuity.cpp
  src/core/goal_session.cpp)
target_include_directories(vs_nav_control_core PUBLIC include ${EIGEN3_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
# no ROS in the core: the obstacle core (same workspace) and OpenCV only
target_link_libraries(vs_nav_control_core PUBLIC vs_nav_obstacles_core opencv_core opencv_calib3d)

# the kinematic harness (tests and benchmark): analytic world, laser through the obstacle core
add_library(vs_nav_control_harness src/core/harness.cpp)
target_link_libraries(vs_nav_control_harness PUBLIC vs_nav_control_core)

# ---- nodelet ---------------------------------------------------------------------------
add_library(vs_nav_control_nodelets src/ros/navigator_nodelet.cpp src/ros/conversions.cpp)
target_include_directories(vs_nav_control_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(vs_nav_control_nodelets vs_nav_control_core ${catkin_LIBRARIES})
add_dependencies(vs_nav_control_nodelets ${catkin_EXPORTED_TARGETS})

# ---- benchmark -------------------------------------------------------------------------
find_package(Boost REQUIRED COMPONENTS program_options)  # the benchmarks' command line (vs_nav_common/cli.h)
add_executable(bench_control bench/bench_control.cpp)
target_include_directories(bench_control PRIVATE ${vs_nav_common_INCLUDE_DIRS})
target_link_libraries(bench_control vs_nav_control_harness Boost::program_options)
add_executable(spherical_cases bench/spherical_cases.cpp)
target_include_directories(spherical_cases PRIVATE ${vs_nav_common_INCLUDE_DIRS})
target_link_libraries(spherical_cases vs_nav_control_core Boost::program_options)

install(TARGETS vs_nav_control_core vs_nav_control_harness vs_nav_control_nodelets bench_control spherical_cases
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY config launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/send_goal DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests -----------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(VISP QUIET COMPONENTS visp_core visp_visual_features)  # test_laws: ViSP's interaction matrices as the reference
  find_package(yaml-cpp REQUIRED)  # test_navigator_parameters: the shipped yaml against the code
  catkin_add_gtest(test_control_core
    test/main.cpp
    test/test_reacquisition.cpp
    test/test_laser_memory.cpp
    test/test_visual_prediction.cpp
    test/test_search.cpp
    test/test_route.cpp
    test/test_avoidance.cpp
    test/test_positioning.cpp
    test/test_spherical.cpp
    test/test_navigator.cpp
    test/test_looking_for_the_poster.cpp
    test/test_concave_obstacles.cpp
    test/test_goal_session.cpp
    test/test_navigator_parameters.cpp)
  target_link_libraries(test_control_core vs_nav_control_harness yaml-cpp)
  if(VISP_FOUND)
    target_sources(test_control_core PRIVATE test/test_laws.cpp)
    target_include_directories(test_control_core PRIVATE ${VISP_INCLUDE_DIRS})
    target_link_libraries(test_control_core ${VISP_LIBRARIES})
  else()
    message(STATUS "vs_nav_control: no ViSP: test_laws.cpp (the laws against ViSP's) is not built")
  endif()
  target_compile_definitions(test_control_core PRIVATE VS_NAV_CONTROL_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config")

  catkin_add_gtest(test_control_ros test/main.cpp test/test_conversions.cpp src/ros/conversions.cpp)
  target_include_directories(test_control_ros PRIVATE ${catkin_INCLUDE_DIRS} src/ros)
  target_link_libraries(test_control_ros vs_nav_control_core ${catkin_LIBRARIES})
  add_dependencies(test_control_ros ${catkin_EXPORTED_TARGETS})

  find_package(rostest REQUIRED)
  add_rostest(test/navigator_inputs.test)
  add_rostest(test/clock_jump.test)
endif()
