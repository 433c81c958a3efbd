#pragma once
// Time-series CSV files (energy, forces, probe values, ...), one row per
// sampled step.
//
// Format:
//  * line 1 is the header: one `name [unit]` per column, comma separated,
//    e.g. `time [s],step [-],dt [s],kinetic_energy [J]`. A dimensionless
//    column has unit `-` (an empty unit is written as `-`).
//  * every further line is one row of numbers, comma separated, '\n'
//    terminated, no quoting. Each value is printed as the shortest text that
//    reads back to the same double (so 1000 -> `1000`, 0.1 -> `0.1`,
//    1e-300 -> `1e-300`); non-finite values are `nan`, `inf`, `-inf`, which
//    numpy, pandas and gnuplot all read.
//
// Each row goes to the operating system with a single write(2) as soon as
// row() is called (no user-space buffer), so a run that is killed keeps
// every row it produced. Rows are not fsynced one by one (that would cost a
// disk round trip per step); call sync() at checkpoints to make them durable
// against a power cut as well.
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace mpsoil {

struct CsvColumn {
  std::string name;  // no ',', '"', '[', ']' or line breaks
  std::string unit;  // no ',', '"', ']' or line breaks; "" means "-"
};

class CsvWriter {
 public:
  enum class Mode {
    Truncate,  // start a new file, replacing any old one
    // Continue an existing file (restart): its header must equal ours
    // (RuntimeFailure otherwise), and a last row cut short by a crash is
    // removed so the next row starts on a line of its own. A missing or empty
    // file is started as with Truncate.
    Append,
  };

  // Throws std::invalid_argument for no columns or a bad name/unit,
  // RuntimeFailure if the file cannot be opened, read or written.
  CsvWriter(std::filesystem::path path, std::vector<CsvColumn> columns, Mode mode = Mode::Truncate);
  // Continues an existing file after its first `keep_rows` rows, removing
  // any later ones: a restart from a checkpoint taken when the file held
  // that many rows. RuntimeFailure if the file holds fewer (it was damaged
  // or replaced since) or its header differs.
  static CsvWriter continue_after(std::filesystem::path path, std::vector<CsvColumn> columns,
                                  std::size_t keep_rows);
  ~CsvWriter();

  CsvWriter(CsvWriter&& other) noexcept;
  CsvWriter& operator=(CsvWriter&& other) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Appends one row; values.size() must equal column_count()
  // (std::invalid_argument otherwise, and nothing is written).
  void row(std::span<const double> values);
  void row(std::initializer_list<double> values) { row(std::span<const double>(values.begin(), values.size())); }

  // Forces the rows written so far to the disk (fsync).
  void sync();

  std::size_t column_count() const { return columns_.size(); }
  const std::vector<CsvColumn>& columns() const { return columns_; }
  const std::filesystem::path& path() const { return path_; }
  // Rows written by this object (not counting rows already in an appended file).
  std::size_t rows_written() const { return rows_; }

  // The header line for `columns`, without the trailing '\n'.
  static std::string header_line(const std::vector<CsvColumn>& columns);

 private:
  void open_truncate();
  void open_append();
  void keep_first_rows(std::size_t rows);
  void write_all(const char* data, std::size_t bytes);

  std::filesystem::path path_;
  std::vector<CsvColumn> columns_;
  int fd_ = -1;
  std::size_t rows_ = 0;
};

}  // namespace mpsoil
