#pragma once
// A case: everything both solvers need to know about one problem, read from one YAML file
// (docs/case-format.md). Plain data, validated on loading: a Case that exists is consistent.
#include <map>
#include <stdexcept>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "coupling/case/case_error.hpp"
#include "coupling/case/schema.hpp"
#include "coupling/geometry/polygon.hpp"
#include "coupling/geometry/polyline.hpp"
#include "coupling/materials/resistance.hpp"

namespace isph {

struct Fluid {
  double density;              ///< ρ_0 [kg/m³]
  double kinematic_viscosity;  ///< ν [m²/s]
};

struct Material {
  std::string name;
  double porosity;  ///< n_w ∈ (0, 1]
  double d50;       ///< grain size [m]
  const ResistanceClosure *closure;
  ClosureParameters parameters;  ///< α, β (closure defaults unless given)
};

enum class RegionKind { fluid, porous, wall };
enum class Slip { no_slip, free_slip };

struct Region {
  std::string name;
  RegionKind kind;
  Polygon polygon;
  int material = -1;      ///< index into Case::materials (porous regions)
  int wall_layers = 0;    ///< wall regions: particle layers inside the boundary (0 = auto)
  Slip slip = Slip::no_slip;
};

struct Wall {
  std::string name;
  Polyline polyline;
  int layers = 0;           ///< particle layers (0 = auto: enough for 2h)
  bool fluid_on_left = true;  ///< the fluid lies to the left of the direction of travel
  Slip slip = Slip::no_slip;
};

struct Inflow {
  Vec2 start, end;        ///< inlet segment; the fluid enters to its left
  double unit_discharge;  ///< q [m²/s]
  int layers = 0;         ///< buffer columns (0 = auto: enough for 2h)
  double max_velocity;    ///< largest accepted inlet velocity U_in [m/s] (formulation §14.2)

  /// Unit normal of the inlet into the fluid (the left of start → end).
  Vec2 normal() const { return left_normal((end - start).normalized()); }
};

struct Outflow {
  double x;  ///< fluid particles downstream of this plane leave the domain [m]
};

struct Boundaries {
  std::optional<Inflow> inflow;
  std::optional<Outflow> outflow;
  std::optional<double> reservoir_level;  ///< upstream level H1 for the reference [m]
  double tailwater_level = 0.0;           ///< downstream level H2 for the reference [m]
};

struct PointProbe {
  std::string name;
  Vec2 position;  ///< pressure head p/(ρg) is recorded here [m]
};

struct GaugeStation {
  std::string name;
  double x;  ///< free-surface elevation is recorded at this abscissa [m]
};

/// Measured free-surface profiles a transient run is scored against (benchmarks.md §3.3, §3.6;
/// read by coupling/comparison/measured_profiles.hpp when `isph compare` runs).
struct MeasuredProfileFile {
  std::string name;  ///< the key below measured.profiles
  double time;       ///< [s]
  std::string file;  ///< resolved against the case file's folder
};

struct MeasuredData {
  std::vector<MeasuredProfileFile> profiles;  ///< in time order
  std::string gauge;                          ///< a gauge station plotted against the profiles' η at its x ("" for none)
  double score_from, score_to;                ///< data times pooled into the overall RMS [s]
  double rms_target;                          ///< the verdict: overall RMS at most this [m]
};

/// The values of the keys the particle solver's schemes contribute to the schema (isph/schemes/),
/// by key path. Each scheme reads its own; the loader has checked type and range.
class SchemeSettings {
 public:
  using Value = std::variant<bool, double, std::string>;
  void set(const std::string &path, Value value) { values_[path] = std::move(value); }
  bool boolean(std::string_view path) const { return get<bool>(path); }
  double number(std::string_view path) const { return get<double>(path); }
  const std::string &choice(std::string_view path) const { return get<std::string>(path); }

