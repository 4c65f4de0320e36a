#include "gprmap/localize/scan_describer.h"

#include <fmt/format.h>

#include <algorithm>

#include "gprmap/core/error.h"
#include "gprmap/core/units.h"
#include "gprmap/localize/descriptor_whitening.h"
#include "gprmap/localize/netvlad.h"

namespace gprmap::localize {

DescriptorFamily descriptorFamilyFromName(const std::string& name) {
  if (name == "netvlad") return DescriptorFamily::kNetVlad;
  if (name == "correlation") return DescriptorFamily::kCorrelation;
  throw ConfigError(fmt::format("unknown descriptors '{}' (netvlad or correlation)", name));
}

const char* descriptorFamilyName(DescriptorFamily family) {
  return family == DescriptorFamily::kNetVlad ? "netvlad" : "correlation";
}

DescriptorFamily descriptorFamilyOfKind(const std::string& kind) {
  return isLearnedDescriptorKind(kind) ? DescriptorFamily::kNetVlad
                                       : DescriptorFamily::kCorrelation;
}

namespace {

std::vector<std::string> storeKinds(const tiles::TileStore& store) {
  std::vector<std::string> kinds;
  for (const auto& survey : store.surveys())
    if (!survey.descriptor_kind.empty() &&
        std::find(kinds.begin(), kinds.end(), survey.descriptor_kind) == kinds.end())
      kinds.push_back(survey.descriptor_kind);
  return kinds;
}

/// The distinct kinds of the records within `radius_m` (horizontally) of `centre_P`.
std::vector<std::string> kindsNear(const tiles::TileStore& store, const Eigen::Vector3d& centre_P,
                                   double radius_m) {
  std::vector<std::string> kinds;
  for (const tiles::TileKey& key : store.tilesNear(centre_P, radius_m))
    for (const tiles::DescriptorRecord& r : store.descriptorsOfTile(key))
      if (!r.kind.empty() && (r.position_P - centre_P).head<2>().norm() <= radius_m &&
          std::find(kinds.begin(), kinds.end(), r.kind) == kinds.end())
        kinds.push_back(r.kind);
  return kinds;
}

/// `describeWith(window)` (AscanDescriptors or a LocalizeQuery) with the window `kind` states,
/// where that describes in `kind`; none where the kind states no window, the trace does not hold
/// it, or the result is another kind (other settings or weights).
template <typename Described, typename DescribeWith>
std::optional<Described> inKind(const std::string& kind, DescribeWith describeWith) {
  const std::optional<double> window = descriptorWindow_ns(kind);
  if (!window) return std::nullopt;
  try {
    Described described = describeWith(*window);
    if (described.kind == kind) return described;
  } catch (const FormatError&) {  // the trace does not hold that window
  }
  return std::nullopt;
}

std::string quotedList(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "\"" : ", \"") + item + "\"";
  return out;
}

}  // namespace

DescriptorFamily queryFamilyFor(const tiles::TileStore& store,
                                std::optional<DescriptorFamily> wanted) {
  const std::vector<std::string> kinds = storeKinds(store);
  if (kinds.empty()) {
    const std::vector<tiles::TileInfo> tiles = store.tiles();
    const bool unkinded = std::any_of(tiles.begin(), tiles.end(),
                                      [](const tiles::TileInfo& t) { return t.descriptors > 0; });
    throw FormatError(fmt::format(
        "{}: {}", store.folder().string(),
        unkinded ? "its descriptor records have no recorded kind (an older gprmap's survey): run "
                   "the survey again to describe its traces"
                 : "no survey of the store kept A-scan descriptors (ingested with --descriptors "
                   "none?)"));
  }
  const auto holds = [&](DescriptorFamily family) {
    return std::any_of(kinds.begin(), kinds.end(),
                       [&](const auto& k) { return descriptorFamilyOfKind(k) == family; });
  };
  if (!wanted)
    return holds(DescriptorFamily::kNetVlad) ? DescriptorFamily::kNetVlad
                                             : DescriptorFamily::kCorrelation;
  if (!holds(*wanted)) {
    throw ConfigError(fmt::format("{}: the store holds no {} descriptors, only {}",
                                  store.folder().string(), descriptorFamilyName(*wanted),
                                  quotedList(kinds)));
  }
  return *wanted;
}

std::optional<DescriptorFamily> familyNear(const tiles::TileStore& store,
                                           const Eigen::Vector3d& centre_P, double radius_m) {
  std::optional<DescriptorFamily> found;
  for (const std::string& kind : kindsNear(store, centre_P, radius_m)) {
    found = descriptorFamilyOfKind(kind);
    if (*found == DescriptorFamily::kNetVlad) break;
  }
  return found;
}

