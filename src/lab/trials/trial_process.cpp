#include "lab/trials/trial_process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <thread>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "output/run_folder.hpp"

namespace mpsoil::trials {

namespace fs = std::filesystem;

std::string trial_dir_name(int index) { return fmt::format("trials/{:04d}", index); }

std::vector<std::string> trial_command(const TrialSetup& setup, const TrialJob& job) {
  std::vector<std::string> args{setup.program.string(), setup.test->name};
  if (setup.scenario) args.push_back(setup.scenario->string());
  for (const std::string& o : setup.overrides) args.insert(args.end(), {"--set", o});
  for (const Setting& s : job.request.settings) args.insert(args.end(), {"--set", s.path + "=" + s.value});
  args.insert(args.end(), setup.extra_args.begin(), setup.extra_args.end());
  // --resume-or-start: a trial cut short by a killed study continues from
  // its last checkpoint when the study resumes (same settings only).
  args.insert(args.end(), {"--out", (setup.study_dir / trial_dir_name(job.index)).string(), "--force",
                           "--resume-or-start", "--checkpoint-minutes", fmt::format("{}", setup.checkpoint_minutes),
                           "--quiet", "--threads", std::to_string(job.threads)});
  return args;
}

fs::path current_executable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeFailure("cannot find the mpsoil executable (/proc/self/exe) to run trials");
  return p;
}

namespace {

struct Running {
  TrialJob job;
  std::chrono::steady_clock::time_point start;
};

std::string last_lines(const fs::path& log, std::size_t count) {
  std::ifstream in(log);
  std::deque<std::string> lines;
  for (std::string l; std::getline(in, l);) {
    if (l.empty()) continue;
    lines.push_back(l);
    if (lines.size() > count) lines.pop_front();
  }
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : " | ") + l;
  return out;
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  record_output(log);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0)
    throw RuntimeFailure(
        fmt::format("{}: cannot create the trial log ({})", log.string(), std::strerror(errno)));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log_fd);
    throw RuntimeFailure(fmt::format("cannot start a trial process ({})", std::strerror(errno)));
  }
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(log_fd);
  return pid;
}

TrialResult collect(const TrialSetup& setup, const Running& run, int wait_status) {
  TrialResult r;
  r.index = run.job.index;
  r.request = run.job.request;
  r.threads = run.job.threads;
  r.out_dir = trial_dir_name(run.job.index);
  r.wall_seconds = seconds_since(run.start);
  const fs::path dir = setup.study_dir / r.out_dir;
  const fs::path log = setup.study_dir / (r.out_dir + ".log");
  if (WIFSIGNALED(wait_status)) {
    r.exit_code = 128 + WTERMSIG(wait_status);
    r.status = "failed";
    r.message = fmt::format("the trial process was killed by signal {} ({})", WTERMSIG(wait_status),
                            strsignal(WTERMSIG(wait_status)));
    return r;
  }
  r.exit_code = WEXITSTATUS(wait_status);
  if (r.exit_code == kExitBadInput) {
    r.status = "rejected";
    r.message = last_lines(log, 3);
    return r;
  }
  std::ifstream in(dir / "summary.json");
  nlohmann::json s;
  try {
    if (!in) throw std::runtime_error("no summary.json");
    in >> s;
    r.status = s.at("status").get<std::string>();
    for (const lab::ResultSpec& result : setup.test->results)
      if (s.contains(result.key) && !s.at(result.key).is_null())
        r.results[result.key] = s.at(result.key).get<double>();
    r.message = s.value("message", "");
  } catch (const std::exception& e) {
    r.status = "failed";
    r.message = fmt::format("exit code {}, no usable summary.json ({}): {}", r.exit_code, e.what(),
                            last_lines(log, 2));
  }
  return r;
}

}  // namespace

void run_trial_processes(const TrialSetup& setup, const std::vector<TrialJob>& jobs, int parallel,
                         const std::function<void(const TrialResult&)>& finished,
                         const std::function<void()>& idle) {
  record_output(setup.study_dir / "trials");
  fs::create_directories(setup.study_dir / "trials");
  std::size_t next = 0;
  std::map<pid_t, Running> running;
  parallel = std::max(1, parallel);
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      const TrialJob& job = jobs[next++];
      // What an interrupted run of this trial left is the child's business:
      // it resumes from its checkpoint (--resume-or-start) or starts anew.
      const pid_t pid =
          spawn(trial_command(setup, job), setup.study_dir / (trial_dir_name(job.index) + ".log"));
      running.emplace(pid, Running{job, std::chrono::steady_clock::now()});
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid < 0 && errno != EINTR && errno != ECHILD)
      throw RuntimeFailure(fmt::format("waiting for trial processes: {}", std::strerror(errno)));
    if (pid > 0) {
      const auto it = running.find(pid);
      if (it == running.end()) continue;  // not one of ours
      const TrialResult r = collect(setup, it->second, status);
      running.erase(it);
      finished(r);
      continue;
    }
    if (idle) idle();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace mpsoil::trials