 private:
  template <typename T>
  const T &get(std::string_view path) const;
  std::map<std::string, Value, std::less<>> values_;
};

struct PpeSettings {
  std::string solver;          ///< gmres | bicgstab (the wall extrapolation makes the matrix non-symmetric)
  std::string preconditioner;  ///< amg | jacobi
  double tolerance;
  int max_iterations;
  double amg_rebuild_factor;
  bool consistency_correction;  ///< first-moment correction of the Laplacian (derived)
};

struct FreeSurfaceSettings {
  bool offset_dirichlet;  ///< p = ρ (a − g)·n d/2 at surface particles (else p = 0)
  double eigenvalue_threshold;
  double shepard_threshold;
  double isolated_threshold;
  double band_eigenvalue;  ///< surface band: interior particles with λ_min(B) below this (0: none)
};

/// When a run with an inflow counts as steady (formulation §14.3, docs/open-boundaries.md).
struct SteadyStateSettings {
  double window;               ///< [s] running means over this window ...
  double tolerance;            ///< [m] ... change less than this between consecutive windows
  double discharge_tolerance;  ///< |mean Q_out − q| / q over the last window below this
  bool stop;                   ///< end the run when steady
};

/// Where the water is at t = 0.
enum class InitialState {
  regions,  ///< the case's fluid regions (for a dam with an inflow: the empty reservoir)
  seepage,  ///< the FE steady state: reservoir to the FE upstream level, the dam below its phreatic line
};

/// Where the fluid particles' skeleton sums come from (isph/porous/skeleton_table.hpp).
enum class SkeletonSums {
  table,   ///< tabulated once, interpolated
  direct,  ///< summed over the skeleton points every step
};

/// The largest `isph.reorder_interval` a case may set (a checkpoint's last re-sort is at most this
/// many steps old).
constexpr int max_reorder_interval = 1000000;

struct IsphSettings {
  double particle_spacing;  ///< d_0 [m]
  double skeleton_spacing;  ///< d_s [m] (defaults to d_0/2)
  double smoothing_ratio;   ///< h = ratio (V_0/min n_w)^(1/D)
  Vec2 lattice_origin;      ///< particles sit at lattice_origin + (k + ½) d
  double cfl;
  double dt_max;        ///< [s]
  double end_time;      ///< [s]
  double output_interval;      ///< [s]
  double checkpoint_interval;  ///< [s]
  double probe_interval;       ///< [s]
  double neighbour_skin;  ///< fraction of h
  int reorder_interval;  ///< steps from one physical re-sort by cell key to the next (exchanges re-sort too)
  int divergence_check_interval = 10;  ///< steps between evaluations of the post-projection divergence error
  bool volume_variation;
  bool phi_weighted_viscosity;  ///< (ν/φ)∇·(φ∇u) rather than ν∇²u
  SchemeSettings schemes;       ///< HS, HL, ECS, GC, DS, … (isph/schemes/registry.cpp)
  InitialState initial_state = InitialState::regions;
  SkeletonSums skeleton_sums = SkeletonSums::table;
  SteadyStateSettings steady_state;
  FreeSurfaceSettings free_surface;
  PpeSettings ppe;

  /// The smallest time step a run may take, 1e-9 end_time: below it a run would need more than 10^9
  /// steps, and t + Δt stops resolving Δt long before double precision does.
  double time_step_floor() const { return 1e-9 * end_time; }
};

struct ReferenceSettings {
  int degree;
  double mesh_size;  ///< target cell size of the zone mesh [m]
  int global_refinements;
  int adaptive_cycles;
  double tolerance;
  int max_iterations;
  // Regularisation and continuation (seepage-reference §3.4, §4.1), seepage face (§5.2),
  // upstream-level search (§7.2), adaptivity (§8).
  double epsilon_start, epsilon_end;  ///< residual conductivity ε of the dry zone, first and last stage
  double delta_start, delta_end;      ///< width δ of the k_r ramp [m], first stage and last cycle
  enum class Ramp { centred, linear_centred, linear_below };
  Ramp ramp;                          ///< shape and placement of the k_r ramp (reference/constitutive.hpp)
  int continuation_steps;             ///< Forchheimer stages from start to end values
  double active_set_c0;               ///< c = c0 · A_ii in the active-set update
  int max_active_set_iterations;
  double refine_fraction;             ///< fraction of cells refined by the Kelly indicator per cycle
  double discharge_tolerance;         ///< |Q_in − q| / q that ends the upstream-level search
  /// The porosity behind each cell's (a, b): the zones' n_w up to sharp faces, or the particles'
  /// kernel-smoothed φ(x) at isph.particle_spacing (seepage-reference §12.7, isph/porous/skeleton_field.hpp).
  enum class Porosity { sharp, particle_kernel };
  Porosity porosity;
};

struct Case {
  /// The per-particle blend of the closures keeps one share per material on the stack
  /// (isph/porous/porous_state.cpp); more materials than this are refused.
  static constexpr int max_materials = 8;

