#include "app/resume.hpp"

#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/printable.hpp"
#include "output/atomic_file.hpp"
#include "output/run_info.hpp"
#include "state/checkpoint_store.hpp"

namespace mpsoil::app {

namespace fs = std::filesystem;

CheckpointPolicy checkpoint_policy(const RunOptions& opt, const ScenarioInput& input,
                                   const std::string& command, const Scenario& sc, const RunFolder& folder) {
  CheckpointPolicy p;
  p.identity.run_id = folder.run_id();
  p.every_steps = opt.checkpoint_steps;
  p.every_seconds = 60.0 * opt.checkpoint_minutes;
  p.keep = opt.checkpoint_keep;
  p.identity.fingerprint = scenario_fingerprint(sc);
  const nlohmann::json stored = {
      {"command", command},
      {"path", input.path ? nlohmann::json(input.path->string()) : nlohmann::json()},
      {"text", sc.source_text},
      {"overrides", input.overrides}};
  p.identity.input = stored.dump();
  return p;
}

ResumePoint load_resume_point(const RunOptions& opt) {
  ResumePoint rp;
  rp.dir = *opt.resume_dir;
  if (opt.force) throw InputError("--resume and --force do not go together: --force starts a run anew");
  if (opt.out_dir && fs::weakly_canonical(*opt.out_dir) != fs::weakly_canonical(rp.dir))
    throw InputError(fmt::format("--resume {} continues the run in that folder; --out {} names another one",
                                 rp.dir.string(), opt.out_dir->string()));
  std::error_code ec;
  if (!fs::is_directory(rp.dir, ec))
    throw InputError(fmt::format("--resume {}: no such output folder", rp.dir.string()));
  rp.folder = RunFolder::reopen(rp.dir);
  rp.checkpoint = CheckpointStore(rp.dir / "checkpoints", 1).load_latest(&rp.file);
  if (rp.checkpoint.identity.run_id != rp.folder->run_id())
    throw InputError(fmt::format(
        "--resume {}: the checkpoint {} was written by another run (run {}, this folder holds run {}); a "
        "checkpoint copied between folders would mix two runs' results. Resume it in the folder it was "
        "written in",
        rp.dir.string(), rp.file.filename().string(), printable(rp.checkpoint.identity.run_id.substr(0, 8)),
        rp.folder->run_id().substr(0, 8)));
  nlohmann::json input;
  try {
    input = nlohmann::json::parse(rp.checkpoint.identity.input);
    rp.command = input.at("command").get<std::string>();
    if (opt.input.path) {
      rp.input = opt.input;
    } else {
      if (!input.at("path").is_null()) rp.input.path = input.at("path").get<std::string>();
      rp.input.overrides = input.at("overrides").get<std::vector<std::string>>();
      rp.input.overrides.insert(rp.input.overrides.end(), opt.input.overrides.begin(),
                                opt.input.overrides.end());
      rp.stored_text = input.at("text").get<std::string>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw RuntimeFailure(
        fmt::format("{}: the stored input of the run is damaged ({})", rp.file.string(), e.what()));
  }
  return rp;
}

std::optional<ResumePoint> matching_resume_point(const fs::path& dir, const std::string& command,
                                                 const Scenario& sc, const ScenarioInput& input) {
  CheckpointStore store(dir / "checkpoints", 1);
  if (store.files().empty()) return std::nullopt;
  ResumePoint rp;
  rp.folder = RunFolder::reopen_if_present(dir);
  if (!rp.folder) return std::nullopt;
  try {
    rp.checkpoint = store.load_latest(&rp.file);
    if (rp.checkpoint.identity.run_id != rp.folder->run_id()) return std::nullopt;
    if (rp.checkpoint.identity.fingerprint != scenario_fingerprint(sc)) return std::nullopt;
    rp.command = nlohmann::json::parse(rp.checkpoint.identity.input).at("command").get<std::string>();
    if (rp.command != command) return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;  // no intact checkpoint of this run: start anew
  }
  rp.dir = dir;
  rp.input = input;
  return rp;
}

void accept_resume(const ResumePoint& rp, const Scenario& sc) {
  refuse_changed_scenario(rp.checkpoint.identity.fingerprint, scenario_fingerprint(sc), rp.file.string());
  // run.json keeps the record of the first start and lists each resumption.
  const fs::path run_json = rp.dir / "run.json";
  nlohmann::json info;
  try {
    info = nlohmann::json::parse(read_file(run_json));
  } catch (const std::exception&) {
    info = make_run_info(sc.source_text, sc.source_path.string(), sc.resolved_json());
  }
  info["resumed"].push_back({{"time_utc", utc_now_iso8601()},
                             {"checkpoint", rp.file.filename().string()},
                             {"step", rp.checkpoint.state.step},
                             {"simulated_time_s", rp.checkpoint.state.time}});
  write_run_json(rp.dir, info);
}

int report_interrupted(const std::string& command, const fs::path& out, int signal,
                       const fs::path& checkpoint) {
  fmt::print(stderr, "mpsoil: stopped by {}; {}\ncontinue with: mpsoil {} --resume {}\n",
             signal == SIGINT    ? "SIGINT (Ctrl-C)"
             : signal == SIGTERM ? "SIGTERM"
                                 : fmt::format("signal {}", signal),
             checkpoint.empty() ? std::string("no checkpoint could be written")
                                : fmt::format("checkpoint {}", checkpoint.string()),
             command, out.string());
  return 128 + signal;  // the shell's convention for a process ended by a signal
}

}  // namespace mpsoil::app
