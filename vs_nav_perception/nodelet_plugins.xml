<class_libraries>
<library path="lib/libvs_nav_perception_nodelets">
  <class name="vs_nav_perception/LandmarkDetector" type="vs_nav_perception::LandmarkDetectorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>SIFT + constrained 2-point RANSAC detection of the poster, off the image callback.</description>
  </class>
  <class name="vs_nav_perception/TargetTracker" type="vs_nav_perception::TargetTrackerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>ESM tracking of the poster and its estimation from odometry while out of view; publishes /target.</description>
  </class>
</library>
<library path="lib/libvs_nav_stereo_odometry_nodelet">
  <class name="vs_nav_perception/StereoOdometry" type="vs_nav_perception::StereoOdometryNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Stereo visual odometry (Appendix B.6): vo/odom and vo/info from the rectified stereo pair.</description>
  </class>
</library>
</class_libraries>
