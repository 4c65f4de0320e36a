// The registry of processing steps: one entry per step, its options declared once here (defaults
// taken from the step's Options struct), and the generated chain schema.

#include <fmt/format.h>

#include "gprmap/proc/chain.h"
#include "gprmap/proc/filters.h"
#include "gprmap/proc/migration.h"

namespace gprmap::proc {
namespace {

using Type = OptionSpec::Type;
using nlohmann::json;

OptionSpec number(std::string name, std::string description, json default_value,
                  std::optional<double> minimum = std::nullopt,
                  std::optional<double> exclusive_minimum = std::nullopt,
                  std::optional<double> maximum = std::nullopt) {
  return {std::move(name),
          Type::kNumber,
          std::move(description),
          std::move(default_value),
          minimum,
          exclusive_minimum,
          maximum,
          {}};
}

OptionSpec migrationVelocity() {
  return number("velocity_m_per_ns", "propagation velocity in the ground [m/ns]", nullptr,
                std::nullopt, 0.0, 0.3);
}
OptionSpec migrationSpacing() {
  return number("trace_spacing_m",
                "trace spacing when the line has no positions [m]; 0 = from positions or header",
                MigrationOptions{}.trace_spacing_m, 0.0);
}

MigrationOptions migrationOptions(const json& p) {
  MigrationOptions o;
  o.velocity_m_per_ns = p.at("velocity_m_per_ns");
  o.trace_spacing_m = p.at("trace_spacing_m");
  if (p.contains("max_angle_deg")) o.max_angle_deg = p.at("max_angle_deg");
  return o;
}

std::vector<StepInfo> makeRegistry() {
  std::vector<StepInfo> steps;
  steps.push_back(
      {"time_zero",
       "Time-zero correction: pick the direct wave on the mean trace (first break or peak) and "
       "cut the samples before it",
       {{"method",
         Type::kString,
         "first_break or peak",
         TimeZeroOptions{}.method,
         {},
         {},
         {},
         {"first_break", "peak"}},
        number("threshold", "first-break level as a fraction of the peak",
               TimeZeroOptions{}.threshold, std::nullopt, 0.0, 1.0),
        number("offset_ns",
               "time from time zero to the pick, e.g. the air travel time of the "
               "antenna offset [ns]",
               TimeZeroOptions{}.offset_ns, 0.0)},
       [](Radargram& rg, const json& p) {
         TimeZeroOptions o;
         o.method = p.at("method");
         o.threshold = p.at("threshold");
         o.offset_ns = p.at("offset_ns");
         correctTimeZero(rg, o);
       }});
  steps.push_back(
      {"dewow",
       "Subtract a centred running mean from every trace (removes the low-frequency wow)",
       {number("window_ns", "window [ns]; 0 = two periods of the antenna frequency",
               DewowOptions{}.window_ns, 0.0)},
       [](Radargram& rg, const json& p) {
         DewowOptions o;
         o.window_ns = p.at("window_ns");
         dewow(rg, o);
       }});
  steps.push_back({"dc_removal", "Subtract each trace's mean", {}, [](Radargram& rg, const json&) {
                     removeDc(rg);
                   }});
  steps.push_back({"background_removal",
                   "Subtract the mean trace of the line, or of a moving window of traces",
                   {{"window_traces",
                     Type::kInteger,
                     "traces in the moving window; 0 = the whole line",
                     BackgroundOptions{}.window_traces,
                     0.0,
                     {},
                     {},
                     {}}},
                   [](Radargram& rg, const json& p) {
                     BackgroundOptions o;
                     o.window_traces = p.at("window_traces");
                     removeBackground(rg, o);
                   }});
  steps.push_back({"agc",
                   "Automatic gain control: divide by the RMS amplitude of a sliding window",
                   {number("window_ns", "window [ns]", AgcOptions{}.window_ns, std::nullopt, 0.0)},
                   [](Radargram& rg, const json& p) {
                     AgcOptions o;
                     o.window_ns = p.at("window_ns");
                     agc(rg, o);
                   }});
  steps.push_back(
      {"sec_gain",
       "Spreading and exponential compensation: (t/ns)^power * exp(alpha t), capped",
       {number("power", "spreading exponent", SecOptions{}.power, 0.0),
        number("alpha_per_ns", "exponential attenuation compensation [1/ns]",
               SecOptions{}.alpha_per_ns, 0.0),
        number("max_gain", "largest gain applied", SecOptions{}.max_gain, std::nullopt, 0.0)},
       [](Radargram& rg, const json& p) {
         SecOptions o;
         o.power = p.at("power");
         o.alpha_per_ns = p.at("alpha_per_ns");
         o.max_gain = p.at("max_gain");
         secGain(rg, o);
       }});
  steps.push_back({"tpow_gain",
                   "Power-of-time gain: (t/ns)^power",
                   {number("power", "exponent", TpowOptions{}.power, 0.0, std::nullopt, 10.0)},
                   [](Radargram& rg, const json& p) {
                     TpowOptions o;
                     o.power = p.at("power");
                     tpowGain(rg, o);
                   }});
  steps.push_back(
      {"bandpass",
       "Zero-phase band-pass filter with cosine tapers",
       {number("low_mhz", "lower edge of the pass band [MHz]", nullptr, 0.0),
        number("high_mhz", "upper edge of the pass band [MHz]", nullptr, std::nullopt, 0.0),
        number("taper", "taper width as a fraction of the pass band", BandpassOptions{}.taper, 0.0,
               std::nullopt, 1.0)},
       [](Radargram& rg, const json& p) {
         BandpassOptions o;
         o.low_mhz = p.at("low_mhz");
         o.high_mhz = p.at("high_mhz");
         o.taper = p.at("taper");
         bandpass(rg, o);
       }});
  steps.push_back({"envelope",
                   "Replace every trace by its envelope (Hilbert transform)",
                   {},
                   [](Radargram& rg, const json&) { envelope(rg); }});
  steps.push_back({"interpolate_traces",
                   "Resample the line to evenly spaced traces",
                   {number("spacing_m", "trace spacing [m]", nullptr, std::nullopt, 0.0)},
                   [](Radargram& rg, const json& p) {
                     InterpolationOptions o;
                     o.spacing_m = p.at("spacing_m");
                     interpolateTraces(rg, o);
                   }});
  steps.push_back(
      {"kirchhoff_migration",
       "Kirchhoff migration (diffraction summation) for a constant velocity",
       {migrationVelocity(),
        number("max_angle_deg", "largest contributing angle from the vertical [deg]",
               MigrationOptions{}.max_angle_deg, 1.0, std::nullopt, 89.0),
        migrationSpacing()},
       [](Radargram& rg, const json& p) { kirchhoffMigration(rg, migrationOptions(p)); }});
  steps.push_back({"stolt_migration",
                   "Stolt (f-k) migration for a constant velocity; even spacing",
                   {migrationVelocity(), migrationSpacing()},
                   [](Radargram& rg, const json& p) { stoltMigration(rg, migrationOptions(p)); }});
  steps.push_back({"back_projection",
                   "Back-projection imaging: sum the samples along each point's two-way time",
                   {migrationVelocity(),
                    number("max_angle_deg", "largest contributing angle from the vertical [deg]",
                           MigrationOptions{}.max_angle_deg, 1.0, std::nullopt, 89.0),
                    migrationSpacing()},
                   [](Radargram& rg, const json& p) { backProjection(rg, migrationOptions(p)); }});
  return steps;
}

json optionSchema(const OptionSpec& o) {
  json s;
  s["description"] = o.description;
  switch (o.type) {
    case Type::kNumber:
      s["type"] = "number";
      break;
    case Type::kInteger:
      s["type"] = "integer";
      break;
    case Type::kString:
      s["type"] = "string";
      break;
  }
  if (!o.default_value.is_null()) s["default"] = o.default_value;
  if (o.minimum) s["minimum"] = *o.minimum;
  if (o.exclusive_minimum) s["exclusiveMinimum"] = *o.exclusive_minimum;
  if (o.maximum) s["maximum"] = *o.maximum;
  if (!o.choices.empty()) s["enum"] = o.choices;
  return s;
}

}  // namespace

const std::vector<StepInfo>& registeredSteps() {
  static const std::vector<StepInfo> steps = makeRegistry();
  return steps;
}

json chainSchema() {
  json names = json::array();
  json conditions = json::array();
  json defs = json::object();
  for (const StepInfo& step : registeredSteps()) {
    names.push_back(step.name);
    json props = {{"step", {{"const", step.name}}}};
    json required = json::array({"step"});
    for (const OptionSpec& o : step.options) {
      props[o.name] = optionSchema(o);
      if (o.default_value.is_null()) required.push_back(o.name);
    }
    defs[step.name] = {{"description", step.description},
                       {"type", "object"},
                       {"properties", props},
                       {"required", required},
                       {"additionalProperties", false}};
    conditions.push_back({{"if", {{"properties", {{"step", {{"const", step.name}}}}}}},
                          {"then", {{"$ref", "#/$defs/" + step.name}}}});
  }
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"$id", "processing_chain.schema.json"},
          {"title", "gprmap processing chain"},
          {"description",
           "A list of processing steps applied in order; each is an object naming its step and "
           "its parameters. Generated from gprmap's step registry (gprmap process --schema)."},
          {"type", "array"},
          {"minItems", 1},
          {"items",
           {{"type", "object"},
            {"required", {"step"}},
            {"properties", {{"step", {{"enum", names}}}}},
            {"allOf", conditions}}},
          {"$defs", defs}};
}

}  // namespace gprmap::proc
