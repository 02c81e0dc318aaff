#include "io/h5file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <utility>

#include "core/error.hpp"

namespace millsim::io {
namespace {

// Chunk (and series buffer) ceiling: large enough for efficient I/O, far below
// HDF5's 4 GiB chunk limit, and small enough that many open series stay cheap.
constexpr std::size_t kMaxChunkBytes = std::size_t{4} << 20;
// Level 1 keeps most of the gain of higher levels on shuffled floats at a
// fraction of the time (docs/output-format.md, File sizes).
constexpr int kDeflateLevel = 1;

// Owns one HDF5 identifier.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);

  Id() = default;
  Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Id(Id&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}
  Id& operator=(Id&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
      closer_ = other.closer_;
    }
    return *this;
  }
  ~Id() { reset(); }

  hid_t get() const { return id_; }

  // Closing files and datasets flushes data, so that failure must be visible.
  herr_t close() {
    const herr_t rc = id_ >= 0 ? closer_(id_) : 0;
    id_ = H5I_INVALID_HID;
    return rc;
  }
  void reset() noexcept { (void)close(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// The library is built thread-safe, which makes the error stack (and its
// auto-print setting) per thread.
void silence_hdf5_errors() {
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    silenced = true;
  }
}

// The innermost entry says what went wrong ("object 'x' doesn't exist"); the
// outer ones only name the API calls on the way down.
std::string take_hdf5_error() {
  std::string detail;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* err, void* out) -> herr_t {
        if (err->desc != nullptr && *err->desc != '\0') *static_cast<std::string*>(out) = err->desc;
        return 0;
      },
      &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

// Error context: which file and which object an operation was about.
struct Where {
  Where(const std::string& file_, std::string object_) : file(file_), object(std::move(object_)) {
    silence_hdf5_errors();
  }

  [[noreturn]] void fail(const std::string& what) const {
    std::string msg = "HDF5 file '" + file + "'" + (object.empty() ? "" : ", " + object) + ": " + what;
    if (const std::string detail = take_hdf5_error(); !detail.empty()) msg += " (" + detail + ")";
    throw std::runtime_error(msg);
  }
  Id id(hid_t id, Id::Closer closer, const char* what) const {
    if (id < 0) fail(what);
    return Id(id, closer);
  }
  void check(herr_t rc, const char* what) const {
    if (rc < 0) fail(what);
  }

  const std::string& file;
  std::string object;
};

std::string in_quotes(const std::string& path) { return "'" + path + "'"; }
std::string attr_label(const std::string& object_path, const std::string& name) {
  return "attribute '" + name + "' of '" + object_path + "'";
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  for (const char c : path) {
    if (c != '/') {
      part += c;
    } else if (!part.empty()) {
      parts.push_back(std::move(part));
      part.clear();
    }
  }
  if (!part.empty()) parts.push_back(std::move(part));
  return parts;
}

std::string join_path(const std::vector<std::string>& parts, std::size_t n) {
  std::string path;
  for (std::size_t i = 0; i < n; ++i) path += "/" + parts[i];
  return path.empty() ? "/" : path;
}

std::size_t product(const std::vector<std::size_t>& dims) {
  std::size_t n = 1;
  for (const std::size_t d : dims) n *= d;
  return n;
}

Id make_space(const std::vector<hsize_t>& dims, const std::vector<hsize_t>* maxdims, const Where& at) {
  const hid_t space = dims.empty() ? H5Screate(H5S_SCALAR)
                                   : H5Screate_simple(static_cast<int>(dims.size()), dims.data(),
                                                      maxdims != nullptr ? maxdims->data() : nullptr);
  return at.id(space, H5Sclose, "cannot create dataspace");
}

// Timestamps in object headers are what would make two identical runs differ.
Id untimed_plist(hid_t cls, const Where& at) {
  Id plist = at.id(H5Pcreate(cls), H5Pclose, "cannot create property list");
  at.check(H5Pset_obj_track_times(plist.get(), 0), "cannot disable time tracking");
  return plist;
}

Id string_type(std::size_t width, const Where& at) {
  Id type = at.id(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create string type");
  at.check(H5Tset_size(type.get(), std::max<std::size_t>(width, 1)), "cannot size string type");
  at.check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "cannot set string padding");
  at.check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string encoding");
  return type;
}

void reject_nul(const std::string& value, const std::string& where) {
  if (value.find('\0') != std::string::npos)
    throw std::invalid_argument("H5Writer: string for " + where + " contains '\\0'");
}

bool is_numeric(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  return cls == H5T_INTEGER || cls == H5T_FLOAT;
}

// Shared by datasets and attributes: `read_into(memtype, buffer)` does the
// actual H5Dread/H5Aread.
template <class ReadInto>
std::vector<std::string> read_string_values(hid_t file_type, std::size_t count, const Where& at,
                                            ReadInto read_into) {
  if (H5Tget_class(file_type) != H5T_STRING) at.fail("not a string");
  std::vector<std::string> values;
  values.reserve(count);

  const htri_t variable = H5Tis_variable_str(file_type);
  if (variable < 0) at.fail("cannot inspect string type");
  if (variable > 0) {
    Id mem = at.id(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create string type");
    at.check(H5Tset_size(mem.get(), H5T_VARIABLE), "cannot size string type");
    // Matching the file's character set avoids a cset conversion error.
    at.check(H5Tset_cset(mem.get(), H5Tget_cset(file_type)), "cannot set string encoding");
    std::vector<char*> ptrs(count, nullptr);
    const herr_t rc = count > 0 ? read_into(mem.get(), ptrs.data()) : 0;
    for (char* p : ptrs) {
      if (rc >= 0) values.emplace_back(p != nullptr ? p : "");
      H5free_memory(p);
    }
    at.check(rc, "cannot read strings");
    return values;
  }

  const std::size_t width = H5Tget_size(file_type);
  if (width == 0) at.fail("cannot inspect string type");
  Id mem = at.id(H5Tcopy(file_type), H5Tclose, "cannot copy string type");
  std::vector<char> buffer(count * width);
  if (count > 0) at.check(read_into(mem.get(), buffer.data()), "cannot read strings");
  const bool space_padded = H5Tget_strpad(file_type) == H5T_STR_SPACEPAD;
  for (std::size_t i = 0; i < count; ++i) {
    const char* s = buffer.data() + i * width;
    std::size_t len = static_cast<std::size_t>(std::find(s, s + width, '\0') - s);
    if (space_padded)
      while (len > 0 && s[len - 1] == ' ') --len;
    values.emplace_back(s, len);
  }
  return values;
}

std::size_t point_count(hid_t space, const Where& at) {
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) at.fail("cannot read dataspace");
  return static_cast<std::size_t>(n);
}

}  // namespace

// ---------------------------------------------------------------------------
// Series

struct Series::Impl {
  void flush();
  void close();

