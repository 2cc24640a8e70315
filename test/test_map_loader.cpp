#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/util/files.h"
#include "fifo_release.h"
#include "reference_data.h"

using namespace mrg;
namespace fs = std::filesystem;

namespace {

const char* kGoodYaml =
    "image: map.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
    "occupied_thresh: 0.65\nfree_thresh: 0.196\n";

// Each test gets a fresh directory under the system temp folder, removed afterwards.
class MapLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() /
           ("mrg_test_map_loader_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& contents) const {
    std::ofstream out(path(name), std::ios::binary);
    out << contents;
    return path(name);
  }
  // A YAML naming `image` with the given extra/override lines appended.
  std::string writeYaml(const std::string& name, const std::string& image,
                        const std::string& extra = "") const {
    return write(name, "image: " + image +
                           "\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n" + extra);
  }
  // P5 8-bit from rows given top first.
  static std::string p5(int w, int h, const std::vector<int>& values, int maxval = 255) {
    std::string s = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n" +
                    std::to_string(maxval) + "\n";
    for (int v : values) {
      if (maxval > 255) s += static_cast<char>((v >> 8) & 0xff);
      s += static_cast<char>(v & 0xff);
    }
    return s;
  }
  fs::path dir_;
};

// Loads and expects a MapLoadError whose message names `must_name` (and `also` if given).
void expectLoadError(const std::string& yaml, const std::string& must_name,
                     const std::string& also = "", const std::string& problem = "") {
  try {
    loadMap(yaml);
    ADD_FAILURE() << "no MapLoadError for " << yaml;
  } catch (const MapLoadError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(must_name), std::string::npos) << "message does not name " << must_name
                                                      << ": " << msg;
    if (!also.empty()) {
      EXPECT_NE(msg.find(also), std::string::npos) << "message does not name " << also << ": "
                                                   << msg;
    }
    if (!problem.empty()) {
      EXPECT_NE(msg.find(problem), std::string::npos) << "message does not say '" << problem
                                                      << "': " << msg;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type for " << yaml << ": " << e.what();
  }
}

// 3 x 2 image, rows top first: free, occupied, unknown / occupied, free, free.
const std::vector<int> kSmall = {254, 0, 205, 0, 254, 254};

}  // namespace

// ---- YAML errors --------------------------------------------------------------------------------

TEST_F(MapLoaderTest, MissingOrUnreadableYaml) {
  expectLoadError(path("nope.yaml"), path("nope.yaml"), "", "does not exist");
  fs::create_directories(path("adir.yaml"));
  expectLoadError(path("adir.yaml"), path("adir.yaml"), "", "directory");
  if (::geteuid() != 0) {  // root reads files whatever their mode
    write("map.pgm", p5(3, 2, kSmall));
    const std::string yaml = writeYaml("locked.yaml", "map.pgm");
    fs::permissions(yaml, fs::perms::none);
    expectLoadError(yaml, yaml, "", "cannot open");
  }
}

TEST_F(MapLoaderTest, NotYamlOrNotAMap) {
  expectLoadError(write("bad.yaml", "image: [unclosed\nresolution: {"), path("bad.yaml"), "",
                  "not valid YAML");
  expectLoadError(write("list.yaml", "- 1\n- 2\n"), path("list.yaml"), "", "not a map");
  expectLoadError(write("scalar.yaml", "hello\n"), path("scalar.yaml"), "", "not a map");
  expectLoadError(write("empty.yaml", ""), path("empty.yaml"), "", "not a map");
}

TEST_F(MapLoaderTest, MissingFields) {
  write("map.pgm", p5(3, 2, kSmall));
  const std::vector<std::string> fields = {"image", "resolution", "origin", "negate",
                                           "occupied_thresh", "free_thresh"};
  for (const auto& field : fields) {
    std::string text;
    std::istringstream lines(kGoodYaml);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(field + ":", 0) != 0) text += line + "\n";
    }
    const std::string yaml = write("missing_" + field + ".yaml", text);
    expectLoadError(yaml, yaml, "'" + field + "'", "missing field");
  }
}

