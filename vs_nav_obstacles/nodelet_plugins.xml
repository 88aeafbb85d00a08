<library path="lib/libvs_nav_obstacles_nodelets">
  <class name="vs_nav_obstacles/LaserObstacles" type="vs_nav_obstacles::LaserObstaclesNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Laser scan to obstacles: clusters, convex chains, B-splines (thesis §2.3); /obstacles and rviz markers.</description>
  </class>
  <class name="vs_nav_obstacles/LaserOdometry" type="vs_nav_obstacles::LaserOdometryNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Laser odometry: /scan matched point-to-line against key scans for the heading, /odom for the distance; /laser_odom (the stereo odometry's bridge).</description>
  </class>
</library>
