// CommandLine: the one reader of the tools' command lines (parameter flags, options, switches,
// positionals, required options, errors naming what is wrong), and runTool, the one mapping of
// a tool's errors to its exit status.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "command_line.h"
#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {
namespace {

using Args = std::vector<std::string>;

// The message of the UsageError that `parse` throws, or "" when it throws none.
template <typename F>
std::string usageMessage(F parse) {
  try {
    parse();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(CommandLine, ReadsBothOptionSpellingsAndSwitches) {
  std::string map, out;
  bool quiet = false, plot = true;
  CommandLine command_line;
  command_line.option("--map", &map).option("--out", &out).flag("--quiet", &quiet).flag("--no-plot", &plot, false);
  command_line.parse({"--map", "a.yaml", "--quiet", "--out=b=c.yaml", "--no-plot"});
  EXPECT_EQ(map, "a.yaml");
  EXPECT_EQ(out, "b=c.yaml");  // only the first '=' splits
  EXPECT_TRUE(quiet);
  EXPECT_FALSE(plot);
  EXPECT_TRUE(command_line.given("--map"));
  EXPECT_TRUE(command_line.given("--quiet"));
}

TEST(CommandLine, LastValueWinsAndReadersRunInOrder) {
  std::string map;
  std::vector<std::string> seen;
  CommandLine command_line;
  command_line.option("--map", &map).option("--goal", [&](const std::string& v) { seen.push_back(v); });
  command_line.parse({"--goal", "3", "--map", "x", "--map=y", "--goal=7"});
  EXPECT_EQ(map, "y");
  EXPECT_EQ(seen, (Args{"3", "7"}));
}

TEST(CommandLine, ValueSpelledLikeAnOptionNameIsAValue) {
  // "--out out" once read "out" as the option --out itself and reported "--out: missing value".
  std::string out, map;
  std::vector<std::string> positionals;
  CommandLine command_line;
  command_line.option("--out", &out).option("--map", &map).positionals(&positionals);
  command_line.parse({"--out", "out", "--map", "map", "out"});
  EXPECT_EQ(out, "out");
  EXPECT_EQ(map, "map");
  EXPECT_EQ(positionals, (Args{"out"}));
}

TEST(CommandLine, OptionValueMayLookLikeAnOption) {
  // As before in every tool: the word after "--title" is its value, whatever it is.
  std::string title;
  CommandLine command_line;
  command_line.option("--title", &title);
  command_line.parse({"--title", "--weird"});
  EXPECT_EQ(title, "--weird");
}

TEST(CommandLine, MissingValueNamesTheOption) {
  std::string map;
  CommandLine command_line;
  command_line.option("--map", &map);
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--map"}); }), "--map: missing value");
}

TEST(CommandLine, LeftoverArgumentsAreNamed) {
  std::string map;
  bool quiet = false;
  CommandLine command_line;
  command_line.option("--map", &map).flag("--quiet", &quiet);
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--map", "m", "--bogus", "1"}); }),
            "unknown option '--bogus' (see --help)");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--bogus=1"}); }), "unknown option '--bogus' (see --help)");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"-x"}); }), "unknown option '-x' (see --help)");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"stray.yaml"}); }),
            "unexpected argument 'stray.yaml' (see --help)");
  // A switch takes no value.
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--quiet=yes"}); }), "unknown option '--quiet' (see --help)");
}

TEST(CommandLine, PositionalsAreCollectedInOrder) {
  std::vector<std::string> paths;
  CommandLine command_line;
  command_line.positionals(&paths);
  command_line.parse({"in.yaml", "out.yaml"});
  EXPECT_EQ(paths, (Args{"in.yaml", "out.yaml"}));
  EXPECT_EQ(usageMessage([&] { command_line.parse({"in.yaml", "--bogus"}); }),
            "unknown option '--bogus' (see --help)");
}

TEST(CommandLine, RequiredOptionsNeedANonEmptyValue) {
  std::string map, out;
  CommandLine command_line;
  command_line.option("--map", &map).option("--out", &out);
  command_line.parse({"--map", "m.yaml"});
  EXPECT_NO_THROW(command_line.require("--map"));
  EXPECT_EQ(usageMessage([&] { command_line.require("--out"); }), "--out is required (see --help)");
  EXPECT_EQ(usageMessage([&] { command_line.require("--out", "with --expected-only"); }),
            "--out is required with --expected-only (see --help)");
  command_line.parse({"--out="});
  EXPECT_FALSE(command_line.given("--map"));  // each parse starts afresh
  EXPECT_EQ(usageMessage([&] { command_line.require("--out"); }), "--out is required (see --help)");
}

TEST(CommandLine, ParameterFlagsAnywhereAndBadValuesAreParameterErrors) {
  double radius = 1.0;
  int count = 2;
  bool nudge = true;
  const std::vector<ParamField> fields = {
      ParamField::realField("robot_radius", "m", "radius", &radius, 0.0, 10.0),
      ParamField::integerField("vertex_count", "count", &count, 1, 100),
      ParamField::flagField("nudge", "nudge", &nudge)};
  std::string map;
  CommandLine command_line;
  command_line.params(fields).option("--map", &map);
  command_line.parse({"--robot-radius=0.5", "--map", "m", "--vertex-count", "7", "--no-nudge"});
  EXPECT_DOUBLE_EQ(radius, 0.5);
  EXPECT_EQ(count, 7);
  EXPECT_FALSE(nudge);
  EXPECT_EQ(map, "m");
  EXPECT_THROW(command_line.parse({"--robot-radius", "11"}), ParameterError);
  EXPECT_THROW(command_line.parse({"--vertex-count", "x"}), ParameterError);
  EXPECT_THROW(command_line.parse({"--vertex-count"}), ParameterError);
}

TEST(CommandLine, HelpAndPeekedOptions) {
  EXPECT_TRUE(wantsHelp({"--map", "m", "-h"}));
  EXPECT_TRUE(wantsHelp({"--help"}));
  EXPECT_FALSE(wantsHelp({"--helpful"}));
  EXPECT_EQ(peekOption({"--a", "1"}, "--model", "exp1"), "exp1");
  EXPECT_EQ(peekOption({"--model", "exp2", "--a", "1"}, "--model", "exp1"), "exp2");
  EXPECT_EQ(peekOption({"--model=exp2", "--model", "exp3"}, "--model", "exp1"), "exp3");
  EXPECT_EQ(usageMessage([] { peekOption({"--a", "--model"}, "--model", "exp1"); }), "--model: missing value");
}

TEST(CommandLine, IntegersMustBeWhole) {
  EXPECT_EQ(parseInteger("--goal", "12"), 12);
  EXPECT_EQ(parseInteger("--goal", "-3"), -3);
  EXPECT_EQ(usageMessage([] { parseInteger("--goal", "12x"); }), "--goal: '12x' is not an integer");
  EXPECT_EQ(usageMessage([] { parseInteger("--goal", ""); }), "--goal: '' is not an integer");
  EXPECT_EQ(usageMessage([] { parseInteger("--goal", "99999999999"); }),
            "--goal: '99999999999' is not an integer");
}

TEST(CommandLine, SeedsAreWholeNonNegative64BitIntegers) {
  EXPECT_EQ(parseSeed("--seed", "18446744073709551615"), 18446744073709551615ULL);
  EXPECT_EQ(parseSeed("--seed", "0"), 0u);
  for (const char* bad : {"-1", "", "1.5", "7x", "18446744073709551616"}) {
    EXPECT_EQ(usageMessage([bad] { parseSeed("--seed", bad); }),
              std::string("--seed: '") + bad + "' is not a non-negative integer");
  }
}

// One field of each kind, for the parameter-flag tests.
struct ExampleFlags {
  double range = 30.0, share = 0.9;
  int robots = 5;
  bool attracts = false;
  std::vector<ParamField> fields() {
    return {ParamField::realField("visibility_range", "m", "range", &range, 0.0),
            ParamField::realField("gaussian_share", "", "share", &share, 0.0, 1.0),
            ParamField::integerField("max_robots", "robots", &robots, 1, 100),
            ParamField::flagField("goal_attracts", "flag", &attracts)};
  }
};

TEST(CommandLine, ParameterFlagsOfEveryKind) {
  // The spellings applyFlags reads (test_parameters), read by CommandLine.
  ExampleFlags flags;
  double& range = flags.range;
  double& share = flags.share;
  int& robots = flags.robots;
  bool& attracts = flags.attracts;
  const std::vector<ParamField> fields = flags.fields();
  std::string map;
  std::vector<std::string> paths;
  CommandLine command_line;
  command_line.params(fields).option("--map", &map).positionals(&paths);
  command_line.parse({"--map", "m.yaml", "--visibility-range=12.5", "--max-robots", "3", "--goal-attracts",
                      "--gaussian-share", "0.5"});
  EXPECT_EQ(map, "m.yaml");
  EXPECT_EQ(range, 12.5);
  EXPECT_EQ(robots, 3);
  EXPECT_TRUE(attracts);
  EXPECT_EQ(share, 0.5);
  command_line.parse({"--no-goal-attracts"});
  EXPECT_FALSE(attracts);
  command_line.parse({"--goal-attracts", "true"});
  EXPECT_TRUE(attracts);
  command_line.parse({"--goal-attracts", "false"});
  EXPECT_FALSE(attracts);
  command_line.parse({"--goal-attracts=yes"});
  EXPECT_TRUE(attracts);
  command_line.parse({"--goal-attracts=0"});
  EXPECT_FALSE(attracts);
  // A flag takes only true / false as its next word; anything else is the next argument.
  command_line.parse({"--goal-attracts", "in.yaml"});
  EXPECT_TRUE(attracts);
  EXPECT_EQ(paths, (Args{"in.yaml"}));
  command_line.parse({"--goal-attracts", "--no-goal-attracts", "true"});  // --no-... takes no value
  EXPECT_FALSE(attracts);
  EXPECT_EQ(paths, (Args{"in.yaml", "true"}));
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--no-goal-attracts=true"}); }),
            "unknown option '--no-goal-attracts' (see --help)");
  command_line.parse({"--visibility-range", "inf"});
  EXPECT_TRUE(std::isinf(range));
}