TEST_F(MapLoaderTest, BadFieldValues) {
  write("map.pgm", p5(3, 2, kSmall));
  struct Case {
    std::string yaml;
    std::string problem;
  };
  const std::string origin = "origin: [1.0, 2.0, 0.0]\n";
  const std::string th = "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::vector<Case> cases = {
      {"image: map.pgm\nresolution: abc\n" + origin + "negate: 0\n" + th, "'resolution' is not a number"},
      {"image: map.pgm\nresolution: [1]\n" + origin + "negate: 0\n" + th, "'resolution' is not a number"},
      {"image: map.pgm\nresolution: 0\n" + origin + "negate: 0\n" + th, "'resolution' must be > 0"},
      {"image: map.pgm\nresolution: -0.05\n" + origin + "negate: 0\n" + th, "'resolution' must be > 0"},
      {"image: map.pgm\nresolution: .nan\n" + origin + "negate: 0\n" + th, "'resolution' must be finite"},
      {"image: map.pgm\nresolution: 0.1\norigin: 5\nnegate: 0\n" + th, "'origin' must be a list of 3"},
      {"image: map.pgm\nresolution: 0.1\norigin: [1, 2]\nnegate: 0\n" + th, "'origin' must be a list of 3"},
      {"image: map.pgm\nresolution: 0.1\norigin: [1, 2, 3, 4]\nnegate: 0\n" + th, "'origin' must be a list of 3"},
      {"image: map.pgm\nresolution: 0.1\norigin: [1, x, 0]\nnegate: 0\n" + th, "'origin[1]' is not a number"},
      {"image: map.pgm\nresolution: 0.1\n" + origin + "negate: maybe\n" + th, "'negate' must be 0 or 1"},
      {"image: map.pgm\nresolution: 0.1\n" + origin + "negate: 0\noccupied_thresh: high\nfree_thresh: 0.1\n", "'occupied_thresh' is not a number"},
      {"image: map.pgm\nresolution: 0.1\n" + origin + "negate: 0\noccupied_thresh: 1.5\nfree_thresh: 0.1\n", "'occupied_thresh' must be within [0, 1]"},
      {"image: map.pgm\nresolution: 0.1\n" + origin + "negate: 0\noccupied_thresh: 0.6\nfree_thresh: -0.1\n", "'free_thresh' must be within [0, 1]"},
      {"image: map.pgm\nresolution: 0.1\n" + origin + "negate: 0\noccupied_thresh: 0.5\nfree_thresh: 0.5\n", "must be below 'occupied_thresh'"},
      {"image: map.pgm\nresolution: 0.1\n" + origin + "negate: 0\noccupied_thresh: 0.3\nfree_thresh: 0.6\n", "must be below 'occupied_thresh'"},
      {"image: map.pgm\nresolution: 0.1\n" + origin + "negate: 0\n" + th + "mode: fancy\n", "unknown 'mode' 'fancy'"},
      {"image: [a, b]\nresolution: 0.1\n" + origin + "negate: 0\n" + th, "'image' must be a file name"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string yaml = write("case" + std::to_string(i) + ".yaml", cases[i].yaml);
    SCOPED_TRACE(cases[i].yaml);
    expectLoadError(yaml, yaml, "", cases[i].problem);
    EXPECT_THROW(loadMapMetadata(yaml), MapLoadError);
  }
}

// ---- Image errors -------------------------------------------------------------------------------

TEST_F(MapLoaderTest, MissingImage) {
  const std::string yaml = writeYaml("map.yaml", "absent.pgm");
  expectLoadError(yaml, yaml, path("absent.pgm"), "does not exist");
  const std::string yaml_png = writeYaml("map_png.yaml", "absent.png");
  expectLoadError(yaml_png, yaml_png, path("absent.png"), "does not exist");
}

