#include "isph/io/hdf5_file.hpp"

#include <stdexcept>
#include <type_traits>

#include <boost/crc.hpp>
#include <hdf5.h>

namespace isph {

static_assert(std::is_same_v<hid_t, std::int64_t>, "hid_t is stored as std::int64_t");

namespace {
/// Closes an HDF5 handle with the matching close function when it leaves scope.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

template <typename T>
std::uint32_t crc32_of(const std::vector<T> &data) {
  boost::crc_32_type crc;
  crc.process_bytes(data.data(), data.size() * sizeof(T));
  return crc.checksum();
}
const char *const checksum_attribute = "crc32";
}  // namespace

Hdf5File::Hdf5File(const std::filesystem::path &path, Mode mode, bool require_checksums)
    : path_(path), require_checksums_(require_checksums) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // report errors ourselves
  id_ = mode == Mode::create ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT)
                             : H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id_ < 0) fail(mode == Mode::create ? "cannot create the file" : "cannot open the file");
}

Hdf5File::~Hdf5File() {
  if (id_ >= 0) H5Fclose(id_);
}

void Hdf5File::fail(const std::string &what) const {
  throw std::runtime_error(path_.string() + ": " + what);
}

template <typename T>
void Hdf5File::write_impl(const std::string &name, const std::vector<T> &data, std::size_t cols, std::int64_t type) {
  const hsize_t dims[2] = {static_cast<hsize_t>(cols ? data.size() / cols : 0), static_cast<hsize_t>(cols)};
  Handle space{H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose};
  Handle set{H5Dcreate2(id_, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  if (set.id < 0 || (!data.empty() && H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0))
    fail("cannot write dataset " + name);
  const std::uint32_t crc = crc32_of(data);
  Handle scalar{H5Screate(H5S_SCALAR), H5Sclose};
  Handle attr{H5Acreate2(set.id, checksum_attribute, H5T_NATIVE_UINT32, scalar.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (attr.id < 0 || H5Awrite(attr.id, H5T_NATIVE_UINT32, &crc) < 0) fail("cannot write the checksum of dataset " + name);
}

template <typename T>
void Hdf5File::read_impl(const std::string &name, std::vector<T> &data, std::size_t &cols, std::int64_t type) const {
  Handle set{H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) fail("no dataset " + name);
  Handle space{H5Dget_space(set.id), H5Sclose};
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) fail("dataset " + name + " is not 1-D or 2-D");
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  cols = rank == 2 ? dims[1] : 1;
  // The size must be backed by stored bytes: a damaged header could claim 10^18 elements.
  const hsize_t stored_bytes = H5Dget_storage_size(set.id);
  if (cols != 0 && dims[0] > stored_bytes / sizeof(T) / cols)
    fail("dataset " + name + " claims " + std::to_string(dims[0]) + " x " + std::to_string(cols) + " entries but stores " +
         std::to_string(stored_bytes) + " bytes");
  data.resize(dims[0] * cols);
  if (!data.empty() && H5Dread(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail("cannot read dataset " + name);
  if (H5Aexists(set.id, checksum_attribute) <= 0) {
    if (require_checksums_) fail(name + ": no checksum (crc32)");
    return;
  }
  std::uint32_t stored = 0;
  Handle attr{H5Aopen(set.id, checksum_attribute, H5P_DEFAULT), H5Aclose};
  if (attr.id < 0 || H5Aread(attr.id, H5T_NATIVE_UINT32, &stored) < 0) fail(name + ": cannot read its checksum (crc32)");
  if (stored != crc32_of(data)) fail(name + ": the data do not match their checksum (crc32)");
}

void Hdf5File::write(const std::string &n, const std::vector<double> &d, std::size_t c) { write_impl(n, d, c, H5T_NATIVE_DOUBLE); }
void Hdf5File::write(const std::string &n, const std::vector<std::uint64_t> &d, std::size_t c) { write_impl(n, d, c, H5T_NATIVE_UINT64); }
void Hdf5File::write(const std::string &n, const std::vector<std::int32_t> &d, std::size_t c) { write_impl(n, d, c, H5T_NATIVE_INT32); }
void Hdf5File::write(const std::string &n, const std::vector<std::uint8_t> &d, std::size_t c) { write_impl(n, d, c, H5T_NATIVE_UINT8); }
void Hdf5File::read(const std::string &n, std::vector<double> &d, std::size_t &c) const { read_impl(n, d, c, H5T_NATIVE_DOUBLE); }
void Hdf5File::read(const std::string &n, std::vector<std::uint64_t> &d, std::size_t &c) const { read_impl(n, d, c, H5T_NATIVE_UINT64); }
void Hdf5File::read(const std::string &n, std::vector<std::int32_t> &d, std::size_t &c) const { read_impl(n, d, c, H5T_NATIVE_INT32); }
void Hdf5File::read(const std::string &n, std::vector<std::uint8_t> &d, std::size_t &c) const { read_impl(n, d, c, H5T_NATIVE_UINT8); }

bool Hdf5File::has(const std::string &name) const { return H5Lexists(id_, name.c_str(), H5P_DEFAULT) > 0; }

namespace {
bool write_scalar_attribute(hid_t file, const std::string &name, hid_t type, const void *value) {
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle attr{H5Acreate2(file, name.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  return attr.id >= 0 && H5Awrite(attr.id, type, value) >= 0;
}
/// A scalar attribute; false if it is missing, not a scalar or not convertible to `type`.
bool read_scalar_attribute(hid_t file, const std::string &name, hid_t type, void *value) {
  Handle attr{H5Aopen(file, name.c_str(), H5P_DEFAULT), H5Aclose};
  if (attr.id < 0) return false;
  Handle space{H5Aget_space(attr.id), H5Sclose};
  return H5Sget_simple_extent_npoints(space.id) == 1 && H5Aread(attr.id, type, value) >= 0;
}
}  // namespace

void Hdf5File::set_attribute(const std::string &name, double value) {
  if (!write_scalar_attribute(id_, name, H5T_NATIVE_DOUBLE, &value)) fail("cannot write attribute " + name);
}
void Hdf5File::set_attribute(const std::string &name, std::int64_t value) {
  if (!write_scalar_attribute(id_, name, H5T_NATIVE_INT64, &value)) fail("cannot write attribute " + name);
}
void Hdf5File::set_attribute(const std::string &name, const std::string &value) {
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, value.size() + 1);
  if (!write_scalar_attribute(id_, name, type.id, value.c_str())) fail("cannot write attribute " + name);
}
double Hdf5File::attribute_double(const std::string &name) const {
  double v = 0;
  if (!read_scalar_attribute(id_, name, H5T_NATIVE_DOUBLE, &v)) fail(name + ": no readable number (attribute)");
  return v;
}
std::int64_t Hdf5File::attribute_int(const std::string &name) const {
  std::int64_t v = 0;
  if (!read_scalar_attribute(id_, name, H5T_NATIVE_INT64, &v)) fail(name + ": no readable integer (attribute)");
  return v;
}
std::string Hdf5File::attribute_string(const std::string &name) const {
  Handle attr{H5Aopen(id_, name.c_str(), H5P_DEFAULT), H5Aclose};
  if (attr.id < 0) fail("no attribute " + name);
  Handle type{H5Aget_type(attr.id), H5Tclose};
  Handle space{H5Aget_space(attr.id), H5Sclose};
  // Only what write_scalar_attribute writes: one fixed-length string (a variable-length one would
  // be read as a pointer, an array would overrun the buffer).
  if (H5Tget_class(type.id) != H5T_STRING || H5Tis_variable_str(type.id) != 0 || H5Sget_simple_extent_npoints(space.id) != 1)
    fail(name + ": not a fixed-length text (attribute)");
  std::string value(H5Tget_size(type.id), '\0');
  if (H5Aread(attr.id, type.id, value.data()) < 0) fail("cannot read attribute " + name);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

}  // namespace isph
