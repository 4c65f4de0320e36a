// The gprMax input reader and the model checks made when a model is discretized: every error a
// user can make gets a clear message naming the file and line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gprmap/core/error.h"
#include "gprmap/sim/fdtd_model.h"
#include "gprmap/sim/gprmax_input.h"

namespace gprmap::sim {
namespace {

using ::testing::HasSubstr;

const std::string kValid = R"(A comment line: anything not starting with # is ignored.
#title: test model
#domain: 0.5 0.4 0.005
#dx_dy_dz: 0.005 0.005 0.005
#time_window: 5e-9

#material: 6 0.01 1 0 soil
#waveform: ricker 1 1.5e9 w1
#hertzian_dipole: z 0.2 0.3 0 w1
#rx: 0.25 0.3 0
#src_steps: 0.01 0 0
#rx_steps: 0.01 0 0
#box: 0 0 0 0.5 0.25 0.005 soil
#cylinder: 0.25 0.15 0 0.25 0.15 0.005 0.02 pec n
#pml_cells: 8
)";

/// kValid with the line starting with `prefix` replaced by `replacement` (or appended if none).
std::string withLine(const std::string& prefix, const std::string& replacement) {
  std::string out;
  bool replaced = false;
  std::size_t start = 0;
  while (start < kValid.size()) {
    const std::size_t end = kValid.find('\n', start);
    const std::string line = kValid.substr(start, end - start);
    if (!replaced && line.rfind(prefix, 0) == 0) {
      if (!replacement.empty()) out += replacement + "\n";
      replaced = true;
    } else {
      out += line + "\n";
    }
    start = end + 1;
  }
  if (!replaced) out += replacement + "\n";
  return out;
}

template <typename E>
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

std::string parseError(const std::string& text) {
  return errorOf<FormatError>([&] { parseGprMaxInputText(text, "model.in"); });
}

std::string buildError(const std::string& text, int traces = 1) {
  const ModelSpec spec = parseGprMaxInputText(text, "model.in");
  return errorOf<ConfigError>([&] { FdtdModel::build(spec, traces); });
}

TEST(GprMaxInput, ParsesTheSubset) {
  const ModelSpec m = parseGprMaxInputText(kValid, "model.in");
  EXPECT_EQ(m.title, "test model");
  EXPECT_DOUBLE_EQ(m.domain_m.x(), 0.5);
  EXPECT_DOUBLE_EQ(*m.time_window_s, 5e-9);
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].name, "soil");
  EXPECT_DOUBLE_EQ(m.materials[0].eps_r, 6.0);
  EXPECT_DOUBLE_EQ(m.materials[0].sigma_S_per_m, 0.01);
  ASSERT_EQ(m.waveforms.size(), 1u);
  EXPECT_EQ(m.waveforms[0].type, WaveformType::kRicker);
  ASSERT_EQ(m.sources.size(), 1u);
  EXPECT_EQ(m.sources[0].line, 9);
  ASSERT_EQ(m.geometry.size(), 2u);
  EXPECT_TRUE(m.geometry[0].averaging);
  EXPECT_FALSE(m.geometry[1].averaging);
  EXPECT_DOUBLE_EQ(m.geometry[1].radius_m, 0.02);
  EXPECT_DOUBLE_EQ(m.src_steps_m.x(), 0.01);
  for (int cells : m.pml_cells) EXPECT_EQ(cells, 8);
}

TEST(GprMaxInput, DiscretizesWithGprMaxConventions) {
  const FdtdModel model = FdtdModel::build(parseGprMaxInputText(kValid, "model.in"), 3);
  EXPECT_EQ(model.nx(), 100);
  EXPECT_EQ(model.ny(), 80);
  // 2D Courant limit at 5 mm, as in gprMax's logs.
  EXPECT_NEAR(model.dt_s(), 1.17933e-11, 1e-16);
  EXPECT_EQ(model.iterations(), 425);  // ceil(5e-9 / dt) + 1
  EXPECT_EQ(model.sourceNode(0, 0).i, 40);
  EXPECT_EQ(model.sourceNode(0, 2).i, 44);  // two steps of 2 cells
  EXPECT_EQ(model.receiverNode(0, 0).j, 60);
  EXPECT_EQ(model.pmlSlabs().size(), 4u);
}

TEST(GprMaxInput, TimeWindowAsIterations) {
  const ModelSpec m = parseGprMaxInputText(withLine("#time_window", "#time_window: 600"), "m.in");
  ASSERT_TRUE(m.time_window_iterations.has_value());
  EXPECT_EQ(FdtdModel::build(m, 1).iterations(), 600);
}

TEST(GprMaxInput, RoundsPositionsLikeGprMax) {
  // 0.475 / 0.005 is 94.999... in binary: gprMax rounds to 95 (not floor); exact halves go down.
  EXPECT_EQ(roundHalfDown(0.475 / 0.005), 95);
  EXPECT_EQ(roundHalfDown(2.5), 2);
  EXPECT_EQ(roundHalfDown(2.5000001), 3);
}

TEST(GprMaxInput, MissingFile) {
  const std::string msg =
      errorOf<IoError>([] { parseGprMaxInput("/nonexistent/folder/model.in"); });
  EXPECT_THAT(msg, HasSubstr("/nonexistent/folder/model.in"));
  EXPECT_THAT(msg, HasSubstr("no such file"));
}

