<?xml version="1.0"?>
<package format="3">
  <name>multi_robot_guidance</name>
  <version>0.1.0</version>
  <description>
    Multi-robot human guidance on topological graphs: builds a topological graph from an
    occupancy grid, solves the guidance MDP by value iteration (with the heuristic baseline),
    and runs guidance through ROS nodes and a simulated person.
  </description>
  <maintainer email="maintainers@multi-robot-guidance.invalid">multi_robot_guidance maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>boost</depend>

  <exec_depend>rospy</exec_depend>
  <!-- nodes/rviz_view: rviz:=true of the launch files -->
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <!-- scripts/dask_solve_policies.py (the policies solved on a Dask cluster) -->
  <exec_depend>python3-dask</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <!-- study_server (the browser study, docs/study.md): web server, three.js, PostgreSQL -->
  <exec_depend>python3-tornado</exec_depend>
  <exec_depend>libjs-three</exec_depend>
  <exec_depend>python3-psycopg2</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rosunit</test_depend>
  <!-- the study's browser and database tests -->
  <test_depend>chromium</test_depend>
  <test_depend>chromium-driver</test_depend>
  <test_depend>python3-selenium</test_depend>
  <test_depend>postgresql</test_depend>
</package>
