// Reading a case: YAML → overrides → key check against the schema → typed reads → consistency
// checks that need several keys at once (overlaps, extents, wall thickness against the kernel).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "coupling/case/case.hpp"
#include "coupling/case/case_tree.hpp"
#include "coupling/case/overrides.hpp"
#include "coupling/case/restart_identity.hpp"
#include "coupling/case/yaml_restrictions.hpp"

namespace isph {

double Case::min_porosity() const {
  double m = 1.0;
  for (const Region &r : regions)
    if (r.kind == RegionKind::porous) m = std::min(m, materials[r.material].porosity);
  return m;
}

double Case::porous_upstream_face(double y) const {
  double face = std::numeric_limits<double>::infinity();
  for (const Region &r : regions) {
    if (r.kind != RegionKind::porous) continue;
    const std::vector<Vec2> &v = r.polygon.vertices();
    for (std::size_t k = 0; k < v.size(); ++k) {
      const Vec2 &a = v[k], &b = v[(k + 1) % v.size()];
      if ((a.y() > y) == (b.y() > y)) continue;
      face = std::min(face, a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
    }
  }
  return face;
}

int Case::inlet_columns() const { return layers_or_auto(boundaries.inflow.value().layers); }

long Case::inlet_particles() const {
  const Inflow &in = boundaries.inflow.value();
  return std::max(1L, std::lround((in.end - in.start).norm() / isph.particle_spacing));
}

double Case::inflow_speed() const {
  return boundaries.inflow.value().unit_discharge / (static_cast<double>(inlet_particles()) * isph.particle_spacing);
}

double Case::reference_volume() const { return std::pow(isph.particle_spacing, dimension); }

double Case::smoothing_length() const {
  return isph.smoothing_ratio * std::pow(reference_volume() / min_porosity(), 1.0 / dimension);
}

double Case::neighbour_cell_size() const {
  return 2.0 * smoothing_length() * (1.0 + 0.5 * isph.neighbour_skin);
}

int Case::layers_for_support() const {
  // A small tolerance keeps an exact multiple (2h = k d_0) at k layers.
  return static_cast<int>(std::ceil(2.0 * smoothing_length() / isph.particle_spacing - 1e-9));
}

void Case::fail(const std::string &key_path, const std::string &message) const {
  // The key itself, else the first key of its block (a section has no location of its own), else
  // its nearest recorded ancestor, else the file.
  if (const auto it = locations.find(key_path); it != locations.end()) throw CaseError(it->second, key_path, message);
  const CaseLocation *first = nullptr;  // the earliest line in the file, else an override's text
  for (auto it = locations.lower_bound(key_path + "."); it != locations.end() && it->first.rfind(key_path + ".", 0) == 0; ++it)
    if (!first || (first->line == 0 && it->second.line > 0) || (it->second.line > 0 && it->second.line < first->line))
      first = &it->second;
  if (first) throw CaseError(*first, key_path, message);
  for (std::string path = key_path;;) {
    if (const auto it = locations.find(path); it != locations.end()) throw CaseError(it->second, key_path, message);
    const auto dot = path.rfind('.');
    if (dot == std::string::npos) break;
    path.resize(dot);
  }
  throw CaseError({file, 0, 0, {}}, key_path, message);
}

namespace {

std::string format_point(const Vec2 &p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

std::string format_box(const Box<2> &b) { return "[" + format_point(b.min) + ", " + format_point(b.max) + "]"; }

std::vector<std::string> names_of(const std::vector<Material> &materials) {
  std::vector<std::string> names;
  for (const Material &m : materials) names.push_back(m.name);
  return names;
}

std::vector<std::string> closure_names() {
  std::vector<std::string> names;
  for (const ResistanceClosure &c : resistance_closures()) names.push_back(c.name);
  return names;
}

Slip read_slip(const Field &f) { return f.choice({"no_slip", "free_slip"}) == "free_slip" ? Slip::free_slip : Slip::no_slip; }

/// Wall and buffer layers: ⌈2h/d_0⌉ is 2–4 (formulation §7); more than this is a mistake.
constexpr int max_layers = 64;

/// The least porosity accepted (see read_materials).
constexpr double least_porosity = 0.05;

/// Layers given as an integer, or 0 for auto.
int read_layers(const Field &f) { return f.defined() ? f.integer(1, max_layers) : 0; }

/// Vertex-by-vertex: each point of a list lies in the domain.
void require_inside(const Field &list, const std::vector<Vec2> &points, const Box<2> &domain) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!domain.contains(points[i], 1e-12))
      list.element(i).fail("point " + format_point(points[i]) + " lies outside the domain " + format_box(domain));
}

class CaseReader {
 public:
  CaseReader(CaseSource &source, const YAML::Node &root)
      : schema_(*source.schema), file_(source.file), root_(source, root, "", "", root.Mark()) {}

  Case read() {
    Case c;
    c.name = root_.get("name").string();
    c.description = root_.get("description").string();
    const Field dimension = root_.get("dimension");
    c.dimension = dimension.integer(2, 3);
    if (c.dimension == 3) dimension.fail("3-D cases are not supported yet; expected 2, found 3");
    if (c.dimension != 2) dimension.fail("expected 2, found " + dimension.found());

    const Field fluid = root_.section("fluid");
    c.fluid.density = fluid.get("density").positive();
    c.fluid.kinematic_viscosity = fluid.get("kinematic_viscosity").positive();
    c.gravity = root_.get("gravity").point();

    read_domain(c);
    read_materials(c);
    read_isph(c);
    read_contributed(c);
    read_regions(c);
    read_walls(c);
    read_boundaries(c);
    read_probes(c);
    read_measured(c);
    read_reference(c);
    check_consistency(c);
    return c;
  }

 private:
  void read_domain(Case &c) {
    const Field domain = root_.section("domain");
    c.domain.min = domain.get("min").point();
    const Field max = domain.get("max");
    c.domain.max = max.point();
    if (!(c.domain.max.array() > c.domain.min.array()).all())
      max.fail("expected a point above and to the right of domain.min " + format_point(c.domain.min) +
               ", found " + format_point(c.domain.max));
    c.periodic_x = domain.get("periodic_x").boolean();
    c.periodic_y = domain.get("periodic_y").boolean();
  }

  void read_materials(Case &c) {
    const Field materials = root_.section("materials");
    if (materials.entries().size() > Case::max_materials)
      materials.fail_at_key("at most " + std::to_string(Case::max_materials) + " materials are supported, found " +
                            std::to_string(materials.entries().size()));
    for (const Field &m : materials.entries()) {
      Material mat;
      mat.name = m.name();
      const Field porosity = m.get("porosity");
      mat.porosity = porosity.number();
      if (!(mat.porosity > 0.0 && mat.porosity <= 1.0))
        porosity.fail("expected a porosity in (0, 1], found " + porosity.found());
      // h = ratio (V_0/n)^(1/D) (formulation §7): below 0.05 the support would hold 20 times the
      // neighbours of clear water, and no granular medium of this model is that dense.
      if (mat.porosity < least_porosity)
        porosity.fail("a porosity of " + porosity.found() + " is below " + std::to_string(least_porosity).substr(0, 4) +
                      ": the smoothing length 1.2 (V_0/n)^(1/D) would exceed 5 d_0");
      mat.d50 = m.get("d50").positive();
      const Field resistance = m.section("resistance");
      mat.closure = find_resistance_closure(resistance.get("closure").choice(closure_names()));
      mat.parameters = mat.closure->defaults;
      if (const Field alpha = resistance.get("alpha"); alpha.defined()) mat.parameters.alpha = alpha.positive();
      if (const Field beta = resistance.get("beta"); beta.defined()) mat.parameters.beta = beta.nonnegative();
      c.materials.push_back(mat);
    }
  }

  void read_regions(Case &c) {
    for (const Field &r : root_.section("regions").entries()) {
      Region region;
      region.name = r.name();
      const std::string kind = r.get("kind").choice({"fluid", "porous", "wall"});
      region.kind = kind == "fluid" ? RegionKind::fluid : kind == "porous" ? RegionKind::porous : RegionKind::wall;

      const Field polygon = r.get("polygon");
      const std::vector<Vec2> vertices = polygon.points(3);
      region.polygon = Polygon(vertices);
      if (auto defect = region.polygon.defect()) polygon.fail(*defect);
      require_inside(polygon, vertices, c.domain);

      const Field material = r.get("material");
      if (region.kind == RegionKind::porous) {
        if (!material.defined()) r.fail_at_key("a porous region needs a material (key 'material')");
        const std::string name = material.string();
        const std::vector<std::string> names = names_of(c.materials);
        const auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end()) {
          const std::string guess = did_you_mean(name, names);
          material.fail("no material named '" + name + "' in materials" +
                        (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
        }
        region.material = static_cast<int>(it - names.begin());
      } else if (material.defined()) {
        material.fail("only porous regions have a material; this region is " + kind);
      }

      const Field layers = r.get("layers");
      const Field slip = r.get("slip");
      if (region.kind == RegionKind::wall) {
        region.wall_layers = read_layers(layers);
        region.slip = read_slip(slip);
      } else {
        if (layers.defined()) layers.fail("only wall regions have layers; this region is " + kind);
        if (r.has("slip")) slip.fail("only wall regions have a slip condition; this region is " + kind);
      }
      c.regions.push_back(region);
    }
  }

  void read_walls(Case &c) {
    for (const Field &w : root_.section("walls").entries()) {
      Wall wall;
      wall.name = w.name();
      const Field polyline = w.get("polyline");
      const std::vector<Vec2> vertices = polyline.points(2);
      wall.polyline = Polyline(vertices);
      if (auto defect = wall.polyline.defect()) polyline.fail(*defect);
      require_inside(polyline, vertices, c.domain);
      wall.layers = read_layers(w.get("layers"));
      wall.fluid_on_left = w.get("fluid_side").choice({"left", "right"}) == "left";
      wall.slip = read_slip(w.get("slip"));
      c.walls.push_back(wall);
    }
  }

  void read_boundaries(Case &c) {
    const Field b = root_.section("boundaries");
    if (b.has("inflow")) {
      const Field in = b.section("inflow");
      Inflow inflow;
      const Field segment = in.get("segment");
      const std::vector<Vec2> ends = segment.points(2);
      if (ends.size() != 2) segment.fail("expected a segment [[x, y], [x, y]], found " + segment.found());
      if ((ends[1] - ends[0]).norm() == 0.0) segment.fail("the inlet segment has zero length");
      require_inside(segment, ends, c.domain);
      inflow.start = ends[0];
      inflow.end = ends[1];
      inflow.unit_discharge = in.get("unit_discharge").positive();
      inflow.layers = read_layers(in.get("layers"));
      inflow.max_velocity = in.get("max_velocity").positive();
      c.boundaries.inflow = inflow;
    }
    if (b.has("outflow")) {
      const Field x = b.section("outflow").get("x");
      const double value = x.number();
      if (value <= c.domain.min.x() || value >= c.domain.max.x())
        x.fail("expected an abscissa inside the domain (" + std::to_string(c.domain.min.x()) + ", " +
               std::to_string(c.domain.max.x()) + "), found " + x.found());
      c.boundaries.outflow = Outflow{value};
    }
    // A level is the elevation of still water against the domain: above its top there is no water to stand.
    const auto level_in_domain = [&](const Field &level) {
      const double value = level.nonnegative();
      if (value > c.domain.max.y()) {
        std::ostringstream m;
        m << "the level " << value << " m lies above the top of the domain (y = " << c.domain.max.y()
          << " m); raise domain.max or lower the level";
        level.fail(m.str());
      }
      return value;
    };
    if (const Field level = b.get("reservoir_level"); level.defined()) c.boundaries.reservoir_level = level_in_domain(level);
    c.boundaries.tailwater_level = level_in_domain(b.get("tailwater_level"));
  }

  void read_probes(Case &c) {
    const Field probes = root_.section("probes");
    for (const Field &p : probes.section("points").entries()) {
      const Vec2 position = p.point();
      if (!c.domain.contains(position, 1e-12))
        p.fail("probe " + format_point(position) + " lies outside the domain " + format_box(c.domain));
      c.probe_points.push_back({p.name(), position});
    }
    for (const Field &s : probes.section("stations").entries()) {
      const double x = s.number();
      if (x < c.domain.min.x() || x > c.domain.max.x())
        s.fail("gauge station x = " + s.found() + " lies outside the domain " + format_box(c.domain));
      c.gauge_stations.push_back({s.name(), x});
    }
  }

  void read_measured(Case &c) {
    const Field m = root_.section("measured");
    const Field profiles = m.section("profiles");
    if (!profiles.defined()) {
      if (m.defined()) m.fail_at_key("expected measured.profiles: the data the other keys of this section refer to");
      return;
    }
    MeasuredData d;
    const std::filesystem::path folder = std::filesystem::path(file_).parent_path();
    for (const Field &p : profiles.entries()) {
      const Field time = p.get("time");
      const double t = time.nonnegative();
      const Field file = p.get("file");
      const std::string name = file.string();
      if (name.empty()) file.fail("expected the path of a data file, found an empty string");
      for (std::size_t k = 0; k < d.profiles.size(); ++k)
        if (d.profiles[k].time == t) time.fail("profile '" + d.profiles[k].name + "' has the same time, " + time.found() + " s");
      d.profiles.push_back({p.name(), t, (folder / name).lexically_normal().string()});
    }
    if (d.profiles.empty()) profiles.fail_at_key("expected at least one profile");
    std::sort(d.profiles.begin(), d.profiles.end(), [](const auto &a, const auto &b) { return a.time < b.time; });

    const Field gauge = m.get("gauge");
    if (gauge.defined()) {
      d.gauge = gauge.string();
      std::vector<std::string> names;
      for (const GaugeStation &s : c.gauge_stations) names.push_back(s.name);
      if (std::find(names.begin(), names.end(), d.gauge) == names.end()) {
        const std::string guess = did_you_mean(d.gauge, names);
        gauge.fail("expected the name of a probes.stations entry, found '" + d.gauge + "'" +
                   (guess.empty() ? std::string() : " (did you mean '" + guess + "'?)"));
      }
    }
    d.score_from = m.get("score_from").nonnegative();
    const Field to = m.get("score_to");
    d.score_to = to.defined() ? to.nonnegative() : d.profiles.back().time;
    if (d.score_to < d.score_from)
      (to.defined() ? to : m.get("score_from")).fail("the scoring window [" + std::to_string(d.score_from) + ", " +
                                                   std::to_string(d.score_to) + "] s is empty");
    d.rms_target = m.get("rms_target").positive();
    c.measured = std::move(d);
  }

  void read_isph(Case &c) {
    const Field s = root_.section("isph");
    IsphSettings &i = c.isph;
    i.particle_spacing = s.get("particle_spacing").positive();
    const Field skeleton = s.get("skeleton_spacing");
    i.skeleton_spacing = skeleton.defined() ? skeleton.positive() : 0.5 * i.particle_spacing;
    i.smoothing_ratio = s.get("smoothing_ratio").positive();
    const Field origin = s.get("lattice_origin");
    i.lattice_origin = origin.point();
    // Particles sit at origin + (k + ½) d: an origin far from the domain loses the digits of d.
    if (((i.lattice_origin - c.domain.min).cwiseAbs().array() > 1e6 * i.particle_spacing).any())
      origin.fail("the lattice origin " + format_point(i.lattice_origin) + " lies more than 10^6 particle spacings from the domain; "
                  "positions origin + (k + ½) d_0 would lose digits (put it in or next to the domain)");
    i.neighbour_skin = s.get("neighbour_skin").nonnegative();
    i.reorder_interval = s.get("reorder_interval").integer(1, max_reorder_interval);
    i.divergence_check_interval = s.get("divergence_check_interval").integer(1, 1000000);
    const Field cfl = s.get("cfl");
    i.cfl = cfl.positive();
    if (i.cfl > 1.0) cfl.fail("expected a Courant number in (0, 1], found " + cfl.found());
    i.dt_max = s.get("dt_max").positive();
    i.end_time = s.get("end_time").positive();
    const Field output = s.get("output_interval");
    i.output_interval = output.defined() ? output.positive() : i.end_time / 100.0;
    const Field checkpoint = s.get("checkpoint_interval");
    i.checkpoint_interval = checkpoint.defined() ? checkpoint.positive() : 10.0 * i.output_interval;
    const Field probe = s.get("probe_interval");
    i.probe_interval = probe.defined() ? probe.positive() : std::min(0.1, i.output_interval);
    i.volume_variation = s.get("volume_variation").boolean();
    i.phi_weighted_viscosity = s.get("viscous_form").choice({"phi_weighted", "plain"}) == "phi_weighted";
    i.skeleton_sums = s.get("skeleton_sums").choice({"table", "direct"}) == "direct" ? SkeletonSums::direct
                                                                                  : SkeletonSums::table;
    i.initial_state = s.get("initial_state").choice({"regions", "seepage"}) == "seepage" ? InitialState::seepage
                                                                                       : InitialState::regions;
    const Field steady = s.section("steady_state");
    const Field window = steady.get("window");
    i.steady_state.window = window.positive();
    if (root_.section("boundaries").has("inflow") && i.steady_state.window < 10.0 * i.probe_interval)
      window.fail("a steady-state window of " + window.found() + " s holds fewer than 10 probe records (isph.probe_interval = " +
                  std::to_string(i.probe_interval) + " s); lengthen it");
    i.steady_state.tolerance = steady.get("tolerance").positive();
    const Field discharge = steady.get("discharge_tolerance");
    i.steady_state.discharge_tolerance = discharge.positive();
    if (i.steady_state.discharge_tolerance >= 1.0) discharge.fail("expected a fraction below 1, found " + discharge.found());
    i.steady_state.stop = steady.get("stop").boolean();

    const Field fs = s.section("free_surface");
    i.free_surface.offset_dirichlet = fs.get("dirichlet").choice({"offset", "zero"}) == "offset";
    auto fraction = [](const Field &f) {
      const double v = f.positive();
      if (v > 1.0) f.fail("expected a threshold in (0, 1], found " + f.found());
      return v;
    };
    i.free_surface.eigenvalue_threshold = fraction(fs.get("eigenvalue_threshold"));
    i.free_surface.shepard_threshold = fraction(fs.get("shepard_threshold"));
    i.free_surface.isolated_threshold = fraction(fs.get("isolated_threshold"));
    const Field band = fs.get("band_eigenvalue");
    i.free_surface.band_eigenvalue = band.nonnegative();
    if (i.free_surface.band_eigenvalue >= 1.0) band.fail("expected an eigenvalue threshold below 1, found " + band.found());

    const Field ppe = s.section("ppe");
    const Field solver = ppe.get("solver");
    i.ppe.solver = solver.choice({"bicgstab", "gmres", "cg"});
    if (i.ppe.solver == "cg")
      solver.fail("cg needs a symmetric matrix, and the PPE is not symmetric: the wall pressure extrapolation "
                  "substitutes fluid pressures into the rows next to walls, and pinned pressure levels replace rows "
                  "but not columns (formulation §13.2, docs/architecture.md); use gmres or bicgstab");
    i.ppe.preconditioner = ppe.get("preconditioner").choice({"amg", "jacobi"});
    const Field tolerance = ppe.get("tolerance");
    i.ppe.tolerance = tolerance.positive();
    if (i.ppe.tolerance >= 1.0) tolerance.fail("expected a relative tolerance below 1, found " + tolerance.found());
    i.ppe.max_iterations = ppe.get("max_iterations").integer(1, 100000);
    i.ppe.consistency_correction = ppe.get("consistency_correction").boolean();
    const Field rebuild = ppe.get("amg_rebuild_factor");
    i.ppe.amg_rebuild_factor = rebuild.positive();
    if (i.ppe.amg_rebuild_factor < 1.0) rebuild.fail("expected a factor >= 1, found " + rebuild.found());
  }

  /// The leaf at a dotted path below `parent` (recursive: assigning a Field would assign through
  /// yaml-cpp's reference semantics and overwrite the tree).
  static Field leaf(const Field &parent, const std::string &path) {
    const std::size_t dot = path.find('.');
    if (dot == std::string::npos) return parent.get(path);
    return leaf(parent.section(path.substr(0, dot)), path.substr(dot + 1));
  }

  /// The keys a solver component contributed to the schema (the particle solver's schemes), read
  /// by their declared type and range into IsphSettings::schemes.
  void read_contributed(Case &c) {
    for (const KeySpec &k : schema_.contributed()) {
      const std::string path(k.path);
      const Field f = leaf(root_, path);
      if (k.type == "boolean") {
        c.isph.schemes.set(path, f.boolean());
      } else if (k.type == "number") {
        const double v = f.number();
        if (!k.range.contains(v))
          f.fail("expected " + std::string(k.range.what) + " in " + k.range.interval() +
                 (k.range.note.empty() ? "" : " " + std::string(k.range.note)) + ", found " + f.found());
        c.isph.schemes.set(path, v);
      } else if (k.type == "choice") {
        std::vector<std::string> options;
        for (std::size_t a = 0, b; a <= k.choices.size(); a = b + 1) {
          b = std::min(k.choices.find('|', a), k.choices.size());
          options.emplace_back(k.choices.substr(a, b - a));
        }
        c.isph.schemes.set(path, f.choice(options));
      } else {
        throw std::logic_error("contributed case key " + path + " has a type the loader cannot read: " + std::string(k.type));
      }
    }
  }

  void read_reference(Case &c) {
    const Field s = root_.section("reference");
    ReferenceSettings &r = c.reference;
    const Field degree = s.get("degree");
    r.degree = degree.integer(1, 4);
    const Field mesh_size = s.get("mesh_size");
    if (mesh_size.defined()) {
      r.mesh_size = mesh_size.positive();
    } else {
      Box<2> extent{c.domain.max, c.domain.min};
      bool any = false;
      for (const Region &region : c.regions)
        if (region.kind == RegionKind::porous) {
          const Box<2> b = region.polygon.bounding_box();
          extent.min = extent.min.cwiseMin(b.min);
          extent.max = extent.max.cwiseMax(b.max);
          any = true;
        }
      r.mesh_size = (any ? extent.extent().maxCoeff() : c.domain.extent().maxCoeff()) / 40.0;
    }
    r.global_refinements = s.get("global_refinements").integer(0, 12);
    r.adaptive_cycles = s.get("adaptive_cycles").integer(0, 20);
    const Field tolerance = s.get("tolerance");
    r.tolerance = tolerance.positive();
    if (r.tolerance >= 1.0) tolerance.fail("expected a relative tolerance below 1, found " + tolerance.found());
    r.max_iterations = s.get("max_iterations").integer(1, 100000);
    r.porosity = s.get("porosity").choice({"sharp", "particle_kernel"}) == "particle_kernel"
                     ? ReferenceSettings::Porosity::particle_kernel
                     : ReferenceSettings::Porosity::sharp;

    // Regularisation and continuation (seepage-reference §3.4, §4.1): ε in (0, 1], δ > 0, both
    // shrinking from start to end; δ defaults to 4 cells of the initial mesh and to one cell of the
    // last cycle at the phreatic line (which every adaptive cycle refines).
    const double cell = r.mesh_size / std::pow(2.0, r.global_refinements);
    const double last_cell = cell / std::pow(2.0, r.adaptive_cycles);
    const Field eps_start = s.get("epsilon_start"), eps_end = s.get("epsilon_end");
    r.epsilon_start = eps_start.positive();
    if (r.epsilon_start > 1.0) eps_start.fail("expected a residual conductivity in (0, 1], found " + eps_start.found());
    r.epsilon_end = eps_end.positive();
    if (r.epsilon_end > r.epsilon_start)
      eps_end.fail("expected a value not above epsilon_start = " + eps_start.found() + ", found " + eps_end.found());
    const Field d_start = s.get("delta_start"), d_end = s.get("delta_end");
    r.delta_start = d_start.defined() ? d_start.positive() : 4.0 * cell;
    r.delta_end = d_end.defined() ? d_end.positive() : std::min(last_cell, r.delta_start);
    if (r.delta_end > r.delta_start)
      (d_end.defined() ? d_end : d_start)
          .fail("expected delta_end ≤ delta_start, found delta_end = " + std::to_string(r.delta_end) +
                " m and delta_start = " + std::to_string(r.delta_start) + " m");
    const std::string ramp = s.get("ramp").choice({"centred", "linear_centred", "linear_below"});
    r.ramp = ramp == "centred"          ? ReferenceSettings::Ramp::centred
             : ramp == "linear_centred" ? ReferenceSettings::Ramp::linear_centred
                                        : ReferenceSettings::Ramp::linear_below;
    r.continuation_steps = s.get("continuation_steps").integer(1, 1000);
    r.active_set_c0 = s.get("active_set_c0").positive();
    r.max_active_set_iterations = s.get("max_active_set_iterations").integer(1, 100000);
    const Field fraction = s.get("refine_fraction");
    r.refine_fraction = fraction.positive();
    if (r.refine_fraction >= 1.0) fraction.fail("expected a fraction in (0, 1), found " + fraction.found());
    const Field discharge = s.get("discharge_tolerance");
    r.discharge_tolerance = discharge.positive();
    if (r.discharge_tolerance >= 0.1) discharge.fail("expected a relative tolerance below 0.1, found " + discharge.found());
  }

  void check_consistency(const Case &c) {
    check_time_step_floor(c);
    const Field regions = root_.section("regions");
    // Porous zones must not overlap (a point belongs to one material), nor may fluid regions (a
    // point holds one particle). A fluid region may overlap porous ones: water initially in the pores.
    for (std::size_t j = 0; j < c.regions.size(); ++j) {
      const Region &b = c.regions[j];
      if (b.kind == RegionKind::wall) continue;
      for (std::size_t i = 0; i < j; ++i) {
        const Region &a = c.regions[i];
        if (a.kind != b.kind) continue;
        const double overlap = a.polygon.overlap_area(b.polygon);
        if (overlap > 1e-9 * std::min(a.polygon.area(), b.polygon.area())) {
          const char *kind = b.kind == RegionKind::porous ? "porous" : "fluid";
          std::ostringstream s;
          s << "overlaps " << kind << " region '" << a.name << "' by " << overlap << " m²; " << kind
            << " regions must not overlap (cut one out of the other)";
          regions.section(b.name).get("polygon").fail(s.str());
        }
      }
    }
    // Walls must be at least one kernel support thick, or the wall pressure and the fluid's kernel
    // sums near the wall are truncated (formulation §13.1).
    const double support = 2.0 * c.smoothing_length();
    auto check_layers = [&](const Field &layers, int n) {
      if (n == 0 || n * c.isph.particle_spacing >= support - 1e-12) return;
      std::ostringstream s;
      s << n << " layers of d_0 = " << c.isph.particle_spacing << " m are " << n * c.isph.particle_spacing
        << " m thick, less than the kernel support 2h = " << support << " m; use at least "
        << c.layers_for_support() << " (or auto)";
      layers.fail(s.str());
    };
    for (const Wall &w : c.walls) check_layers(root_.section("walls").section(w.name).get("layers"), w.layers);
    for (const Region &r : c.regions)
      if (r.kind == RegionKind::wall) check_layers(regions.section(r.name).get("layers"), r.wall_layers);
    if (c.boundaries.inflow)
      check_layers(root_.section("boundaries").section("inflow").get("layers"), c.boundaries.inflow->layers);

    // A periodic direction wraps the lattice onto itself: the period must hold whole spacings.
    for (int axis = 0; axis < 2; ++axis) {
      if (!(axis == 0 ? c.periodic_x : c.periodic_y)) continue;
      const double d0 = c.isph.particle_spacing;
      const double cells = (c.domain.max[axis] - c.domain.min[axis]) / d0;
      const double shift = (c.domain.min[axis] - c.isph.lattice_origin[axis]) / d0;
      if (std::abs(cells - std::round(cells)) > 1e-9 * cells ||
          std::abs(shift - std::round(shift)) > 1e-9 * std::max(1.0, std::abs(shift)))
        root_.section("domain").get(axis == 0 ? "periodic_x" : "periodic_y").fail(
            "a periodic direction needs a period (domain.max − domain.min) that is a whole number of particle "
            "spacings, starting on the lattice (domain.min − lattice_origin a multiple of d_0)");
    }

    // The neighbour search wraps a periodic direction onto itself: it must hold three cells of the
    // search radius, or a particle would meet the same neighbour through two images.
    for (int axis = 0; axis < 2; ++axis) {
      if (!(axis == 0 ? c.periodic_x : c.periodic_y)) continue;
      const double length = c.domain.max[axis] - c.domain.min[axis], cell = c.neighbour_cell_size();
      if (std::floor(length / cell) < 3) {
        std::ostringstream s;
        s << "the periodic " << (axis == 0 ? "x" : "y") << " direction is " << length
          << " m long, less than three neighbour cells of 2h + skin = " << cell << " m; make domain.max."
          << (axis == 0 ? "x" : "y") << " − domain.min." << (axis == 0 ? "x" : "y") << " at least " << 3 * cell
          << " m (or refine isph.particle_spacing: the cells scale with h)";
        root_.section("domain").get("max").fail(s.str());
      }
    }

    check_open_boundaries(c);

    const bool has_water = c.boundaries.inflow.has_value() ||
                           std::any_of(c.regions.begin(), c.regions.end(),
                                       [](const Region &r) { return r.kind == RegionKind::fluid; });
    if (!has_water)
      root_.section("regions").fail_at_key("the case has no water: add a region of kind fluid or boundaries.inflow");
  }

  /// The inlet velocity below its limit, the outflow plane downstream of the inlet (formulation §14).
  void check_open_boundaries(const Case &c) const {
    const Field b = root_.section("boundaries");
    if (c.boundaries.inflow) {
      const Inflow &in = *c.boundaries.inflow;
      const double u_in = c.inflow_speed();
      if (u_in > in.max_velocity) {
        std::ostringstream s;
        s << "q = " << in.unit_discharge << " m²/s through the " << (in.end - in.start).norm()
          << " m inlet needs U_in = " << u_in << " m/s, above the stable limit boundaries.inflow.max_velocity = "
          << in.max_velocity << " m/s (formulation §14.2); lengthen the inlet segment";
        b.section("inflow").get("unit_discharge").fail(s.str());
      }
    }
    if (c.boundaries.inflow) {
      // A wall that continues the inlet must have its fluid on the inlet's fluid side: an inlet
      // given the wrong way round would push the water into the wall's solid side.
      const Inflow &in = *c.boundaries.inflow;
      const Vec2 inlet_normal = in.normal();
      const double near = 0.5 * c.isph.particle_spacing;
      for (const Wall &w : c.walls) {
        const std::vector<Vec2> &v = w.polyline.vertices();
        for (std::size_t k = 0; k + 1 < v.size(); ++k) {
          const bool touches = (v[k] - in.start).norm() < near || (v[k] - in.end).norm() < near ||
                               (v[k + 1] - in.start).norm() < near || (v[k + 1] - in.end).norm() < near;
          if (!touches) continue;
          const Vec2 d = (v[k + 1] - v[k]).normalized();
          const Vec2 fluid_side = (w.fluid_on_left ? 1.0 : -1.0) * left_normal(d);
          if (fluid_side.dot(inlet_normal) < -0.5)
            b.section("inflow").get("segment").fail(
                "the inlet's fluid side (the left of [start, end]) faces the solid side of wall '" + w.name +
                "', which continues it; the inlet is not on the fluid side of the wall: swap its end points");
        }
      }
    }
    if (c.boundaries.inflow && c.boundaries.outflow) {
      const Inflow &in = *c.boundaries.inflow;
      const double inlet_x = std::max(in.start.x(), in.end.x());
      if (c.boundaries.outflow->x <= inlet_x) {
        std::ostringstream s;
        s << "the outflow plane x = " << c.boundaries.outflow->x << " m lies upstream of the inlet (x = " << inlet_x
          << " m); fluid enters at the inlet and leaves downstream of it";
        b.section("outflow").get("x").fail(s.str());
      }
    }
  }

  /// Every bound of Δt (formulation §15) that does not depend on the flow, and every interval, at
  /// or above IsphSettings::time_step_floor(): a run cannot freeze simulated time or spin in its schedule.
  void check_time_step_floor(const Case &c) {
    const double floor = c.isph.time_step_floor();
    std::ostringstream bound;
    bound << " the time-step floor 1e-9 isph.end_time = " << floor << " s (a run of more than 10^9 steps)";
    const Field s = root_.section("isph");
    if (c.isph.dt_max < floor) s.get("dt_max").fail("Δt_max = " + s.get("dt_max").found() + " s is below" + bound.str());
    for (const auto &[key, interval] : {std::pair<const char *, double>{"output_interval", c.isph.output_interval},
                                        {"probe_interval", c.isph.probe_interval},
                                        {"checkpoint_interval", c.isph.checkpoint_interval}}) {
      if (interval < floor) {
        std::ostringstream m;
        m << "an interval of " << interval << " s is below" << bound.str();
        (s.has(key) ? s.get(key) : s.get("end_time")).fail(m.str());
      }
    }
    const double h = c.smoothing_length(), g = c.gravity.stableNorm();
    if (g > 0.0 && 0.25 * std::sqrt(h / g) < floor) {
      std::ostringstream m;
      m << "|g| = " << g << " m/s² limits Δt to 0.25 (h/|g|)^(1/2) = " << 0.25 * std::sqrt(h / g) << " s, below" << bound.str();
      root_.get("gravity").fail(m.str());
    }
    if (0.125 * h * h / c.fluid.kinematic_viscosity < floor) {
      std::ostringstream m;
      m << "ν limits Δt to 0.125 h²/ν = " << 0.125 * h * h / c.fluid.kinematic_viscosity << " s, below" << bound.str();
      root_.section("fluid").get("kinematic_viscosity").fail(m.str());
    }
  }

  const CaseSchema &schema_;
  std::string file_;  ///< the case file, for paths given relative to it
  Field root_;
};

/// A case file is a few kilobytes; this bounds what a device or a wrong path can make us read.
constexpr std::uintmax_t max_case_file_bytes = 4u << 20;

std::string read_file(const std::string &file) {
  const auto refuse = [&](const std::string &why) { throw CaseError({file, 0, 0, {}}, "", why); };
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(file, ec);
  if (ec) refuse("cannot read the case file: " + ec.message());
  if (std::filesystem::is_directory(status)) refuse("is a directory, not a case file (give the case.yaml inside it)");
  if (!std::filesystem::is_regular_file(status)) refuse("is not a regular file; a case is a YAML file");
  if (std::filesystem::file_size(file, ec) > max_case_file_bytes)
    refuse("is larger than " + std::to_string(max_case_file_bytes >> 20) + " MiB; a case file is a few kilobytes (data tables are separate files)");
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse(std::string("cannot read the case file: ") + std::strerror(errno));
  std::string text(max_case_file_bytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_case_file_bytes) refuse("grew beyond " + std::to_string(max_case_file_bytes >> 20) + " MiB while being read");
  return text;
}

}  // namespace

Case load_case_from_text(const std::string &yaml, const std::string &file, const std::vector<std::string> &overrides,
                         const CaseSchema &schema) {
  CaseSource source;
  source.schema = &schema;
  source.file = file;
  YAML::Node root;
  check_yaml_restrictions(yaml, source);  // also: one document at most
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException &e) {
    throw CaseError(source.locate("", e.mark), "", "invalid YAML: " + e.msg);
  }
  if (root.IsNull() || !root.IsDefined()) root = YAML::Node(YAML::NodeType::Map);
  for (const std::string &o : overrides) apply_override(root, o, source);
  check_keys_against_schema(source, root);
  Case c = CaseReader(source, root).read();
  c.file = file;
  c.restart_identity = restart_identity(root);
  c.locations = std::move(source.locations);
  check_all_keys_consumed(source, root);
  return c;
}

Case load_case(const std::string &file, const std::vector<std::string> &overrides, const CaseSchema &schema) {
  return load_case_from_text(read_file(file), file, overrides, schema);
}

}  // namespace isph