TEST(CommandLine, BadParameterValuesNameTheParameter) {
  ExampleFlags flags;
  double& range = flags.range;
  double& share = flags.share;
  int& robots = flags.robots;
  bool& attracts = flags.attracts;
  const std::vector<ParamField> fields = flags.fields();
  CommandLine command_line;
  command_line.params(fields);
  // UsageErrors (exit status 2 in runTool) that are ParameterErrors with ParamField::set's message.
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--gaussian-share", "1.5"}); }),
            "parameter 'gaussian_share': 1.5 is outside [0, 1]");
  EXPECT_THROW(command_line.parse({"--gaussian-share", "inf"}), ParameterError);
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--max-robots", "2.5"}); }),
            "parameter 'max_robots': expected an integer");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--max-robots=two"}); }),
            "parameter 'max_robots': 'two' is not a number");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--visibility-range", "-1"}); }),
            "parameter 'visibility_range': -1 is outside [0, 1e+300]");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--visibility-range"}); }), "--visibility-range: missing value");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--goal-attracts=maybe"}); }),
            "parameter 'goal_attracts': expected true or false, got 'maybe'");
  EXPECT_EQ(robots, 5);  // nothing changed by the failed parses
  EXPECT_EQ(share, 0.9);
  EXPECT_EQ(range, 30.0);
  EXPECT_FALSE(attracts);
}

