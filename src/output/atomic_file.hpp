#pragma once
// Atomic file replacement: the content goes to a temporary file in the
// target's own folder, is flushed to the disk (fsync), and only then renamed
// over the target. rename(2) within one file system is atomic, so any reader
// (ParaView polling a PVD, a restart reading a checkpoint, a crashed run's
// post-mortem) sees either the complete old file or the complete new one,
// never a half-written one. The temporary must live in the same folder:
// a rename across file systems is a copy and is not atomic.
//
// Every failure throws RuntimeFailure naming the path and the system's error
// text; the target is then untouched and the temporary is removed.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace mpsoil {

// Streams content to `target` through a temporary file. Nothing is visible
// under the target's name until commit() returns; destroying the writer
// without commit() (e.g. while an exception unwinds) discards the temporary.
// Writes are buffered, so many small writes cost few system calls; large
// blocks bypass the buffer and go straight to the kernel.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::filesystem::path target);
  ~AtomicFileWriter();

  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(const void* data, std::size_t bytes);
  void write(std::string_view text) { write(text.data(), text.size()); }

  // Flushes, fsyncs, closes and renames the temporary over the target, then
  // fsyncs the folder so the rename itself survives a power cut. After
  // commit() the writer is finished: further write() or commit() throw.
  void commit();

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return temp_; }
  // Bytes handed to write() so far.
  std::size_t bytes_written() const { return total_; }

 private:
  void flush_buffer();
  void write_fd(const void* data, std::size_t bytes);
  [[noreturn]] void fail(std::string_view what, int err);
  void discard() noexcept;

  std::filesystem::path target_;
  std::filesystem::path temp_;
  int fd_ = -1;
  bool committed_ = false;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
  std::size_t total_ = 0;
};

// Replaces `target` atomically with `contents`.
void write_file_atomic(const std::filesystem::path& target, std::string_view contents);

// The read side, for files the output module reads back (PVD on restart,
// CSV header check): the whole file as bytes. Throws RuntimeFailure naming
// the path and the system's error text.
std::string read_file(const std::filesystem::path& path);

}  // namespace mpsoil
