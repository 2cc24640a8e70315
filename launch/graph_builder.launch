<launch>
  <!-- Serves a map (map_publisher) and builds its topological graph (graph_builder, topic mode:
       the graph is rebuilt on every map on /map). Markers: /graph_builder/graph_markers.
       Example: roslaunch multi_robot_guidance graph_builder.launch map:=$(rospack find multi_robot_guidance)/maps/fig1.yaml graph_file:=/tmp/fig1_graph.yaml rviz:=true -->
  <arg name="map" default="$(find multi_robot_guidance)/maps/grid.yaml"
       doc="map YAML in the map_server format"/>
  <arg name="graph_file" default="" doc="graph YAML written after each build (empty: not written; ~write_graph still needs it)"/>
  <arg name="images_dir" default="" doc="directory for the stage pictures 01_voronoi.png .. 09_graph.png (empty: none)"/>
  <arg name="config" default="$(find multi_robot_guidance)/config/graph_builder.yaml"
       doc="parameter file (name: value; the format of build_graph --config): preset and fields"/>
  <arg name="preset" default="" doc="graph preset (paper, slam) over the config file's; empty: the file's"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/graph.rviz"/>

  <include file="$(find multi_robot_guidance)/launch/map_publisher.launch">
    <arg name="map" value="$(arg map)"/>
  </include>

  <node pkg="multi_robot_guidance" type="graph_builder" name="graph_builder" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param if="$(eval preset != '')" name="preset" value="$(arg preset)"/>
    <param name="graph_file" value="$(arg graph_file)"/>
    <param name="images_dir" value="$(arg images_dir)"/>
  </node>

  <!-- rviz with rviz/graph.rviz, its view fitted to the map (nodes/rviz_view). -->
  <node if="$(arg rviz)" pkg="multi_robot_guidance" type="rviz_view" name="rviz"
        args="--map $(arg map) --config $(find multi_robot_guidance)/rviz/graph.rviz"/>
</launch>