  std::string file;
  std::string path;
  Id dataset;
  std::vector<hsize_t> row_dims;
  std::size_t row_size = 1;
  std::size_t chunk_rows = 1;
  std::vector<double> buffer;  // rows not yet in the file
  std::size_t rows_in_file = 0;
  bool closed = false;
};

void Series::Impl::flush() {
  if (buffer.empty()) return;
  const Where at(file, in_quotes(path));
  const hsize_t new_rows = buffer.size() / row_size;

  std::vector<hsize_t> extent{rows_in_file + new_rows};
  extent.insert(extent.end(), row_dims.begin(), row_dims.end());
  at.check(H5Dset_extent(dataset.get(), extent.data()), "cannot extend series");

  std::vector<hsize_t> start(extent.size(), 0);
  start[0] = rows_in_file;
  std::vector<hsize_t> count = extent;
  count[0] = new_rows;
  Id file_space = at.id(H5Dget_space(dataset.get()), H5Sclose, "cannot get dataspace");
  at.check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                               nullptr),
           "cannot select rows");
  Id mem_space = make_space(count, nullptr, at);
  at.check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, mem_space.get(), file_space.get(), H5P_DEFAULT,
                    buffer.data()),
           "cannot write rows");
  rows_in_file += new_rows;
  buffer.clear();
}

void Series::Impl::close() {
  if (closed) return;
  closed = true;
  try {
    flush();
  } catch (...) {
    dataset.reset();
    throw;
  }
  Where(file, in_quotes(path)).check(dataset.close(), "cannot close series");
}

