<launch>
  <!-- One live guidance episode over a map and its topological graph: map_publisher (the map),
       policy_solver (the VI policy of the goal, solved or reused in policy_dir),
       guidance_controller (places robots, publishes markers), simulated_human (walks by the
       hand-coded human model at `speed` m/s, tf map -> person, graph markers) and, with
       rviz:=true, rviz/guidance.rviz. The episode starts by itself (simulated_human
       ~auto_start); start more with
         rosservice call /simulated_human/start_episode "{start_node: 0, start_dir: 0, goal: 24, robots: 2}"
       Example:
         roslaunch multi_robot_guidance guidance_episode.launch graph:=/tmp/grid_graph.yaml goal:=24 rviz:=true -->
  <arg name="map" default="$(find multi_robot_guidance)/maps/grid.yaml" doc="map_server YAML"/>
  <arg name="graph" default="$(find multi_robot_guidance)/maps/graphs/grid.yaml"
       doc="graph YAML of that map (from build_graph)"/>
  <arg name="policy" default="vi" doc="vi or heuristic"/>
  <arg name="model" default="exp1" doc="model preset: exp1 or exp2"/>
  <!-- The same default as guidance.launch (test_launch_files checks that shared arguments agree). -->
  <arg name="policy_dir"
       default="$(eval env('HOME') + '/.ros/multi_robot_guidance/policies/' + arg('graph').strip('/').replace('/', '_').rsplit('.', 1)[0])"
       doc="where the policy files and index.yaml go (one folder per graph file)"/>
  <arg name="max_robots" default="5" doc="maxRobots of the VI solve"/>
  <arg name="start" default="0" doc="start node"/>
  <arg name="start_dir" default="0" doc="start direction bin 0..15 (0 = +x)"/>
  <arg name="goal" default="24" doc="goal node"/>
  <arg name="robots" default="2" doc="robots available in the episode"/>
  <arg name="speed" default="1.5" doc="walking speed of the simulated person, m/s (0: instant)"/>
  <arg name="seed" default="0" doc="seed of the simulated person"/>
  <arg name="auto_start" default="true" doc="start the episode at once"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/guidance.rviz"/>

  <!-- map_publisher is not needed once the others run: it respawns, it does not end the launch -->
  <node pkg="multi_robot_guidance" type="map_publisher" name="map_publisher" respawn="true"
        respawn_delay="1">
    <param name="map_file" value="$(arg map)"/>
  </node>
  <node pkg="multi_robot_guidance" type="policy_solver" name="policy_solver" output="screen">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="policy_dir" value="$(arg policy_dir)"/>
    <param name="model" value="$(arg model)"/>
    <param name="max_robots" value="$(arg max_robots)"/>
    <rosparam param="goals" subst_value="true">[$(arg goal)]</rosparam>
  </node>
  <node pkg="multi_robot_guidance" type="guidance_controller" name="guidance_controller" output="screen">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="policy" value="$(arg policy)"/>
    <param name="model" value="$(arg model)"/>
    <param name="max_robots" value="$(arg max_robots)"/>
  </node>
  <node pkg="multi_robot_guidance" type="simulated_human" name="simulated_human" output="screen">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="model" value="$(arg model)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="speed" value="$(arg speed)"/>
    <param name="auto_start" value="$(arg auto_start)"/>
    <param name="start_node" value="$(arg start)"/>
    <param name="start_dir" value="$(arg start_dir)"/>
    <param name="goal" value="$(arg goal)"/>
    <param name="robots" value="$(arg robots)"/>
  </node>
  <!-- rviz with rviz/guidance.rviz, its view fitted to the map (nodes/rviz_view). -->
  <node if="$(arg rviz)" pkg="multi_robot_guidance" type="rviz_view" name="rviz"
        args="--map $(arg map) --config $(find multi_robot_guidance)/rviz/guidance.rviz"/>
</launch>
