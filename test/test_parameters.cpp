#include <gtest/gtest.h>

#include <cmath>

#include "multi_robot_guidance/util/parameters.h"

using namespace mrg;

namespace {
struct Example {
  double range = 30.0;
  double share = 0.9;
  int robots = 5;
  bool exp2 = false;
  std::vector<ParamField> fields() {
    return {ParamField::realField("visibility_range", "m", "range", &range, 0.0),
            ParamField::realField("gaussian_share", "", "share", &share, 0.0, 1.0),
            ParamField::integerField("max_robots", "robots", &robots, 1, 100),
            ParamField::flagField("goal_attracts", "flag", &exp2)};
  }
};
}  // namespace

TEST(Parameters, FlagsSetEveryKindAndLeaveTheRest) {
  Example e;
  auto rest = applyFlags(e.fields(), {"--map", "m.yaml", "--visibility-range=12.5", "--max-robots",
                                      "3", "--goal-attracts", "--gaussian-share", "0.5"});
  EXPECT_EQ(rest, (std::vector<std::string>{"--map", "m.yaml"}));
  EXPECT_EQ(e.range, 12.5);
  EXPECT_EQ(e.robots, 3);
  EXPECT_TRUE(e.exp2);
  EXPECT_EQ(e.share, 0.5);
  applyFlags(e.fields(), {"--no-goal-attracts"});
  EXPECT_FALSE(e.exp2);
  applyFlags(e.fields(), {"--goal-attracts", "true"});
  EXPECT_TRUE(e.exp2);
}

TEST(Parameters, InfinityOnlyWhereUnbounded) {
  Example e;
  applyFlags(e.fields(), {"--visibility-range", "inf"});
  EXPECT_TRUE(std::isinf(e.range));
  EXPECT_THROW(applyFlags(e.fields(), {"--gaussian-share", "inf"}), ParameterError);
  EXPECT_EQ(e.fields()[0].valueString(), "inf");
}

TEST(Parameters, BadValuesNameTheParameter) {
  Example e;
  try {
    applyFlags(e.fields(), {"--gaussian-share", "1.5"});
    FAIL() << "out of range accepted";
  } catch (const ParameterError& err) {
    EXPECT_NE(std::string(err.what()).find("gaussian_share"), std::string::npos);
  }
  EXPECT_THROW(applyFlags(e.fields(), {"--max-robots", "2.5"}), ParameterError);
  EXPECT_THROW(applyFlags(e.fields(), {"--max-robots", "two"}), ParameterError);
  EXPECT_THROW(applyFlags(e.fields(), {"--visibility-range", "-1"}), ParameterError);
  EXPECT_THROW(applyFlags(e.fields(), {"--visibility-range"}), ParameterError);
  EXPECT_THROW(e.fields()[3].set("maybe"), ParameterError);
  EXPECT_EQ(e.robots, 5);  // nothing changed by the failed calls
  EXPECT_EQ(flagName("split_region_size"), "--split-region-size");
}
