<library path="lib/libvs_nav_obstacles_nodelets">
  <class name="vs_nav_obstacles/LaserObstacles" type="vs_nav_obstacles::LaserObstaclesNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Laser scan to obstacles: clusters, convex chains, B-splines (thesis §2.3); /obstacles and rviz markers.</description>
  </class>
</library>
