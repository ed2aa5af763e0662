// Numbers read from JSON stay within float range (core/json_numbers.h): 1e308 and the infinity the
// parser makes of 1e400 are refused naming the field, where they would otherwise become inf in a
// float32 quantity and null when written back.
#include "core/json_numbers.h"

#include <gtest/gtest.h>

#include "core/json_lines.h"
#include "tests/support/error_of.h"

namespace handforge {
namespace {

using testing::error_of;

TEST(JsonNumbers, OutOfFloatRangeNumbersAreRefusedByField) {
  const std::string where = "frames.jsonl:3";
  EXPECT_EQ(error_of([&] { parse_json_line(R"({"palm": {"u": 1, "depth_m": 1e308}})", where); }),
            where + ": palm.depth_m: 1e+308, expected a number within the float range (|x| <= 3.40282e+38)");
  // The parser refuses a literal beyond double range itself; the line still names the file and line.
  EXPECT_NE(error_of([&] { parse_json_line(R"({"xyz": [[0, 1e400, 0]]})", where); }).find(where + ": not a JSON line ("),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_json_line(R"({"xyz": [[0, 3.5e38, 0]]})", where); }).find("xyz[0][1]: 3.5e+38"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_json_line("-1e39", where); }).find(where + ": value: -1e+39"), std::string::npos);
  // Integers (seeds, counts) are exact 64-bit values; float-range doubles pass.
  EXPECT_EQ(parse_json_line(R"({"noise_seed": 18446744073709551615, "z": 3.4e38, "d": -1e-300})", where)["z"], 3.4e38);
}

}  // namespace
}  // namespace handforge
