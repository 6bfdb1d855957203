// The regression driver of the particle solver (issue 9): runs a case for a fixed number of steps
// and writes the particle state both builds share (ids, kinds, positions, velocities, pressures,
// volumes, masses, fluid fractions, surface flags, drag accelerations) to HDF5, so that two builds — before and after a change that must not
// change behaviour — can be compared field by field (tests/regression/compare_states.py). The same
// source builds against the current tree and against older commits (scripts/regression-check.sh),
// hence the __has_include switch.
//
//   isph_state_driver CASE.yaml STEPS OUT.h5 [--threads N] [--set key=value ...]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#if __has_include("isph/projection/isph_solver.hpp")
#include "isph/projection/isph_solver.hpp"
#include "isph/setup/case_schema.hpp"
#else
#include "isph/solver/isph_solver.hpp"
#endif
#include "coupling/discretisation/particle_layout.hpp"
#include "isph/io/hdf5_file.hpp"
#include "isph/setup/initial_particles.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

std::vector<double> flatten(const std::vector<isph::Vec2> &v) {
  std::vector<double> out;
  for (const isph::Vec2 &x : v) out.insert(out.end(), {x.x(), x.y()});
  return out;
}

int usage() {
  std::fprintf(stderr, "usage: isph_state_driver CASE.yaml STEPS OUT.h5 [--threads N] [--set key=value ...]\n");
  return 2;
}

}  // namespace

int main(int argc, char **argv) {
  if (argc < 4) return usage();
  const std::string case_file = argv[1], out = argv[3];
  const long steps = std::atol(argv[2]);
  std::vector<std::string> overrides;
  int threads = 1;
  for (int k = 4; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--threads" && k + 1 < argc) threads = std::atoi(argv[++k]);
    else if (a == "--set" && k + 1 < argc) overrides.push_back(argv[++k]);
    else return usage();
  }
#ifdef _OPENMP
  omp_set_num_threads(threads);
#endif
  using namespace isph;
  const Case c = load_case(case_file, overrides);
  IsphSolver<2> solver(c, make_initial_particles(c, make_particle_layout(c)));
  long iterations = 0;
  for (long k = 0; k < steps; ++k) iterations += solver.advance().ppe.iterations;

  const ParticleSet<2> &p = solver.particles();
  Hdf5File f(out, Hdf5File::Mode::create);
  f.set_attribute("case", c.name);
  f.set_attribute("time", solver.time());
  f.set_attribute("step", static_cast<std::int64_t>(solver.step()));
  f.set_attribute("threads", static_cast<std::int64_t>(threads));
  f.set_attribute("ppe_iterations", static_cast<std::int64_t>(iterations));
  f.write("id", p.id);
  std::vector<std::uint8_t> kind;
  for (const ParticleKind k : p.kind) kind.push_back(static_cast<std::uint8_t>(k));
  f.write("kind", kind);
  f.write("position", flatten(p.position), 2);
  f.write("velocity", flatten(p.velocity), 2);
  f.write("pressure", p.pressure);
  f.write("volume", p.volume);
  f.write("mass", p.mass);
  f.write("resistance", flatten(p.resistance), 2);
  f.write("volume_fraction", p.volume_fraction);
  f.write("free_surface", p.free_surface);
  std::printf("%s: %ld steps to t = %.9g s, %ld PPE iterations -> %s\n", c.name.c_str(), solver.step(), solver.time(),
              iterations, out.c_str());
  return 0;
}
