#include "core/input_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>

#include "core/error.hpp"
#include "core/printable.hpp"

namespace mpsoil {

namespace {

constexpr std::uintmax_t kMiB = std::uintmax_t{1} << 20;
constexpr std::uintmax_t kGiB = std::uintmax_t{1} << 30;

// A scenario is a few pages of TOML; a curve a few thousand rows; a mesh of
// ten million triangles is 500 MB as binary STL.
constexpr std::array<InputKindInfo, 3> kKinds{{
    {InputKind::Scenario, "scenario", "scenario file", 16 * kMiB},
    {InputKind::Mesh, "mesh", "mesh file", 2 * kGiB},
    {InputKind::Curve, "curve", "measured curve", 64 * kMiB},
}};

std::array<std::uintmax_t, kKinds.size()> g_limits{kKinds[0].default_limit_bytes, kKinds[1].default_limit_bytes,
                                                    kKinds[2].default_limit_bytes};

std::size_t index_of(InputKind kind) { return static_cast<std::size_t>(kind); }

const char* file_type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a named pipe (FIFO)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= kGiB && bytes % kGiB == 0) return fmt::format("{} GiB", bytes / kGiB);
  if (bytes >= kMiB && bytes % kMiB == 0) return fmt::format("{} MiB", bytes / kMiB);
  if (bytes >= 1024 && bytes % 1024 == 0) return fmt::format("{} KiB", bytes / 1024);
  return fmt::format("{} bytes", bytes);
}

// Refuses what is not a regular file, or is over the limit; `st` from stat or fstat.
void check_status(const struct stat& st, const std::string& name, std::string_view what, InputKind kind) {
  if (!S_ISREG(st.st_mode))
    throw InputError(SourceLocation{name},
                     fmt::format("the {} is {}, not a regular file; mpsoil reads inputs only from regular files",
                                 what, file_type_name(st.st_mode)));
  const std::uintmax_t limit = input_limit(kind);
  if (static_cast<std::uintmax_t>(st.st_size) > limit)
    throw InputError(SourceLocation{name},
                     fmt::format("the {} has {} bytes, more than the limit of {} for {} inputs; "
                                 "raise it with --input-limit {}=SIZE if the file is really meant",
                                 what, static_cast<std::uintmax_t>(st.st_size), size_text(limit),
                                 input_kind_info(kind).name, input_kind_info(kind).name));
}

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::span<const InputKindInfo> input_kinds() { return kKinds; }

const InputKindInfo& input_kind_info(InputKind kind) { return kKinds[index_of(kind)]; }

std::uintmax_t input_limit(InputKind kind) { return g_limits[index_of(kind)]; }

void set_input_limit(InputKind kind, std::uintmax_t bytes) { g_limits[index_of(kind)] = bytes; }

void set_input_limit_from_text(std::string_view assignment) {
  std::string names;
  for (const InputKindInfo& k : kKinds) names += fmt::format("{}{}", names.empty() ? "" : ", ", k.name);
  const auto bad = [&](const std::string& why) {
    return InputError(fmt::format("--input-limit {}: {}; expected KIND=SIZE with KIND one of {} and SIZE a "
                                  "whole number of bytes with an optional KiB, MiB or GiB (e.g. mesh=4GiB)",
                                  printable(assignment), why, names));
  };
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) throw bad("no '='");
  const std::string_view name = assignment.substr(0, eq);
  std::string_view size = assignment.substr(eq + 1);
  const InputKindInfo* kind = nullptr;
  for (const InputKindInfo& k : kKinds)
    if (k.name == name) kind = &k;
  if (!kind) throw bad(fmt::format("unknown kind '{}'", printable(name)));
  std::uintmax_t value = 0;
  const auto [end, ec] = std::from_chars(size.data(), size.data() + size.size(), value);
  if (ec != std::errc() || end == size.data()) throw bad("the size is not a whole number");
  const std::string_view unit(end, static_cast<std::size_t>(size.data() + size.size() - end));
  std::uintmax_t factor = 1;
  if (unit == "KiB")
    factor = 1024;
  else if (unit == "MiB")
    factor = kMiB;
  else if (unit == "GiB")
    factor = kGiB;
  else if (!unit.empty() && unit != "B")
    throw bad(fmt::format("unknown size unit '{}'", printable(unit)));
  if (value == 0 || value > UINTMAX_MAX / factor) throw bad("the size must be positive and finite");
  set_input_limit(kind->kind, value * factor);
}

std::string read_input_file(const std::filesystem::path& path, InputKind kind, std::string_view what_override) {
  const std::string name = path.string();
  const std::string_view what = what_override.empty() ? input_kind_info(kind).what : what_override;
  // stat before open: a FIFO is never opened (opening one for reading would
  // wait for a writer), a device never touched.
  struct stat st {};
  if (::stat(name.c_str(), &st) != 0) {
    const int err = errno;
    throw InputError(SourceLocation{name},
                     err == ENOENT ? fmt::format("cannot open the {}: it does not exist", what)
                                   : fmt::format("cannot open the {} ({})", what, std::strerror(err)));
  }
  check_status(st, name, what, kind);
  const FileDescriptor fd(::open(name.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK));
  if (fd.get() < 0)
    throw InputError(SourceLocation{name}, fmt::format("cannot open the {} ({})", what, std::strerror(errno)));
  // What was opened may not be what was looked at (the path changed in between).
  if (::fstat(fd.get(), &st) != 0)
    throw InputError(SourceLocation{name}, fmt::format("cannot read the {} ({})", what, std::strerror(errno)));
  check_status(st, name, what, kind);
  const std::uintmax_t limit = input_limit(kind);
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t used = 0;
  for (;;) {
    if (used == bytes.size()) {
      // Past the size fstat gave: the file grows while it is read. Read on,
      // but never past the limit.
      if (bytes.size() > limit)
        throw InputError(SourceLocation{name},
                         fmt::format("the {} grew past the limit of {} while it was read", what, size_text(limit)));
      bytes.resize(std::max<std::size_t>(bytes.size() * 2, 4096));
    }
    const ssize_t got = ::read(fd.get(), bytes.data() + used, bytes.size() - used);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(SourceLocation{name}, fmt::format("cannot read the {} ({})", what, std::strerror(errno)));
    }
    if (got == 0) break;
    used += static_cast<std::size_t>(got);
  }
  bytes.resize(used);
  if (used > limit)
    throw InputError(SourceLocation{name},
                     fmt::format("the {} grew past the limit of {} while it was read", what, size_text(limit)));
  return bytes;
}

}  // namespace mpsoil