void requireStoreKind(const tiles::TileStore& store, const std::string& kind,
                      const std::string& what) {
  const std::vector<std::string> kinds = storeKinds(store);
  if (std::find(kinds.begin(), kinds.end(), kind) != kinds.end()) return;
  throw ConfigError(fmt::format(
      "{}: described as \"{}\", but the store's descriptors are {}: another time window (or a "
      "time zero found otherwise: --time-zero-ns), another setting{}",
      what, kind, quotedList(kinds),
      isLearnedDescriptorKind(kind) ? ", or other NetVLAD weights (--netvlad-weights)" : ""));
}

ScanDescriber::ScanDescriber(DescriptorFamily family, const std::filesystem::path& weights) {
  if (family == DescriptorFamily::kNetVlad)
    netvlad_ = std::make_unique<NetVladDescriptor>(weights, 1);
}

ScanDescriber::~ScanDescriber() = default;
ScanDescriber::ScanDescriber(ScanDescriber&&) noexcept = default;

AscanDescriptors ScanDescriber::describe(const Radargram& line, double time_zero_s,
                                         const std::string& what,
                                         std::optional<double> window_ns) const {
  if (netvlad_) return netvlad_->describe(line, time_zero_s, what, window_ns);
  AscanDescriptorOptions options;
  if (window_ns) options.window_ns = *window_ns;
  return correlationDescriptors(line, time_zero_s, options, what);
}

AscanDescriptors ScanDescriber::describeAs(const Radargram& line, double time_zero_s,
                                           const std::string& what, const std::string& kind) const {
  AscanDescriptors own = describe(line, time_zero_s, what);
  if (own.kind == kind) return own;
  std::optional<AscanDescriptors> aligned = inKind<AscanDescriptors>(
      kind, [&](double window) { return describe(line, time_zero_s, what, window); });
  return aligned ? std::move(*aligned) : std::move(own);
}

LocalizeQuery ScanDescriber::query(const Radargram& line, std::size_t first, std::size_t count,
                                   double time_zero_s, double time_search_ns,
                                   const std::string& what, std::optional<double> window_ns) const {
  if (count == 0 || first >= line.traces() || count > line.traces() - first) {  // no overflow
    throw ConfigError(fmt::format("{}: {} trace(s) from trace {} asked for, it has {}", what, count,
                                  first, line.traces()));
  }
  if (!(time_search_ns >= 0.0 && time_search_ns <= 1.0))
    throw ConfigError(fmt::format("time search must be 0..1 ns, got {}", time_search_ns));
  const Radargram window =
      first == 0 && count == line.traces() ? line : line.tracesCopy(first, count);
  AscanDescriptors described = describe(window, time_zero_s, what, window_ns);
  LocalizeQuery q;
  q.kind = std::move(described.kind);
  q.descriptors = std::move(described.vectors);
  if (netvlad_ && time_search_ns > 0.0) {
    for (double sign : {-1.0, 1.0}) {
      try {
        q.alternatives.push_back(
            describe(window, time_zero_s + sign * units::nsToS(time_search_ns), what, window_ns)
                .vectors);
      } catch (const FormatError&) {  // moved later, the trace no longer holds a window given
        if (!window_ns) throw;
      }
    }
  }
  return q;
}

LocalizeQuery queryInStoreKind(const ScanDescriber& describer, const tiles::TileStore& store,
                               const Eigen::Vector3d& prior_P, double radius_m,
                               const Radargram& line, std::size_t first, std::size_t count,
                               double time_zero_s, double time_search_ns, const std::string& what) {
  LocalizeQuery q = describer.query(line, first, count, time_zero_s, time_search_ns, what);
  std::vector<std::string> kinds = kindsNear(store, prior_P, radius_m);
  if (kinds.empty()) kinds = storeKinds(store);
  if (std::find(kinds.begin(), kinds.end(), q.kind) != kinds.end()) return q;
  for (const std::string& kind : kinds) {
    if (descriptorFamilyOfKind(kind) != descriptorFamilyOfKind(q.kind)) continue;
    if (std::optional<LocalizeQuery> aligned = inKind<LocalizeQuery>(kind, [&](double window) {
          return describer.query(line, first, count, time_zero_s, time_search_ns, what, window);
        }))
      return std::move(*aligned);
  }
  requireStoreKind(store, q.kind, what);  // throws, naming the kinds
  return q;
}

}  // namespace gprmap::localize
