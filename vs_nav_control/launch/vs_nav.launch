<launch>
  <!-- vs_nav on any robot: one nodelet manager with the landmark detector, the target
       tracker, the laser obstacles, the navigator and (stereo:=true) the stereo odometry with
       the laser odometry's heading. No simulator, no ground truth, no map frame; the wall
       clock unless the caller sets use_sim_time. docs/robot.md says how to use it.

       roslaunch vs_nav_control vs_nav.launch [camera_image:=/usb_cam/image_raw camera_info:=/usb_cam/camera_info
          scan:=/scan odom:=/odom cmd_vel:=/cmd_vel] [config:=my_overrides.yaml] [gui:=true]
       rosrun vs_nav_control send_goal, its option reference DIR (the goal; DIR: reference.png + reference.yaml)

       Every topic argument is the name the robot's drivers use; vs_nav's nodes see them under
       its own names (camera/image_raw, scan, ...) by remapping. -->

  <!-- inputs and the output, as the robot's drivers name them -->
  <arg name="camera_image" default="camera/image_raw"/>      <!-- sensor_msgs/Image, the navigation camera -->
  <arg name="camera_info" default="camera/camera_info"/>     <!-- its sensor_msgs/CameraInfo -->
  <arg name="scan" default="scan"/>                          <!-- sensor_msgs/LaserScan -->
  <arg name="odom" default="odom"/>                          <!-- nav_msgs/Odometry, the base's wheel odometry -->
  <arg name="cmd_vel" default="cmd_vel"/>                    <!-- geometry_msgs/Twist, to the base -->
  <!-- camera_rectified:=true when camera_image is image_rect (image_proc upstream): its
       camera_info's P is used as it comes; false: a raw image, its distortion (camera_info D)
       undone by the detector and the tracker -->
  <arg name="camera_rectified" default="false"/>
  <!-- image_transport:=compressed: the camera's JPEG/PNG stream (camera_image/compressed), as
       from a camera on another machine; raw: the images as they are -->
  <arg name="image_transport" default="raw"/>
  <arg name="stereo_left_image" default="stereo/left/image_raw"/>
  <arg name="stereo_left_info" default="stereo/left/camera_info"/>
  <arg name="stereo_right_image" default="stereo/right/image_raw"/>
  <arg name="stereo_right_info" default="stereo/right/camera_info"/>
  <!-- frames: the robot's base (tf from it to the camera's and the laser's frames must exist)
       and the odometry's (the navigator's markers) -->
  <arg name="base_frame" default="base_link"/>
  <arg name="odom_frame" default="odom"/>

  <!-- wait_for_goal:=true (the default): idle, not one cmd_vel message, until a goal comes
       through the action navigate_to_reference (rosrun vs_nav_control send_goal with the reference folder);
       false: drive at once to the reference below -->
  <arg name="wait_for_goal" default="true"/>
  <!-- without the action: the reference photograph taken at the goal, the poster's region in it
       (TL TR BR BL, px; [] = the whole image) and, optionally, its printed size [w, h] in m -->
  <arg name="reference_image" default=""/>
  <arg name="region" default="[]"/>
  <arg name="poster_size" default="[]"/>
  <!-- the simulator's launch only: the reference rendered by the simulator at goal [x, y, yaw] (map) -->
  <arg name="reference_from_simulator" default="false"/>
  <arg name="goal" default="[5.0, 0.0, 0.0]"/>

  <!-- stereo:=true: a stereo pair (stereo_*) gives vo/odom, the tracker's motion source while
       the poster is out of view (the thesis's, §3.5.5.2); false: the wheel odometry -->
  <arg name="stereo" default="false"/>
  <!-- with stereo: the laser odometry (scan + odom -> laser_odom) gives vo/odom its heading -->
  <arg name="laser_heading" default="true"/>
  <arg name="law" default="IJP"/>                 <!-- navigator servo/law -->
  <arg name="positioning" default="axis"/>        <!-- navigator positioning/scheme -->
  <arg name="estimation" default="auto"/>         <!-- target_tracker estimation/method -->
  <!-- a yaml of overrides, one section per node (landmark_detector:, target_tracker:,
       laser_obstacles:, navigator:, stereo_odometry:, laser_odometry:), loaded after the
       packages' defaults: e.g. "navigator: {safety: {v_max: 0.3}}". "" = none -->
  <arg name="config" default=""/>
  <arg name="manager" default="vs_nav_manager"/>
  <!-- the manager's death ends the launch (true); false: the rest (a simulator) lives on, as the
       fault benchmark's manager:kill needs to show the base stopping on its own cmd_vel watchdog -->
  <arg name="manager_required" default="true"/>
  <arg name="gui" default="false"/>               <!-- rviz with the robot's view (fixed frame odom_frame) -->

  <arg name="estimation_odom" value="$(eval 'vo/odom' if arg('stereo') else 'odom')"/>

  <group>
    <remap from="camera/image_raw" to="$(arg camera_image)"/>
    <remap from="camera/camera_info" to="$(arg camera_info)"/>
    <remap from="scan" to="$(arg scan)"/>
    <remap from="odom" to="$(arg odom)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel)"/>
    <remap from="stereo/left/image_raw" to="$(arg stereo_left_image)"/>
    <remap from="stereo/left/camera_info" to="$(arg stereo_left_info)"/>
    <remap from="stereo/right/image_raw" to="$(arg stereo_right_image)"/>
    <remap from="stereo/right/camera_info" to="$(arg stereo_right_info)"/>

    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="$(arg manager_required)"/>
    <include file="$(find vs_nav_perception)/launch/perception.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="start_manager" value="false"/>
      <arg name="goal" value="$(arg goal)"/>
      <arg name="poster_size" value="$(arg poster_size)"/>
      <arg name="odom_topic" value="$(arg estimation_odom)"/>
    </include>
    <param name="landmark_detector/reference_from_simulator" value="$(arg reference_from_simulator)"/>
    <param name="landmark_detector/reference_image" value="$(arg reference_image)"/>
    <rosparam param="landmark_detector/region" subst_value="true">$(arg region)</rosparam>
    <param name="target_tracker/estimation/method" value="$(arg estimation)"/>
    <param name="target_tracker/base_frame" value="$(arg base_frame)"/>
    <param name="landmark_detector/camera_rectified" value="$(arg camera_rectified)"/>
    <param name="target_tracker/camera_rectified" value="$(arg camera_rectified)"/>
    <param name="landmark_detector/image_transport" value="$(arg image_transport)"/>
    <param name="target_tracker/image_transport" value="$(arg image_transport)"/>
    <include if="$(arg stereo)" file="$(find vs_nav_perception)/launch/stereo_odometry.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="start_manager" value="false"/>
      <arg name="heading_odom_topic" value="$(eval 'laser_odom' if arg('laser_heading') else '')"/>
    </include>
    <param if="$(arg stereo)" name="stereo_odometry/base_frame" value="$(arg base_frame)"/>
    <include if="$(eval arg('stereo') and arg('laser_heading'))" file="$(find vs_nav_obstacles)/launch/laser_odometry.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="start_manager" value="false"/>
    </include>
    <param if="$(eval arg('stereo') and arg('laser_heading'))" name="laser_odometry/base_frame" value="$(arg base_frame)"/>
    <include file="$(find vs_nav_obstacles)/launch/laser_obstacles.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="start_manager" value="false"/>
      <arg name="knot_spacing" value="0.3"/>
    </include>
    <param name="laser_obstacles/base_frame" value="$(arg base_frame)"/>
    <include file="$(find vs_nav_control)/launch/navigator.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="start_manager" value="false"/>
      <arg name="law" value="$(arg law)"/>
      <arg name="positioning" value="$(arg positioning)"/>
      <arg name="odom_topic" value="odom"/>
    </include>
    <param name="navigator/odom_frame" value="$(arg odom_frame)"/>
    <param name="navigator/base_frame" value="$(arg base_frame)"/>
    <param name="navigator/wait_for_goal" value="$(arg wait_for_goal)"/>
    <!-- last: the user's overrides win over every default above -->
    <rosparam if="$(eval config != '')" command="load" file="$(arg config)"/>
  </group>

  <!-- rviz: without a GPU (Mesa llvmpipe, Xvfb) the 3-D view is a flat flood unless OpenGL 2.1 is asked for -->
  <node if="$(arg gui)" pkg="rviz" type="rviz" name="rviz" args="--opengl 210 -d $(find vs_nav_control)/rviz/robot.rviz"/>
</launch>
