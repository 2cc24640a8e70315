// Test node for test/rostest/graph_builder.test: map_publisher -> /map -> graph_builder (topic
// mode). Checks the latched markers against the graph file the node wrote, the file against the
// build_graph CLI's output for the same map and parameters, the ~write_graph service, and the
// ROS parameter reader of nodes/lib (which needs a parameter server; the marker and message
// conversions are tested without one in test/ros/test_ros_conversions).
//
// Private parameters: ~map_file (the map map_publisher serves), ~graph_file (the builder's
// ~graph_file), ~builder_ns (default /graph_builder), ~build_graph (the CLI; default: beside this
// executable in the devel space), ~timeout (s, default 45), ~config_file
// (config/graph_builder.yaml, checked to leave every field to ~preset paper).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>

#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <yaml-cpp/yaml.h>
#include <visualization_msgs/MarkerArray.h>

#include "lib/graph_markers.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace fs = std::filesystem;
using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;

namespace {

std::string privateString(const std::string& name, const std::string& fallback) {
  std::string value;
  ros::NodeHandle("~").param(name, value, fallback);
  return value;
}

std::string builderNamespace() { return privateString("builder_ns", "/graph_builder"); }

double timeoutSeconds() {
  double t = 45.0;
  ros::NodeHandle("~").param("timeout", t, t);
  return t;
}

// The last MarkerArray with at least one vertex marker on the builder's latched topic.
class MarkerWaiter {
 public:
  MarkerWaiter() {
    ros::NodeHandle nh;
    sub_ = nh.subscribe(builderNamespace() + "/graph_markers", 1, &MarkerWaiter::callback, this);
  }
  bool wait(double seconds, MarkerArray* out) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool ok = cv_.wait_for(lock, std::chrono::duration<double>(seconds),
                                 [this] { return received_; });
    if (ok) *out = last_;
    return ok;
  }

 private:
  void callback(const MarkerArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_ = *msg;
    received_ = true;
    cv_.notify_all();
  }
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  MarkerArray last_;
  bool received_ = false;
};

MarkerArray waitForMarkers() {
  static MarkerArray markers;
  static bool have = false;
  if (!have) {
    MarkerWaiter waiter;
    have = waiter.wait(timeoutSeconds(), &markers);
    EXPECT_TRUE(have) << "no MarkerArray on " << builderNamespace() << "/graph_markers within "
                      << timeoutSeconds() << " s";
  }
  return markers;
}

std::vector<const Marker*> markersIn(const MarkerArray& array, const std::string& ns) {
  std::vector<const Marker*> out;
  for (const Marker& m : array.markers) {
    if (m.ns == ns && m.action == Marker::ADD) out.push_back(&m);
  }
  return out;
}

void expectSameGraph(const mrg::Graph& a, const mrg::Graph& b, const std::string& what) {
  ASSERT_EQ(a.numVertices(), b.numVertices()) << what;
  EXPECT_EQ(a.numEdges(), b.numEdges()) << what;
  for (mrg::VertexId v = 0; v < static_cast<mrg::VertexId>(a.numVertices()); ++v) {
    EXPECT_NEAR(a.vertex(v).x, b.vertex(v).x, 1e-9) << what << ": vertex " << v;
    EXPECT_NEAR(a.vertex(v).y, b.vertex(v).y, 1e-9) << what << ": vertex " << v;
    EXPECT_EQ(a.adjacentNodes(v), b.adjacentNodes(v)) << what << ": edges of vertex " << v;
  }
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string cliPath() {
  const std::string given = privateString("build_graph", "");
  if (!given.empty()) return given;
  return (fs::path(MRG_PROGRAM_DIR) / "build_graph").string();
}

}  // namespace

