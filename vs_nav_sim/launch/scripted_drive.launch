<launch>
  <!-- Scripted drive through a world, headless, recording a bag and writing a camera
       frame and a top-down laser plot: the simulator alone. Ends when the script ends. -->
  <arg name="world" default="$(find vs_nav_sim)/worlds/thesis_experiment.yaml"/>
  <arg name="out_dir" default="$(find vs_nav_sim)/../results/scripted_drive"/>
  <arg name="rate_factor" default="1.0"/>
  <arg name="record" default="true"/>

  <include file="$(find vs_nav_sim)/launch/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rate_factor" value="$(arg rate_factor)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag" value="$(arg out_dir)/demo.bag"/>
  </include>

  <node pkg="vs_nav_sim" type="scripted_drive.py" name="scripted_drive" required="true" output="screen">
    <param name="world" value="$(arg world)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
  </node>
</launch>
