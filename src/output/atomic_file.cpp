#include "output/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

#include <fmt/format.h>

#include "core/error.hpp"
#include "output/run_folder.hpp"

namespace mpsoil {

namespace {

// Large enough that the many small XML/header writes coalesce, small enough
// not to matter next to a frame's particle data.
constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

// Distinguishes temporaries of concurrent writers in one process (threads
// writing different files to the same folder); the pid separates processes.
std::atomic<unsigned> g_temp_counter{0};

std::filesystem::path folder_of(const std::filesystem::path& p) {
  const auto parent = p.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(std::filesystem::path target) : target_(std::move(target)) {
  const std::string name = target_.filename().string();
  if (name.empty() || name == "." || name == "..") {
    throw RuntimeFailure(fmt::format("cannot write '{}': not a file name", target_.string()));
  }
  record_output(target_);
  // A dot prefix keeps the temporary out of ParaView's file dialog and out of
  // globs like frames/*.vtu while it is being written.
  for (int attempt = 0; attempt < 100; ++attempt) {
    temp_ = folder_of(target_) /
            fmt::format(".{}.tmp.{}.{}", name, static_cast<long>(::getpid()), g_temp_counter.fetch_add(1));
    // O_EXCL: never adopt (and later clobber) a file someone else created.
    // Mode 0666 minus the umask, like any ordinary output file (mkstemp's
    // 0600 would make results unreadable to the group).
    fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ >= 0) break;
    if (errno != EEXIST) {
      const int err = errno;
      throw RuntimeFailure(fmt::format("cannot write '{}': cannot create temporary file '{}': {}", target_.string(),
                                       temp_.string(), errno_text(err)));
    }
  }
  if (fd_ < 0) {
    throw RuntimeFailure(
        fmt::format("cannot write '{}': no free temporary file name in '{}'", target_.string(), folder_of(target_).string()));
  }
  buffer_.resize(kBufferBytes);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!committed_) discard();
}

void AtomicFileWriter::discard() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  if (!temp_.empty()) {
    ::unlink(temp_.c_str());
    temp_.clear();
  }
}

void AtomicFileWriter::fail(std::string_view what, int err) {
  discard();
  committed_ = true;  // finished (unsuccessfully): nothing more may be written
  throw RuntimeFailure(fmt::format("cannot write '{}': {}: {}", target_.string(), what, errno_text(err)));
}

void AtomicFileWriter::write_fd(const void* data, std::size_t bytes) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    // Linux transfers at most ~2 GiB per call; loop on short writes.
    const ssize_t n = ::write(fd_, p, bytes);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed", errno);
    }
    p += n;
    bytes -= static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::flush_buffer() {
  if (used_ > 0) {
    write_fd(buffer_.data(), used_);
    used_ = 0;
  }
}

void AtomicFileWriter::write(const void* data, std::size_t bytes) {
  if (committed_ || fd_ < 0) {
    throw RuntimeFailure(fmt::format("cannot write '{}': writer already finished", target_.string()));
  }
  // An empty vector's data() may be null, and memcpy(_, nullptr, 0) is UB.
  if (bytes == 0) return;
  total_ += bytes;
  if (used_ + bytes <= buffer_.size()) {
    std::memcpy(buffer_.data() + used_, data, bytes);
    used_ += bytes;
    return;
  }
  flush_buffer();
  if (bytes >= buffer_.size()) {
    write_fd(data, bytes);  // big block: skip the extra copy
  } else {
    std::memcpy(buffer_.data(), data, bytes);
    used_ = bytes;
  }
}

void AtomicFileWriter::commit() {
  if (committed_ || fd_ < 0) {
    throw RuntimeFailure(fmt::format("cannot write '{}': writer already finished", target_.string()));
  }
  flush_buffer();
  // fsync before rename: otherwise a power cut after the rename can leave the
  // target name pointing at a file whose data never reached the disk.
  if (::fsync(fd_) != 0) fail("fsync failed", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("close failed", errno);  // NFS reports write errors here
  if (::rename(temp_.c_str(), target_.c_str()) != 0) fail("rename of the temporary file failed", errno);
  temp_.clear();
  committed_ = true;
  // Persist the directory entry. Best effort on purpose: the new content is
  // already complete and visible, and some file systems refuse fsync on a
  // directory; reporting a failure now would wrongly suggest the write failed.
  const int dir = ::open(folder_of(target_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void write_file_atomic(const std::filesystem::path& target, std::string_view contents) {
  AtomicFileWriter w(target);
  w.write(contents);
  w.commit();
}

std::string read_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw RuntimeFailure(fmt::format("cannot read '{}': {}", path.string(), errno_text(err)));
  }
  std::string data;
  char chunk[65536];
  while (true) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw RuntimeFailure(fmt::format("cannot read '{}': {}", path.string(), errno_text(err)));
    }
    data.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return data;
}

}  // namespace mpsoil
