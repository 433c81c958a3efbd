#include "state/checkpoint_store.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <system_error>

#include "core/error.hpp"

namespace mpsoil {

namespace fs = std::filesystem;

namespace {
constexpr const char* kPrefix = "step_";
constexpr const char* kSuffix = ".ckpt";

std::optional<std::uint64_t> step_of(const fs::path& p) {
  const std::string name = p.filename().string();
  const std::string prefix = kPrefix, suffix = kSuffix;
  if (name.size() <= prefix.size() + suffix.size() || !name.starts_with(prefix) || !name.ends_with(suffix))
    return std::nullopt;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoull(digits);
}
}  // namespace

CheckpointStore::CheckpointStore(fs::path dir, int keep) : dir_(std::move(dir)), keep_(std::max(1, keep)) {}

fs::path CheckpointStore::file_name(std::uint64_t step) {
  return fmt::format("{}{:012d}{}", kPrefix, step, kSuffix);
}

std::vector<fs::path> CheckpointStore::files() const {
  std::vector<std::pair<std::uint64_t, fs::path>> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec))
    if (auto step = step_of(it->path()); step && it->is_regular_file(ec))
      found.emplace_back(*step, it->path());
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  for (auto& f : found) out.push_back(std::move(f.second));
  return out;
}

fs::path CheckpointStore::save(const CheckpointIdentity& id, const SimulationState& state,
                               const CheckpointSections& sections) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    throw RuntimeFailure(
        fmt::format("cannot create the checkpoint folder {}: {}", dir_.string(), ec.message()));
  const fs::path path = dir_ / file_name(state.step);
  write_checkpoint(path, id, state, sections);
  std::vector<fs::path> all = files();
  for (std::size_t k = 0; k + static_cast<std::size_t>(keep_) < all.size(); ++k) fs::remove(all[k], ec);
  remove_stale_temporaries(true);
  return path;
}

void CheckpointStore::remove_all() const {
  std::error_code ec;
  for (const fs::path& f : files()) fs::remove(f, ec);
  remove_stale_temporaries(false);
  fs::remove(dir_, ec);  // only if nothing else is in it
}

void CheckpointStore::remove_stale_temporaries(bool keep_own) const {
  // A checkpoint write cut by a kill leaves its temporary (".step_<N>.ckpt.tmp.<pid>.<k>",
  // output/atomic_file.cpp) behind; it is never a checkpoint.
  const std::string own = fmt::format(".tmp.{}.", static_cast<long>(::getpid()));
  std::error_code ec;
  std::vector<fs::path> stale;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.starts_with(std::string(".") + kPrefix) && name.find(".tmp.") != std::string::npos &&
        !(keep_own && name.find(own) != std::string::npos))
      stale.push_back(it->path());
  }
  for (const fs::path& p : stale) fs::remove(p, ec);
}

Checkpoint CheckpointStore::load_latest(fs::path* loaded_from) const {
  const std::vector<fs::path> all = files();
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    try {
      Checkpoint c = read_checkpoint(*it);
      if (loaded_from) *loaded_from = *it;
      return c;
    } catch (const RuntimeFailure& e) {
      std::fprintf(stderr, "warning: %s; trying an older one\n", e.what());
    }
  }
  throw InputError(fmt::format("--resume: no intact checkpoint in {} ({})", dir_.string(),
                               all.empty()
                                   ? "the folder holds none: a run writes them every few minutes and when it "
                                     "is stopped with Ctrl-C or SIGTERM, and removes them when it has "
                                     "finished"
                                   : "every one is damaged"));
}

}  // namespace mpsoil
