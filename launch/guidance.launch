<launch>
  <!-- Guidance on a map: map_publisher serves the map, policy_solver precomputes (or reuses)
       the value-iteration policies of the goals, guidance_controller runs episodes
       (~start_episode) from the person's locations (person_location / person_pose / tf).
       Solver parameters: config/guidance.yaml; controller: config/guidance_controller.yaml.
       Only the controller is required (its end ends the launch: nothing guides then);
       map_publisher (not needed once the others run) and policy_solver (reuses its files when
       it comes back) respawn.
       Defaults: the project's grid map and its graph (maps/graphs/grid.yaml). Example:
         roslaunch multi_robot_guidance guidance.launch map:=$(rospack find multi_robot_guidance)/maps/fig1.yaml graph:=/tmp/fig1_graph.yaml -->
  <arg name="map" default="$(find multi_robot_guidance)/maps/grid.yaml" doc="map YAML (map_server format)"/>
  <arg name="graph" default="$(find multi_robot_guidance)/maps/graphs/grid.yaml"
       doc="graph YAML of the map (build_graph --map MAP --out GRAPH)"/>
  <!-- The folder is named by the graph's whole path, so two graphs with the same file name in
       different folders do not share (and keep re-solving) one policy folder. -->
  <arg name="policy_dir"
       default="$(eval env('HOME') + '/.ros/multi_robot_guidance/policies/' + arg('graph').strip('/').replace('/', '_').rsplit('.', 1)[0])"
       doc="where the policy files and index.yaml go (one folder per graph file)"/>
  <arg name="goals" default="all" doc="goals to precompute: all or a list like 3,7,12 (others on demand)"/>
  <arg name="max_robots" default="5" doc="maxRobots of the model"/>
  <arg name="model" default="exp1" doc="model preset: exp1 or exp2"/>
  <arg name="policy" default="vi" doc="controller policy: vi or heuristic"/>
  <arg name="threads" default="0" doc="solver threads (0: every core)"/>
  <arg name="use_tf" default="false" doc="controller follows the tf frame 'person' in 'map'"/>
  <arg name="frame_id" default="map" doc="map frame"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/guidance.rviz"/>

  <node pkg="multi_robot_guidance" type="map_publisher" name="map_publisher" output="screen"
        respawn="true" respawn_delay="1">
    <param name="map_file" value="$(arg map)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>

  <node pkg="multi_robot_guidance" type="policy_solver" name="policy_solver" output="screen"
        respawn="true" respawn_delay="2">
    <rosparam command="load" file="$(find multi_robot_guidance)/config/guidance.yaml"/>
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="policy_dir" value="$(arg policy_dir)"/>
    <param name="goals" value="$(arg goals)"/>
    <param name="max_robots" value="$(arg max_robots)"/>
    <param name="model" value="$(arg model)"/>
    <param name="threads" value="$(arg threads)"/>
  </node>

  <node pkg="multi_robot_guidance" type="guidance_controller" name="guidance_controller" output="screen" required="true">
    <rosparam command="load" file="$(find multi_robot_guidance)/config/guidance_controller.yaml"/>
    <!-- With policy:=vi the controller takes map, graph, model and max_robots from the
         solver's policy index; those given here must agree with it (or it refuses to start). -->
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="policy" value="$(arg policy)"/>
    <param name="policy_solver_ns" value="/policy_solver"/>
    <param name="max_robots" value="$(arg max_robots)"/>
    <param name="model" value="$(arg model)"/>
    <param name="use_tf" value="$(arg use_tf)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>

  <!-- rviz with rviz/guidance.rviz, its view fitted to the map (nodes/rviz_view). -->
  <node if="$(arg rviz)" pkg="multi_robot_guidance" type="rviz_view" name="rviz"
        args="--map $(arg map) --config $(find multi_robot_guidance)/rviz/guidance.rviz"/>
</launch>
