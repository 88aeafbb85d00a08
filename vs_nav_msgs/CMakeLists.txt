cmake_minimum_required(VERSION 3.16)
project(vs_nav_msgs)
find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs sensor_msgs actionlib_msgs)
add_message_files(FILES
  CollisionEvent.msg
  Detection.msg
  GoalReference.msg
  GoalReferenceStatus.msg
  Obstacle.msg
  NavigatorState.msg
  ObstacleArray.msg
  RouteWaypoint.msg
  SimulatorStats.msg
  StereoOdometryInfo.msg
  Target.msg
)
add_service_files(FILES
  SetRobotPose.srv
  RenderCamera.srv
  SetSensorEnabled.srv
  InjectFault.srv
)
add_action_files(FILES NavigateToReference.action NavigateRoute.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs actionlib_msgs)
catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs actionlib_msgs)
