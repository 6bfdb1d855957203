#pragma once
// The particle field table (particles/particle_set.hpp) in HDF5: one dataset per field, vectors as
// rows of `vector_columns` components (3 in snapshots, the form every XDMF reader accepts; D in
// checkpoints). Snapshots and checkpoints both go through these, so neither lists fields itself.
#include <string>
#include <vector>

#include "isph/io/hdf5_file.hpp"
#include "isph/particles/particle_set.hpp"

namespace isph {

/// Writes the fields of the table (all, or only those marked for snapshots).
template <int dim>
void write_particle_fields(Hdf5File &file, const ParticleSet<dim> &particles, bool snapshot_only, int vector_columns);

/// Reads the fields of the table; a field missing from the file is zero unless `all_required`,
/// when it is an error naming the file and the field.
template <int dim>
void read_particle_fields(const Hdf5File &file, ParticleSet<dim> &particles, bool all_required);

/// How a snapshot field appears in the XDMF index.
struct XdmfField {
  std::string name;
  const char *number_type;  ///< Float, UInt, Int, UChar
  int precision;            ///< bytes
  bool vector;              ///< 3 components per particle
};
template <int dim>
std::vector<XdmfField> snapshot_fields();

}  // namespace isph
