<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_msgs</name>
  <version>0.1.0</version>
  <description>Messages and services of vs_nav (visual-servoing navigation with collision avoidance).</description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
