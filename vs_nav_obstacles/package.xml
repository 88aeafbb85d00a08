<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_obstacles</name>
  <version>0.1.0</version>
  <description>Laser obstacle modelling: scan -> clusters -> convex polygonal chains -> cubic B-splines; collision prediction.</description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
