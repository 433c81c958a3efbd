#include "app/cli.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "mpsoil/build_info.hpp"

namespace mpsoil::app {

namespace {

void add_scenario_options(CLI::App* cmd, ScenarioInput& in, bool required) {
  auto* opt = cmd->add_option("scenario", in.path, "scenario file (TOML), see docs/scenario.md");
  if (required) opt->required();
  cmd->add_option("--set", in.overrides, "override a scenario value: path=value (e.g. simulation.end_time=2s)")
      ->take_all()
      ->allow_extra_args(false);
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{fmt::format(
      "mpsoil {} — MPS particle simulation of soil (Bingham fluid) and water for geotechnical engineering.\n"
      "With no sub-command, runs the built-in default case: the paper's unconfined compression test (mpsoil uct).\n"
      "Exit codes: 0 success, 1 runtime failure, 2 bad usage or input, 3 UCT specimen collapsed.",
      build_info::version)};
  app.set_version_flag("--version", fmt::format("mpsoil {} ({})", build_info::version, build_info::git_revision));
  app.require_subcommand(0, 1);

  RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario and write its results to an output folder");
  add_scenario_options(run_cmd, run.input, true);
  run_cmd->add_option("--out,-o", run.out_dir, "output folder (default: out/<scenario name>)");
  run_cmd->add_flag("--force", run.force, "write into an output folder that already holds results");
  run_cmd->add_flag("--quiet,-q", run.quiet, "no progress output");
  run_cmd->add_option("--threads", run.threads, "OpenMP threads (default: the scenario's, or every core)")
      ->check(CLI::NonNegativeNumber);

  RunOptions uct;
  auto* uct_cmd = app.add_subcommand(
      "uct", "unconfined compression test (SPEC §5); no file: the paper's 3 mm Table 1 test. Exit code 3: collapsed");
  add_scenario_options(uct_cmd, uct.input, false);
  uct_cmd->add_option("--out,-o", uct.out_dir, "output folder (default: out/<file name> or out/uct_paper_3mm)");
  uct_cmd->add_flag("--force", uct.force, "write into an output folder that already holds results");
  uct_cmd->add_flag("--quiet,-q", uct.quiet, "no progress output");
  uct_cmd->add_option("--threads", uct.threads, "OpenMP threads (default: every core)")->check(CLI::NonNegativeNumber);

  ScenarioInput check;
  auto* check_cmd = app.add_subcommand(
      "check", "validate a scenario and print resolved values, particle counts, MPS constants and memory");
  add_scenario_options(check_cmd, check, true);

  std::string topic = "scenario";
  auto* docs_cmd = app.add_subcommand("docs", "print generated reference documentation (Markdown)");
  docs_cmd->add_option("topic", topic, "what to document: scenario")->check(CLI::IsMember({"scenario"}));

  // Global options of the default case.
  RunOptions def;
  app.add_option("--out,-o", def.out_dir, "output folder of the default case (default: out/uct_paper_3mm)");
  app.add_flag("--force", def.force, "write into an output folder that already holds results");
  app.add_flag("--quiet,-q", def.quiet, "no progress output");
  app.add_option("--threads", def.threads, "OpenMP threads (default: every core)")->check(CLI::NonNegativeNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitSuccess : kExitBadInput;
  }

  try {
    if (*run_cmd) {
      if (def.quiet) run.quiet = true;
      if (run.input.path && is_uct_file(*run.input.path)) return uct_command(run);
      return run_command(run);
    }
    if (*uct_cmd) {
      if (def.quiet) uct.quiet = true;
      return uct_command(uct);
    }
    if (*check_cmd) return check_command(check);
    if (*docs_cmd) return docs_command(topic);
    return uct_command(def);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const RuntimeFailure& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntimeFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return kExitRuntimeFailure;
  }
}

}  // namespace mpsoil::app
