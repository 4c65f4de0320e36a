// gprmap info FILE [--json]: the header facts of any readable GPR file.

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/core/units.h"
#include "gprmap/io/gpr_file.h"

namespace gprmap::cli {
namespace {

struct InfoArgs {
  std::string input;
  bool json = false;
};

template <typename T>
nlohmann::json orNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

void runInfo(const InfoArgs& a) {
  const io::GprFile file = io::readGprFile(a.input);
  const io::GprFileInfo& i = file.info;
  if (a.json) {
    const nlohmann::json j = {
        {"file", a.input},
        {"format", std::string(io::formatName(i.format))},
        {"samples", i.samples},
        {"traces", i.traces},
        {"channels", i.channels},
        {"bits", i.bits},
        {"time_window_ns", i.time_window_ns},
        {"dt_ns", i.dt_ns},
        {"frequency_mhz", orNull(i.frequency_mhz)},
        {"trace_spacing_m", orNull(i.trace_spacing_m)},
        {"scans_per_second", orNull(i.scans_per_second)},
        {"relative_permittivity", orNull(i.relative_permittivity)},
        {"has_gnss", i.has_gnss},
        {"projected_track", i.projected_track.empty() ? nlohmann::json(nullptr)
                                                      : nlohmann::json(i.projected_track.string())},
        {"antenna", i.antenna},
        {"instrument", i.instrument},
        {"trailing_bytes", i.trailing_bytes}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("file             {}\n", a.input);
  fmt::print("format           {}\n", io::formatName(i.format));
  fmt::print("instrument       {}\n", i.instrument.empty() ? "-" : i.instrument);
  fmt::print("antenna          {}\n", i.antenna.empty() ? "-" : i.antenna);
  fmt::print("frequency        {}\n",
             i.frequency_mhz ? fmt::format("{:g} MHz", *i.frequency_mhz) : "unknown");
  fmt::print("channels         {}\n", i.channels);
  fmt::print("samples          {} ({} bits)\n", i.samples, i.bits);
  fmt::print("traces           {}{}\n", i.traces,
             i.trailing_bytes
                 ? fmt::format(" (and {} bytes of a partial trace, left out)", i.trailing_bytes)
                 : "");
  fmt::print("time window      {:g} ns (dt {:g} ns)\n", i.time_window_ns, i.dt_ns);
  fmt::print("trace spacing    {}\n",
             i.trace_spacing_m ? fmt::format("{:g} m", *i.trace_spacing_m) : "unknown");
  if (i.scans_per_second) fmt::print("scans per second {:g}\n", *i.scans_per_second);
  if (i.relative_permittivity)
    fmt::print("permittivity     {:g} (the header's setting, {:.3f} m/ns)\n",
               *i.relative_permittivity,
               units::kSpeedOfLight_m_per_s * 1e-9 / std::sqrt(*i.relative_permittivity));
  if (!i.projected_track.empty())
    fmt::print("GNSS             projected track {} (its CRS not stated)\n",
               i.projected_track.string());
  else
    fmt::print("GNSS             {}\n", i.has_gnss ? "yes" : "no");
}

}  // namespace

void registerInfo(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd =
      app.add_subcommand("info", "Print the header facts of a GPR file (any readable format)");
  cmd->add_option("file", args->input, "GPR file: .dzt, .dt1, .rd3, .rd7, .sgy, gprMax .out")
      ->required();
  cmd->add_flag("--json", args->json, "print a JSON object");
  cmd->callback([args] { runInfo(*args); });
}

}  // namespace gprmap::cli