TEST(GprMaxInput, UnknownCommand) {
  const std::string msg = parseError(withLine("#pml_cells", "#fractal_box: 0 0 0 1 1 1"));
  EXPECT_THAT(msg, HasSubstr("model.in:15"));
  EXPECT_THAT(msg, HasSubstr("#fractal_box is not supported"));
}

TEST(GprMaxInput, NegativeSize) {
  EXPECT_THAT(parseError(withLine("#domain", "#domain: -0.5 0.4 0.005")),
              HasSubstr("model.in:3: #domain: sizes must be > 0"));
  EXPECT_THAT(parseError(withLine("#dx_dy_dz", "#dx_dy_dz: 0.005 -0.005 0.005")),
              HasSubstr("model.in:4"));
  EXPECT_THAT(parseError(withLine("#cylinder", "#cylinder: 0.25 0.15 0 0.25 0.15 0.005 -0.02 pec")),
              HasSubstr("radius must be > 0"));
  EXPECT_THAT(parseError(withLine("#box", "#box: 0.5 0 0 0.1 0.25 0.005 soil")),
              HasSubstr("upper corner must be above the lower corner"));
}

TEST(GprMaxInput, SourceOutsideTheDomain) {
  const std::string msg =
      buildError(withLine("#hertzian_dipole", "#hertzian_dipole: z 0.7 0.3 0 w1"));
  EXPECT_THAT(msg, HasSubstr("model.in:9"));
  EXPECT_THAT(msg, HasSubstr("source at node (140, 60) is outside the domain"));
}

TEST(GprMaxInput, ReceiverSteppedOutOfTheDomain) {
  // 0.25 m + 30 * 0.01 m = 0.55 m > 0.5 m.
  const std::string msg = buildError(kValid, 31);
  EXPECT_THAT(msg, HasSubstr("model.in:10"));
  EXPECT_THAT(msg, HasSubstr("receiver is stepped out of the domain"));
  EXPECT_THAT(msg, HasSubstr("trace 31"));
}

TEST(GprMaxInput, TimeWindowTooShort) {
  // A 1.5 GHz Ricker peaks at sqrt(2)/f = 0.94 ns.
  const std::string msg = buildError(withLine("#time_window", "#time_window: 0.5e-9"));
  EXPECT_THAT(msg, HasSubstr("time window of 0.5 ns is too short"));
  EXPECT_THAT(parseError(withLine("#time_window", "#time_window: -1e-9")),
              HasSubstr("#time_window must be > 0"));
}

TEST(GprMaxInput, UndefinedMaterial) {
  const std::string msg = parseError(withLine("#box", "#box: 0 0 0 0.5 0.25 0.005 clay"));
  EXPECT_THAT(msg, HasSubstr("model.in:13: #box: material 'clay' was never defined"));
}

TEST(GprMaxInput, UndefinedWaveform) {
  EXPECT_THAT(parseError(withLine("#hertzian_dipole", "#hertzian_dipole: z 0.2 0.3 0 w2")),
              HasSubstr("waveform 'w2' was never defined"));
}

TEST(GprMaxInput, ThreeDimensionalDomainIsRefused) {
  EXPECT_THAT(buildError(withLine("#domain", "#domain: 0.5 0.4 0.1")),
              HasSubstr("20 cells thick in z; gprmap simulates 2D TMz models"));
}

TEST(GprMaxInput, MalformedCommands) {
  EXPECT_THAT(parseError(withLine("#rx", "#rx: 0.25 abc 0")),
              HasSubstr("model.in:10: #rx: argument 2 ('abc') is not a number"));
  EXPECT_THAT(parseError(withLine("#material", "#material: 6 0.01 1 soil")),
              HasSubstr("#material takes 5 arguments, got 4"));
  EXPECT_THAT(parseError(withLine("#hertzian_dipole", "#hertzian_dipole: x 0.2 0.3 0 w1")),
              HasSubstr("polarisation 'x' is not supported"));
  EXPECT_THAT(parseError(withLine("#waveform", "#waveform: chirp 1 1e9 w1")),
              HasSubstr("unknown waveform type 'chirp'"));
  EXPECT_THAT(
      parseError(withLine("#cylinder", "#cylinder: 0.25 0.15 0 0.25 0.15 0.005 0.02 pec x")),
      HasSubstr("smoothing flag must be 'y' or 'n'"));
  EXPECT_THAT(parseError(withLine("#title", "#title test")), HasSubstr("has no ':'"));
  EXPECT_THAT(parseError(withLine("#material", "#material: 0.5 0.01 1 0 soil")),
              HasSubstr("relative permittivity must be >= 1"));
  EXPECT_THAT(parseError(withLine("#pml_cells", "#pml_cells: 8 8")),
              HasSubstr("#pml_cells takes 1 or 6 arguments"));
  EXPECT_THAT(parseError(kValid + "#domain: 1 1 0.005\n"),
              HasSubstr("#domain given more than once"));
  EXPECT_THAT(parseError(withLine("#dx_dy_dz", "")),
              HasSubstr("required command #dx_dy_dz is missing"));
}

TEST(GprMaxInput, GeometryOutsideTheDomain) {
  EXPECT_THAT(buildError(withLine("#box", "#box: 0 0 0 0.6 0.25 0.005 soil")),
              HasSubstr("model.in:13: object extends outside the domain in x"));
}

}  // namespace
}  // namespace gprmap::sim
