// Keeping a tile store:
//   gprmap verify STORE [--json]          read every file against the manifest; exit 1 on a problem
//   gprmap remove STORE --survey ID       take one survey's cells, descriptors and report out

#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "gprmap/core/error.h"
#include "gprmap/core/text.h"
#include "gprmap/tiles/store_verify.h"
#include "gprmap/tiles/tile_store.h"

namespace gprmap::cli {
namespace {
namespace fs = std::filesystem;

struct VerifyArgs {
  std::string store;
  bool json = false;
};

/// The store verified against one manifest. A file a write superseded meanwhile may be gone
/// once its grace period passes: where the check found problems and the store's revision has
/// moved on, it runs again against the new manifest (three times at most).
tiles::StoreVerification verifySteadily(const std::string& folder, std::int64_t& revision) {
  for (int attempt = 0;; ++attempt) {
    const tiles::TileStore store = tiles::TileStore::open(folder);
    revision = store.revision();
    tiles::StoreVerification v = tiles::verifyStore(store);
    if (v.ok() || tiles::TileStore::open(folder).revision() == revision) return v;
    if (attempt == 2)
      throw IoError(
          fmt::format("{}: the store was written to during each of three checks; run "
                      "verify again when no writer is busy",
                      folder));
  }
}

void runVerify(const VerifyArgs& a) {
  std::int64_t revision = 0;
  const tiles::StoreVerification v = verifySteadily(a.store, revision);
  if (a.json) {
    nlohmann::json problems = nlohmann::json::array();
    for (const tiles::StoreProblem& p : v.problems)
      problems.push_back({{"file", p.file}, {"problem", p.problem}});
    const nlohmann::json out = {{"store", a.store},
                                {"revision", revision},
                                {"ok", v.ok()},
                                {"tiles", v.tiles},
                                {"cells", v.cells},
                                {"descriptors", v.descriptors},
                                {"unnamed_files", v.unnamed_files},
                                {"unnamed_bytes", v.unnamed_bytes},
                                {"problems", problems}};
    fmt::print("{}\n", out.dump(2));
  } else {
    for (const tiles::StoreProblem& p : v.problems) fmt::print("{}\n", p.problem);
    fmt::print("store {} (revision {}): {} tile(s), {} cell(s), {} descriptor record(s) read",
               a.store, revision, v.tiles, v.cells, v.descriptors);
    if (v.unnamed_files)
      fmt::print(
          "; {} file(s) under tiles/ the manifest does not name ({} bytes: superseded "
          "versions or a dead writer's, removed by a later write once past their grace "
          "period)",
          v.unnamed_files, v.unnamed_bytes);
    fmt::print("\n");
  }
  if (!v.ok())
    throw FormatError(fmt::format("{}: {} problem(s) found", a.store, v.problems.size()));
}

struct RemoveArgs {
  std::string store, survey;
};

void runRemove(const RemoveArgs& a) {
  tiles::TileStore store = tiles::TileStore::open(a.store);
  if (!store.removeSurvey(a.survey)) {  // under the writer's lock: the manifest as it is now
    std::string ids;
    for (const tiles::SurveyInfo& s : store.surveys()) ids += (ids.empty() ? "" : ", ") + s.id;
    throw ConfigError(fmt::format("{}: no survey '{}' (the store holds: {})", a.store, a.survey,
                                  ids.empty() ? "none" : ids));
  }
  fmt::print("store {} (revision {}): survey {} removed; {} survey(s), {} tile(s) left\n", a.store,
             store.revision(), a.survey, store.surveys().size(), store.tiles().size());
  // The run report `gprmap run` kept beside the survey (STORE/runs/ID) goes with it; the survey
  // is out of the store already, so a report that stays is a warning, not a failure.
  if (!text::isPlainName(a.survey)) return;
  std::error_code ec;
  fs::remove_all(fs::path(a.store) / "runs" / a.survey, ec);
  if (ec)
    fmt::print(stderr, "gprmap: warning: {}: the run report of survey {} stays: {}\n", a.store,
               a.survey, ec.message());
}

}  // namespace

void registerStoreMaintenance(CLI::App& app) {
  auto v = std::make_shared<VerifyArgs>();
  CLI::App* verify = app.add_subcommand(
      "verify", "Check a tile store: read every tile and descriptor file against the manifest");
  verify->add_option("store", v->store, "tile store folder")->required();
  verify->add_flag("--json", v->json, "print JSON");
  verify->callback([v] { runVerify(*v); });

  auto r = std::make_shared<RemoveArgs>();
  CLI::App* remove = app.add_subcommand(
      "remove", "Remove a survey from a tile store (its cells, descriptors and run report)");
  remove->add_option("store", r->store, "tile store folder")->required();
  remove->add_option("--survey", r->survey, "the survey's id")->required();
  remove->callback([r] { runRemove(*r); });
}

}  // namespace gprmap::cli
