cmake_minimum_required(VERSION 3.16)
project(vs_nav_perception)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  roscpp nodelet pluginlib std_msgs sensor_msgs nav_msgs geometry_msgs visualization_msgs tf2 tf2_ros tf2_eigen
  tf2_msgs cv_bridge image_transport rosbag message_filters vs_nav_msgs vs_nav_common)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d flann calib3d video)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)  # stereo_odometry_offline's --config
find_package(Boost REQUIRED COMPONENTS program_options)  # the tools' command line (vs_nav_common/cli.h)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES vs_nav_perception_core vs_nav_stereo_odometry_core
  CATKIN_DEPENDS roscpp nodelet sensor_msgs nav_msgs geometry_msgs vs_nav_msgs
)

# ---- ROS-free core -------------------------------------------------------------------
add_library(vs_nav_perception_core
  src/core/camera.cpp
  src/core/rectifier.cpp
  src/core/features.cpp
  src/core/homography.cpp
  src/core/appearance.cpp
  src/core/detector.cpp
  src/core/esm.cpp
  src/core/tracker.cpp
  src/core/estimation.cpp
  src/core/poster_structure.cpp
  src/core/poster_size.cpp
  src/core/odometry_history.cpp
  src/core/target.cpp)
target_include_directories(vs_nav_perception_core PUBLIC include ${EIGEN3_INCLUDE_DIRS} ${vs_nav_common_INCLUDE_DIRS})
target_link_libraries(vs_nav_perception_core PUBLIC ${OpenCV_LIBS})

# stereo visual odometry: its own core library (OpenCV, Eigen; Ceres for the windowed refinement)
add_library(vs_nav_stereo_odometry_core
  src/core/stereo_camera.cpp
  src/core/stereo_odometry_params.cpp
  src/core/motion_fit.cpp
  src/core/stereo_window.cpp
  src/core/stereo_features.cpp
  src/core/stereo_odometry.cpp
  src/core/pose_history.cpp
  src/core/wheel_calibration.cpp
  src/core/stereo_trajectory.cpp
  src/core/stereo_pipeline.cpp
  src/core/stereo_config.cpp)
target_include_directories(vs_nav_stereo_odometry_core PUBLIC include ${EIGEN3_INCLUDE_DIRS})
target_include_directories(vs_nav_stereo_odometry_core PUBLIC ${vs_nav_common_INCLUDE_DIRS})
target_link_libraries(vs_nav_stereo_odometry_core PUBLIC ${OpenCV_LIBS} PRIVATE Ceres::ceres yaml-cpp)

# ---- nodelets and tools ----------------------------------------------------------------
add_library(vs_nav_perception_nodelets
  src/ros/landmark_detector_nodelet.cpp
  src/ros/target_tracker_nodelet.cpp
  src/ros/conversions.cpp
  src/ros/image_message.cpp)
