<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_perception</name>
  <version>0.1.0</version>
  <description>
    Planar landmark detection (SIFT + constrained 2-point RANSAC homography, refined by ESM),
    ESM template tracking (ours, SL(3) with the lighting's gain and bias), target estimation while the poster is out of view, after W. Fu's
    thesis; the LandmarkDetector and TargetTracker nodelets and offline tools.
  </description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>vs_nav_msgs</depend>
  <depend>vs_nav_common</depend>
  <depend>cv_bridge</depend>
  <depend>image_transport</depend>
  <depend>message_filters</depend>
  <depend>rosbag</depend>
  <depend>tf2_msgs</depend>
  <depend>eigen</depend>
  <depend>opencv</depend>
  <depend>libceres-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>boost</depend>
  <!-- tests and benchmarks render views and sequences with the simulator's core; bench_vo
       bridges with the laser odometry; bench_perception compares with ViSP's ESM -->
  <test_depend>vs_nav_sim</test_depend>
  <test_depend>vs_nav_obstacles</test_depend>
  <test_depend>visp</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <image_transport plugin="${prefix}/image_transport_plugins.xml"/>
  </export>
</package>
