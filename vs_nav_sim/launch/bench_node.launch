<launch>
  <!-- ./vsnav bench sim: the node at full speed, with subscribers on every sensor topic. -->
  <param name="/use_sim_time" value="true"/>
  <node pkg="vs_nav_sim" type="simulator" name="simulator" required="true">
    <rosparam command="load" file="$(find vs_nav_sim)/config/simulator.yaml"/>
    <param name="world" value="$(find vs_nav_sim)/worlds/thesis_experiment.yaml"/>
    <param name="rate_factor" value="0.0"/>
  </node>
  <node pkg="vs_nav_sim" type="bench_node.py" name="bench_node" required="true" output="screen"/>
</launch>
