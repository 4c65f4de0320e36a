// Processing chains: the schema file in schemas/ is the registry's, chains are validated with
// errors that name the step and field, and a chain runs end to end on a real file.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"
#include "gprmap/io/gpr_file.h"
#include "gprmap/proc/chain.h"

namespace gprmap::proc {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::string errorOf(const json& doc) {
  try {
    Chain::fromJson(doc, "chain.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Chain, SchemaFileIsTheRegistrysSchema) {
  std::ifstream in(std::filesystem::path(GPRMAP_SOURCE_DIR) / "schemas" /
                   "processing_chain.schema.json");
  const json file = json::parse(in);
  EXPECT_EQ(file, chainSchema())
      << "regenerate with: build/gprmap process --schema > schemas/processing_chain.schema.json";
  EXPECT_EQ(embeddedSchema("processing_chain.schema.json"), chainSchema());
}

TEST(Chain, EveryRegisteredStepRunsWithItsDefaults) {
  for (const StepInfo& step : registeredSteps()) {
    json item = {{"step", step.name}};
    for (const OptionSpec& o : step.options) {
      if (o.default_value.is_null())
        item[o.name] = o.name == "high_mhz" ? 800.0 : o.name == "low_mhz" ? 100.0 : 0.1;
    }
    Radargram rg(64, 8, 0.1e-9);
    for (std::size_t t = 0; t < 8; ++t) rg.at(20 + t, t) = 1.0f;
    rg.traceSpacing_m() = 0.05;
    const Chain chain = Chain::fromJson(json::array({item}), "chain.json");
    EXPECT_NO_THROW(chain.apply(rg)) << step.name;
    // Every step keeps a finite, non-zero picture of the diagonal reflector.
    ASSERT_GT(rg.samples(), 0u) << step.name;
    float peak = 0.0f;
    for (std::size_t t = 0; t < rg.traces(); ++t)
      for (std::size_t s = 0; s < rg.samples(); ++s) {
        ASSERT_TRUE(std::isfinite(rg.at(s, t))) << step.name << " at " << s << ", " << t;
        peak = std::max(peak, std::abs(rg.at(s, t)));
      }
    EXPECT_GT(peak, 0.0f) << step.name;
  }
}

TEST(Chain, ValidationErrorsNameTheStepAndField) {
  EXPECT_THAT(errorOf(json::array({{{"step", "sharpen"}}})),
              HasSubstr("chain.json: /0/step: must be one of"));
  EXPECT_THAT(errorOf(json::array({{{"step", "dewow"}, {"window_ns", -1}}})),
              HasSubstr("/0/window_ns: must be >= 0, got -1"));
  EXPECT_THAT(errorOf(json::array({{{"step", "dewow"}}, {{"step", "bandpass"}, {"low_mhz", 100}}})),
              HasSubstr("/1: required field 'high_mhz' is missing"));
  EXPECT_THAT(errorOf(json::array({{{"step", "agc"}, {"window", 3}}})),
              HasSubstr("unknown field 'window'"));
  EXPECT_THAT(errorOf(json::array({{{"step", "time_zero"}, {"method", "guess"}}})),
              HasSubstr("/0/method: must be one of"));
  EXPECT_THAT(errorOf(json::array({{{"step", "agc"}, {"window_ns", "ten"}}})),
              HasSubstr("/0/window_ns: must be of type number"));
  EXPECT_THAT(errorOf(json::array()), HasSubstr("needs at least 1 items"));
  EXPECT_THAT(errorOf(json::object()), HasSubstr("must be of type array"));
  // Consistency beyond the schema: ConfigError naming the step when it runs.
  const Chain chain = Chain::fromJson(
      json::array({{{"step", "bandpass"}, {"low_mhz", 500}, {"high_mhz", 100}}}), "c.json");
  Radargram rg(16, 2, 1e-10);
  try {
    chain.apply(rg);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(
        e.what(),
        HasSubstr(
            "c.json: step 1 (bandpass): bandpass.high_mhz (100) must be above low_mhz (500)"));
  }
}

TEST(Chain, MalformedJsonFile) {
  const auto path = std::filesystem::temp_directory_path() / "gprmap_bad_chain.json";
  std::ofstream(path) << "[{\"step\": \"dewow\",}]";
  try {
    Chain::load(path);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_THAT(e.what(), HasSubstr("gprmap_bad_chain.json: malformed JSON"));
  }
  std::filesystem::remove(path);
  EXPECT_THROW(Chain::load("/nonexistent/chain.json"), IoError);
}

TEST(Chain, RunsOnARealGssiLine) {
  Radargram rg = io::readGprFile(std::filesystem::path(GPRMAP_REFERENCE_DIR) / "realdata" /
                                 "GPRPy_GSSI" / "FILE____032.DZT")
                     .channels[0];
  const json doc = json::parse(R"([
    {"step": "time_zero", "method": "first_break", "threshold": 0.2},
    {"step": "dewow"},
    {"step": "background_removal"},
    {"step": "bandpass", "low_mhz": 150, "high_mhz": 900},
    {"step": "sec_gain", "alpha_per_ns": 0.05},
    {"step": "kirchhoff_migration", "velocity_m_per_ns": 0.1}
  ])");
  const Chain chain = Chain::fromJson(doc, "chain.json");
  EXPECT_EQ(chain.names().size(), 6u);
  const std::size_t samples = rg.samples();
  chain.apply(rg);
  EXPECT_LT(rg.samples(), samples);  // time zero cut the samples before the direct wave
  EXPECT_EQ(rg.traces(), 1040u);
  for (float v : rg.data()) ASSERT_TRUE(std::isfinite(v));
  EXPECT_GT(rg.maxAbs(), 0.0f);
}

}  // namespace
}  // namespace gprmap::proc
