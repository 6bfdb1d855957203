#include "isph/io/particle_snapshot.hpp"

#include <cstdio>
#include <sstream>

#include "isph/io/atomic_file.hpp"
#include "isph/io/hdf5_file.hpp"
#include "isph/io/particle_fields.hpp"

namespace isph {

std::string snapshot_file_name(std::size_t k) {
  char name[64];
  std::snprintf(name, sizeof name, "snapshots/particles_%06zu.h5", k);
  return name;
}

void write_particle_snapshot(const std::filesystem::path &h5, const ParticleSet<2> &p, const SnapshotMetadata &meta) {
  write_atomically(h5, [&](const std::filesystem::path &temporary) {
    Hdf5File f(temporary, Hdf5File::Mode::create);
    f.set_attribute("time", meta.time);
    f.set_attribute("step", static_cast<std::int64_t>(meta.step));
    f.set_attribute("dimension", static_cast<std::int64_t>(2));
    f.set_attribute("case", meta.case_name);
    write_particle_fields(f, p, true, 3);
  });
}

ParticleSet<2> read_particle_snapshot(const std::filesystem::path &h5, SnapshotMetadata *meta) {
  Hdf5File f(h5, Hdf5File::Mode::read);
  ParticleSet<2> p;
  read_particle_fields(f, p, false);
  if (meta) {
    meta->time = f.attribute_double("time");
    meta->step = f.attribute_int("step");
    meta->case_name = f.attribute_string("case");
  }
  return p;
}

void write_xdmf_index(const std::filesystem::path &xdmf, const std::vector<SnapshotRecord> &snapshots) {
  const std::vector<XdmfField> fields = snapshot_fields<2>();
  std::ostringstream x;
  x.precision(17);
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const SnapshotRecord &s : snapshots) {
    const std::size_t n = s.particles;
    auto item = [&](const std::string &dataset, const char *type, int precision, int cols) {
      x << "     <DataItem Dimensions=\"" << n << (cols > 1 ? " " + std::to_string(cols) : std::string())
        << "\" NumberType=\"" << type << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << s.file << ":/"
        << dataset << "</DataItem>\n";
    };
    x << "   <Grid Name=\"t=" << s.time << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << s.time << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
      << "    <Geometry GeometryType=\"XYZ\">\n";
    item("position", "Float", 8, 3);
    x << "    </Geometry>\n";
    for (const XdmfField &f : fields) {
      x << "    <Attribute Name=\"" << f.name << "\" AttributeType=\"" << (f.vector ? "Vector" : "Scalar")
        << "\" Center=\"Node\">\n";
      item(f.name, f.number_type, f.precision, f.vector ? 3 : 1);
      x << "    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  write_text_atomically(xdmf, x.str());
}

}  // namespace isph
