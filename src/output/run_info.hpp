#pragma once
// run.json: the provenance record written next to a run's results, so that
// every output folder says which code, which input and which machine made
// it, and can be re-run from that record alone.
#include <filesystem>
#include <string_view>

#include <nlohmann/json.hpp>

namespace mpsoil {

// Builds the record:
//   program           "mpsoil"
//   version           project version (CMake)
//   git_revision      `git describe --always --dirty` at configure time
//   start_time_utc    ISO 8601, e.g. "2025-03-01T12:34:56Z" (time of this call)
//   host              host name
//   threads           omp_get_max_threads()
//   scenario_path     as given by the user
//   resolved_parameters  every parameter as the run uses it (defaults filled in)
//   scenario_text     verbatim copy of the input file, so the run can be
//                     reproduced even after the input file has changed
// Callers may add their own keys to the returned object before writing.
// Now, as "2026-12-24T18:00:00Z".
std::string utc_now_iso8601();

nlohmann::json make_run_info(std::string_view scenario_text, std::string_view scenario_path,
                             const nlohmann::json& resolved_parameters);

// Writes `info` to out_dir/run.json atomically (pretty printed, 2-space
// indent). Bytes in strings that are not valid UTF-8 (e.g. a Latin-1
// comment in the input file) are written as U+FFFD rather than failing the
// run. Throws RuntimeFailure on I/O errors.
void write_run_json(const std::filesystem::path& out_dir, const nlohmann::json& info);

}  // namespace mpsoil