Series::Series() = default;
Series::~Series() = default;

void Series::append(const double* row) {
  if (impl_->closed) throw std::logic_error("Series::append: '" + impl_->path + "' is closed");
  if (row == nullptr) throw std::invalid_argument("Series::append: null row for '" + impl_->path + "'");
  impl_->buffer.insert(impl_->buffer.end(), row, row + impl_->row_size);
  if (impl_->buffer.size() == impl_->chunk_rows * impl_->row_size) impl_->flush();
}

std::size_t Series::rows() const { return impl_->rows_in_file + impl_->buffer.size() / impl_->row_size; }

// ---------------------------------------------------------------------------
// H5Writer

struct H5Writer::Impl {
  // Opens (creating where missing) the object at the first n parts. All but
  // the last must be groups; the last too unless any_leaf.
  Id open_groups(const std::vector<std::string>& parts, std::size_t n, bool any_leaf = false) const;
  // Parent group of `path` plus the final name.
  std::pair<Id, std::string> parent_of(const std::string& path) const;
  void put_attr(const std::string& object_path, const std::string& name, hid_t file_type,
                hid_t mem_type, const void* value) const;

  std::string path;
  Id file;
  Id gcpl;
  Id lcpl;
  Id acpl;
  std::vector<std::unique_ptr<Series>> series;
  bool closed = false;
};

Id H5Writer::Impl::open_groups(const std::vector<std::string>& parts, std::size_t n,
                               bool any_leaf) const {
  const Where root(path, "'/'");
  Id current = root.id(H5Gopen2(file.get(), "/", H5P_DEFAULT), H5Gclose, "cannot open root group");
  for (std::size_t i = 0; i < n; ++i) {
    const Where at(path, in_quotes(join_path(parts, i + 1)));
    const char* name = parts[i].c_str();
    const htri_t exists = H5Lexists(current.get(), name, H5P_DEFAULT);
    if (exists < 0) at.fail("cannot look up object");
    if (exists == 0) {
      // Created one level at a time: HDF5's own intermediate-group creation
      // ignores our creation property list and would stamp times.
      current = at.id(H5Gcreate2(current.get(), name, lcpl.get(), gcpl.get(), H5P_DEFAULT), H5Oclose,
                      "cannot create group");
      continue;
    }
    current = at.id(H5Oopen(current.get(), name, H5P_DEFAULT), H5Oclose, "cannot open object");
    const bool leaf = i + 1 == n;
    if (!(leaf && any_leaf) && H5Iget_type(current.get()) != H5I_GROUP) at.fail("exists and is not a group");
  }
  return current;
}

std::pair<Id, std::string> H5Writer::Impl::parent_of(const std::string& object_path) const {
  std::vector<std::string> parts = split_path(object_path);
  if (parts.empty()) throw std::invalid_argument("H5Writer: '" + object_path + "' names no dataset");
  Id parent = open_groups(parts, parts.size() - 1);
  return {std::move(parent), parts.back()};
}

void H5Writer::Impl::put_attr(const std::string& object_path, const std::string& name,
                              hid_t file_type, hid_t mem_type, const void* value) const {
  const Where at(path, attr_label(object_path, name));
  const std::vector<std::string> parts = split_path(object_path);
  Id object = open_groups(parts, parts.size(), /*any_leaf=*/true);
  const htri_t exists = H5Aexists(object.get(), name.c_str());
  if (exists < 0) at.fail("cannot look up attribute");
  if (exists > 0) at.check(H5Adelete(object.get(), name.c_str()), "cannot replace attribute");
  Id space = make_space({}, nullptr, at);
  Id attr = at.id(H5Acreate2(object.get(), name.c_str(), file_type, space.get(), acpl.get(), H5P_DEFAULT),
                  H5Aclose, "cannot create attribute");
  at.check(H5Awrite(attr.get(), mem_type, value), "cannot write attribute");
  at.check(attr.close(), "cannot close attribute");
}