TEST_F(MapLoaderTest, BadPgmData) {
  struct Case {
    std::string name;
    std::string data;
    std::string problem;
  };
  std::string truncated8 = p5(3, 2, kSmall);
  truncated8.pop_back();
  std::string truncated16 = p5(3, 2, {65000, 0, 30000, 0, 65000, 65000}, 65535);
  truncated16.pop_back();
  const std::vector<Case> cases = {
      {"magic_p6.pgm", "P6\n3 2\n255\n" + std::string(18, '\0'), "wrong magic"},
      {"magic_text.pgm", "hello world", "wrong magic"},
      {"magic_empty.pgm", "", "wrong magic"},
      {"hdr_width.pgm", "P5\nabc 2\n255\n" + std::string(6, '\0'), "bad PGM header"},
      {"hdr_noheight.pgm", "P5\n3", "bad PGM header"},
      {"hdr_maxval0.pgm", "P5\n3 2\n0\n" + std::string(6, '\0'), "maxval"},
      {"hdr_maxval_big.pgm", "P5\n3 2\n70000\n" + std::string(12, '\0'), "maxval"},
      {"hdr_nospace.pgm", "P5\n3 2\n255", "bad PGM header"},
      {"trunc8.pgm", truncated8, "truncated"},
      {"trunc16.pgm", truncated16, "truncated"},
      {"trunc_p2.pgm", "P2\n3 2\n255\n254 0 205 0 254\n", "truncated"},
      {"p2_badvalue.pgm", "P2\n3 2\n255\n254 0 x 0 254 254\n", "bad pixel value"},
      {"p2_over_max.pgm", "P2\n3 2\n100\n100 0 205 0 100 100\n", "exceeds maxval"},
      {"zero_width.pgm", "P5\n0 2\n255\n", "zero size"},
      {"zero_height.pgm", "P2\n3 0\n255\n", "zero size"},
      {"corrupt.png", "\x89PNG\r\n\x1a\n garbage", "cannot decode"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string image = write(c.name, c.data);
    const std::string yaml = writeYaml(c.name + ".yaml", c.name);
    expectLoadError(yaml, yaml, image, c.problem);
    MapMetadata meta;
    meta.resolution = 0.1;
    try {
      loadMapImage(image, meta);
      ADD_FAILURE() << "loadMapImage accepted " << c.name;
    } catch (const MapLoadError& e) {
      EXPECT_NE(std::string(e.what()).find(image), std::string::npos) << e.what();
    }
  }
}

TEST_F(MapLoaderTest, MapWithoutFreeCell) {
  write("dark.pgm", p5(3, 2, {0, 0, 205, 205, 0, 0}));
  const std::string yaml = writeYaml("dark.yaml", "dark.pgm");
  expectLoadError(yaml, yaml, "", "no free cell");
  // The same image is all free once negated... except the grey cells, which stay unknown.
  const std::string negated = write("dark_neg.yaml",
                                    "image: dark.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                    "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = loadMap(negated);
  EXPECT_EQ(g.countFree(), 4u);
}

// ---- Good inputs --------------------------------------------------------------------------------

TEST_F(MapLoaderTest, TrinaryP5ConventionsAndWorldCoordinates) {
  write("map.pgm", p5(3, 2, kSmall));
  const std::string yaml = writeYaml("map.yaml", "map.pgm");
  const OccupancyGrid g = loadMap(yaml);
  ASSERT_EQ(g.width, 3);
  ASSERT_EQ(g.height, 2);
  EXPECT_DOUBLE_EQ(g.resolution, 0.1);
  EXPECT_DOUBLE_EQ(g.origin_x, 1.0);
  EXPECT_DOUBLE_EQ(g.origin_y, 2.0);
  // Image row 0 (top) lands in data row height-1.
  EXPECT_EQ(g.at(0, 1), kCellFree);
  EXPECT_EQ(g.at(1, 1), kCellOccupied);
  EXPECT_EQ(g.at(2, 1), kCellUnknown);
  EXPECT_EQ(g.at(0, 0), kCellOccupied);
  EXPECT_EQ(g.at(1, 0), kCellFree);
  EXPECT_EQ(g.at(2, 0), kCellFree);
  // The pixel at image row 0, col 0 is cell (0, height-1); its centre in world metres:
  const Point2 p = g.cellToWorld(0, g.height - 1);
  EXPECT_NEAR(p.x, 1.0 + 0.05, 1e-12);
  EXPECT_NEAR(p.y, 2.0 + 0.15, 1e-12);
  EXPECT_EQ(g.worldToCell(1.05, 2.15), (Cell{0, 1}));
  // The origin is the lower-left corner of cell (0, 0) = image row height-1, col 0.
  EXPECT_EQ(g.worldToCell(1.0001, 2.0001), (Cell{0, 0}));
  EXPECT_EQ(g.worldToCell(1.2999, 2.1999), (Cell{2, 1}));
  EXPECT_FALSE(g.inBounds(g.worldToCell(0.99, 2.05)));
}

// The distance to the map's rectangle, which guidance_controller compares with ~pose_margin to
// refuse a person pose far outside the map (1e12, 1e12 was mapped to the nearest vertex).
TEST(OccupancyGridExtent, DistanceOutsideIsZeroInsideAndGrowsAwayFromTheEdge) {
  OccupancyGrid g;
  g.width = 30;  // 3 m x 2 m at 0.1 m from (1, 2)
  g.height = 20;
  g.resolution = 0.1;
  g.origin_x = 1.0;
  g.origin_y = 2.0;
  EXPECT_EQ(g.distanceOutside({1.0, 2.0}), 0.0);
  EXPECT_EQ(g.distanceOutside({2.5, 3.0}), 0.0);
  EXPECT_EQ(g.distanceOutside({4.0, 4.0}), 0.0);
  EXPECT_NEAR(g.distanceOutside({0.5, 3.0}), 0.5, 1e-12);
  EXPECT_NEAR(g.distanceOutside({2.0, 5.0}), 1.0, 1e-12);
  EXPECT_NEAR(g.distanceOutside({7.0, 8.0}), 5.0, 1e-12);  // 3 m right, 4 m above the corner
  EXPECT_GT(g.distanceOutside({1e12, 1e12}), 1e11);
  EXPECT_TRUE(std::isinf(g.distanceOutside({NAN, 3.0})));
  EXPECT_TRUE(std::isinf(g.distanceOutside({2.0, -INFINITY})));
}

TEST_F(MapLoaderTest, ThresholdsAreStrictLikeMapServer) {
  // p = (255 - v) / 255: v = 205 gives p = 0.19608 (> 0.196, unknown), v = 206 gives 0.1922
  // (free); occupied needs p > 0.65: v = 89 gives 0.6510 (occupied), v = 90 gives 0.6471.
  write("t.pgm", p5(4, 1, {205, 206, 89, 90}));
  const OccupancyGrid g = loadMap(writeYaml("t.yaml", "t.pgm"));
  EXPECT_EQ(g.at(0, 0), kCellUnknown);
  EXPECT_EQ(g.at(1, 0), kCellFree);
  EXPECT_EQ(g.at(2, 0), kCellOccupied);
  EXPECT_EQ(g.at(3, 0), kCellUnknown);
}

TEST_F(MapLoaderTest, SixteenBitPgmUsesMaxvalBigEndian) {
  // maxval 1000: 990 -> p = 0.01 free; 0 -> occupied; 500 -> p = 0.5 unknown;
  // 0x0300 = 768 -> p = 0.232 unknown, misread little-endian it would be 3 -> occupied.
  write("m16.pgm", p5(4, 1, {990, 0, 500, 768}, 1000));
  const OccupancyGrid g = loadMap(writeYaml("m16.yaml", "m16.pgm"));
  EXPECT_EQ(g.at(0, 0), kCellFree);
  EXPECT_EQ(g.at(1, 0), kCellOccupied);
  EXPECT_EQ(g.at(2, 0), kCellUnknown);
  EXPECT_EQ(g.at(3, 0), kCellUnknown);
  // 65535 full scale
  write("m16b.pgm", p5(2, 1, {65535, 0x0100}, 65535));
  const OccupancyGrid h = loadMap(writeYaml("m16b.yaml", "m16b.pgm"));
  EXPECT_EQ(h.at(0, 0), kCellFree);
  EXPECT_EQ(h.at(1, 0), kCellOccupied);
}

TEST_F(MapLoaderTest, AsciiP2WithComments) {
  write("a.pgm", "P2\n# a comment\n3 2 # trailing\n255\n254 0 205\n0 254\n254\n");
  const OccupancyGrid g = loadMap(writeYaml("a.yaml", "a.pgm"));
  write("map.pgm", p5(3, 2, kSmall));
  const OccupancyGrid ref = loadMap(writeYaml("map.yaml", "map.pgm"));
  EXPECT_EQ(g.data, ref.data);
}

TEST_F(MapLoaderTest, PgmHeaderCommentsAndSmallMaxval) {
  // maxval 15: 15 is white (free), 0 black, 8 grey (p = 0.467 unknown).
  write("c.pgm", "P5\n# CREATOR: test\n2 1\n# another\n15\n" + std::string("\x0f\x08", 2));
  const OccupancyGrid g = loadMap(writeYaml("c.yaml", "c.pgm"));
  EXPECT_EQ(g.at(0, 0), kCellFree);
  EXPECT_EQ(g.at(1, 0), kCellUnknown);
}

TEST_F(MapLoaderTest, PngGreyColourAndAlpha) {
  cv::Mat grey(2, 3, CV_8UC1);
  for (int i = 0; i < 6; ++i) grey.at<uint8_t>(i / 3, i % 3) = static_cast<uint8_t>(kSmall[i]);
  ASSERT_TRUE(cv::imwrite(path("g.png"), grey));
  write("map.pgm", p5(3, 2, kSmall));
  const OccupancyGrid ref = loadMap(writeYaml("map.yaml", "map.pgm"));
  EXPECT_EQ(loadMap(writeYaml("g.yaml", "g.png")).data, ref.data);

  // Colour: the mean of the channels counts. (254,254,254) free; (0,0,255) mean 85 -> p = 0.667
  // occupied; (255,255,0) mean 170 -> p = 0.333 unknown.
  cv::Mat colour(1, 3, CV_8UC3);
  colour.at<cv::Vec3b>(0, 0) = {254, 254, 254};
  colour.at<cv::Vec3b>(0, 1) = {0, 0, 255};
  colour.at<cv::Vec3b>(0, 2) = {255, 255, 0};
  ASSERT_TRUE(cv::imwrite(path("c.png"), colour));
  const OccupancyGrid c = loadMap(writeYaml("c.yaml", "c.png"));
  EXPECT_EQ(c.at(0, 0), kCellFree);
  EXPECT_EQ(c.at(1, 0), kCellOccupied);
  EXPECT_EQ(c.at(2, 0), kCellUnknown);

  // Alpha: a fully transparent pixel is unknown whatever its colour; opaque ones as usual.
  cv::Mat rgba(1, 3, CV_8UC4);
  rgba.at<cv::Vec4b>(0, 0) = {255, 255, 255, 255};
  rgba.at<cv::Vec4b>(0, 1) = {255, 255, 255, 0};
  rgba.at<cv::Vec4b>(0, 2) = {0, 0, 0, 255};
  ASSERT_TRUE(cv::imwrite(path("a.png"), rgba));
  const OccupancyGrid a = loadMap(writeYaml("a.yaml", "a.png"));
  EXPECT_EQ(a.at(0, 0), kCellFree);
  EXPECT_EQ(a.at(1, 0), kCellUnknown);
  EXPECT_EQ(a.at(2, 0), kCellOccupied);

  // 16-bit PNG uses 65535 as full scale.
  cv::Mat deep(1, 2, CV_16UC1);
  deep.at<uint16_t>(0, 0) = 65535;
  deep.at<uint16_t>(0, 1) = 30000;  // p = 0.542 unknown
  ASSERT_TRUE(cv::imwrite(path("d.png"), deep));
  const OccupancyGrid d = loadMap(writeYaml("d.yaml", "d.png"));
  EXPECT_EQ(d.at(0, 0), kCellFree);
  EXPECT_EQ(d.at(1, 0), kCellUnknown);
}

TEST_F(MapLoaderTest, ScaleAndRawModes) {
  // free_thresh 0.2, occupied_thresh 0.7: v = 255 free; 0 occupied; p = 0.45 -> ratio 0.5 -> 50
  // (v = 140.25, use 140: p = 0.45098, ratio 0.50196, 99 * ratio = 49.69 -> 50);
  // v = 203: p = 0.2039, ratio 0.0078 -> 0.77 -> 1 (in-between never reads as free).
  write("s.pgm", p5(4, 1, {255, 0, 140, 203}));
  const std::string th = "occupied_thresh: 0.7\nfree_thresh: 0.2\n";
  const std::string base = "image: s.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n";
  const OccupancyGrid s = loadMap(write("s.yaml", base + "negate: 0\n" + th + "mode: scale\n"));
  EXPECT_EQ(s.at(0, 0), kCellFree);
  EXPECT_EQ(s.at(1, 0), kCellOccupied);
  EXPECT_EQ(s.at(2, 0), 50);
  EXPECT_EQ(s.at(3, 0), 1);
  const OccupancyGrid t = loadMap(write("t.yaml", base + "negate: 0\n" + th + "mode: trinary\n"));
  EXPECT_EQ(t.at(2, 0), kCellUnknown);
  EXPECT_EQ(t.at(3, 0), kCellUnknown);

  // Raw: the grey value itself (negated first when negate is set); int8 wraps above 127.
  write("r.pgm", p5(5, 1, {0, 100, 127, 200, 255}));
  const std::string rbase = "image: r.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n";
  const OccupancyGrid r = loadMap(write("r.yaml", rbase + "negate: 0\n" + th + "mode: raw\n"));
  EXPECT_EQ(r.at(0, 0), 0);
  EXPECT_EQ(r.at(1, 0), 100);
  EXPECT_EQ(r.at(2, 0), 127);
  EXPECT_EQ(r.at(3, 0), static_cast<int8_t>(static_cast<uint8_t>(200)));
  const OccupancyGrid rn = loadMap(write("rn.yaml", rbase + "negate: 1\n" + th + "mode: raw\n"));
  EXPECT_EQ(rn.at(0, 0), static_cast<int8_t>(static_cast<uint8_t>(255)));
  EXPECT_EQ(rn.at(1, 0), static_cast<int8_t>(static_cast<uint8_t>(155)));
  EXPECT_EQ(rn.at(2, 0), static_cast<int8_t>(static_cast<uint8_t>(128)));
  EXPECT_EQ(rn.at(3, 0), 55);
  EXPECT_EQ(rn.at(4, 0), 0);
  EXPECT_EQ(r.at(4, 0), -1);
}

TEST_F(MapLoaderTest, NegateSwapsBlackAndWhite) {
  write("n.pgm", p5(3, 1, {0, 255, 128}));
  const OccupancyGrid g =
      loadMap(write("n.yaml", "image: n.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: true\n"
                              "occupied_thresh: 0.65\nfree_thresh: 0.196\n"));
  EXPECT_EQ(g.at(0, 0), kCellFree);
  EXPECT_EQ(g.at(1, 0), kCellOccupied);
  EXPECT_EQ(g.at(2, 0), kCellUnknown);
}

TEST_F(MapLoaderTest, ImagePathRelativeToYamlOrAbsolute) {
  fs::create_directories(path("sub/img"));
  write("sub/img/m.pgm", p5(3, 2, kSmall));
  const OccupancyGrid rel = loadMap(writeYaml("sub/rel.yaml", "img/m.pgm"));
  const OccupancyGrid abs = loadMap(writeYaml("abs.yaml", path("sub/img/m.pgm")));
  EXPECT_EQ(rel.data, abs.data);
  EXPECT_EQ(rel.width, 3);
  const MapMetadata meta = loadMapMetadata(path("sub/rel.yaml"));
  EXPECT_EQ(meta.image, "img/m.pgm");
  EXPECT_EQ(meta.mode, "trinary");
}

TEST_F(MapLoaderTest, SaveAndLoadRoundTrip) {
  OccupancyGrid g;
  g.width = 5;
  g.height = 3;
  g.resolution = 0.05;
  g.origin_x = -1.65;
  g.origin_y = -1.55;
  g.origin_yaw = 0.25;
  g.data = {0, 0, 100, -1, 0, 100, 0, 0, -1, 0, -1, -1, 0, 100, 0};
  const std::string yaml = path("saved.yaml");
  saveMap(g, yaml);
  EXPECT_TRUE(fs::exists(path("saved.pgm")));
  // No temporary files are left beside the outputs.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 2);
  const OccupancyGrid back = loadMap(yaml);
  EXPECT_EQ(back.width, g.width);
  EXPECT_EQ(back.height, g.height);
  EXPECT_DOUBLE_EQ(back.resolution, g.resolution);
  EXPECT_DOUBLE_EQ(back.origin_x, g.origin_x);
  EXPECT_DOUBLE_EQ(back.origin_y, g.origin_y);
  EXPECT_DOUBLE_EQ(back.origin_yaw, g.origin_yaw);
  EXPECT_EQ(back.data, g.data);
  // Pixel values as map_saver writes them; row 0 of the image is the top row (y = 2).
  std::ifstream in(path("saved.pgm"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string header = "P5\n5 3\n255\n";
  ASSERT_EQ(bytes.size(), header.size() + 15);
  EXPECT_EQ(bytes.substr(0, header.size()), header);
  const auto px = [&](int i) { return static_cast<unsigned char>(bytes[header.size() + i]); };
  EXPECT_EQ(px(0), 205);  // (0, 2) unknown
  EXPECT_EQ(px(1), 205);
  EXPECT_EQ(px(2), 254);  // (2, 2) free
  EXPECT_EQ(px(3), 0);    // (3, 2) occupied
  EXPECT_EQ(px(10), 254);  // (0, 0) free
  EXPECT_EQ(px(12), 0);    // (2, 0) occupied

  // Saving a bad grid throws and writes nothing.
  OccupancyGrid bad = g;
  bad.data.pop_back();
  EXPECT_THROW(saveMap(bad, path("bad.yaml")), MapLoadError);
  EXPECT_FALSE(fs::exists(path("bad.yaml")));
  EXPECT_FALSE(fs::exists(path("bad.pgm")));
  EXPECT_THROW(saveMap(g, path("no_such_dir/x.yaml")), MapLoadError);
}

// ---- Inputs that are not what they seem: FIFOs, devices, implausible sizes -----------------

// The message of the MapLoadError that `load` (loadMap by default) throws for `yaml` ("" when
// none); a reader that opens `fifo` is released after 2 s (ReleaseFifoLater).
static std::string loadErrorReleasingFifo(const std::string& yaml, const std::string& fifo,
                                          const std::function<void(const std::string&)>& load =
                                              [](const std::string& y) { loadMap(y); }) {
  mrg_test::ReleaseFifoLater release(fifo);
  try {
    load(yaml);
  } catch (const MapLoadError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a MapLoadError: ") + e.what();
  }
  return "";
}

TEST_F(MapLoaderTest, FifoAsMapOrImageIsRefusedWithoutOpeningIt) {
  const std::string fifo = path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto t0 = std::chrono::steady_clock::now();
  std::string msg = loadErrorReleasingFifo(fifo, fifo);
  EXPECT_NE(msg.find(fifo + ": map file is a FIFO (named pipe), not a regular file"), std::string::npos) << msg;
  const std::string yaml = writeYaml("m.yaml", "fifo");
  msg = loadErrorReleasingFifo(yaml, fifo);
  EXPECT_NE(msg.find(fifo + ": image file is a FIFO (named pipe), not a regular file"), std::string::npos) << msg;
  EXPECT_NE(msg.find(yaml), std::string::npos) << msg;
  // A link to a FIFO is a FIFO.
  fs::create_symlink(fifo, path("link.pgm"));
  msg = loadErrorReleasingFifo(writeYaml("l.yaml", "link.pgm"), fifo);
  EXPECT_NE(msg.find("link.pgm: image file is a FIFO"), std::string::npos) << msg;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST_F(MapLoaderTest, ImageLinkedToADeviceIsRefused) {
  // Read to the end, /dev/zero would fill the memory until std::bad_alloc.
  fs::create_symlink("/dev/zero", path("zero.pgm"));
  expectLoadError(writeYaml("z.yaml", "zero.pgm"), path("zero.pgm"),
                  "image file is a character device, not a regular file");
  fs::create_symlink("/dev/zero", path("zero.png"));
  expectLoadError(writeYaml("zp.yaml", "zero.png"), path("zero.png"), "character device");
}

// loadMapMetadata on its own (as check_graph and the tools read the YAML first): a FIFO, a link
// to a device and a YAML above kMaxMapYamlBytes are refused before reading, naming the file and
// what it is (the old reader said only "error while reading map file", and read a YAML of any size).
TEST_F(MapLoaderTest, MapYamlThatIsNoRegularFileOrTooLargeIsRefusedBeforeReading) {
  const auto metadataError = [](const std::string& yaml) {
    try {
      loadMapMetadata(yaml);
    } catch (const MapLoadError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string fifo = path("fifo.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string msg = loadErrorReleasingFifo(fifo, fifo, [](const std::string& y) { loadMapMetadata(y); });
  EXPECT_EQ(msg, fifo + ": map file is a FIFO (named pipe), not a regular file");
  fs::create_symlink("/dev/zero", path("zero.yaml"));
  EXPECT_EQ(metadataError(path("zero.yaml")), path("zero.yaml") + ": map file is a character device, not a regular file");
  // A valid map description padded with a comment beyond the bound (a sparse file: no disk used).
  const std::string big = writeYaml("big.yaml", "map.pgm");
  std::ofstream(big, std::ios::app) << "# padding\n";
  fs::resize_file(big, kMaxMapYamlBytes + 1);
  EXPECT_EQ(metadataError(big), big + ": map file is " + std::to_string(kMaxMapYamlBytes + 1) +
                                    " bytes, above the limit of " + std::to_string(kMaxMapYamlBytes) + " bytes");
}

// The 8-byte signature and an IHDR chunk claiming width x height (8-bit grey), with its CRC,
// then IEND: a file of a few dozen bytes that decoders would size by its header.
static std::string pngHeaderClaiming(uint32_t width, uint32_t height) {
  const auto crc32 = [](const std::string& data) {
    uint32_t crc = 0xffffffffu;
    for (unsigned char c : data) {
      crc ^= c;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xffffffffu;
  };
  const auto be32 = [](uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  const auto chunk = [&](const std::string& type, const std::string& data) {
    return be32(static_cast<uint32_t>(data.size())) + type + data + be32(crc32(type + data));
  };
  const std::string ihdr = be32(width) + be32(height) + std::string{8, 0, 0, 0, 0};
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IEND", "");
}

TEST_F(MapLoaderTest, ImageSizeAboveTheBoundIsRefusedBeforeDecoding) {
  write("huge.png", pngHeaderClaiming(60000, 60000));
  expectLoadError(writeYaml("png.yaml", "huge.png"), path("huge.png"),
                  "image of 60000 x 60000 = 3600000000 pixels is above the limit of 100000000 pixels");
  // The same for a PGM header (and its data truncated: the bound is checked first).
  write("huge.pgm", "P5\n20000 20000\n255\n" + std::string(100, '\xfe'));
  expectLoadError(writeYaml("pgm.yaml", "huge.pgm"), path("huge.pgm"),
                  "image of 20000 x 20000 = 400000000 pixels is above the limit of 100000000 pixels");
  // Below the bound, a broken PNG is still the decoder's plain error, naming the file.
  write("small.png", pngHeaderClaiming(4, 4));
  expectLoadError(writeYaml("small.yaml", "small.png"), path("small.png"), "cannot decode image");
}

TEST(ReadWholeFile, RefusesWhatIsNotARegularFileAndFilesAboveTheBound) {
  try {
    readWholeFile("/dev/zero");
    ADD_FAILURE() << "read /dev/zero";
  } catch (const FileReadError& e) {
    EXPECT_EQ(e.problem, FileReadError::Problem::NotRegularFile);
    EXPECT_STREQ(e.what(), "/dev/zero: is a character device, not a regular file");
  }
  const fs::path file = fs::temp_directory_path() / ("mrg_test_read_whole_" + std::to_string(::getpid()));
  std::ofstream(file) << std::string(1000, 'x');
  EXPECT_EQ(readWholeFile(file.string(), 1000).size(), 1000u);
  try {
    readWholeFile(file.string(), 999);
    ADD_FAILURE() << "read above the bound";
  } catch (const FileReadError& e) {
    EXPECT_EQ(e.problem, FileReadError::Problem::TooLarge);
    EXPECT_EQ(e.what(), file.string() + ": is 1000 bytes, above the limit of 999 bytes");
  }
  fs::remove(file);
  try {
    readWholeFile(file.string());
    ADD_FAILURE() << "read a missing file";
  } catch (const FileReadError& e) {
    EXPECT_EQ(e.problem, FileReadError::Problem::CannotOpen);
    EXPECT_EQ(e.what(), file.string() + ": cannot open");
  }
}

// ---- The paper's maps and two real SLAM maps, when the reference folder is present ---------

TEST(MapLoaderReference, LoadsReferenceMapsWithTheirSizes) {
  const std::string ref = mrg_test::referenceDir();
  if (!fs::is_directory(ref)) {
    GTEST_SKIP() << mrg_test::referenceMissing(ref);
  }
  struct Expected {
    std::string file;
    int width, height;
    double resolution;
  };
  const std::vector<Expected> maps = {
      {"maps/map1.yaml", 936, 936, 0.05}, {"maps/map2.yaml", 936, 936, 0.05},
      {"maps/map3.yaml", 999, 999, 0.05}, {"maps/fig1.yaml", 592, 368, 0.05},
      {"real/intel.yaml", 579, 581, 0.1}, {"real/willow.yaml", 1165, 945, 0.05},
  };
  for (const auto& m : maps) {
    SCOPED_TRACE(m.file);
    const OccupancyGrid g = loadMap(ref + "/" + m.file);
    EXPECT_EQ(g.width, m.width);
    EXPECT_EQ(g.height, m.height);
    EXPECT_DOUBLE_EQ(g.resolution, m.resolution);
    EXPECT_EQ(g.data.size(), static_cast<size_t>(m.width) * m.height);
    // A real map: a good share of free cells, and walls.
    EXPECT_GT(g.countFree(), g.data.size() / 20);
    EXPECT_GT(std::count(g.data.begin(), g.data.end(), kCellOccupied), 1000);
  }
  // map1's origin; the outer border of the first column is wall.
  const OccupancyGrid map1 = loadMap(ref + "/maps/map1.yaml");
  EXPECT_DOUBLE_EQ(map1.origin_x, -1.65);
  EXPECT_DOUBLE_EQ(map1.origin_y, -1.55);
}

// ---- The project's own maps (maps/*.yaml, drawn by scripts/draw_map.py) ---------------------

TEST(MapLoaderProjectMaps, EveryCommittedMapLoads) {
  const fs::path maps = fs::path(MRG_SOURCE_DIR) / "maps";
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(maps)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const OccupancyGrid g = loadMap(entry.path().string());
    EXPECT_GT(g.width, 0);
    EXPECT_DOUBLE_EQ(g.resolution, 0.05);
    EXPECT_GT(g.countFree(), g.data.size() / 10);
    ++loaded;
  }
  EXPECT_GE(loaded, 4);
  // The corridor grid: 46.8 m square at 0.05 m; free area 46.0^2 - 36 * 5.1^2 m^2 in cells.
  const OccupancyGrid grid = loadMap((maps / "grid.yaml").string());
  EXPECT_EQ(grid.width, 936);
  EXPECT_EQ(grid.height, 936);
  EXPECT_EQ(grid.countFree(), static_cast<size_t>(std::lround((46.0 * 46.0 - 36 * 5.1 * 5.1) / 0.0025)));
  // The first corridor crossing is at 0.4..2.6 m from the lower-left corner; a block starts at 2.6.
  EXPECT_TRUE(grid.isFree(grid.worldToCell(1.5, 1.5)));
  EXPECT_EQ(grid.at(grid.worldToCell(3.0, 3.0)), kCellOccupied);
  EXPECT_EQ(grid.at(grid.worldToCell(0.2, 20.0)), kCellOccupied);  // outer wall
  const OccupancyGrid fig1 = loadMap((maps / "fig1.yaml").string());
  EXPECT_EQ(fig1.width, 592);
  EXPECT_EQ(fig1.height, 368);
}