  std::string file;  ///< the case file as given on the command line
  std::string name;
  std::string description;
  int dimension;
  Fluid fluid;
  Vec2 gravity;  ///< [m/s²]
  Box<2> domain;
  bool periodic_x = false;
  bool periodic_y = false;
  std::vector<Material> materials;
  std::vector<Region> regions;
  std::vector<Wall> walls;
  Boundaries boundaries;
  std::vector<PointProbe> probe_points;
  std::vector<GaugeStation> gauge_stations;
  std::optional<MeasuredData> measured;
  IsphSettings isph;
  ReferenceSettings reference;

  /// Smallest porosity over the materials used by porous regions (1 without porous regions).
  double min_porosity() const;
  /// V_0 = d_0^D [m^D].
  double reference_volume() const;
  /// The common smoothing length h = ratio (V_0 / min n_w)^(1/D) (formulation §7).
  double smoothing_length() const;
  /// Particle layers that make a wall (or buffer) at least one kernel support 2h thick.
  int layers_for_support() const;
  /// Cell size of the particle solver's neighbour grid: the Verlet search radius 2h + skin.
  double neighbour_cell_size() const;
  /// x of the porous body's upstream face at height y: the leftmost crossing of the horizontal
  /// line with an edge of a porous region (+∞ where no porous region reaches that height).
  double porous_upstream_face(double y) const;
  /// A layer count as given, or layers_for_support() for 0 (auto).
  int layers_or_auto(int given) const { return given > 0 ? given : layers_for_support(); }
  /// Buffer columns behind the inlet: boundaries.inflow.layers, or enough for 2h.
  int inlet_columns() const;
  /// Particles per buffer column: the inlet length in whole spacings (at least one).
  long inlet_particles() const;
  /// U_in = q / (inlet_particles · d_0): the converted particles carry V_0 each, so the fluid volume
  /// entering is exactly q per unit time even when the inlet is not a whole number of spacings long.
  double inflow_speed() const;

  /// The sorted "key.path=value" lines a checkpoint of this case carries and a restart must match
  /// (coupling/case/restart_identity.hpp).
  std::vector<std::string> restart_identity;

  /// Where a key (concrete dotted path, e.g. "regions.dam.polygon") was given, so that checks
  /// made after loading (particle layout, solver set-up) can point at the file and line.
  std::map<std::string, CaseLocation> locations;
  [[noreturn]] void fail(const std::string &key_path, const std::string &message) const;
};

template <typename T>
const T &SchemeSettings::get(std::string_view path) const {
  const auto it = values_.find(path);
  if (it == values_.end() || !std::holds_alternative<T>(it->second))
    throw std::logic_error("scheme setting '" + std::string(path) + "' was not read as declared");
  return std::get<T>(it->second);
}

/// Reads and validates a case file against `schema`, applying `--set` overrides first. Throws
/// CaseError. (The particle solver's complete schema: isph/setup/case_schema.hpp.)
Case load_case(const std::string &file, const std::vector<std::string> &overrides, const CaseSchema &schema);
/// The same for YAML text; `file` only labels the messages.
Case load_case_from_text(const std::string &yaml, const std::string &file, const std::vector<std::string> &overrides,
                         const CaseSchema &schema);

}  // namespace isph
