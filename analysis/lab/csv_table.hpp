#pragma once
// A small, strict CSV reader for lab exports (docs/lab-data-format.md). Strict
// because a lab file that is half understood gives numbers that look right and
// are not: anything this reader cannot read exactly is an InputError, one line,
// "FILE:LINE: what" (LINE is the file's own line number, counting comment and
// blank lines, so the user can go straight to it) or "FILE: what".
//
// Format: the first line that is neither blank nor a '#' comment is the header
// (column names, comma separated, surrounding spaces trimmed, names unique);
// every later non-blank, non-comment line is a row with exactly the header's
// number of fields. No quoting, no decimal commas, no thousands separators:
// numbers are read with std::from_chars, so the reader's locale does not matter.
// CRLF line ends and a leading UTF-8 byte-order mark (spreadsheet exports) are
// accepted.
#include <span>
#include <string>
#include <vector>

namespace millsim::lab {

// The parsed cells, row after row in one array: a million-row gyro file as a vector per row
// cost a million allocations. rows[i][j] reads as before.
class Rows {
 public:
  explicit Rows(std::size_t width = 0) : width_(width) {}
  std::size_t size() const { return width_ ? cells_.size() / width_ : 0; }
  bool empty() const { return cells_.empty(); }
  std::span<const double> operator[](std::size_t i) const { return {cells_.data() + i * width_, width_}; }
  void reserve(std::size_t rows) { cells_.reserve(rows * width_); }
  // A row of width() cells.
  void append(const double* row) { cells_.insert(cells_.end(), row, row + width_); }

 private:
  std::size_t width_;
  std::vector<double> cells_;
};

struct CsvTable {
  // The columns asked for, in the order asked (the file may order them any way),
  // or every header column when none were asked for. rows[i][j] is columns[j].
  std::vector<std::string> columns;
  Rows rows;
  std::vector<int> line;  // line[i]: the file line of rows[i], for messages
};

// Reads `path`. Only the `required_columns` are parsed: other columns must be
// named in the header and counted in every row, but their cells are never read,
// so a logger's text column (a clock, a status flag) does not stop an import.
// Every parsed cell must be a finite number; NaN and inf are refused, since a
// dropped sample written as NaN would otherwise be averaged over downstream.
// A header with no rows is not an error here: the caller decides how many it needs.
// Columns whose names start with `optional_prefix` (when not empty) are parsed too,
// after the required ones in header order: a file's per-part columns (torque_shell)
// are known only from its header.
CsvTable read_csv(const std::string& path, const std::vector<std::string>& required_columns,
                  const std::string& optional_prefix = "");

// Throws the InputError above: "FILE:LINE: what", or "FILE: what" when line <= 0.
// Shared so that checks made after reading (time order, units) read the same.
[[noreturn]] void fail_at(const std::string& file, int line, const std::string& what);

}  // namespace millsim::lab