TEST(CommandLine, NoAbbreviationsShortSwitchesAndNoEndOfOptions) {
  std::string map, goal;
  bool help = false;
  CommandLine command_line;
  command_line.option("--map", &map).option("--goal", &goal).flag("-h", &help);
  command_line.parse({"-h", "--goal", "-3"});
  EXPECT_TRUE(help);
  EXPECT_EQ(goal, "-3");
  EXPECT_TRUE(command_line.given("-h"));
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--ma", "x"}); }), "unknown option '--ma' (see --help)");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"-hx"}); }), "unknown option '-hx' (see --help)");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"-m"}); }), "unknown option '-m' (see --help)");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--", "--map", "x"}); }), "unknown option '--' (see --help)");
  EXPECT_EQ(usageMessage([&] { command_line.parse({"-"}); }), "unknown option '-' (see --help)");
  // Boost's syntax errors (a missing value) are found before any leftover is named.
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--map", "x", "--bogus", "--map"}); }),
            "--map: missing value");
}

TEST(CommandLine, BadToolOptionValuesAreUsageErrors) {
  CommandLine command_line;
  command_line.option("--shard", [](const std::string& text) { throw ParameterError("--shard: bad " + text); });
  EXPECT_EQ(usageMessage([&] { command_line.parse({"--shard", "9"}); }), "--shard: bad 9");
  EXPECT_EQ(usageMessage([] { readOptionValue("--model", []() -> int { throw ParameterError("preset 'x' is unknown"); }); }),
            "--model: preset 'x' is unknown");
  EXPECT_EQ(readOptionValue("--model", [] { return 3; }), 3);
}

