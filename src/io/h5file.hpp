#pragma once

// Minimal HDF5 access for simulation output. HDF5 headers stay inside
// h5file.cpp so that only millsim_core needs them and HDF5 handle lifetimes
// are managed in one place.
//
// Paths are HDF5 paths such as "/bodies/mass"; "/" is the root group.
// Failures reported by HDF5 throw std::runtime_error naming the file and the
// object; misuse (size mismatches, use after close) throws std::invalid_argument
// or std::logic_error. HDF5's own error printing is switched off, since the
// exceptions carry its innermost message instead.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace millsim::io {

class H5Writer;

// How a series is laid out on disk. Rows are always appended as doubles.
struct SeriesLayout {
  // Upper bound on rows per chunk; lowered so one chunk stays within 4 MiB.
  std::size_t chunk_rows = 256;
  // Entries of the first row dimension per chunk (0: all). A [T,N,3] body
  // series chunked [rows, 1, 3] stores each body's samples side by side, so
  // shuffle + deflate sees slowly changing values instead of unrelated bodies.
  std::size_t chunk_lead = 0;
  // Stored as IEEE float32 (rounded to nearest on write) instead of float64.
  bool float32 = false;
};

// Extendable float64 (or float32, see SeriesLayout) dataset of shape [rows, row_dims...], filled row by row.
// Rows are buffered until a whole chunk is ready so each HDF5 write covers one
// chunk exactly: no partial-chunk rewrites, and no recompression.
class Series {
 public:
  Series(const Series&) = delete;
  Series& operator=(const Series&) = delete;
  ~Series();

  // `row` points to product(row_dims) doubles, row-major.
  void append(const double* row);
  // Rows appended so far, buffered ones included.
  std::size_t rows() const;

 private:
  friend class H5Writer;
  Series();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes a new file. Output is byte-reproducible: object timestamps are off and
// the file format version is pinned, so identical writes give identical bytes.
class H5Writer {
 public:
  // Creates or truncates `path`.
  explicit H5Writer(const std::string& path);
  H5Writer(H5Writer&&) noexcept;
  H5Writer& operator=(H5Writer&&) noexcept;  // closes the current file first, errors ignored
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;
  ~H5Writer();  // closes; errors are swallowed, call close() to see them

  // Float64 dataset of shape `dims` (empty dims: scalar). Missing parent groups
  // are created. data.size() must equal product(dims).
  void write(const std::string& path, const std::vector<double>& data,
             const std::vector<std::size_t>& dims);

  // 1-D dataset of fixed-length, NUL-padded UTF-8 strings as wide as the longest
  // value. Fixed length keeps the strings out of HDF5's global heap, so the
  // file stays a plain function of the data. Values must not contain '\0'.
  void write_strings(const std::string& path, const std::vector<std::string>& values);

  // Int32 dataset (mesh connectivity, which XDMF readers expect as integers);
  // values outside the int32 range throw std::invalid_argument.
  void write_ints(const std::string& path, const std::vector<std::int64_t>& data,
                  const std::vector<std::size_t>& dims);

  // Scalar attribute on a group or dataset, replacing any attribute of that
  // name. A missing object is created as a group (with its parents).
  void set_attr(const std::string& object_path, const std::string& name, const std::string& value);
  void set_attr(const std::string& object_path, const std::string& name, double value);
  void set_attr(const std::string& object_path, const std::string& name, std::int64_t value);

  // The reference stays valid for the writer's lifetime, moves included.
  // chunk_rows is an upper bound: it is lowered so one chunk (which is also
  // the in-memory buffer) stays within 4 MiB.
  Series& series(const std::string& path, const std::vector<std::size_t>& row_dims,
                 std::size_t chunk_rows = 256);
  Series& series(const std::string& path, const std::vector<std::size_t>& row_dims,
                 const SeriesLayout& layout);

  // Flushes every series and closes the file; later calls do nothing.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class H5Reader {
 public:
  explicit H5Reader(const std::string& path);
  H5Reader(H5Reader&&) noexcept;
  H5Reader& operator=(H5Reader&&) noexcept;
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;
  ~H5Reader();

  // True if `path` names an existing group or dataset.
  bool has(const std::string& path) const;
  // Dataset shape; empty for a scalar.
  std::vector<std::size_t> dims(const std::string& path) const;
  // Any integer or float dataset, converted to double, row-major.
  std::vector<double> read(const std::string& path) const;
  // Stored element type of a numeric dataset: float or integer, and bytes per value.
  struct NumberType {
    bool is_float = true;
    std::size_t bytes = 8;
  };
  NumberType number_type(const std::string& path) const;
  // Fixed- or variable-length string dataset, flattened row-major.
  std::vector<std::string> read_strings(const std::string& path) const;

  std::string attr_string(const std::string& object_path, const std::string& name) const;
  // True if the object exists and carries the attribute (older runs lack newer ones).
  bool has_attr(const std::string& object_path, const std::string& name) const;
  double attr_double(const std::string& object_path, const std::string& name) const;  // int or float
  std::int64_t attr_int(const std::string& object_path, const std::string& name) const;  // int only

  // Full paths of all datasets, sorted, for comparing files dataset by dataset.
  std::vector<std::string> datasets() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A run file gets the root attribute complete = 1 only when its run ended
// normally; readers call this so that a file from a crashed or killed writer
// (or a copy made mid-run) is never measured as if it were a whole run. Throws
// InputError "PATH: not a complete run (attribute complete is missing or 0)".
void require_complete_run(const H5Reader& f, const std::string& path);

}  // namespace millsim::io
