// Test node for test/rostest/map_publisher.test: the latched map and map_metadata topics and the
// static_map service of map_publisher carry the map file exactly as the core loader reads it;
// the map <-> message conversions of nodes/lib round-trip and reject inconsistent messages; a
// bad map makes map_publisher exit with status 1 and a message naming the file.
//
// Private parameters: ~map_file (the map map_publisher serves), ~frame_id (expected frame,
// default "map"), ~timeout (s, default 20).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "lib/map_conversions.h"
#include "multi_robot_guidance/map/map_loader.h"

namespace fs = std::filesystem;

namespace {

std::string privateString(const std::string& name, const std::string& fallback) {
  std::string value;
  ros::NodeHandle("~").param(name, value, fallback);
  return value;
}

double timeoutSeconds() {
  double t = 20.0;
  ros::NodeHandle("~").param("timeout", t, t);
  return t;
}

template <class Msg>
typename Msg::ConstPtr waitLatched(const std::string& topic) {
  return ros::topic::waitForMessage<Msg>(topic, ros::Duration(timeoutSeconds()));
}

mrg::OccupancyGrid smallGrid() {
  mrg::OccupancyGrid g;
  g.width = 4;
  g.height = 3;
  g.resolution = 0.05;
  g.origin_x = -1.65;
  g.origin_y = 2.5;
  g.origin_yaw = 0.75;
  g.data = {0, 100, -1, 0, 0, 0, 50, 100, -1, -1, 0, 0};
  return g;
}

}  // namespace

TEST(MapPublisher, LatchedMapMatchesTheLoader) {
  const std::string map_file = privateString("map_file", "");
  ASSERT_FALSE(map_file.empty()) << "~map_file not set";
  const mrg::OccupancyGrid expected = mrg::loadMap(map_file);

  const auto map = waitLatched<nav_msgs::OccupancyGrid>("map");
  ASSERT_TRUE(map) << "no message on /map within the timeout";
  EXPECT_EQ(map->header.frame_id, privateString("frame_id", "map"));
  EXPECT_EQ(map->info.width, static_cast<uint32_t>(expected.width));
  EXPECT_EQ(map->info.height, static_cast<uint32_t>(expected.height));
  EXPECT_FLOAT_EQ(map->info.resolution, static_cast<float>(expected.resolution));
  EXPECT_DOUBLE_EQ(map->info.origin.position.x, expected.origin_x);
  EXPECT_DOUBLE_EQ(map->info.origin.position.y, expected.origin_y);
  EXPECT_EQ(map->data, expected.data);

  const auto meta = waitLatched<nav_msgs::MapMetaData>("map_metadata");
  ASSERT_TRUE(meta) << "no message on /map_metadata within the timeout";
  EXPECT_EQ(meta->width, map->info.width);
  EXPECT_EQ(meta->height, map->info.height);
  EXPECT_EQ(meta->map_load_time, map->info.map_load_time);

  nav_msgs::GetMap srv;
  ASSERT_TRUE(ros::service::waitForService("static_map", ros::Duration(timeoutSeconds())));
  ASSERT_TRUE(ros::service::call("static_map", srv));
  EXPECT_EQ(srv.response.map.data, expected.data);
  EXPECT_EQ(srv.response.map.info.width, map->info.width);

  // The received message converts back into the loader's grid, resolution included.
  const mrg::OccupancyGrid back = mrg_ros::fromOccupancyGridMsg(*map, "/map");
  EXPECT_EQ(back.width, expected.width);
  EXPECT_EQ(back.height, expected.height);
  EXPECT_DOUBLE_EQ(back.resolution, expected.resolution);
  EXPECT_EQ(back.data, expected.data);
}