H5Writer::H5Writer(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const Where at(path, "");

  // Pinning both bounds fixes every on-disk structure version; 1.8 format
  // rather than 1.10 because the 1.10 superblock records "open for writing",
  // which leaves a crashed run's file unopenable until h5clear.
  Id fapl = at.id(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create property list");
  at.check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "cannot set format version");
  // The root group is created with the file, from the file creation list.
  Id fcpl = untimed_plist(H5P_FILE_CREATE, at);
  impl_->file = at.id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose,
                      "cannot create file");

  impl_->gcpl = untimed_plist(H5P_GROUP_CREATE, at);
  impl_->lcpl = at.id(H5Pcreate(H5P_LINK_CREATE), H5Pclose, "cannot create property list");
  at.check(H5Pset_char_encoding(impl_->lcpl.get(), H5T_CSET_UTF8), "cannot set name encoding");
  impl_->acpl = at.id(H5Pcreate(H5P_ATTRIBUTE_CREATE), H5Pclose, "cannot create property list");
  at.check(H5Pset_char_encoding(impl_->acpl.get(), H5T_CSET_UTF8), "cannot set name encoding");
}

H5Writer::H5Writer(H5Writer&&) noexcept = default;

H5Writer& H5Writer::operator=(H5Writer&& other) noexcept {
  if (this != &other) {
    try {
      close();
    } catch (...) {
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

H5Writer::~H5Writer() {
  try {
    close();
  } catch (...) {
  }
}

void H5Writer::write(const std::string& path, const std::vector<double>& data,
                     const std::vector<std::size_t>& dims) {
  if (!impl_ || impl_->closed) throw std::logic_error("H5Writer::write: file is closed");
  if (product(dims) != data.size())
    throw std::invalid_argument("H5Writer::write: '" + path + "' has " + std::to_string(data.size()) +
                                " values but dims hold " + std::to_string(product(dims)));
  const Where at(impl_->path, in_quotes(path));
  auto [parent, name] = impl_->parent_of(path);
  Id space = make_space(std::vector<hsize_t>(dims.begin(), dims.end()), nullptr, at);
  Id dcpl = untimed_plist(H5P_DATASET_CREATE, at);
  Id dataset = at.id(H5Dcreate2(parent.get(), name.c_str(), H5T_IEEE_F64LE, space.get(),
                                impl_->lcpl.get(), dcpl.get(), H5P_DEFAULT),
                     H5Dclose, "cannot create dataset");
  if (!data.empty())
    at.check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
             "cannot write dataset");
  at.check(dataset.close(), "cannot close dataset");
}

void H5Writer::write_strings(const std::string& path, const std::vector<std::string>& values) {
  if (!impl_ || impl_->closed) throw std::logic_error("H5Writer::write_strings: file is closed");
  std::size_t width = 1;
  for (const std::string& v : values) {
    reject_nul(v, "'" + path + "'");
    width = std::max(width, v.size());
  }
  const Where at(impl_->path, in_quotes(path));
  std::vector<char> buffer(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    std::memcpy(buffer.data() + i * width, values[i].data(), values[i].size());

  auto [parent, name] = impl_->parent_of(path);
  Id type = string_type(width, at);
  Id space = make_space({values.size()}, nullptr, at);
  Id dcpl = untimed_plist(H5P_DATASET_CREATE, at);
  Id dataset = at.id(H5Dcreate2(parent.get(), name.c_str(), type.get(), space.get(), impl_->lcpl.get(),
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, "cannot create dataset");
  if (!values.empty())
    at.check(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()),
             "cannot write dataset");
  at.check(dataset.close(), "cannot close dataset");
}

void H5Writer::write_ints(const std::string& path, const std::vector<std::int64_t>& data,
                          const std::vector<std::size_t>& dims) {
  if (!impl_ || impl_->closed) throw std::logic_error("H5Writer::write_ints: file is closed");
  if (product(dims) != data.size())
    throw std::invalid_argument("H5Writer::write_ints: '" + path + "' has " + std::to_string(data.size()) +
                                " values but dims hold " + std::to_string(product(dims)));
  std::vector<std::int32_t> values(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i] < INT32_MIN || data[i] > INT32_MAX)
      throw std::invalid_argument("H5Writer::write_ints: '" + path + "' value out of int32 range");
    values[i] = static_cast<std::int32_t>(data[i]);
  }
  const Where at(impl_->path, in_quotes(path));
  auto [parent, name] = impl_->parent_of(path);
  Id space = make_space(std::vector<hsize_t>(dims.begin(), dims.end()), nullptr, at);
  Id dcpl = untimed_plist(H5P_DATASET_CREATE, at);
  Id dataset = at.id(H5Dcreate2(parent.get(), name.c_str(), H5T_STD_I32LE, space.get(), impl_->lcpl.get(),
                                dcpl.get(), H5P_DEFAULT),
                     H5Dclose, "cannot create dataset");
  if (!values.empty())
    at.check(H5Dwrite(dataset.get(), H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
             "cannot write dataset");
  at.check(dataset.close(), "cannot close dataset");
}

void H5Writer::set_attr(const std::string& object_path, const std::string& name,
                        const std::string& value) {
  if (!impl_ || impl_->closed) throw std::logic_error("H5Writer::set_attr: file is closed");
  reject_nul(value, attr_label(object_path, name));
  const Where at(impl_->path, attr_label(object_path, name));
  Id type = string_type(value.size(), at);
  std::vector<char> buffer(std::max<std::size_t>(value.size(), 1), '\0');
  std::memcpy(buffer.data(), value.data(), value.size());
  impl_->put_attr(object_path, name, type.get(), type.get(), buffer.data());
}

void H5Writer::set_attr(const std::string& object_path, const std::string& name, double value) {
  if (!impl_ || impl_->closed) throw std::logic_error("H5Writer::set_attr: file is closed");
  impl_->put_attr(object_path, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void H5Writer::set_attr(const std::string& object_path, const std::string& name, std::int64_t value) {
  if (!impl_ || impl_->closed) throw std::logic_error("H5Writer::set_attr: file is closed");
  impl_->put_attr(object_path, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

Series& H5Writer::series(const std::string& path, const std::vector<std::size_t>& row_dims,
                         std::size_t chunk_rows) {
  SeriesLayout layout;
  layout.chunk_rows = chunk_rows;
  return series(path, row_dims, layout);
}

Series& H5Writer::series(const std::string& path, const std::vector<std::size_t>& row_dims,
                         const SeriesLayout& layout) {
  if (!impl_ || impl_->closed) throw std::logic_error("H5Writer::series: file is closed");
  if (layout.chunk_rows == 0) throw std::invalid_argument("H5Writer::series: chunk_rows must be positive");
  const std::size_t row_size = product(row_dims);
  if (row_size == 0) throw std::invalid_argument("H5Writer::series: '" + path + "' has an empty row");
  std::vector<hsize_t> row_chunk(row_dims.begin(), row_dims.end());
  if (layout.chunk_lead > 0 && !row_chunk.empty())
    row_chunk[0] = std::min<hsize_t>(row_chunk[0], layout.chunk_lead);
  // The buffer holds whole rows in doubles, so it, not the chunk, sets the bound.
  const std::size_t chunk_rows =
      std::clamp<std::size_t>(kMaxChunkBytes / (row_size * sizeof(double)), 1, layout.chunk_rows);

  const Where at(impl_->path, in_quotes(path));
  auto [parent, name] = impl_->parent_of(path);

  std::vector<hsize_t> dims{0};
  std::vector<hsize_t> max_dims{H5S_UNLIMITED};
  std::vector<hsize_t> chunk{chunk_rows};
  for (const std::size_t d : row_dims) {
    dims.push_back(d);
    max_dims.push_back(d);
  }
  chunk.insert(chunk.end(), row_chunk.begin(), row_chunk.end());
  Id space = make_space(dims, &max_dims, at);
  Id dcpl = untimed_plist(H5P_DATASET_CREATE, at);
  at.check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "cannot set chunking");
  // An explicit fill value pins the bytes of the unwritten tail of the last chunk.
  const double zero = 0.0;
  at.check(H5Pset_fill_value(dcpl.get(), H5T_NATIVE_DOUBLE, &zero), "cannot set fill value");
  // zlib is deterministic for a given build; shuffle makes floats compress.
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    at.check(H5Pset_shuffle(dcpl.get()), "cannot set shuffle filter");
    at.check(H5Pset_deflate(dcpl.get(), kDeflateLevel), "cannot set deflate filter");
  }

  auto state = std::make_unique<Series::Impl>();
  state->dataset = at.id(H5Dcreate2(parent.get(), name.c_str(), layout.float32 ? H5T_IEEE_F32LE : H5T_IEEE_F64LE,
                                    space.get(), impl_->lcpl.get(), dcpl.get(), H5P_DEFAULT),
                         H5Dclose, "cannot create series");
  state->file = impl_->path;
  state->path = path;
  state->row_dims.assign(row_dims.begin(), row_dims.end());
  state->row_size = row_size;
  state->chunk_rows = chunk_rows;
  state->buffer.reserve(chunk_rows * row_size);

  std::unique_ptr<Series> handle(new Series());
  handle->impl_ = std::move(state);
  impl_->series.push_back(std::move(handle));
  return *impl_->series.back();
}

void H5Writer::close() {
  if (!impl_ || impl_->closed) return;
  impl_->closed = true;  // a failed close is not retried by the destructor
  std::exception_ptr first_error;
  for (const auto& s : impl_->series) {
    try {
      s->impl_->close();
    } catch (...) {
      if (!first_error) first_error = std::current_exception();
    }
  }
  const herr_t rc = impl_->file.close();
  if (first_error) std::rethrow_exception(first_error);
  if (rc < 0) Where(impl_->path, "").fail("cannot close file");
}

// ---------------------------------------------------------------------------
// H5Reader

struct H5Reader::Impl {
  Id open_dataset(const std::string& dataset_path, const Where& at) const {
    return at.id(H5Dopen2(file.get(), dataset_path.c_str(), H5P_DEFAULT), H5Dclose, "cannot open dataset");
  }
  Id open_attr(const std::string& object_path, const std::string& name, const Where& at) const {
    return at.id(H5Aopen_by_name(file.get(), object_path.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose, "cannot open attribute");
  }
  // Scalar numeric attribute read as mem_type.
  void read_scalar_attr(const std::string& object_path, const std::string& name, hid_t mem_type,
                        bool allow_float, void* out) const;

  std::string path;
  Id file;
};

void H5Reader::Impl::read_scalar_attr(const std::string& object_path, const std::string& name,
                                      hid_t mem_type, bool allow_float, void* out) const {
  const Where at(path, attr_label(object_path, name));
  Id attr = open_attr(object_path, name, at);
  Id type = at.id(H5Aget_type(attr.get()), H5Tclose, "cannot get type");
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && !(allow_float && cls == H5T_FLOAT))
    at.fail(allow_float ? "not a numeric attribute" : "not an integer attribute");
  Id space = at.id(H5Aget_space(attr.get()), H5Sclose, "cannot get dataspace");
  if (point_count(space.get(), at) != 1) at.fail("not a single value");
  at.check(H5Aread(attr.get(), mem_type, out), "cannot read attribute");
}

H5Reader::H5Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  const Where at(path, "");
  impl_->file = at.id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "cannot open file");
}

H5Reader::H5Reader(H5Reader&&) noexcept = default;
H5Reader& H5Reader::operator=(H5Reader&&) noexcept = default;
H5Reader::~H5Reader() = default;

bool H5Reader::has(const std::string& path) const {
  const Where at(impl_->path, in_quotes(path));
  const std::vector<std::string> parts = split_path(path);
  // H5Lexists fails rather than answers when an intermediate group is missing.
  for (std::size_t i = 1; i <= parts.size(); ++i) {
    const htri_t exists = H5Lexists(impl_->file.get(), join_path(parts, i).c_str(), H5P_DEFAULT);
    if (exists <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
  }
  // A link can exist yet dangle.
  const htri_t resolves = H5Oexists_by_name(impl_->file.get(), join_path(parts, parts.size()).c_str(),
                                            H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return resolves > 0;
}

std::vector<std::size_t> H5Reader::dims(const std::string& path) const {
  const Where at(impl_->path, in_quotes(path));
  Id dataset = impl_->open_dataset(path, at);
  Id space = at.id(H5Dget_space(dataset.get()), H5Sclose, "cannot get dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) at.fail("cannot read dataspace");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
    at.fail("cannot read dataspace");
  return {dims.begin(), dims.end()};
}

std::vector<double> H5Reader::read(const std::string& path) const {
  const Where at(impl_->path, in_quotes(path));
  Id dataset = impl_->open_dataset(path, at);
  Id type = at.id(H5Dget_type(dataset.get()), H5Tclose, "cannot get type");
  if (!is_numeric(type.get())) at.fail("not a numeric dataset");
  Id space = at.id(H5Dget_space(dataset.get()), H5Sclose, "cannot get dataspace");
  std::vector<double> values(point_count(space.get(), at));
  if (!values.empty())
    at.check(H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
             "cannot read dataset");
  return values;
}

H5Reader::NumberType H5Reader::number_type(const std::string& path) const {
  const Where at(impl_->path, in_quotes(path));
  Id dataset = impl_->open_dataset(path, at);
  Id type = at.id(H5Dget_type(dataset.get()), H5Tclose, "cannot get type");
  if (!is_numeric(type.get())) at.fail("not a numeric dataset");
  NumberType t;
  t.is_float = H5Tget_class(type.get()) == H5T_FLOAT;
  t.bytes = H5Tget_size(type.get());
  return t;
}

std::vector<std::string> H5Reader::read_strings(const std::string& path) const {
  const Where at(impl_->path, in_quotes(path));
  Id dataset = impl_->open_dataset(path, at);
  Id type = at.id(H5Dget_type(dataset.get()), H5Tclose, "cannot get type");
  Id space = at.id(H5Dget_space(dataset.get()), H5Sclose, "cannot get dataspace");
  return read_string_values(type.get(), point_count(space.get(), at), at, [&](hid_t mem, void* buf) {
    return H5Dread(dataset.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  });
}

std::string H5Reader::attr_string(const std::string& object_path, const std::string& name) const {
  const Where at(impl_->path, attr_label(object_path, name));
  Id attr = impl_->open_attr(object_path, name, at);
  Id type = at.id(H5Aget_type(attr.get()), H5Tclose, "cannot get type");
  Id space = at.id(H5Aget_space(attr.get()), H5Sclose, "cannot get dataspace");
  if (point_count(space.get(), at) != 1) at.fail("not a single value");
  return read_string_values(type.get(), 1, at, [&](hid_t mem, void* buf) {
    return H5Aread(attr.get(), mem, buf);
  }).front();
}

bool H5Reader::has_attr(const std::string& object_path, const std::string& name) const {
  if (!has(object_path) && object_path != "/") return false;
  return H5Aexists_by_name(impl_->file.get(), object_path.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

double H5Reader::attr_double(const std::string& object_path, const std::string& name) const {
  double value = 0.0;
  impl_->read_scalar_attr(object_path, name, H5T_NATIVE_DOUBLE, /*allow_float=*/true, &value);
  return value;
}

std::int64_t H5Reader::attr_int(const std::string& object_path, const std::string& name) const {
  // Floats are refused rather than silently truncated.
  std::int64_t value = 0;
  impl_->read_scalar_attr(object_path, name, H5T_NATIVE_INT64, /*allow_float=*/false, &value);
  return value;
}

std::vector<std::string> H5Reader::datasets() const {
  const Where at(impl_->path, "");
  std::vector<std::string> found;
  // Visiting links rather than objects (H5Ovisit) sidesteps the H5O_info_t
  // signature changes between 1.10 and 1.12; H5Lvisit visits each object once.
  const herr_t rc = H5Lvisit(
      impl_->file.get(), H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t group, const char* name, const H5L_info_t* info, void* out) -> herr_t {
        if (info->type != H5L_TYPE_HARD) return 0;
        const hid_t object = H5Oopen(group, name, H5P_DEFAULT);
        if (object < 0) return -1;
        const bool is_dataset = H5Iget_type(object) == H5I_DATASET;
        H5Oclose(object);
        if (is_dataset) static_cast<std::vector<std::string>*>(out)->push_back(std::string("/") + name);
        return 0;
      },
      &found);
  if (rc < 0) at.fail("cannot list datasets");
  std::sort(found.begin(), found.end());
  return found;
}

void require_complete_run(const H5Reader& f, const std::string& path) {
  double complete = 0;
  try {
    complete = f.attr_double("/", "complete");
  } catch (const std::exception&) {
    complete = 0;  // missing: the writer never reached finish()
  }
  if (complete != 1) throw InputError(path + ": not a complete run (attribute complete is missing or 0)");
}

}  // namespace millsim::io
