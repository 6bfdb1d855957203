#include "isph/io/particle_fields.hpp"

#include <stdexcept>
#include <type_traits>

namespace isph {

namespace {

template <int dim>
std::vector<double> flatten(const std::vector<Vec<dim>> &v, int columns) {
  std::vector<double> out(static_cast<std::size_t>(columns) * v.size(), 0.0);
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int d = 0; d < dim; ++d) out[columns * i + d] = v[i][d];
  return out;
}

template <int dim>
std::vector<Vec<dim>> unflatten(const std::vector<double> &values, std::size_t columns) {
  std::vector<Vec<dim>> out(columns ? values.size() / columns : 0);
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int d = 0; d < dim; ++d) out[i][d] = values[columns * i + d];
  return out;
}

// The stored element type of each field type: HDF5 has no enums, Eigen vectors become rows.
template <typename T>
struct Stored {
  using type = T;
};
template <>
struct Stored<int> {
  using type = std::int32_t;
};
template <>
struct Stored<ParticleKind> {
  using type = std::uint8_t;
};

template <typename T>
void write_field(Hdf5File &f, const std::string &name, const std::vector<T> &field, int vector_columns) {
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
    using S = typename Stored<T>::type;
    if constexpr (std::is_same_v<S, T>)
      f.write(name, field);
    else {
      std::vector<S> stored(field.size());
      for (std::size_t i = 0; i < field.size(); ++i) stored[i] = static_cast<S>(field[i]);
      f.write(name, stored);
    }
    (void)vector_columns;
  } else {
    f.write(name, flatten<T::RowsAtCompileTime>(field, vector_columns), vector_columns);
  }
}

template <typename T>
void read_field(const Hdf5File &f, const std::string &name, std::vector<T> &field) {
  std::size_t columns = 0;
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
    using S = typename Stored<T>::type;
    std::vector<S> stored;
    f.read(name, stored, columns);
    field.resize(stored.size());
    for (std::size_t i = 0; i < stored.size(); ++i) field[i] = static_cast<T>(stored[i]);
  } else {
    std::vector<double> stored;
    f.read(name, stored, columns);
    field = unflatten<T::RowsAtCompileTime>(stored, columns);
  }
}

template <typename T>
XdmfField xdmf_field(const std::string &name) {
  if constexpr (std::is_floating_point_v<T>) return {name, "Float", 8, false};
  else if constexpr (std::is_same_v<T, std::uint64_t>) return {name, "UInt", 8, false};
  else if constexpr (std::is_same_v<T, int>) return {name, "Int", 4, false};
  else if constexpr (std::is_same_v<T, std::uint8_t> || std::is_same_v<T, ParticleKind>) return {name, "UChar", 1, false};
  else return {name, "Float", 8, true};
}

}  // namespace

template <int dim>
void write_particle_fields(Hdf5File &f, const ParticleSet<dim> &p, bool snapshot_only, int vector_columns) {
  p.for_each_field([&](const FieldInfo &info, const auto &field) {
    if (!snapshot_only || info.in_snapshot) write_field(f, info.name, field, vector_columns);
  });
}

template <int dim>
void read_particle_fields(const Hdf5File &f, ParticleSet<dim> &p, bool all_required) {
  std::vector<std::uint64_t> id;
  std::size_t columns = 0;
  f.read("id", id, columns);
  p.resize(id.size());
  p.for_each_field([&](const FieldInfo &info, auto &field) {
    if (f.has(info.name)) {
      read_field(f, info.name, field);
      if (field.size() != id.size())
        throw std::runtime_error(f.path().string() + ": dataset '" + info.name + "' has " + std::to_string(field.size()) +
                                 " entries for " + std::to_string(id.size()) + " particles");
    } else if (all_required) {
      throw std::runtime_error(f.path().string() + ": no dataset '" + info.name +
                               "' (written by another version of isph?)");
    }
  });
}

template <int dim>
std::vector<XdmfField> snapshot_fields() {
  std::vector<XdmfField> fields;
  const ParticleSet<dim> empty;
  empty.for_each_field([&](const FieldInfo &info, const auto &field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    if (info.in_snapshot && std::string(info.name) != "position") fields.push_back(xdmf_field<T>(info.name));
  });
  return fields;
}

template void write_particle_fields(Hdf5File &, const ParticleSet<2> &, bool, int);
template void read_particle_fields(const Hdf5File &, ParticleSet<2> &, bool);
template std::vector<XdmfField> snapshot_fields<2>();

}  // namespace isph
