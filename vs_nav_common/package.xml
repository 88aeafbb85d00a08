<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_common</name>
  <version>0.1.0</version>
  <description>What every vs_nav package shares: a ROS-free core of primitives, and the nodelets' /diagnostics helper.</description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <depend>roscpp</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>nav_msgs</depend>  <!-- ros/odometry_check.h -->
  <depend>boost</depend>  <!-- program_options: cli.h -->
  <depend>eigen</depend>  <!-- pose2d.h, pinhole.h -->
  <build_export_depend>yaml-cpp</build_export_depend>  <!-- yaml_parameters.h -->
  <exec_depend>rospy</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>cv_bridge</exec_depend>
  <exec_depend>vs_nav_msgs</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-diagnostic-msgs</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
</package>
