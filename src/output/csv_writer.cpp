#include "output/csv_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "core/error.hpp"
#include "output/run_folder.hpp"

namespace mpsoil {

namespace {

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

bool has_any(std::string_view s, std::string_view chars) { return s.find_first_of(chars) != std::string_view::npos; }

void check_columns(const std::vector<CsvColumn>& columns) {
  if (columns.empty()) throw std::invalid_argument("CsvWriter: no columns");
  for (const auto& c : columns) {
    // These characters would break the unquoted header or its `name [unit]`
    // structure for whoever parses it back.
    if (c.name.empty() || has_any(c.name, ",\"[]\r\n") || c.name.front() == ' ' || c.name.back() == ' ') {
      throw std::invalid_argument(fmt::format("CsvWriter: invalid column name \"{}\"", c.name));
    }
    if (has_any(c.unit, ",\"]\r\n")) {
      throw std::invalid_argument(fmt::format("CsvWriter: invalid unit \"{}\" of column \"{}\"", c.unit, c.name));
    }
  }
}

}  // namespace

std::string CsvWriter::header_line(const std::vector<CsvColumn>& columns) {
  std::string h;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) h += ',';
    h += fmt::format("{} [{}]", columns[i].name, columns[i].unit.empty() ? std::string_view("-") : columns[i].unit);
  }
  return h;
}

CsvWriter::CsvWriter(std::filesystem::path path, std::vector<CsvColumn> columns, Mode mode)
    : path_(std::move(path)), columns_(std::move(columns)) {
  check_columns(columns_);
  if (mode == Mode::Truncate) {
    open_truncate();
  } else {
    open_append();
  }
}

CsvWriter CsvWriter::continue_after(std::filesystem::path path, std::vector<CsvColumn> columns,
                                   std::size_t keep_rows) {
  CsvWriter w(std::move(path), std::move(columns), Mode::Append);
  w.keep_first_rows(keep_rows);
  return w;
}

void CsvWriter::keep_first_rows(std::size_t rows) {
  // Count line ends after the header, reading forward in blocks.
  const std::size_t header_end = header_line(columns_).size() + 1;
  struct stat st {};
  if (::fstat(fd_, &st) != 0)
    throw RuntimeFailure(fmt::format("cannot continue CSV file '{}': fstat failed: {}", path_.string(), errno_text(errno)));
  const auto size = static_cast<std::size_t>(st.st_size);
  std::size_t pos = header_end, seen = 0;
  char chunk[65536];
  while (seen < rows && pos < size) {
    const std::size_t n = std::min(sizeof chunk, size - pos);
    if (::pread(fd_, chunk, n, static_cast<off_t>(pos)) != static_cast<ssize_t>(n))
      throw RuntimeFailure(fmt::format("cannot continue CSV file '{}': reading failed: {}", path_.string(), errno_text(errno)));
    std::size_t k = 0;
    for (; k < n && seen < rows; ++k)
      if (chunk[k] == '\n') ++seen;
    pos += k;
  }
  if (seen < rows)
    throw RuntimeFailure(fmt::format("cannot continue CSV file '{}': it holds {} rows, the checkpoint was taken "
                                     "after row {} (the file was replaced or damaged since)",
                                     path_.string(), seen, rows));
  if (pos != size && ::ftruncate(fd_, static_cast<off_t>(pos)) != 0)
    throw RuntimeFailure(fmt::format("cannot continue CSV file '{}': truncating failed: {}", path_.string(), errno_text(errno)));
}

CsvWriter::~CsvWriter() {
  if (fd_ >= 0) ::close(fd_);
}

CsvWriter::CsvWriter(CsvWriter&& other) noexcept
    : path_(std::move(other.path_)),
      columns_(std::move(other.columns_)),
      fd_(std::exchange(other.fd_, -1)),
      rows_(other.rows_) {}

CsvWriter& CsvWriter::operator=(CsvWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    columns_ = std::move(other.columns_);
    fd_ = std::exchange(other.fd_, -1);
    rows_ = other.rows_;
  }
  return *this;
}