TEST(GraphBuilder, MarkersHoldOneVertexAndOneEdgeMarkerPerGraphElement) {
  const MarkerArray markers = waitForMarkers();
  ASSERT_FALSE(markers.markers.empty());
  EXPECT_EQ(markers.markers.front().action, Marker::DELETEALL);
  const std::string graph_file = privateString("graph_file", "");
  ASSERT_FALSE(graph_file.empty()) << "~graph_file not set";
  ASSERT_TRUE(fs::exists(graph_file)) << graph_file << " was not written before the markers";
  const mrg::Graph graph = mrg::loadGraphYaml(graph_file);
  ASSERT_GT(graph.numVertices(), 1u);

  const auto vertices = markersIn(markers, "vertices");
  const auto edges = markersIn(markers, "edges");
  const auto labels = markersIn(markers, "labels");
  EXPECT_EQ(vertices.size(), graph.numVertices());
  EXPECT_EQ(edges.size(), graph.numEdges());
  EXPECT_EQ(labels.size(), graph.numVertices());
  for (const Marker* m : vertices) {
    ASSERT_TRUE(graph.contains(m->id)) << "vertex marker id " << m->id;
    EXPECT_EQ(m->type, Marker::SPHERE);
    EXPECT_NEAR(m->pose.position.x, graph.vertex(m->id).x, 1e-9);
    EXPECT_NEAR(m->pose.position.y, graph.vertex(m->id).y, 1e-9);
    EXPECT_EQ(m->header.frame_id, "map");
  }
  for (const Marker* m : edges) {
    ASSERT_EQ(m->points.size(), 2u);
    const mrg::VertexId u = mrg::nearestVertex(graph, {m->points[0].x, m->points[0].y});
    const mrg::VertexId v = mrg::nearestVertex(graph, {m->points[1].x, m->points[1].y});
    EXPECT_TRUE(graph.hasEdge(u, v)) << "edge marker " << m->id << " joins no edge";
  }
  for (const Marker* m : labels) EXPECT_EQ(m->text, std::to_string(m->id));
  // Both stage layers are on by default in the .test file.
  EXPECT_EQ(markersIn(markers, "voronoi").size(), 1u);
  EXPECT_EQ(markersIn(markers, "critical_lines").size(), 1u);
}

TEST(GraphBuilder, WrittenGraphEqualsTheCliOutputForTheSameMapAndParameters) {
  waitForMarkers();
  const std::string graph_file = privateString("graph_file", "");
  const std::string map_file = privateString("map_file", "");
  ASSERT_FALSE(map_file.empty()) << "~map_file not set";
  ASSERT_TRUE(fs::exists(graph_file)) << graph_file;

  // The parameters the node used, as it published them (writeParams), read back generically.
  mrg::GraphBuilderParams builder;
  mrg::PreprocessParams preprocess;
  std::vector<mrg::ParamField> fields = builder.fields();
  for (const auto& f : preprocess.fields()) fields.push_back(f);
  ros::NodeHandle builder_nh(builderNamespace());
  for (const auto& f : fields) {
    EXPECT_TRUE(builder_nh.hasParam(f.name)) << "the node did not publish ~" << f.name;
  }
  mrg_ros::NodeParams(builder_nh).fields(fields);
  // The .test file sets a non-default value; it must have reached the node and come back.
  EXPECT_DOUBLE_EQ(builder.vertex_merge_distance, 1.9);
  // ~preset slam set the SLAM fixes first (the single parameter above changed one field after).
  std::string preset;
  EXPECT_TRUE(builder_nh.getParam("preset", preset));
  EXPECT_EQ(preset, "slam");
  EXPECT_TRUE(builder.repair_blocked_edges);
  EXPECT_FALSE(builder.merge_along_edges_only);
  EXPECT_DOUBLE_EQ(builder.min_part_area, 40.0);

  const std::string cli_out = graph_file + ".cli.yaml";
  std::ostringstream cmd;
  cmd << shellQuote(cliPath()) << " --map " << shellQuote(map_file) << " --out "
      << shellQuote(cli_out);
  for (const auto& f : fields) cmd << " " << mrg::flagName(f.name) << "=" << f.valueString();
  cmd << " > " << shellQuote(cli_out + ".log") << " 2>&1";
  const int status = std::system(cmd.str().c_str());
  std::string log;
  {
    std::ifstream in(cli_out + ".log");
    std::stringstream ss;
    ss << in.rdbuf();
    log = ss.str();
  }
  ASSERT_EQ(status, 0) << cmd.str() << "\n" << log;
  expectSameGraph(mrg::loadGraphYaml(graph_file), mrg::loadGraphYaml(cli_out), "node vs CLI");
  fs::remove(cli_out);
  fs::remove(cli_out + ".log");
}

