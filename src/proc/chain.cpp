#include "gprmap/proc/chain.h"

#include <fmt/format.h>

#include "gprmap/core/error.h"
#include "gprmap/core/json_schema.h"

namespace gprmap::proc {

Chain Chain::fromJson(const nlohmann::json& document, const std::string& what) {
  validateJson(document, embeddedSchema("processing_chain.schema.json"), what);
  Chain chain;
  chain.what_ = what;
  for (const nlohmann::json& item : document) {
    const std::string name = item.at("step");
    const StepInfo* info = nullptr;
    for (const StepInfo& s : registeredSteps()) {
      if (s.name == name) info = &s;
    }
    nlohmann::json params = item;
    for (const OptionSpec& o : info->options) {
      if (!params.contains(o.name)) params[o.name] = o.default_value;
    }
    chain.steps_.push_back({info, std::move(params)});
  }
  return chain;
}

Chain Chain::load(const std::filesystem::path& path) {
  return fromJson(readValidatedJson(path.string(), "processing_chain.schema.json"), path.string());
}

void Chain::apply(Radargram& rg, Progress* progress) const {
  for (std::size_t k = 0; k < steps_.size(); ++k) {
    try {
      steps_[k].info->run(rg, steps_[k].params);
    } catch (const ConfigError& e) {
      throw ConfigError(
          fmt::format("{}: step {} ({}): {}", what_, k + 1, steps_[k].info->name, e.what()));
    }
    if (progress) progress->advance();
  }
}

std::vector<std::string> Chain::names() const {
  std::vector<std::string> out;
  for (const Entry& e : steps_) out.push_back(e.info->name);
  return out;
}

}  // namespace gprmap::proc
