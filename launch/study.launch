<launch>
  <!-- The browser study (docs/study.md): map_publisher, policy_solver (the VI policies of the
       study's goals under the study's model) and study_server, which serves the page and starts
       a guidance_controller for each participant. `make study` runs it on the project's grid
       map (studies/exp2_grid.yaml). Example:
         roslaunch multi_robot_guidance study.launch port:=8080 host:=0.0.0.0 -->
  <arg name="study" default="$(find multi_robot_guidance)/studies/exp2_grid.yaml" doc="study file"/>
  <arg name="map" default="$(find multi_robot_guidance)/maps/grid.yaml" doc="the study file's map"/>
  <arg name="graph" default="$(find multi_robot_guidance)/maps/graphs/grid.yaml" doc="the study file's graph"/>
  <arg name="goals" default="all" doc="goals the solver precomputes: all or a list like 3,7,12 (others on demand)"/>
  <arg name="model" default="exp2" doc="model preset (the study file's model)"/>
  <arg name="max_robots" default="5" doc="the study file's max_robots"/>
  <arg name="policy_dir"
       default="$(eval env('HOME') + '/.ros/multi_robot_guidance/policies/exp2_' + arg('graph').strip('/').replace('/', '_').rsplit('.', 1)[0])"
       doc="where the policy files go (one folder per graph file and model)"/>
  <arg name="db" default="default" doc="SQLite file or postgresql:// URL (default: ~/.ros/multi_robot_guidance/studies/NAME.sqlite)"/>
  <arg name="host" default="127.0.0.1" doc="address to listen on (0.0.0.0 for an online study)"/>
  <arg name="port" default="8080" doc="TCP port"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/guidance.rviz (the researcher's view)"/>

  <node pkg="multi_robot_guidance" type="map_publisher" name="map_publisher" required="true">
    <param name="map_file" value="$(arg map)"/>
  </node>
  <node pkg="multi_robot_guidance" type="policy_solver" name="policy_solver" output="screen" required="true">
    <param name="map_file" value="$(arg map)"/>
    <param name="graph_file" value="$(arg graph)"/>
    <param name="policy_dir" value="$(arg policy_dir)"/>
    <param name="model" value="$(arg model)"/>
    <param name="max_robots" value="$(arg max_robots)"/>
    <param name="goals" value="$(arg goals)"/>
  </node>
  <node pkg="multi_robot_guidance" type="study_server" name="study_server" output="screen" required="true">
    <param name="study_file" value="$(arg study)"/>
    <param if="$(eval arg('db') != 'default')" name="db" value="$(arg db)"/>
    <param name="host" value="$(arg host)"/>
    <param name="port" value="$(arg port)"/>
  </node>
  <!-- rviz with rviz/guidance.rviz, its view fitted to the map (nodes/rviz_view). -->
  <node if="$(arg rviz)" pkg="multi_robot_guidance" type="rviz_view" name="rviz"
        args="--map $(arg map) --config $(find multi_robot_guidance)/rviz/guidance.rviz"/>
</launch>
