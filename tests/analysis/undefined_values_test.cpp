// Issue 11 item 2: statistics that cannot be computed are written as undefined, with a reason,
// in summary.json (null plus KEY_reason) and in the CSVs ("undefined"), never as a bare null,
// nan or inf.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analysis/profile.h"
#include "analysis/uniformity.h"

namespace lg {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

TEST(undefined_values, uniformity_nulls_carry_their_reason) {
  uniformity_result u;
  u.roi = full_grid(4, 4);
  for (estimate& m : u.metrics) m = {0.5, 0.1, 0.0, 0.2};
  u.metrics[3] = {0.0, nan, 0.0, nan};  // nine_point 0, its spread undefined (the old crash)
  u.metrics[4] = {nan, nan, nan, nan};  // thirteen_point 0 / 0
  const nlohmann::json j = uniformity_json(u, {{"nine_point", 0.1}, {"thirteen_point", 0.1}});
  const auto& nine = j["nine_point"];
  EXPECT_EQ(nine["value"], 0.0);
  EXPECT_TRUE(nine["stderr"].is_null());
  EXPECT_NE(nine["stderr_reason"].get<std::string>().find("sub-sample"), std::string::npos);
  EXPECT_TRUE(nine["error"].is_null());
  EXPECT_TRUE(nine["error_reason"].is_string());
  EXPECT_FALSE(nine.contains("value_reason"));
  EXPECT_FALSE(nine["pass"].get<bool>());
  const auto& thirteen = j["thirteen_point"];
  EXPECT_TRUE(thirteen["value"].is_null());
  EXPECT_NE(thirteen["value_reason"].get<std::string>().find("no light"), std::string::npos);
  for (const char* f : {"stderr_reason", "bias_reason", "error_reason"})
    EXPECT_EQ(thirteen[f], "undefined: so is the value") << f;
  EXPECT_FALSE(thirteen["pass"].get<bool>());
  // Defined metrics carry no reason; infinity is undefined too (JSON has no infinity).
  EXPECT_FALSE(j["cv"].contains("stderr_reason"));
  u.metrics[2].stderr_ = HUGE_VAL;
  EXPECT_TRUE(uniformity_json(u, nullptr)["cv"]["stderr"].is_null());
  EXPECT_TRUE(uniformity_json(u, nullptr)["cv"]["stderr_reason"].is_string());
}

TEST(undefined_values, csv_numbers_are_never_nan_or_inf) {
  EXPECT_EQ(csv_number(nan), "undefined");
  EXPECT_EQ(csv_number(HUGE_VAL), "undefined");
  EXPECT_EQ(csv_number(-HUGE_VAL), "undefined");
  EXPECT_EQ(csv_number(0.123456789), "0.12345679");  // 8 digits, as the CSVs always had
  // A profile over a cell with an undefined error.
  grid_map m;
  m.nx = m.ny = 1;
  m.x = {0.0};
  m.y = {0.0};
  m.x_name = "x";
  m.y_name = "y";
  m.cells = {{2.0, nan}};
  const std::string csv = profile_csv(grid_profiles(m));
  EXPECT_NE(csv.find("x,0,2,undefined,2,undefined\n"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(",nan"), std::string::npos) << csv;  // ("illuminance" holds "nan")
}

}  // namespace
}  // namespace lg
