#include "lab/trials/journal.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/error.hpp"
#include "core/json_diff.hpp"
#include "output/run_folder.hpp"

namespace mpsoil::trials {

namespace fs = std::filesystem;

namespace {

void append_line(const fs::path& path, const std::string& line) {
  record_output(path);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0)
    throw RuntimeFailure(
        fmt::format("{}: cannot open the journal ({})", path.string(), std::strerror(errno)));
  const std::string text = line + "\n";
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw RuntimeFailure(
          fmt::format("{}: cannot write the journal ({})", path.string(), std::strerror(err)));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    throw RuntimeFailure(fmt::format("{}: cannot flush the journal ({})", path.string(), std::strerror(err)));
  }
  ::close(fd);
}

// What differs between two headers, for the refusal message.
std::string header_differences(const nlohmann::json& was, const nlohmann::json& now) {
  std::string out;
  for (const std::string& d : json_differences(was, now)) out += "\n  " + d;
  return out;
}

}  // namespace

Journal::Journal(fs::path path, nlohmann::json header, bool resume, bool force) : path_(std::move(path)) {
  const bool exists = fs::exists(path_);
  if (resume) {
    if (!exists)
      throw InputError(fmt::format(
          "--resume: there is no journal at {} (nothing to resume; drop --resume to start)", path_.string()));
    std::ifstream in(path_);
    std::string line;
    int lineno = 0;
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(line);
    for (const std::string& l : lines) {
      ++lineno;
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(l);
      } catch (const nlohmann::json::exception&) {
        if (lineno == static_cast<int>(lines.size()) && lineno > 1) {
          fmt::print(stderr,
                     "warning: {}:{}: the last journal line is incomplete (cut by a kill?); that trial "
                     "runs again\n",
                     path_.string(), lineno);
          break;
        }
        throw InputError(SourceLocation{path_.string(), lineno, 1}, "the journal line is not valid JSON");
      }
      if (lineno == 1) {
        if (!j.contains("study") || j.at("study") != header.at("study"))
          throw InputError(SourceLocation{path_.string(), 1, 1},
                           fmt::format("this is not a journal of a {} study", header.at("study").dump()));
        if (j != header)
          throw InputError(
              SourceLocation{path_.string(), 1, 1},
              fmt::format("--resume refused: the study's input changed since the journal was "
                          "begun:{}\nresume with the same input, or start anew with another --out "
                          "(or --force)",
                          header_differences(j, header)));
        continue;
      }
      try {
        TrialResult r = trial_from_json(j);
        by_key_[r.request.key()] = trials_.size();
        trials_.push_back(std::move(r));
      } catch (const std::exception& e) {
        throw InputError(SourceLocation{path_.string(), lineno, 1},
                         fmt::format("not a trial record: {}", e.what()));
      }
    }
    // Rewrite the journal without a cut-off last line, so appends start clean.
    std::string clean = header.dump() + "\n";
    for (const TrialResult& r : trials_) clean += to_json(r).dump() + "\n";
    const fs::path tmp = path_.string() + ".tmp";
    fs::remove(tmp);
    append_line(tmp, clean.substr(0, clean.size() - 1));
    fs::rename(tmp, path_);
    return;
  }
  if (exists && !force)
    throw InputError(
        fmt::format("{} already holds a journal: pass --resume to continue that study, --force to "
                    "start it anew, or choose another --out",
                    path_.string()));
  fs::create_directories(path_.parent_path());
  const fs::path tmp = path_.string() + ".tmp";
  fs::remove(tmp);
  append_line(tmp, header.dump());
  fs::rename(tmp, path_);
}

const TrialResult* Journal::find(const std::string& key) const {
  const auto it = by_key_.find(key);
  return it == by_key_.end() ? nullptr : &trials_[it->second];
}

void Journal::append(const TrialResult& r) {
  append_line(path_, to_json(r).dump());
  by_key_[r.request.key()] = trials_.size();
  trials_.push_back(r);
}

}  // namespace mpsoil::trials
