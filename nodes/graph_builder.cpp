// graph_builder: builds the topological graph of a map (from ~map_file, or from every map on the
// `map` topic), publishes it and the build stages as latched rviz markers, writes the graph YAML
// and optionally the stage pictures. Only translates: ROS parameters and messages in, core calls
// (buildGraphFromMap, saveGraphYaml, writePipelineImages), markers and files out.
#include <cstdlib>
#include <exception>
#include <string>

#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

#include "lib/node_help.h"
#include "lib/graph_markers.h"
#include "lib/map_conversions.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/topology/graph_pipeline.h"
#include "multi_robot_guidance/topology/graph_presets.h"
#include "multi_robot_guidance/map/map_loader.h"

namespace {

class GraphBuilderNode {
 public:
  GraphBuilderNode() : private_nh_("~") {}

  // Reads the parameters, sets up topics and the service, and builds from ~map_file when set.
  // Returns false (after ROS_FATAL) when the node cannot start.
  bool start(mrg_ros::OwnParams& own) {
    std::vector<mrg::ParamField> fields = parameterFields();
    try {
      mrg_ros::NodeParams params(private_nh_);
      // The preset first, then the fields set on the server (a parameter file loaded with
      // rosparam, or single <param>s) change it field by field, as build_graph's --preset,
      // --config and flags do.
      preset_ = params.string("preset", "paper");
      try {
        mrg::applyGraphPreset(mrg::graphPreset(preset_), fields);
      } catch (const mrg::ParameterError& e) {
        throw mrg_ros::paramError(params.handle(), "preset", e.what());
      }
      params.fields(fields);
      // The sanity rules' names may be in the same parameter file (check_graph reads them).
      for (const std::string& name : mrg::graphParameterNames()) params.known(name);
      map_file_ = params.string("map_file", "");
      graph_file_ = params.string("graph_file", "");
      images_dir_ = params.string("images_dir", "");
      marker_options_.frame_id = params.string("frame_id", "map");
      marker_options_.voronoi = params.boolean("publish_voronoi", true);
      marker_options_.critical_lines = params.boolean("publish_critical_lines", true);
      params.warnUnknown();
    } catch (const std::exception& e) {
      ROS_FATAL("%s", e.what());
      return false;
    }
    // Publish the values in use, so `rosparam get` (and tests) see the defaults too; those it
    // was not given go when the node ends (a later start must not take them as given).
    for (const mrg::ParamField& f : fields) {
      if (!private_nh_.hasParam(f.name)) own.addStatus(f.name);
    }
    for (const char* name : {"preset", "frame_id", "publish_voronoi", "publish_critical_lines"}) {
      if (!private_nh_.hasParam(name)) own.addStatus(name);
    }
    mrg_ros::writeParams(private_nh_, fields);
    private_nh_.setParam("preset", preset_);
    private_nh_.setParam("frame_id", marker_options_.frame_id);
    private_nh_.setParam("publish_voronoi", marker_options_.voronoi);
    private_nh_.setParam("publish_critical_lines", marker_options_.critical_lines);
    ROS_INFO_STREAM("graph_builder parameters (preset " << preset_ << " and the values given):\n"
                    << mrg_ros::describeParams(fields));

    markers_pub_ = private_nh_.advertise<visualization_msgs::MarkerArray>("graph_markers", 1, true);
    write_service_ = private_nh_.advertiseService("write_graph", &GraphBuilderNode::writeGraph, this);

    if (!map_file_.empty()) {
      mrg::OccupancyGrid grid;
      try {
        grid = mrg::loadMap(map_file_);
      } catch (const std::exception& e) {
        ROS_FATAL("cannot load ~map_file %s: %s", map_file_.c_str(), e.what());
        return false;
      }
      if (!build(grid, "map file " + map_file_)) return false;
    } else {
      map_sub_ = nh_.subscribe("map", 1, &GraphBuilderNode::mapCallback, this);
      ROS_INFO("graph_builder: ~map_file is empty; waiting for maps on %s",
               map_sub_.getTopic().c_str());
    }
    return true;
  }

 private:
  std::vector<mrg::ParamField> parameterFields() { return pipeline_params_.fields(); }

  void mapCallback(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
    mrg::OccupancyGrid grid;
    try {
      grid = mrg_ros::fromOccupancyGridMsg(*msg, "the map on " + map_sub_.getTopic());
    } catch (const std::exception& e) {
      ROS_ERROR("graph_builder: ignoring a map message: %s", e.what());
      return;
    }
    ++maps_received_;
    build(grid, "map #" + std::to_string(maps_received_) + " on " + map_sub_.getTopic());
  }

