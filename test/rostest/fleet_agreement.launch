<launch>
  <!-- What fleet_agreement.test (heuristic), fleet_agreement_uct.test (UCT) and
       fleet_agreement_hold_max.test (heuristic, no person tf) share: the fleet (fleet_simulator
       with 3 robots and its person, fleet_controller with ~planner) on maps/grid.yaml and the
       check node test/rostest/fleet_agreement_check.py against evaluate_fleet with the same
       planner, on the first `episodes` instances of seed 7. Simulated time runs in fixed steps
       of 1 s, 300 steps per wall second, and stands still while the person waits for the
       controller (~hold_for_controller), as the batch's actions take no time. -->
  <arg name="test_name"/>
  <arg name="planner"/>
  <!-- UCT's simulations per decision (fixed, so both loops plan alike); the others ignore it -->
  <arg name="rollouts" default="100"/>
  <!-- episodes that must take the batch's time within 1 % (0: the means only) -->
  <arg name="min_same" default="0"/>
  <!-- the most utility per episode the ROS loop may lose beyond the batch, on average (negative: not checked) -->
  <arg name="max_extra_loss" default="-1"/>
  <arg name="utility_weight" default="1.0"/>
  <arg name="episodes" default="100"/>
  <!-- the controller's: the person's tf frame (a released robot showing its screen leaves once
       the person has left their node) and the longest it shows it after the release -->
  <arg name="person_frame" default="person"/>
  <arg name="screen_hold_max" default="10.0"/>
  <!-- the simulated person's tf is exact: a released robot may leave as soon as they step off -->
  <arg name="departure_radius" default="0.3"/>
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
    <param name="person_frame" value="$(arg person_frame)"/>
    <param name="screen_hold_max" value="$(arg screen_hold_max)"/>
    <param name="departure_radius" value="$(arg departure_radius)"/>
  </node>
  <test test-name="$(arg test_name)" pkg="multi_robot_guidance" type="fleet_agreement_check.py" time-limit="120.0">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="robots" value="3"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="rollouts" value="$(arg rollouts)"/>
    <param name="num_episodes" value="$(arg episodes)"/>
    <param name="seed" value="7"/>
    <param name="min_same" value="$(arg min_same)"/>
    <param name="max_extra_loss" value="$(arg max_extra_loss)"/>
  </test>
</launch>
