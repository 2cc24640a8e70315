<launch>
  <!-- What fleet_agreement.test (heuristic) and fleet_agreement_uct.test (UCT) share: the fleet
       (fleet_simulator with 3 robots and its person, fleet_controller with ~planner) on
       maps/grid.yaml and the check node test/rostest/fleet_agreement_check.py against
       evaluate_fleet with the same planner, on the first 100 instances of seed 7. Simulated time
       runs in fixed steps of 1 s, 300 steps per wall second, and stands still while the person
       waits for the controller (~hold_for_controller), as the batch's actions take no time. -->
  <arg name="test_name"/>
  <arg name="planner"/>
  <!-- UCT's simulations per decision (fixed, so both loops plan alike); the others ignore it -->
  <arg name="rollouts" default="100"/>
  <!-- episodes that must take the batch's time within 1 % (0: the means only) -->
  <arg name="min_same" default="0"/>
  <arg name="utility_weight" default="1.0"/>
  <arg name="map" default="$(find multi_robot_guidance)/maps/grid.yaml"/>
  <arg name="graph" default="$(find multi_robot_guidance)/maps/graphs/grid.yaml"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="multi_robot_guidance" type="fleet_simulator" name="fleet_simulator" output="log">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="robots" value="3"/>
    <param name="utility_weight" value="$(arg utility_weight)"/>
    <param name="publish_clock" value="true"/>
    <param name="rate" value="300.0"/>
    <param name="time_scale" value="300.0"/>
    <param name="fixed_step" value="true"/>
    <param name="hold_for_controller" value="true"/>
  </node>
  <node pkg="multi_robot_guidance" type="fleet_controller" name="fleet_controller" output="log">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="robots" value="3"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="rollouts" value="$(arg rollouts)"/>
    <param name="utility_weight" value="$(arg utility_weight)"/>
    <param name="robot_timeout" value="30.0"/>
  </node>
  <test test-name="$(arg test_name)" pkg="multi_robot_guidance" type="fleet_agreement_check.py" time-limit="120.0">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="robots" value="3"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="rollouts" value="$(arg rollouts)"/>
    <param name="num_episodes" value="100"/>
    <param name="seed" value="7"/>
    <param name="min_same" value="$(arg min_same)"/>
  </test>
</launch>
