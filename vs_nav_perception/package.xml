<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_perception</name>
  <version>0.1.0</version>
  <description>Planar landmark detection (SIFT + constrained 2-point RANSAC), ESM template tracking, target estimation during loss, stereo visual odometry.</description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
</package>
