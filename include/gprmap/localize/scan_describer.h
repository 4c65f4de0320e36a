#pragma once
/// \file
/// How traces are described for the map and for its queries, in one of two families: the
/// correlation baseline's descriptors (ascan_descriptor.h) or NetVLAD's (netvlad.h, the paper's).
/// `gprmap run` keeps every trace's descriptor of one family in the store; `gprmap localize` and
/// `gprmap eval localize` describe their queries the same way. A single NetVLAD A-scan is also
/// described with its time zero moved a little either way (LocalizeQuery::alternatives), the
/// correlation's lags for a descriptor that has none (models/netvlad.md).

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "gprmap/core/radargram.h"
#include "gprmap/localize/ascan_descriptor.h"
#include "gprmap/localize/localizer.h"

namespace gprmap::localize {

enum class DescriptorFamily { kNetVlad, kCorrelation };
DescriptorFamily descriptorFamilyFromName(const std::string& name);  ///< "netvlad" | "correlation"
const char* descriptorFamilyName(DescriptorFamily family);
/// The family a record's kind belongs to ("netvlad/..." or the correlation's "ncc-ascan/...").
DescriptorFamily descriptorFamilyOfKind(const std::string& kind);

/// The time search of a single NetVLAD A-scan that `gprmap localize` and the evaluation use: the
/// query also described at time zero -0.1 and +0.1 ns (chosen on seeds 1-3, models/netvlad.md).
constexpr double kDefaultNetVladTimeSearch_ns = 0.1;

/// The family a query against `store` is described in: `wanted` when given, otherwise NetVLAD's
/// when any of its surveys kept NetVLAD descriptors, else the correlation's. Throws FormatError
/// naming the store when no survey kept descriptors, ConfigError when none kept the wanted family.
DescriptorFamily queryFamilyFor(const tiles::TileStore& store,
                                std::optional<DescriptorFamily> wanted);

/// The family of the descriptor records within `radius_m` of `centre_P` (in the store's CRS):
/// NetVLAD's where any is, else the correlation's; nullopt where there are none. What
/// `--descriptors auto` takes, so that a prior over a correlation survey of a store that also
/// holds NetVLAD surveys elsewhere is described as its records are.
std::optional<DescriptorFamily> familyNear(const tiles::TileStore& store,
                                           const Eigen::Vector3d& centre_P, double radius_m);
/// Throws ConfigError naming `what` when no survey of `store` kept descriptors of `kind` (another
/// time window, antenna setting or, for NetVLAD, other weights).
void requireStoreKind(const tiles::TileStore& store, const std::string& kind,
                      const std::string& what);

class NetVladDescriptor;

class ScanDescriber {
 public:
  /// For NetVLAD, loads `weights` (empty: defaultNetVladWeights()); throws IoError or FormatError
  /// naming the file.
  explicit ScanDescriber(DescriptorFamily family, const std::filesystem::path& weights = {});
  ~ScanDescriber();
  ScanDescriber(ScanDescriber&&) noexcept;

  /// Every trace of `line`, `time_zero_s` being the pulse's departure on its time axis. Throws
  /// FormatError naming `what` when the trace does not hold the descriptor's window.
  /// With `window_ns`, the window after the gate is that (another line's, the map's) rather
  /// than the trace's own end rounded down to 0.1 ns.
  AscanDescriptors describe(const Radargram& line, double time_zero_s, const std::string& what,
                            std::optional<double> window_ns = std::nullopt) const;
  /// As describe, in `kind` where the line can be (its own kind, else with the window `kind`
  /// states: a time zero picked a little otherwise ends a line's own window a tenth of a
  /// nanosecond off), else in its own kind.
  AscanDescriptors describeAs(const Radargram& line, double time_zero_s, const std::string& what,
                              const std::string& kind) const;

  /// A query of `count` traces of `line` from `first`: its kind and descriptors and, for NetVLAD
  /// with `time_search_ns` > 0, the alternative descriptions at time zero -time_search_ns and
  /// +time_search_ns (for every trace; a sequence matcher does without them). Prior, radius and
  /// spacing are left to the caller. Throws ConfigError when the traces are not in the line.
  LocalizeQuery query(const Radargram& line, std::size_t first, std::size_t count,
                      double time_zero_s, double time_search_ns, const std::string& what,
                      std::optional<double> window_ns = std::nullopt) const;

 private:
  std::unique_ptr<NetVladDescriptor> netvlad_;  ///< empty: the correlation's descriptors
};

/// describer.query(...) in a kind of the records within `radius_m` of `prior_P` (where there are
/// none, of the store's): with the traces' own window, else with a window those kinds of the same
/// family state (their time zero was picked a little otherwise). Throws ConfigError as
/// requireStoreKind when none fits.
LocalizeQuery queryInStoreKind(const ScanDescriber& describer, const tiles::TileStore& store,
                               const Eigen::Vector3d& prior_P, double radius_m,
                               const Radargram& line, std::size_t first, std::size_t count,
                               double time_zero_s, double time_search_ns, const std::string& what);

}  // namespace gprmap::localize
