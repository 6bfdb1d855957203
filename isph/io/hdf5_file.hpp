#pragma once
// A minimal RAII layer over the HDF5 C API: whole 1-D or 2-D datasets of a few element types and
// scalar attributes on the file root. Every dataset carries the CRC-32 of its bytes (attribute
// `crc32`), checked on read, so a file edited or damaged below HDF5's own structure is refused.
// Errors become std::runtime_error naming file and dataset.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace isph {

class Hdf5File {
 public:
  enum class Mode { create, read };
  /// require_checksums: a dataset without its `crc32` is refused on read (files written before
  /// the checksums were introduced have none; only checkpoints insist).
  Hdf5File(const std::filesystem::path &path, Mode mode, bool require_checksums = false);
  ~Hdf5File();
  Hdf5File(const Hdf5File &) = delete;
  Hdf5File &operator=(const Hdf5File &) = delete;

  /// rows × cols, row-major (cols = 1 for a vector).
  void write(const std::string &name, const std::vector<double> &data, std::size_t cols = 1);
  void write(const std::string &name, const std::vector<std::uint64_t> &data, std::size_t cols = 1);
  void write(const std::string &name, const std::vector<std::int32_t> &data, std::size_t cols = 1);
  void write(const std::string &name, const std::vector<std::uint8_t> &data, std::size_t cols = 1);

  void read(const std::string &name, std::vector<double> &data, std::size_t &cols) const;
  void read(const std::string &name, std::vector<std::uint64_t> &data, std::size_t &cols) const;
  void read(const std::string &name, std::vector<std::int32_t> &data, std::size_t &cols) const;
  void read(const std::string &name, std::vector<std::uint8_t> &data, std::size_t &cols) const;
  bool has(const std::string &name) const;
  const std::filesystem::path &path() const { return path_; }

  void set_attribute(const std::string &name, double value);
  void set_attribute(const std::string &name, std::int64_t value);
  void set_attribute(const std::string &name, const std::string &value);
  double attribute_double(const std::string &name) const;
  std::int64_t attribute_int(const std::string &name) const;
  std::string attribute_string(const std::string &name) const;

 private:
  template <typename T>
  void write_impl(const std::string &name, const std::vector<T> &data, std::size_t cols, std::int64_t type);
  template <typename T>
  void read_impl(const std::string &name, std::vector<T> &data, std::size_t &cols, std::int64_t type) const;
  [[noreturn]] void fail(const std::string &what) const;

  std::filesystem::path path_;
  std::int64_t id_ = -1;  // hid_t
  bool require_checksums_ = false;
};

}  // namespace isph