TEST(MapConversions, RoundTripKeepsEverything) {
  const mrg::OccupancyGrid g = smallGrid();
  const ros::Time stamp(12.5);
  const nav_msgs::OccupancyGrid msg = mrg_ros::toOccupancyGridMsg(g, "world", stamp);
  EXPECT_EQ(msg.header.frame_id, "world");
  EXPECT_EQ(msg.header.stamp, stamp);
  EXPECT_EQ(msg.info.map_load_time, stamp);
  EXPECT_EQ(msg.info.width, 4u);
  EXPECT_EQ(msg.info.height, 3u);
  EXPECT_NEAR(msg.info.origin.orientation.z, std::sin(0.375), 1e-12);
  EXPECT_NEAR(msg.info.origin.orientation.w, std::cos(0.375), 1e-12);
  // Row-major from the lower-left cell on both sides.
  EXPECT_EQ(msg.data[static_cast<size_t>(g.index(2, 1))], 50);
  const mrg::OccupancyGrid back = mrg_ros::fromOccupancyGridMsg(msg);
  EXPECT_EQ(back.width, g.width);
  EXPECT_EQ(back.height, g.height);
  EXPECT_DOUBLE_EQ(back.resolution, 0.05);  // not the float 0.0500000007
  EXPECT_DOUBLE_EQ(back.origin_x, g.origin_x);
  EXPECT_DOUBLE_EQ(back.origin_y, g.origin_y);
  EXPECT_NEAR(back.origin_yaw, g.origin_yaw, 1e-12);
  EXPECT_EQ(back.data, g.data);
  const nav_msgs::MapMetaData info = mrg_ros::toMapMetaDataMsg(g);
  EXPECT_EQ(info.width, 4u);
  EXPECT_FLOAT_EQ(info.resolution, 0.05f);
}

TEST(MapConversions, InconsistentMessagesAreRejectedWithTheReason) {
  const nav_msgs::OccupancyGrid good = mrg_ros::toOccupancyGridMsg(smallGrid(), "map");
  const auto expectError = [](const nav_msgs::OccupancyGrid& m, const std::string& part) {
    try {
      mrg_ros::fromOccupancyGridMsg(m, "/test_map");
      ADD_FAILURE() << "accepted a message that should fail with '" << part << "'";
    } catch (const mrg_ros::MapMessageError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("/test_map"), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  nav_msgs::OccupancyGrid m = good;
  m.data.pop_back();
  expectError(m, "data has 11 values");
  m = good;
  m.info.resolution = 0.0f;
  expectError(m, "resolution");
  m = good;
  m.info.resolution = std::nanf("");
  expectError(m, "resolution");
  m = good;
  m.info.width = 0;
  m.data.clear();
  expectError(m, "empty map");
  m = good;
  m.info.origin.position.x = std::nan("");
  expectError(m, "not finite");
  m = good;
  m.info.origin.orientation.x = 0.7;
  m.info.origin.orientation.w = 0.7;
  m.info.origin.orientation.z = 0.0;
  expectError(m, "out of the x-y plane");
  // An all-zero quaternion (a default message) is read as no rotation.
  m = good;
  m.info.origin.orientation = geometry_msgs::Quaternion();
  EXPECT_DOUBLE_EQ(mrg_ros::fromOccupancyGridMsg(m).origin_yaw, 0.0);
}

TEST(MapPublisher, BadMapExitsNonZeroNamingTheFile) {
  const fs::path exe = fs::read_symlink("/proc/self/exe").parent_path() / "map_publisher";
  ASSERT_TRUE(fs::exists(exe)) << exe;
  const fs::path dir = fs::temp_directory_path() / ("mrg_map_publisher_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path yaml = dir / "broken.yaml";
  {
    std::ofstream out(yaml);
    out << "image: broken.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
           "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::ofstream img(dir / "broken.pgm", std::ios::binary);
    img << "P5\n10 10\n255\n" << std::string(50, '\xfe');  // half the pixels missing
  }
  const fs::path log = dir / "out.txt";
  // A node name of its own, so it does not replace the map_publisher under test.
  const std::string cmd = exe.string() + " " + yaml.string() +
                          " __name:=broken_map_publisher > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  std::ifstream in(log);
  const std::string output((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(output.find(yaml.string()), std::string::npos) << output;
  EXPECT_NE(output.find("truncated"), std::string::npos) << output;
  std::error_code ec;
  fs::remove_all(dir, ec);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "map_publisher_check");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
