// The "clutter" section of the sampling config (generator/sampling/clutter_sampler.h,
// sampling_config.h): defaults, JSON round trip, left out while off, and every bad value refused
// with one line naming the field.
#include <gtest/gtest.h>

#include <cmath>

#include "generator/sampling/sampling_config.h"
#include "tests/support/error_of.h"

namespace handforge::generator {
namespace {

using handforge::testing::error_of;
using nlohmann::json;

std::string parse_error(const std::string& text) {
  return error_of([&] { (void)sampling_config_from_json(json::parse(text), "cfg.json"); });
}

TEST(ClutterConfig, OffByDefaultAndLeftOutOfTheConfigWhileOff) {
  const SamplingConfig c;
  EXPECT_EQ(c.clutter.probability, 0.0);
  EXPECT_FALSE(sampling_config_to_json(c).contains("clutter"));
  // Probability 0 draws nothing, whatever the other fields say: still left out, so the run keeps
  // the config bytes (and fingerprint) of a run without the section.
  const SamplingConfig zero =
      sampling_config_from_json(json::parse(R"({"clutter": {"probability": 0, "count": [4, 6]}})"), "cfg.json");
  EXPECT_EQ(sampling_config_to_json(zero), sampling_config_to_json(c));
}

TEST(ClutterConfig, EveryFieldReadsAndRoundTrips) {
  const SamplingConfig c = sampling_config_from_json(json::parse(R"({"clutter": {
      "probability": 0.4, "count": [2, 5], "size_m": [0.05, 0.1], "shapes": ["cylinder", "box"],
      "depth_offset_m": [-0.05, 0.2], "clearance_m": 0.02, "max_attempts": 9}})"),
                                                     "cfg.json");
  const ClutterOptions& o = c.clutter;
  EXPECT_EQ(o.probability, 0.4);
  EXPECT_EQ(o.count, (Range{2, 5}));
  EXPECT_EQ(o.size_m, (Range{0.05, 0.1}));
  EXPECT_EQ(o.shapes, (std::vector<std::string>{"cylinder", "box"}));
  EXPECT_EQ(o.depth_offset_m, (Range{-0.05, 0.2}));
  EXPECT_EQ(o.clearance_m, 0.02);
  EXPECT_EQ(o.max_attempts, 9);
  const json j = sampling_config_to_json(c);
  ASSERT_TRUE(j.contains("clutter"));
  EXPECT_EQ(sampling_config_from_json(j, "again"), c);
}

TEST(ClutterConfig, BadValuesAreRefusedWithOneLineNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"clutter": {"probability": 1.5}})", "cfg.json: clutter.probability = 1.5"},
      {R"({"clutter": {"probability": -0.1}})", "cfg.json: clutter.probability = -0.1"},
      {R"({"clutter": {"count": [3, 1]}})", "cfg.json: clutter.count = [3, 1]: min > max"},
      {R"({"clutter": {"count": [0, 2]}})", "cfg.json: clutter.count = [0, 2]"},
      {R"({"clutter": {"count": [1, 2.5]}})", "expected whole numbers"},
      {R"({"clutter": {"count": 3}})", "cfg.json: clutter.count: expected [min, max]"},
      {R"({"clutter": {"size_m": [-0.1, 0.1]}})", "cfg.json: clutter.size_m = [-0.1, 0.1] m"},
      {R"({"clutter": {"size_m": [0.2, 0.1]}})", "cfg.json: clutter.size_m = [0.2, 0.1] m: min > max"},
      {R"({"clutter": {"shapes": ["box", "cone"]}})", "cfg.json: clutter.shapes: 'cone'"},
      {R"({"clutter": {"shapes": []}})", "cfg.json: clutter.shapes = []"},
      {R"({"clutter": {"shapes": ["box", "box"]}})", "cfg.json: clutter.shapes: a shape named twice"},
      {R"({"clutter": {"depth_offset_m": [-9, 0]}})", "cfg.json: clutter.depth_offset_m"},
      {R"({"clutter": {"clearance_m": -0.01}})", "cfg.json: clutter.clearance_m = -0.01 m"},
      {R"({"clutter": {"max_attempts": 0}})", "cfg.json: clutter.max_attempts = 0"},
      {R"({"clutter": {"probabilty": 1}})", "cfg.json: clutter.probabilty: unknown key"},
      {R"({"clutter": 1})", "cfg.json: clutter: expected a JSON object"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string e = parse_error(text);
    EXPECT_NE(e.find(expected), std::string::npos) << text << " -> " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // NaN cannot be written in JSON; the option struct refuses it.
  SamplingConfig c;
  c.clutter.size_m.max = NAN;
  EXPECT_NE(error_of([&] { c.validate(); }).find("clutter.size_m = [0.04, nan] m: expected finite bounds"),
            std::string::npos);
  c = SamplingConfig{};
  c.clutter.probability = NAN;
  EXPECT_EQ(error_of([&] { c.validate(); }).rfind("clutter.probability = nan", 0), 0u);
}

}  // namespace
}  // namespace handforge::generator
