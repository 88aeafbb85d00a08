<library path="lib/libvs_nav_control_nodelets">
  <class name="vs_nav_control/Navigator" type="vs_nav_control::NavigatorNodelet" base_class_type="nodelet::Nodelet">
    <description>The behaviour state machine and the blended visual-servo / avoidance controllers; the only publisher of cmd_vel.</description>
  </class>
</library>
