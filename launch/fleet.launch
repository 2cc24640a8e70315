<launch>
  <!-- A fleet guiding a person, live: map_publisher (the map), fleet_simulator (the robots
       robot_0 .. robot_{robots-1} with their move_base servers, tf, screens, background tasks,
       and, with person:=simulated, the simulated person), fleet_controller (plans online with
       `planner`) and, with rviz:=true, rviz/fleet.rviz. Start an episode with
         rosservice call /fleet_simulator/start_episode "{start_node: 0, start_dir: 0, goal: 24, robots: 0}"
       or the batch evaluator's instance 5 of seed 7 with
         rosservice call /fleet_simulator/start_instance "{instance: 5, seed: 7}"
       time_scale > 1 runs simulated time faster (the simulator publishes /clock). With
       person:=none a person tracker publishes person_location and calls
       /fleet_controller/start_episode itself (docs/fleet.md, "ROS nodes"). -->
  <arg name="map" default="$(find multi_robot_guidance)/maps/grid.yaml" doc="map_server YAML"/>
  <arg name="graph" default="$(find multi_robot_guidance)/maps/graphs/grid.yaml"
       doc="graph YAML of that map (from build_graph)"/>
  <arg name="fleet_robots" default="3" doc="robots of the fleet (the robots argument of the other launch files is the robots one episode may use)"/>
  <arg name="home_bases" default="" doc="their home base vertices, &quot;3,7,12&quot; (empty: spread over the graph)"/>
  <arg name="planner" default="uct" doc="single_robot, heuristic or uct"/>
  <arg name="rollouts" default="1000" doc="UCT rollouts per decision (0: the time budget)"/>
  <arg name="robot_speed" default="0.5" doc="m/s of the robots"/>
  <arg name="task_seed" default="0" doc="seed of the robots' background tasks"/>
  <arg name="seed" default="0" doc="seed of the planner and of the simulated person"/>
  <arg name="time_scale" default="1.0" doc="simulated seconds per wall second"/>
  <arg name="person" default="simulated" doc="simulated: fleet_simulator's person (the fleet human model of the C++ core); none: a person tracker publishes person_location"/>
  <arg name="person_frame" default="person" doc="tf frame of the person (the simulated person's, or the tracker's): a released robot showing its screen leaves once the person has left the node"/>
  <arg name="screen_hold_max" default="10.0" doc="s a released robot shows its screen at most (0: until the person has left)"/>
  <arg name="departure_radius" default="1.0" doc="m from their node beyond which the person's tf has left it (about 4 sigma of a tracker's noise)"/>
  <arg name="hold_for_controller" default="false" doc="true: simulated time stands still while the person waits for the controller (as the batch evaluator)"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/fleet.rviz"/>

  <param name="/use_sim_time" value="true"/>
  <node pkg="multi_robot_guidance" type="map_publisher" name="map_publisher" required="true">
    <param name="map_file" value="$(arg map)"/>
  </node>
  <node pkg="multi_robot_guidance" type="fleet_simulator" name="fleet_simulator" output="screen" required="true">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="robots" value="$(arg fleet_robots)"/>
    <param name="home_bases" value="$(arg home_bases)"/>
    <param name="robot_speed" value="$(arg robot_speed)"/>
    <param name="task_seed" value="$(arg task_seed)"/>
    <param name="person_seed" value="$(arg seed)"/>
    <param name="publish_clock" value="true"/>
    <param name="time_scale" value="$(arg time_scale)"/>
    <param name="person" value="$(eval arg('person') == 'simulated')"/>
    <param name="hold_for_controller" value="$(arg hold_for_controller)"/>
    <param name="person_frame" value="$(arg person_frame)"/>
  </node>
  <node pkg="multi_robot_guidance" type="fleet_controller" name="fleet_controller" output="screen" required="true">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="robots" value="$(arg fleet_robots)"/>
    <param name="home_bases" value="$(arg home_bases)"/>
    <param name="robot_speed" value="$(arg robot_speed)"/>
    <param name="task_seed" value="$(arg task_seed)"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="rollouts" value="$(arg rollouts)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="person_frame" value="$(arg person_frame)"/>
    <param name="screen_hold_max" value="$(arg screen_hold_max)"/>
    <param name="departure_radius" value="$(arg departure_radius)"/>
  </node>
  <!-- rviz with rviz/fleet.rviz, its view fitted to the map (nodes/rviz_view). -->
  <node if="$(arg rviz)" pkg="multi_robot_guidance" type="rviz_view" name="rviz"
        args="--map $(arg map) --config $(find multi_robot_guidance)/rviz/fleet.rviz"/>
</launch>
