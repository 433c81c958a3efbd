#include "simulation/checkpointing.hpp"

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/json_diff.hpp"

namespace mpsoil {

std::string scenario_fingerprint(const Scenario& sc) {
  nlohmann::json j = sc.resolved_json();
  if (j.contains("simulation")) j["simulation"].erase("threads");
  return j.dump();
}

void refuse_changed_scenario(const std::string& checkpoint_fingerprint, const std::string& now,
                             const std::string& source) {
  if (checkpoint_fingerprint == now) return;
  nlohmann::json was, is;
  try {
    was = nlohmann::json::parse(checkpoint_fingerprint);
    is = nlohmann::json::parse(now);
  } catch (const nlohmann::json::exception&) {
    throw InputError(fmt::format("--resume refused: {} was written for another scenario", source));
  }
  std::string list;
  for (const std::string& d : json_differences(was, is)) list += "\n  " + d;
  throw InputError(fmt::format(
      "--resume refused: the scenario differs from the one {} was written for:{}\n"
      "resume with the input of that run (run `--resume DIR` without a file to use it as stored), or start "
      "a new run",
      source, list));
}

}  // namespace mpsoil
