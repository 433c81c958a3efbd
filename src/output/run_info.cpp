#include "output/run_info.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <ctime>
#include <string>

#include "core/openmp_runtime.hpp"
#include "core/thread_placement.hpp"
#include "mps/pair_geometry.hpp"
#include "mpsoil/build_info.hpp"
#include "neighbors/neighbor_list.hpp"
#include "output/atomic_file.hpp"

namespace mpsoil {

namespace {

std::string host_name() {
  char buf[HOST_NAME_MAX + 1] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);  // reentrant: std::gmtime shares a static buffer
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json make_run_info(std::string_view scenario_text, std::string_view scenario_path,
                             const nlohmann::json& resolved_parameters) {
  nlohmann::json info = nlohmann::json::object();
  info["program"] = "mpsoil";
  info["version"] = build_info::version;
  info["git_revision"] = build_info::git_revision;
  info["start_time_utc"] = utc_now_iso8601();
  info["host"] = host_name();
  info["threads"] = omp_get_max_threads();
  info["thread_placement"] = thread_placement().reason;
  info["openmp_runtime"] = openmp_runtime();
  // Which copy of the neighbour-list scan this CPU runs (the results are the
  // same; the speed is not), so benchmark figures say what they measured.
  info["neighbor_scan"] = NeighborList::scan_kernel_name(NeighborList::scan_kernel());
  info["pair_kernel"] = pair_kernel_name(pair_kernel_kind());
  info["scenario_path"] = std::string(scenario_path);
  info["resolved_parameters"] = resolved_parameters;
  info["scenario_text"] = std::string(scenario_text);
  return info;
}

void write_run_json(const std::filesystem::path& out_dir, const nlohmann::json& info) {
  std::string text = info.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  text += '\n';
  write_file_atomic(out_dir / "run.json", text);
}

}  // namespace mpsoil
