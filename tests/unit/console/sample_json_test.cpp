// Samples as JSON through the recording's field lists, their schema, and base64.
#include "beatsync/console/sample_json.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace beatsync::console {
namespace {

using nlohmann::json;

TEST(SampleJson, APoiMeasurementHasItsHeaderAndFields) {
  const auto b = recorder::UsPoiTopic();
  idl::PoiMeasurement s;
  s.header().stamp_acquired_ns(1000);
  s.header().stamp_published_ns(2000);
  s.header().seq(7);
  s.header().source_id("imaging");
  s.valid(true);
  s.poi_position_m(0.0125);
  s.reason("ok");
  s.tool_poi_distance_m(std::nan(""));
  const auto columns = JsonColumns(b);
  const json j = SampleToJson(b, s, 3000, columns);
  EXPECT_EQ(j["reception_ns"], 3000);
  EXPECT_EQ(j["stamp_acquired_ns"], 1000);
  EXPECT_EQ(j["stamp_published_ns"], 2000);
  EXPECT_EQ(j["seq"], 7);
  EXPECT_EQ(j["source_id"], "imaging");
  EXPECT_EQ(j["valid"], 1);
  EXPECT_DOUBLE_EQ(j["poi_position_m"].get<double>(), 0.0125);
  EXPECT_EQ(j["reason"], "ok");
  EXPECT_TRUE(j["tool_poi_distance_m"].is_null()) << "JSON has no NaN";
  EXPECT_FALSE(j.contains("cdr"));
  // The schema names every key the object has.
  const json schema = RowSchema("beatsync.idl.PoiMeasurement", columns);
  for (const auto& [k, v] : j.items()) EXPECT_TRUE(schema["properties"].contains(k)) << k;
  EXPECT_EQ(schema["properties"].size(), j.size());
  EXPECT_EQ(schema["properties"]["seq"]["type"], "integer");
  EXPECT_EQ(schema["properties"]["reason"]["type"], "string");
}

TEST(SampleJson, FloatSequencesAreArraysAndEnumsTheirNames) {
  const auto b = recorder::EcgSamplesTopic();
  idl::EcgSamples s;
  s.sample_rate_hz(360.0);
  s.samples_mv({0.5f, -1.25f, 2.0f});
  const auto columns = JsonColumns(b);
  const json j = SampleToJson(b, s, 1, columns);
  EXPECT_EQ(j["samples_mv"], json::array({0.5, -1.25, 2.0}));
  EXPECT_EQ(j["second_lead_mv"], json::array());
  EXPECT_EQ(RowSchema("x", columns)["properties"]["samples_mv"]["type"], "array");

  const auto m = recorder::SafetyModeTopic();
  idl::SafetyMode mode;
  mode.mode(idl::MODE_RETRACT);
  mode.reason("us/poi silent");
  const json jm = SampleToJson(m, mode, 1, JsonColumns(m));
  EXPECT_EQ(jm["mode"], "RETRACT");
  EXPECT_EQ(jm["reason"], "us/poi silent");

  const auto p = recorder::MotionPredictedTopic();
  idl::PredictedMotion pm;
  pm.poi_m({0.001, 0.002});
  EXPECT_EQ(SampleToJson(p, pm, 1, JsonColumns(p))["poi_m"], json::array({0.001, 0.002}));
}

TEST(SampleJson, ARowOfTheWrongWidthIsAnError) {
  EXPECT_THROW(RowToJson({{"a", recorder::ColumnType::kInteger}}, {}), InputError);
}

TEST(SampleJson, Base64IsRfc4648) {
  auto b64 = [](const std::string& s) { return Base64(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()); };
  // RFC 4648 section 10's test vectors.
  EXPECT_EQ(b64(""), "");
  EXPECT_EQ(b64("f"), "Zg==");
  EXPECT_EQ(b64("fo"), "Zm8=");
  EXPECT_EQ(b64("foo"), "Zm9v");
  EXPECT_EQ(b64("foob"), "Zm9vYg==");
  EXPECT_EQ(b64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(b64("foobar"), "Zm9vYmFy");
  const std::uint8_t high[] = {0xFF, 0xFE, 0x00};
  EXPECT_EQ(Base64(high, 3), "//4A");
}

}  // namespace
}  // namespace beatsync::console
