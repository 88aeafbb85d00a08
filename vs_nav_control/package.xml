<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_control</name>
  <version>0.1.0</version>
  <description>
    Goal-driven visual servoing (IBVS / PBVS / 2.5-D) with a positioning scheme, B-spline
    path-following and potential-field obstacle avoidance blended with it, target
    re-acquisition, safety limits and the behaviour state machine of W. Fu's thesis
    (Fig. 3.5); the Navigator nodelet, the only publisher of cmd_vel.
  </description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>actionlib</depend>
  <depend>vs_nav_msgs</depend>
  <depend>vs_nav_common</depend>
  <depend>vs_nav_obstacles</depend>
  <!-- vs_nav.launch brings up the perception nodelets too -->
  <exec_depend>vs_nav_perception</exec_depend>
  <depend>eigen</depend>
  <depend>opencv</depend>
  <depend>boost</depend>
  <test_depend>visp</test_depend>
  <test_depend>yaml-cpp</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
