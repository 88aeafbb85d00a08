<?xml version="1.0"?>
<package format="2">
  <name>vs_nav_sim</name>
  <version>0.1.0</version>
  <description>
    MRPT/Bullet simulator of a differential-drive robot with a forward camera, a stereo
    pair, a 2-D laser and drifting wheel odometry; worlds, launch files, scenario runner.
  </description>
  <maintainer email="dev@vs-nav.invalid">vs_nav developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>python3-setuptools</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>image_transport</depend>
  <depend>vs_nav_msgs</depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <depend>vs_nav_common</depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>topic_tools</exec_depend>  <!-- record.launch -->
  <exec_depend>python3-numpy</exec_depend>  <!-- scripted_drive.py -->
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>rviz</exec_depend>
  <depend>eigen</depend>
  <depend>opencv</depend>
  <depend>yaml-cpp</depend>
  <depend>bullet</depend>
  <depend>mrpt2</depend>
  <depend>boost</depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
</package>
