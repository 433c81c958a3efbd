#include "lab/trials/trial_executor.hpp"

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/error.hpp"

namespace mpsoil::trials {

namespace {

constexpr int kTagJobs = 11;
constexpr int kTagResult = 12;

nlohmann::json job_to_json(const TrialJob& j) {
  TrialResult r;
  r.index = j.index;
  r.request = j.request;
  nlohmann::json out = to_json(r);
  out["threads"] = j.threads;
  return out;
}

TrialJob job_from_json(const nlohmann::json& j) {
  const TrialResult r = trial_from_json(j);
  return TrialJob{.index = r.index, .request = r.request, .threads = r.threads};
}

}  // namespace

TrialExecutor::TrialExecutor(TrialSetup setup, ParallelOptions parallel, Journal* journal,
                             const MpiWorld& world)
    : setup_(std::move(setup)), parallel_(parallel), journal_(journal), world_(world) {}

int TrialExecutor::threads_for(std::size_t local_jobs) const {
  if (parallel_.threads_per_run > 0) return parallel_.threads_per_run;
  const int at_once = parallel_.runs_at_once > 0
                          ? parallel_.runs_at_once
                          : std::min<int>(static_cast<int>(local_jobs), world_.cores());
  return std::max(1, world_.cores() / std::max(1, at_once));
}

void TrialExecutor::run_local(const std::vector<TrialJob>& jobs,
                              const std::function<void(const TrialResult&)>& finished,
                              const std::function<void()>& idle) {
  if (jobs.empty()) return;
  const int at_once = parallel_.runs_at_once > 0
                          ? parallel_.runs_at_once
                          : std::min<int>(static_cast<int>(jobs.size()), world_.cores());
  run_trial_processes(setup_, jobs, at_once, finished, idle);
}

std::vector<TrialResult> TrialExecutor::run(const std::vector<TrialRequest>& batch) {
  std::vector<TrialResult> results(batch.size());
  std::map<int, std::size_t> slot_of_index;
  std::vector<TrialJob> to_run;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    const int index = next_index_++;
    if (const TrialResult* done = journal_->find(batch[i].key())) {
      results[i] = *done;
      ++reused_;
      if (on_result) on_result(*done, true);
      continue;
    }
    slot_of_index[index] = i;
    to_run.push_back(TrialJob{.index = index, .request = batch[i]});
  }
  if (to_run.empty()) return results;

  // Job k goes to rank k mod size; each rank decides its threads from its
  // own share, so a rank's trials do not depend on the others' machines.
  const int ranks = world_.size();
  std::vector<std::vector<TrialJob>> share(static_cast<std::size_t>(ranks));
  for (std::size_t k = 0; k < to_run.size(); ++k) share[k % ranks].push_back(to_run[k]);
  for (int r = 1; r < ranks; ++r) {
    nlohmann::json msg = {{"jobs", nlohmann::json::array()}};
    for (const TrialJob& j : share[r]) msg["jobs"].push_back(job_to_json(j));
    world_.send(r, kTagJobs, msg.dump());
  }

  std::size_t received = 0;
  const auto take = [&](const TrialResult& r) {
    journal_->append(r);
    ++run_;
    ++received;
    results[slot_of_index.at(r.index)] = r;
    if (on_result) on_result(r, false);
  };
  const auto poll_workers = [&] {
    while (auto msg = world_.poll(kTagResult)) take(trial_from_json(nlohmann::json::parse(msg->second)));
  };
  std::vector<TrialJob> mine = share[0];
  const int threads = threads_for(mine.size());
  for (TrialJob& j : mine) j.threads = threads;
  run_local(mine, take, poll_workers);
  while (received < to_run.size()) {
    poll_workers();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return results;
}

void TrialExecutor::stop_workers() {
  for (int r = 1; r < world_.size(); ++r) world_.send(r, kTagJobs, R"({"stop": true})");
}

void TrialExecutor::serve() {
  for (;;) {
    const auto msg = world_.poll(kTagJobs);
    if (!msg) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    const nlohmann::json j = nlohmann::json::parse(msg->second);
    if (j.value("stop", false)) return;
    std::vector<TrialJob> jobs;
    for (const auto& jj : j.at("jobs")) jobs.push_back(job_from_json(jj));
    const int threads = threads_for(jobs.size());
    for (TrialJob& job : jobs) job.threads = threads;
    run_local(jobs, [&](const TrialResult& r) { world_.send(0, kTagResult, to_json(r).dump()); }, {});
  }
}

}  // namespace mpsoil::trials
