#include "peridot/output/hdf5.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>

#include "peridot/output/file.hpp"
#include "peridot/output/record.hpp"

namespace peridot::output {

namespace {

// HDF5 prints its error stack by default; Peridot reports errors itself.
void quiet_hdf5() {
  static const bool done = [] {
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

// An HDF5 identifier, closed by its kind's function.
class Id {
 public:
  using Close = herr_t (*)(hid_t);
  Id(hid_t h, Close close) : h_(h), close_(close) {}
  ~Id() {
    if (h_ >= 0) close_(h_);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return h_; }
  bool ok() const { return h_ >= 0; }

 private:
  hid_t h_;
  Close close_;
};

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error(fmt::format("checkpoint '{}': {}", file, what));
}

// A fixed-length text type of n bytes plus the terminator.
hid_t text_type(std::size_t n) {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, n + 1);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

template <class T>
void write_dataset(hid_t file, const std::string& path, const std::vector<T>& v, hid_t file_type,
                   hid_t mem_type) {
  const hsize_t n = v.size(), max = H5S_UNLIMITED;
  const hsize_t chunk = std::clamp<hsize_t>(n, 1, hsize_t{1} << 16);
  Id space(H5Screate_simple(1, &n, &max), H5Sclose);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_chunk(dcpl, 1, &chunk);
  H5Pset_fletcher32(dcpl);
  H5Pset_create_intermediate_group(lcpl, 1);
  Id d(H5Dcreate2(file, path.c_str(), file_type, space, lcpl, dcpl, H5P_DEFAULT), H5Dclose);
  if (!d.ok()) throw std::runtime_error(fmt::format("HDF5 could not create dataset '{}'", path));
  if (n && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error(fmt::format("HDF5 could not write dataset '{}'", path));
}

template <class T>
std::vector<T> read_dataset(hid_t file, const std::string& file_name, const std::string& path,
                            hid_t mem_type) {
  Id d(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) fail(file_name, fmt::format("has no dataset '{}'", path));
  Id space(H5Dget_space(d), H5Sclose);
  if (H5Sget_simple_extent_ndims(space) != 1)
    fail(file_name, fmt::format("dataset '{}' is not one-dimensional", path));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) fail(file_name, fmt::format("dataset '{}' has no size", path));
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n && H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    fail(file_name, fmt::format("dataset '{}' cannot be read (damaged: its checksum or its "
                                "storage does not match)",
                                path));
  return v;
}

std::atomic<int> g_image_count{0};

}  // namespace

H5Out::H5Out() {
  quiet_hdf5();
  Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // In memory, growing 4 MiB at a time, never written by HDF5 itself (save() writes the image).
  H5Pset_fapl_core(fapl, std::size_t{4} << 20, 0);
  const std::string name = fmt::format("peridot-image-{}", g_image_count++);
  file_ = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  if (file_ < 0) throw std::runtime_error("HDF5 could not create a file in memory");
}

H5Out::~H5Out() {
  if (file_ >= 0) H5Fclose(file_);
}

void H5Out::attribute(const std::string& name, const std::string& value) {
  Id type(text_type(value.size()), H5Tclose);
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(H5Acreate2(file_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok() || H5Awrite(a, type, value.c_str()) < 0)
    throw std::runtime_error(fmt::format("HDF5 could not write attribute '{}'", name));
}

void H5Out::attribute(const std::string& name, double value) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(H5Acreate2(file_, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok() || H5Awrite(a, H5T_NATIVE_DOUBLE, &value) < 0)
    throw std::runtime_error(fmt::format("HDF5 could not write attribute '{}'", name));
}

void H5Out::attribute(const std::string& name, std::int64_t value) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a(H5Acreate2(file_, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.ok() || H5Awrite(a, H5T_NATIVE_INT64, &value) < 0)
    throw std::runtime_error(fmt::format("HDF5 could not write attribute '{}'", name));
}

void H5Out::dataset(const std::string& path, const std::vector<double>& values) {
  write_dataset(file_, path, values, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
}
void H5Out::dataset(const std::string& path, const std::vector<std::uint8_t>& values) {
  write_dataset(file_, path, values, H5T_STD_U8LE, H5T_NATIVE_UINT8);
}
void H5Out::dataset(const std::string& path, const std::vector<std::int64_t>& values) {
  write_dataset(file_, path, values, H5T_STD_I64LE, H5T_NATIVE_INT64);
}

void H5Out::text(const std::string& path, const std::string& value) {
  Id type(text_type(value.size()), H5Tclose);
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  Id d(H5Dcreate2(file_, path.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!d.ok() || H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value.c_str()) < 0)
    throw std::runtime_error(fmt::format("HDF5 could not write text '{}'", path));
}

void H5Out::save(const std::filesystem::path& path) {
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
    throw std::runtime_error(fmt::format("HDF5 could not complete '{}'", path.string()));
  const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
  if (size < 0)
    throw std::runtime_error(fmt::format("HDF5 could not complete '{}'", path.string()));
  std::vector<char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(file_, image.data(), image.size()) != size)
    throw std::runtime_error(fmt::format("HDF5 could not complete '{}'", path.string()));
  record(path);
  write_atomically(path, [&](OutFile& out) {
    out.write(image.data(), image.size());
    out.sync();
  });
}

H5In::H5In(const std::filesystem::path& path) : path_(path) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path.string(), "no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    fail(path.string(), "is not an HDF5 file (or its header is damaged)");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) fail(path.string(), "HDF5 cannot open it (truncated or damaged)");
}

H5In::~H5In() {
  if (file_ >= 0) H5Fclose(file_);
}

bool H5In::has(const std::string& path) const {
  // Each link along the path must exist for H5Lexists to answer for the last.
  std::size_t at = 0;
  while (true) {
    const std::size_t slash = path.find('/', at);
    const std::string prefix = path.substr(0, slash);
    if (H5Lexists(file_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    at = slash + 1;
  }
}

bool H5In::has_attribute(const std::string& name) const {
  return H5Aexists(file_, name.c_str()) > 0;
}

std::string H5In::text_attribute(const std::string& name) const {
  Id a(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.ok()) fail(path_.string(), fmt::format("has no attribute '{}'", name));
  Id type(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(type) != H5T_STRING)
    fail(path_.string(), fmt::format("attribute '{}' is not a text", name));
  const std::size_t n = H5Tget_size(type);
  std::string s(n, '\0');
  Id mem(text_type(n - 1), H5Tclose);
  if (H5Aread(a, mem, s.data()) < 0)
    fail(path_.string(), fmt::format("attribute '{}' cannot be read", name));
  s.resize(std::char_traits<char>::length(s.c_str()));
  return s;
}

double H5In::number_attribute(const std::string& name) const {
  Id a(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose);
  double v = 0;
  if (!a.ok() || H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0)
    fail(path_.string(), fmt::format("has no number attribute '{}'", name));
  return v;
}

std::int64_t H5In::integer_attribute(const std::string& name) const {
  Id a(H5Aopen(file_, name.c_str(), H5P_DEFAULT), H5Aclose);
  std::int64_t v = 0;
  if (!a.ok() || H5Aread(a, H5T_NATIVE_INT64, &v) < 0)
    fail(path_.string(), fmt::format("has no integer attribute '{}'", name));
  return v;
}

std::vector<double> H5In::doubles(const std::string& path) const {
  return read_dataset<double>(file_, path_.string(), path, H5T_NATIVE_DOUBLE);
}
std::vector<std::uint8_t> H5In::bytes(const std::string& path) const {
  return read_dataset<std::uint8_t>(file_, path_.string(), path, H5T_NATIVE_UINT8);
}
std::vector<std::int64_t> H5In::integers(const std::string& path) const {
  return read_dataset<std::int64_t>(file_, path_.string(), path, H5T_NATIVE_INT64);
}

std::string H5In::text(const std::string& path) const {
  Id d(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) fail(path_.string(), fmt::format("has no text '{}'", path));
  Id type(H5Dget_type(d), H5Tclose);
  if (H5Tget_class(type) != H5T_STRING)
    fail(path_.string(), fmt::format("'{}' is not a text", path));
  const std::size_t n = H5Tget_size(type);
  std::string s(n, '\0');
  Id mem(text_type(n - 1), H5Tclose);
  if (H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0)
    fail(path_.string(), fmt::format("text '{}' cannot be read", path));
  s.resize(std::char_traits<char>::length(s.c_str()));
  return s;
}

namespace {
herr_t collect_link(hid_t, const char* name, const H5L_info_t* info, void* data) {
  if (info->type == H5L_TYPE_HARD) static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> H5In::datasets() const {
  std::vector<std::string> links, out;
  if (H5Lvisit(file_, H5_INDEX_NAME, H5_ITER_INC, collect_link, &links) < 0)
    fail(path_.string(), "its contents cannot be listed (damaged)");
  for (const std::string& l : links) {
    const hid_t d = H5Dopen2(file_, l.c_str(), H5P_DEFAULT);  // groups do not open as datasets
    if (d < 0) continue;
    H5Dclose(d);
    out.push_back(l);
  }
  return out;
}

char H5In::kind(const std::string& path) const {
  Id d(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) return '?';
  Id type(H5Dget_type(d), H5Tclose);
  const H5T_class_t c = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  if (c == H5T_FLOAT && size == 8) return 'd';
  if (c == H5T_INTEGER && size == 1) return 'b';
  if (c == H5T_INTEGER && size == 8) return 'i';
  if (c == H5T_STRING) return 't';
  return '?';
}

}  // namespace peridot::output
