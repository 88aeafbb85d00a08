<launch>
  <!-- The whole system in the simulator: the simulator plus vs_nav.launch (one nodelet
       manager with the landmark detector, the target tracker, the laser obstacles and the
       navigator), the goal sent through vs_nav's action with the reference the simulator
       renders at the goal pose (render_reference.py send, as a user's send_goal).
       roslaunch vs_nav_sim navigate.launch [scenario:=FILE | world:=... goal:="[x, y, yaw]"] [gui:=true] [record:=true] -->
  <!-- a scenario file (vs_nav_sim/README.md, "Scenarios"): its world, start and goal replace world and goal -->
  <arg name="scenario" default=""/>
  <arg name="world" default="$(find vs_nav_sim)/worlds/thesis_experiment.yaml"/>
  <arg name="goal" default="[5.0, 0.0, 0.0]"/>     <!-- [m, m, rad] in map: the reference image is rendered here -->
  <arg name="gui" default="false"/>
  <arg name="record" default="false"/>
  <arg name="rate_factor" default="1.0"/>
  <arg name="law" default="IJP"/>
  <arg name="positioning" default="axis"/>
  <arg name="odom_topic" default="odom"/>
  <!-- the poster's printed size, a property of the goal: "[w, h]" in m, or [] (not given:
       measured from the motion while the poster is tracked). A scenario's poster_size is
       used when this is []. A given size is checked against the measured one and replaced
       by the measured scale when they disagree (vs_nav_perception/README.md) -->
  <arg name="poster_size" default="[]"/>
  <!-- the poster's plane while it is tracked: auto (PnP on the poster's model: the size
       given, or measured, §3.5.5.1) or homography (pairs of homographies and the measured
       motion, (3.30); poorly conditioned for a poster spanning a few degrees) -->
  <arg name="estimation" default="auto"/>
  <!-- stereo:=true (the default) renders the stereo pair (two renders at 15 Hz) and runs
       StereoOdometry in the manager; the tracker estimates the lost poster from vo/odom (the
       thesis's motion source, §3.5.5.2: with the laser odometry's heading 0.17 % / 0.012 deg/m
       over 2-20 m segments against the wheel odometry's 2.62 % / 0.62 deg/m,
       vs_nav_perception/README.md; in the scenario benchmark the estimate met the
       re-detection within 2.9 px median against 5.6 px from the wheel odometry, 24/24 runs
       either way, docs/results.md). stereo:=false: the wheel
       odometry (odom_topic) and no stereo rendering, for a lighter machine -->
  <arg name="stereo" default="true"/>
  <!-- laser_heading:=true (the default, with stereo) runs the laser odometry (vs_nav_obstacles'
       LaserOdometry: /scan + /odom -> /laser_odom) and gives vo/odom its scan-matched heading
       with the VO's translation (vs_nav_perception/README.md, "StereoOdometry"); false: the
       VO's own heading -->
  <arg name="laser_heading" default="true"/>
  <!-- a yaml of parameter overrides, one section per node (vs_nav.launch's config) -->
  <arg name="config" default=""/>
  <arg name="manager" default="vs_nav_manager"/>
  <arg name="manager_required" default="true"/>  <!-- vs_nav.launch's: false for manager:kill -->
  <arg name="bag" default="$(find vs_nav_sim)/../results/nav/navigate.bag"/>

  <include file="$(find vs_nav_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="gui" value="false"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="rate_factor" value="$(arg rate_factor)"/>
    <arg name="bag" value="$(arg bag)"/>
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="stereo" value="$(arg stereo)"/>
  </include>

  <!-- vs_nav itself, as on a robot (vs_nav_control/launch/vs_nav.launch): the simulator
       publishes under vs_nav's own topic names; vs_nav waits for the goal -->
  <include file="$(find vs_nav_control)/launch/vs_nav.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="manager_required" value="$(arg manager_required)"/>
    <arg name="odom" value="$(arg odom_topic)"/>
    <arg name="stereo" value="$(arg stereo)"/>
    <arg name="laser_heading" value="$(arg laser_heading)"/>
    <arg name="law" value="$(arg law)"/>
    <arg name="positioning" value="$(arg positioning)"/>
    <arg name="estimation" value="$(arg estimation)"/>
    <arg name="config" value="$(arg config)"/>
  </include>
  <!-- the goal: the reference rendered at the goal pose (a scenario's goal and poster size
       when one is given), sent through the action navigate_to_reference -->
  <node pkg="vs_nav_sim" type="render_reference.py" name="simulator_goal" output="screen" args="--send">
    <rosparam param="pose" subst_value="true">$(arg goal)</rosparam>
    <rosparam param="poster_size" subst_value="true">$(arg poster_size)</rosparam>
    <rosparam if="$(eval scenario != '')" command="load" file="$(arg scenario)" ns="scenario"/>
    <param if="$(eval scenario != '')" name="scenario_file" value="$(arg scenario)"/>
  </node>

  <node if="$(arg gui)" pkg="rviz" type="rviz" name="rviz" args="--opengl 210 -d $(find vs_nav_sim)/rviz/navigate.rviz"/>
</launch>
