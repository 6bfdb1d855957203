// The particle field table (isph/particles/particle_set.hpp) is the one list of fields: resizing
// zero-fills every field, a re-sort permutes every field, checkpoints hold every field and
// snapshots exactly those marked for them.
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "isph/io/hdf5_file.hpp"
#include "isph/io/particle_fields.hpp"
#include "isph/io/particle_snapshot.hpp"

namespace isph {
namespace {

std::set<std::string> table_fields(bool snapshot_only) {
  std::set<std::string> names;
  ParticleSet<2>().for_each_field([&](const FieldInfo &info, const auto &) {
    if (!snapshot_only || info.in_snapshot) names.insert(info.name);
  });
  return names;
}

ParticleSet<2> numbered(std::size_t n) {
  ParticleSet<2> p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.id[i] = 10 + i;
    p.position[i] = Vec2(double(i), -double(i));
    p.acceleration[i] = Vec2(0.5 * double(i), 1.0);
    p.pressure[i] = 100.0 * double(i);
    p.material[i] = int(i) - 1;
  }
  return p;
}

TEST(ParticleFields, ResizeZeroFillsEveryField) {
  ParticleSet<2> p;
  p.resize(4);
  p.for_each_field([](const FieldInfo &info, const auto &field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    ASSERT_EQ(field.size(), 4u) << info.name;
    for (const T &v : field) EXPECT_TRUE(v == zero_value<T>()) << info.name;
  });
}

TEST(ParticleFields, PermuteReordersEveryField) {
  ParticleSet<2> p = numbered(3);
  p.permute({2, 0, 1});
  EXPECT_EQ(p.id, (std::vector<std::uint64_t>{12, 10, 11}));
  EXPECT_EQ(p.acceleration[0], Vec2(1.0, 1.0));
  EXPECT_EQ(p.material, (std::vector<int>{1, -1, 0}));
}

TEST(ParticleFields, CheckpointsHoldEveryFieldAndSnapshotsTheMarkedOnes) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "isph_particle_fields";
  std::filesystem::create_directories(dir);
  const ParticleSet<2> p = numbered(5);
  for (const bool snapshot : {false, true}) {
    const std::filesystem::path file = dir / (snapshot ? "snapshot.h5" : "all.h5");
    {
      Hdf5File f(file, Hdf5File::Mode::create);
      write_particle_fields(f, p, snapshot, snapshot ? 3 : 2);
    }
    const Hdf5File f(file, Hdf5File::Mode::read);
    for (const std::string &name : table_fields(false)) EXPECT_EQ(f.has(name), !snapshot || table_fields(true).count(name)) << name;
    ParticleSet<2> back;
    read_particle_fields(f, back, !snapshot);
    EXPECT_EQ(back.position, p.position);
    EXPECT_EQ(back.material, p.material);
    EXPECT_EQ(back.acceleration, snapshot ? std::vector<Vec2>(5, Vec2::Zero()) : p.acceleration);
  }
  // A checkpoint without one of the table's fields is refused, naming the field.
  {
    Hdf5File f(dir / "partial.h5", Hdf5File::Mode::create);
    write_particle_fields(f, p, true, 2);
  }
  ParticleSet<2> back;
  const Hdf5File partial(dir / "partial.h5", Hdf5File::Mode::read);
  EXPECT_THROW(read_particle_fields(partial, back, true), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace isph