target_include_directories(vs_nav_perception_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(vs_nav_perception_nodelets vs_nav_perception_core ${catkin_LIBRARIES})
add_dependencies(vs_nav_perception_nodelets ${catkin_EXPORTED_TARGETS})

# the "compressed" image transport (Debian has no compressed_image_transport): light, as
# every image_transport publisher on the machine (a camera driver) loads it
add_library(vs_nav_image_codec src/core/image_codec.cpp)
target_include_directories(vs_nav_image_codec PUBLIC include)
target_link_libraries(vs_nav_image_codec PUBLIC opencv_core opencv_imgproc opencv_imgcodecs)
add_library(vs_nav_image_transport_plugins src/ros/compressed_transport.cpp)
target_include_directories(vs_nav_image_transport_plugins PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(vs_nav_image_transport_plugins vs_nav_image_codec ${catkin_LIBRARIES})

add_library(vs_nav_stereo_odometry_nodelet src/ros/stereo_odometry_nodelet.cpp src/ros/image_message.cpp)
target_include_directories(vs_nav_stereo_odometry_nodelet PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(vs_nav_stereo_odometry_nodelet vs_nav_stereo_odometry_core ${catkin_LIBRARIES})
add_dependencies(vs_nav_stereo_odometry_nodelet ${catkin_EXPORTED_TARGETS})
add_executable(stereo_odometry_offline tools/stereo_odometry_offline.cpp)
target_include_directories(stereo_odometry_offline PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(stereo_odometry_offline vs_nav_stereo_odometry_core ${catkin_LIBRARIES} Boost::program_options)

add_executable(detect_landmark tools/detect_landmark.cpp)
target_include_directories(detect_landmark PRIVATE ${vs_nav_common_INCLUDE_DIRS})
target_link_libraries(detect_landmark vs_nav_perception_core Boost::program_options)
add_executable(track_sequence tools/track_sequence.cpp)
target_include_directories(track_sequence PRIVATE ${vs_nav_common_INCLUDE_DIRS})
target_link_libraries(track_sequence vs_nav_perception_core Boost::program_options)

install(TARGETS vs_nav_perception_core vs_nav_perception_nodelets vs_nav_image_codec vs_nav_image_transport_plugins detect_landmark track_sequence
  vs_nav_stereo_odometry_core vs_nav_stereo_odometry_nodelet stereo_odometry_offline
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml image_transport_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/capture_reference DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- benchmarks and tests: views and runs rendered by the simulator's core (test_depends: a
# robot install builds neither, and has no simulator, MRPT, Bullet or ViSP) ----------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # libFuzzer over the images vs_nav reads from outside (compressed bytes, image messages whose
  # size, step and data disagree), built with clang outside this build, run for a bounded time
  catkin_run_tests_target("fuzz" "images" "fuzz-images.xml"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/../tools/run_fuzz.sh images vs_nav_perception.fuzz ${CMAKE_CURRENT_BINARY_DIR}/fuzz 6 ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/fuzz-images.xml ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/seeds -- ${CMAKE_CURRENT_SOURCE_DIR}/src/core/image_codec.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/ros/image_message.cpp ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/fuzz_images.cpp -I${CMAKE_CURRENT_SOURCE_DIR}/include -I/usr/include/opencv4 -lopencv_imgcodecs -lopencv_imgproc -lopencv_core"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  find_package(vs_nav_sim QUIET)
  find_package(vs_nav_obstacles QUIET)
  find_package(VISP QUIET COMPONENTS visp_core visp_tt)  # bench_perception: ViSP's plain ESM beside ours
endif()
if(CATKIN_ENABLE_TESTING AND vs_nav_sim_FOUND AND vs_nav_obstacles_FOUND AND VISP_FOUND)
  add_executable(bench_perception bench/bench_perception.cpp test/views.cpp test/wall_views.cpp)
  target_compile_definitions(bench_perception PRIVATE VS_NAV_SIM_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/../vs_nav_sim/worlds")
  target_include_directories(bench_perception PRIVATE ${catkin_INCLUDE_DIRS} ${vs_nav_sim_INCLUDE_DIRS} ${VISP_INCLUDE_DIRS})
  target_link_libraries(bench_perception vs_nav_perception_core ${vs_nav_sim_LIBRARIES} ${catkin_LIBRARIES} ${VISP_LIBRARIES}
    Boost::program_options)

  add_executable(bench_features bench/bench_features.cpp)
  target_compile_definitions(bench_features PRIVATE VS_NAV_SIM_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/../vs_nav_sim/worlds")
  target_include_directories(bench_features PRIVATE ${vs_nav_common_INCLUDE_DIRS})
  target_link_libraries(bench_features vs_nav_perception_core Boost::program_options)

  add_executable(bench_vo bench/bench_vo.cpp)
  target_compile_definitions(bench_vo PRIVATE VS_NAV_SIM_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/../vs_nav_sim/worlds")
  target_include_directories(bench_vo PRIVATE ${catkin_INCLUDE_DIRS} ${vs_nav_sim_INCLUDE_DIRS} ${vs_nav_obstacles_INCLUDE_DIRS})
  target_link_libraries(bench_vo vs_nav_stereo_odometry_core ${vs_nav_sim_LIBRARIES} ${vs_nav_obstacles_LIBRARIES} ${catkin_LIBRARIES}
    Boost::program_options)  # the laser odometry: the bridge over untrusted pairs

  catkin_add_gtest(test_perception_core
    test/main.cpp
    test/views.cpp
    test/wall_views.cpp
    test/test_homography.cpp
    test/test_detector.cpp
    test/test_unseen_posters.cpp
    test/test_esm.cpp
    test/test_tracker.cpp
    test/test_estimation.cpp
    test/test_odometry_history.cpp
    test/test_target_parameters.cpp
    test/test_target.cpp
    test/test_poster_size.cpp
    test/test_rectifier.cpp
    test/test_image_codec.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_compile_definitions(test_perception_core PRIVATE
    VS_NAV_SIM_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/../vs_nav_sim/worlds"
    VS_NAV_PERCEPTION_BIN="${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}"
    VS_NAV_PERCEPTION_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config")
  target_include_directories(test_perception_core PRIVATE ${catkin_INCLUDE_DIRS} ${vs_nav_sim_INCLUDE_DIRS})
  target_link_libraries(test_perception_core vs_nav_perception_core vs_nav_image_codec ${vs_nav_sim_LIBRARIES} ${catkin_LIBRARIES} yaml-cpp)
  add_dependencies(test_perception_core detect_landmark track_sequence)

  catkin_add_gtest(test_stereo_odometry test/main.cpp test/test_stereo_geometry.cpp test/test_stereo_matching.cpp
    test/test_stereo_odometry.cpp test/test_stereo_trajectory.cpp test/test_stereo_pipeline.cpp
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_compile_definitions(test_stereo_odometry PRIVATE VS_NAV_SIM_WORLDS="${CMAKE_CURRENT_SOURCE_DIR}/../vs_nav_sim/worlds"
    VS_NAV_PERCEPTION_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config")
  target_include_directories(test_stereo_odometry PRIVATE ${catkin_INCLUDE_DIRS} ${vs_nav_sim_INCLUDE_DIRS})
  target_link_libraries(test_stereo_odometry vs_nav_stereo_odometry_core ${vs_nav_sim_LIBRARIES} ${catkin_LIBRARIES} yaml-cpp)

  add_rostest(test/perception_sim.test)
  add_rostest(test/detector_inputs.test)
  add_rostest(test/capture_clicks.test)
  add_rostest(test/stereo_odometry.test DEPENDENCIES vs_nav_stereo_odometry_nodelet stereo_odometry_offline)
  add_rostest(test/stereo_pair_offset.test DEPENDENCIES vs_nav_stereo_odometry_nodelet)
elseif(CATKIN_ENABLE_TESTING)
  message(STATUS "vs_nav_perception: no vs_nav_sim, vs_nav_obstacles or ViSP: its benchmarks and tests are not built")
endif()