TEST(GraphBuilder, WriteGraphServiceRewritesTheFile) {
  waitForMarkers();
  const std::string graph_file = privateString("graph_file", "");
  ASSERT_TRUE(fs::exists(graph_file));
  const mrg::Graph before = mrg::loadGraphYaml(graph_file);
  fs::remove(graph_file);
  const std::string service = builderNamespace() + "/write_graph";
  ASSERT_TRUE(ros::service::waitForService(service, ros::Duration(10.0))) << service;
  std_srvs::Trigger trigger;
  ASSERT_TRUE(ros::service::call(service, trigger));
  EXPECT_TRUE(trigger.response.success) << trigger.response.message;
  EXPECT_NE(trigger.response.message.find(graph_file), std::string::npos) << trigger.response.message;
  ASSERT_TRUE(fs::exists(graph_file));
  expectSameGraph(before, mrg::loadGraphYaml(graph_file), "service vs first write");
}

// The defaults file leaves the graph building and preprocessing fields to ~preset (paper): each
// is there commented out at its default, none is set (a set field would override any preset).
TEST(GraphBuilder, ConfigFileLeavesTheFieldsToThePreset) {
  const std::string config = privateString("config_file", "");
  ASSERT_FALSE(config.empty()) << "~config_file not set";
  const YAML::Node root = YAML::LoadFile(config);
  ASSERT_TRUE(root["preset"]) << config << " lacks preset";
  EXPECT_EQ(root["preset"].Scalar(), "paper");
  std::string text;
  {
    std::ifstream in(config);
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  mrg::GraphBuilderParams builder;
  mrg::PreprocessParams preprocess;
  std::vector<mrg::ParamField> fields = builder.fields();
  for (const auto& f : preprocess.fields()) fields.push_back(f);
  for (const mrg::ParamField& f : fields) {
    EXPECT_FALSE(root[f.name]) << config << " sets " << f.name << ", which would override ~preset";
    EXPECT_NE(text.find("\n# " + f.name + ": " + f.valueString() + "\n"), std::string::npos)
        << config << " lacks the commented default of " << f.name;
  }
  for (const char* name : {"frame_id", "publish_voronoi", "publish_critical_lines"}) {
    EXPECT_TRUE(root[name]) << config << " lacks " << name;
  }
}

// ---- nodes/lib on their own (the parameter server of this rostest) ------------------------

namespace {
struct ExampleParams {
  double length = 2.5;
  int count = 3;
  bool enabled = false;
  double range = 1.0;
  std::vector<mrg::ParamField> fields() {
    return {mrg::ParamField::realField("length", "m", "a length", &length, 0.0, 10.0),
            mrg::ParamField::integerField("count", "a count", &count, 0, 100),
            mrg::ParamField::flagField("enabled", "a switch", &enabled),
            mrg::ParamField::realField("range", "m", "a range, may be inf", &range, 0.0,
                                       std::numeric_limits<double>::infinity())};
  }
};

std::string expectParameterError(const ros::NodeHandle& nh, const std::string& what) {
  ExampleParams p;
  try {
    mrg_ros::NodeParams(nh).fields(p.fields());
  } catch (const mrg::ParameterError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParameterError for " << what;
  return "";
}
}  // namespace

TEST(RosParams, ReadsValuesLeavesAbsentOnesAndWritesBack) {
  ros::NodeHandle nh("~params_good");
  nh.setParam("length", 4);        // an int for a Real
  nh.setParam("enabled", true);
  nh.setParam("range", std::string("inf"));
  ExampleParams p;
  mrg_ros::NodeParams(nh).fields(p.fields());
  EXPECT_DOUBLE_EQ(p.length, 4.0);
  EXPECT_EQ(p.count, 3);  // absent: default kept
  EXPECT_TRUE(p.enabled);
  EXPECT_TRUE(std::isinf(p.range));

  ros::NodeHandle out("~params_written");
  p.count = 7;
  mrg_ros::writeParams(out, p.fields());
  ExampleParams q;
  mrg_ros::NodeParams(out).fields(q.fields());
  EXPECT_DOUBLE_EQ(q.length, 4.0);
  EXPECT_EQ(q.count, 7);
  EXPECT_TRUE(q.enabled);
  EXPECT_TRUE(std::isinf(q.range));
  int count = 0;
  EXPECT_TRUE(out.getParam("count", count));
  EXPECT_EQ(count, 7);
}

TEST(RosParams, BadValuesNameTheResolvedParameter) {
  {
    ros::NodeHandle nh("~params_range");
    nh.setParam("length", 12.0);
    const std::string msg = expectParameterError(nh, "out of range");
    EXPECT_NE(msg.find(nh.resolveName("length")), std::string::npos) << msg;
    EXPECT_NE(msg.find("outside"), std::string::npos) << msg;
  }
  {
    ros::NodeHandle nh("~params_type");
    nh.setParam("count", std::string("many"));
    const std::string msg = expectParameterError(nh, "a non-number string");
    EXPECT_NE(msg.find(nh.resolveName("count")), std::string::npos) << msg;
  }
  {
    ros::NodeHandle nh("~params_fraction");
    nh.setParam("count", 2.5);
    EXPECT_NE(expectParameterError(nh, "a fractional integer").find("integer"), std::string::npos);
  }
  {
    ros::NodeHandle nh("~params_bool");
    nh.setParam("length", true);
    EXPECT_FALSE(expectParameterError(nh, "a boolean for a number").empty());
  }
  {
    ros::NodeHandle nh("~params_flag");
    nh.setParam("enabled", 0.5);
    EXPECT_FALSE(expectParameterError(nh, "a number for a flag").empty());
  }
  {
    ros::NodeHandle nh("~params_list");
    std::vector<double> list{1.0, 2.0};
    nh.setParam("length", list);
    EXPECT_NE(expectParameterError(nh, "a list").find("list"), std::string::npos);
  }
}

TEST(RosParams, UnknownPrivateParametersAreNamed) {
  ros::NodeHandle nh("~params_unknown");
  nh.setParam("length", 2.0);
  nh.setParam("lenght", 3.0);  // misspelt
  nh.setParam("status/done", true);
  nh.setParam("extra/deep", 1);
  mrg_ros::NodeParams params(nh);
  ExampleParams p;
  params.fields(p.fields());
  params.known("status/");
  EXPECT_EQ(params.warnUnknown(), (std::vector<std::string>{"extra/deep", "lenght"}));
  EXPECT_DOUBLE_EQ(p.length, 2.0);
  EXPECT_EQ(params.integer("count", 9, 0, 100), 9);
  nh.setParam("count", 200);
  EXPECT_THROW(params.integer("count", 9, 0, 100), mrg::ParameterError);
  EXPECT_THROW(params.requiredString("absent_file"), mrg::ParameterError);
}

TEST(RosParams, StringAndBoolHelpers) {
  ros::NodeHandle nh("~params_helpers");
  EXPECT_EQ(mrg_ros::NodeParams(nh).string("absent", "fallback"), "fallback");
  nh.setParam("name", std::string("value"));
  EXPECT_EQ(mrg_ros::NodeParams(nh).string("name", ""), "value");
  nh.setParam("number", 3);
  EXPECT_THROW(mrg_ros::NodeParams(nh).string("number", ""), mrg::ParameterError);
  EXPECT_TRUE(mrg_ros::NodeParams(nh).boolean("absent", true));
  nh.setParam("switch", false);
  EXPECT_FALSE(mrg_ros::NodeParams(nh).boolean("switch", true));
  nh.setParam("word", std::string("maybe"));
  EXPECT_THROW(mrg_ros::NodeParams(nh).boolean("word", true), mrg::ParameterError);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "graph_builder_check");
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  // Leave no temporary files behind (the .test file puts them in /tmp).
  const std::string graph_file = privateString("graph_file", "");
  if (!graph_file.empty()) {
    std::error_code ec;
    fs::remove(graph_file, ec);
  }
  spinner.stop();
  ros::shutdown();
  return result;
}
