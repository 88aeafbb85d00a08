<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_obstacles</name>
  <version>0.1.0</version>
  <description>
    Laser obstacle modelling after W. Fu's thesis, chapter 2: scan -> clusters -> convex
    polygonal chains -> cubic B-splines, envelopes and collision prediction; the
    LaserObstacles nodelet and an offline tool; the LaserOdometry nodelet (the scans'
    heading, the wheels' distance).
  </description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>rosbag</depend>
  <depend>vs_nav_msgs</depend>
  <depend>vs_nav_common</depend>
  <depend>eigen</depend>
  <depend>boost</depend>
  <!-- benchmark and tests cast realistic scans with the simulator's core; the rawlog tool
       and the tests read real SICK scans with MRPT (optional: without it the tool is not built) -->
  <test_depend>vs_nav_sim</test_depend>
  <test_depend>mrpt2</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