// runTool's exit status and stderr for `body`, run on the arguments {"--x"}.
template <typename Body>
std::pair<int, std::string> runToolWith(Body body) {
  char name[] = "tool", arg[] = "--x";
  char* argv[] = {name, arg, nullptr};
  testing::internal::CaptureStderr();
  const int status = runTool(2, argv, "tool", body);
  return {status, testing::internal::GetCapturedStderr()};
}

TEST(RunTool, MapsErrorsToExitStatuses) {
  using Result = std::pair<int, std::string>;
  EXPECT_EQ(runToolWith([](const Args& args) { return args == Args{"--x"} ? 7 : 0; }), (Result{7, ""}));
  EXPECT_EQ(runToolWith([](const Args&) -> int { throw UsageError("--map is required (see --help)"); }),
            (Result{kExitUsage, "tool: --map is required (see --help)\n"}));
  EXPECT_EQ(runToolWith([](const Args&) -> int { throw ParameterError("g.yaml: the graph has no vertices"); }),
            (Result{kExitFailure, "tool: g.yaml: the graph has no vertices\n"}));
  EXPECT_EQ(runToolWith([](const Args&) -> int { throw FileError("out/g.yaml: directory out does not exist"); }),
            (Result{kExitFailure, "tool: out/g.yaml: directory out does not exist\n"}));
  EXPECT_EQ(runToolWith([](const Args&) -> int { throw std::runtime_error("m.yaml: does not exist"); }),
            (Result{kExitFailure, "tool: m.yaml: does not exist\n"}));
  const Result out_of_memory = runToolWith([](const Args&) -> int { throw std::bad_alloc(); });
  EXPECT_EQ(out_of_memory.first, kExitFailure);
  EXPECT_EQ(out_of_memory.second.rfind("tool: out of memory", 0), 0u) << out_of_memory.second;
  EXPECT_EQ(runToolWith([](const Args&) -> int { throw 3; }), (Result{kExitFailure, "tool: unknown error\n"}));
}

// An output that is an input (the same path written another way, a symbolic or hard link, the
// image of a map YAML) is refused naming both; distinct files, and files that do not exist yet,
// pass.
TEST(RefuseOverwritingInputs, SameFileByPathLinkOrImage) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mrg_test_refuse_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  const auto file = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string map = file("m.yaml",
                               "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                               "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  file("m.pgm", "P5\n1 1\n255\n\xfe");
  fs::create_symlink(dir / "m.yaml", dir / "link.yaml");
  fs::create_hard_link(dir / "m.pgm", dir / "hard.pgm");
  const std::vector<ToolFile> inputs = mapInputFiles("--map", map);
  ASSERT_EQ(inputs.size(), 2u);
  EXPECT_EQ(fs::path(inputs[1].path), dir / "m.pgm");
  const auto refused = [&](const std::string& out) {
    return usageMessage([&] { refuseOverwritingInputs({{"--out", out}}, inputs); });
  };
  EXPECT_EQ(refused(map), "--out " + map + " is the same file as --map " + map +
                              ": refusing to overwrite it");
  EXPECT_NE(refused((dir / "sub" / ".." / "m.yaml").string()).find("--map"), std::string::npos);
  EXPECT_NE(refused((dir / "link.yaml").string()).find("--map"), std::string::npos);
  EXPECT_NE(refused((dir / "m.pgm").string()).find("the image of --map"), std::string::npos);
  EXPECT_NE(refused((dir / "hard.pgm").string()).find("the image of --map"), std::string::npos);
  EXPECT_EQ(refused((dir / "graph.yaml").string()), "");
  EXPECT_EQ(refused((dir / "missing" / "m.yaml").string()), "");
  EXPECT_EQ(refused(""), "");
  // Two outputs that are one file.
  EXPECT_NE(usageMessage([&] {
              refuseOverwritingInputs({{"--image", (dir / "a.png").string()},
                                       {"--write-map", (dir / "sub/../a.png").string()}},
                                      {});
            }).find("is the same file as --image"),
            std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mrg
