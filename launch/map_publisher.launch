<launch>
  <!-- Serves a map_server-format map (YAML + PGM/PNG) on the latched topics map and
       map_metadata and the service static_map. A map that cannot be loaded stops the launch. -->
  <arg name="map" default="$(find multi_robot_guidance)/maps/grid.yaml"
       doc="map YAML in the map_server format"/>
  <arg name="frame_id" default="map" doc="frame of the published map"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/graph.rviz (the map), fitted to the map"/>
  <node pkg="multi_robot_guidance" type="map_publisher" name="map_publisher" output="screen"
        required="true">
    <param name="map_file" value="$(arg map)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
  <!-- rviz with rviz/graph.rviz, its view fitted to the map (nodes/rviz_view). -->
  <node if="$(arg rviz)" pkg="multi_robot_guidance" type="rviz_view" name="rviz"
        args="--map $(arg map) --config $(find multi_robot_guidance)/rviz/graph.rviz"/>
</launch>
