// Test node for test/rostest/map_publisher.test: the latched map and map_metadata topics and the
// static_map service of map_publisher carry the map file exactly as the core loader reads it; a
// bad map makes map_publisher exit with status 1 and a message naming the file. (The map <->
// message conversions themselves are tested without a master in test/ros/test_ros_conversions.)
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

TEST(MapPublisher, BadMapExitsNonZeroNamingTheFile) {
  const fs::path exe = fs::path(MRG_PROGRAM_DIR) / "map_publisher";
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
