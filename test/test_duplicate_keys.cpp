// Hostile input: a YAML key given twice is refused by every reader (yaml-cpp alone keeps the
// first and drops the second silently), with the file and the key named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/guidance/policy_solving.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/util/yaml_checks.h"

using namespace mrg;
namespace fs = std::filesystem;

namespace {

template <typename Error, typename Read>
std::string errorOf(Read read) {
  try {
    read();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

PolicyIndex smallIndex() {
  PolicyIndex index;
  index.map_file = "m.yaml";
  index.graph_file = "g.yaml";
  index.model_name = "exp1";
  index.model_params = {{"visibility_range", "30"}};
  index.solver_params = {{"epsilon", "0.05"}};
  index.max_robots = 5;
  index.num_vertices = 4;
  index.num_states = 10;
  return index;
}

}  // namespace

TEST(DuplicateYamlKeys, HelperNamesTheKeyAndWhereItIs) {
  EXPECT_EQ(duplicateYamlKeyProblem(YAML::Load("a: 1\nb: [1, 2]\nc: {d: 1, e: 2}\n")), "");
  EXPECT_EQ(duplicateYamlKeyProblem(YAML::Load("- {x: 1}\n- {x: 2}\n")), "");  // one per map
  EXPECT_NE(duplicateYamlKeyProblem(YAML::Load("a: 1\nb: 2\na: 3\n")).find("duplicate key 'a'"),
            std::string::npos);
  const std::string nested = duplicateYamlKeyProblem(YAML::Load("- {x: 1}\n- {x: 2, y: 0, x: 3}\n"));
  EXPECT_NE(nested.find("duplicate key 'x' in [1]"), std::string::npos) << nested;
  const std::string deeper = duplicateYamlKeyProblem(YAML::Load("p:\n  q: 1\n  'q': 2\n"));
  EXPECT_NE(deeper.find("duplicate key 'q' in p"), std::string::npos) << deeper;  // compared as scalars
}

TEST(DuplicateYamlKeys, GraphYamlRefusesARepeatedKey) {
  const std::string good = "- id: 0\n  x: 0\n  y: 0\n  edges: [1]\n- id: 1\n  x: 2\n  y: 0\n  edges: [0]\n";
  EXPECT_EQ(parseGraphYaml(good, "g.yaml").numVertices(), 2u);
  const std::string twice = "- id: 0\n  x: 0\n  y: 0\n  edges: [1]\n- id: 1\n  x: 2\n  y: 0\n  x: 9\n  edges: [0]\n";
  const std::string message = errorOf<GraphFormatError>([&] { parseGraphYaml(twice, "twice.yaml"); });
  EXPECT_NE(message.find("twice.yaml: duplicate key 'x' in [1]"), std::string::npos) << message;
}

TEST(DuplicateYamlKeys, PolicyIndexRefusesARepeatedKey) {
  const std::string text = policyIndexToYaml(smallIndex());
  EXPECT_EQ(parsePolicyIndexYaml(text, "index.yaml").max_robots, 5);
  const std::string message =
      errorOf<PolicyIndexError>([&] { parsePolicyIndexYaml(text + "max_robots: 2\n", "index.yaml"); });
  EXPECT_NE(message.find("index.yaml: duplicate key 'max_robots'"), std::string::npos) << message;
}

TEST(DuplicateYamlKeys, MapYamlRefusesARepeatedKey) {
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() /
                       ("mrg_test_duplicate_keys_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
  fs::create_directories(dir);
  const std::string good = "image: map.pgm\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const std::string ok_path = (dir / "ok.yaml").string(), bad_path = (dir / "twice.yaml").string();
  std::ofstream(ok_path) << good;
  std::ofstream(bad_path) << good << "resolution: 0.05\n";
  EXPECT_DOUBLE_EQ(loadMapMetadata(ok_path).resolution, 0.1);
  const std::string message = errorOf<MapLoadError>([&] { loadMapMetadata(bad_path); });
  std::error_code ec;
  fs::remove_all(dir, ec);
  EXPECT_NE(message.find(bad_path + ": duplicate key 'resolution'"), std::string::npos) << message;
}
