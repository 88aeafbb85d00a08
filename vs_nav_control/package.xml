<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_control</name>
  <version>0.1.0</version>
  <description>Blended visual-servo / path-following avoidance control and the behaviour state machine; the only publisher of cmd_vel.</description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