void CsvWriter::open_truncate() {
  // O_APPEND in both modes: every row lands at the end even if something
  // else (a second writer by mistake) moved the file offset.
  record_output(path_);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int err = errno;
    throw RuntimeFailure(fmt::format("cannot create CSV file '{}': {}", path_.string(), errno_text(err)));
  }
  const std::string header = fmt::format("{}\n", header_line(columns_));
  write_all(header.data(), header.size());
}

void CsvWriter::open_append() {
  record_output(path_);
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int err = errno;
    throw RuntimeFailure(fmt::format("cannot open CSV file '{}' for appending: {}", path_.string(), errno_text(err)));
  }
  auto fail = [&](std::string_view what, int err) {
    ::close(fd_);
    fd_ = -1;
    return RuntimeFailure(fmt::format("cannot append to CSV file '{}': {}: {}", path_.string(), what, errno_text(err)));
  };
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw fail("fstat failed", errno);
  const auto size = static_cast<std::size_t>(st.st_size);

  const std::string expected = header_line(columns_);
  // Read only the header and the tail, never the whole (possibly large) file.
  std::string head(std::min(size, expected.size() + 1), '\0');
  if (!head.empty() && ::pread(fd_, head.data(), head.size(), 0) != static_cast<ssize_t>(head.size())) {
    throw fail("reading the header failed", errno);
  }
  const std::string expected_nl = fmt::format("{}\n", expected);
  if (size <= expected.size() && expected_nl.compare(0, size, head) == 0) {
    // Empty, or only part of our header (killed while creating it): start over.
    if (::ftruncate(fd_, 0) != 0) throw fail("truncating failed", errno);
    write_all(expected_nl.data(), expected_nl.size());
    return;
  }
  if (head != expected_nl) {
    const std::string found = head.substr(0, head.find('\n'));
    ::close(fd_);
    fd_ = -1;
    throw RuntimeFailure(fmt::format(
        "cannot append to CSV file '{}': its header does not match the columns of this run\n  found:    {}\n  expected: {}",
        path_.string(), found, expected));
  }

  // Drop a trailing partial row: scan back from the end to the last '\n'.
  // The header's newline (at expected.size()) bounds the search.
  std::size_t end = size;
  char chunk[4096];
  while (end > expected.size() + 1) {
    const std::size_t n = std::min(sizeof chunk, end - (expected.size() + 1));
    if (::pread(fd_, chunk, n, static_cast<off_t>(end - n)) != static_cast<ssize_t>(n)) {
      throw fail("reading the last row failed", errno);
    }
    const auto it = std::find(std::make_reverse_iterator(chunk + n), std::make_reverse_iterator(chunk), '\n');
    if (it != std::make_reverse_iterator(chunk)) {
      end = end - n + static_cast<std::size_t>(it.base() - chunk);
      break;
    }
    end -= n;
  }
  if (end != size && ::ftruncate(fd_, static_cast<off_t>(end)) != 0) throw fail("truncating a partial row failed", errno);
}

void CsvWriter::write_all(const char* data, std::size_t bytes) {
  if (fd_ < 0) throw RuntimeFailure(fmt::format("cannot write CSV file '{}': not open", path_.string()));
  while (bytes > 0) {
    const ssize_t n = ::write(fd_, data, bytes);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      throw RuntimeFailure(fmt::format("cannot write CSV file '{}': {}", path_.string(), errno_text(err)));
    }
    data += n;
    bytes -= static_cast<std::size_t>(n);
  }
}

void CsvWriter::row(std::span<const double> values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument(fmt::format("CsvWriter '{}': row has {} values, but the file has {} columns",
                                            path_.string(), values.size(), columns_.size()));
  }
  fmt::memory_buffer line;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) line.push_back(',');
    fmt::format_to(std::back_inserter(line), "{}", values[i]);
  }
  line.push_back('\n');
  write_all(line.data(), line.size());
  ++rows_;
}

void CsvWriter::sync() {
  if (fd_ >= 0 && ::fsync(fd_) != 0) {
    const int err = errno;
    throw RuntimeFailure(fmt::format("cannot sync CSV file '{}': {}", path_.string(), errno_text(err)));
  }
}

}  // namespace mpsoil