  // Preprocesses (when enabled), builds, logs the stages, publishes the markers and writes the
  // outputs. Returns false when the map gives no graph (the error is logged).
  bool build(mrg::OccupancyGrid grid, const std::string& source) {
    const ros::WallTime started = ros::WallTime::now();
    ROS_INFO("graph_builder: building the graph of the %s: %d x %d cells at %g m", source.c_str(),
             grid.width, grid.height, grid.resolution);
    mrg::GraphPipelineResult pipeline;
    std::vector<std::string> builder_lines;
    try {
      pipeline = mrg::buildGraphFromMap(grid, pipeline_params_, [&](const std::string& line) {
        ROS_INFO("graph_builder: %s", line.c_str());
        if (line.rfind("preprocess: ", 0) != 0) builder_lines.push_back(line);
      });
    } catch (const std::exception& e) {
      ROS_ERROR("graph_builder: no graph for the %s: %s", source.c_str(), e.what());
      return false;
    }
    const mrg::GraphBuildResult& result = pipeline.build;
    // The stage log (counts and what was dropped), unless the progress lines said it all.
    if (result.log != builder_lines) {
      for (const std::string& line : result.log) ROS_INFO("graph_builder: %s", line.c_str());
    }
    ROS_INFO("graph_builder: graph of the %s: %zu vertices, %zu edges (%.2f s)", source.c_str(),
             result.graph.numVertices(), result.graph.numEdges(),
             (ros::WallTime::now() - started).toSec());

    graph_ = result.graph;
    have_graph_ = true;
    // The file first, then the markers: whoever sees the markers can read the file.
    if (!graph_file_.empty()) {
      std::string message;
      saveGraph(&message);
      if (!message.empty()) ROS_INFO("graph_builder: %s", message.c_str());
    }
    if (!images_dir_.empty()) {
      try {
        const auto paths = mrg::writePipelineImages(pipeline, pipeline_params_, images_dir_);
        ROS_INFO("graph_builder: wrote %zu stage pictures to %s", paths.size(), images_dir_.c_str());
      } catch (const std::exception& e) {
        ROS_ERROR("graph_builder: stage pictures: %s", e.what());
      }
    }
    markers_pub_.publish(mrg_ros::buildResultMarkers(pipeline.grid, result, ros::Time::now(), marker_options_));
    return true;
  }

  // Writes the current graph to ~graph_file; the message says what happened.
  bool saveGraph(std::string* message) {
    if (!have_graph_) {
      *message = "no graph has been built yet";
      return false;
    }
    if (graph_file_.empty()) {
      *message = "~graph_file is not set";
      return false;
    }
    try {
      mrg::saveGraphYaml(graph_, graph_file_);
    } catch (const std::exception& e) {
      *message = std::string("cannot write the graph: ") + e.what();
      ROS_ERROR("graph_builder: %s", message->c_str());
      return false;
    }
    *message = "wrote " + std::to_string(graph_.numVertices()) + " vertices, " +
               std::to_string(graph_.numEdges()) + " edges to " + graph_file_;
    return true;
  }

  bool writeGraph(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    response.success = saveGraph(&response.message);
    return true;
  }

  ros::NodeHandle nh_;
  ros::NodeHandle private_nh_;
  mrg::GraphPipelineParams pipeline_params_;
  mrg_ros::GraphMarkerOptions marker_options_;
  std::string preset_;
  std::string map_file_, graph_file_, images_dir_;
  ros::Publisher markers_pub_;
  ros::Subscriber map_sub_;
  ros::ServiceServer write_service_;
  mrg::Graph graph_;
  bool have_graph_ = false;
  int maps_received_ = 0;  // valid map messages, to tell builds apart in the log
};

}  // namespace

int main(int argc, char** argv) {
  if (mrg_ros::printHelpIfAsked(argc, argv, "graph_builder",
                                "Builds the topological graph of ~map_file, or of every map on the "
                                "map topic; latched rviz markers, ~write_graph, optional stage "
                                "pictures.")) {
    return 0;
  }
  const std::vector<std::string> command_line = mrg_ros::OwnParams::fromCommandLine(argc, argv);
  ros::init(argc, argv, "graph_builder");
  mrg_ros::OwnParams own(ros::NodeHandle("~"), command_line, {});
  GraphBuilderNode node;
  if (!node.start(own)) return 1;
  ros::spin();
  return 0;
}
