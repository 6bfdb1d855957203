#include "isph/projection/step_description.hpp"

#include <sstream>

#include "isph/schemes/registry.hpp"

namespace isph {

namespace {

std::string method(const SchemeInfo &info) {
  return std::string(info.name) + ": " + std::string(info.method) + " — " + std::string(info.citation) + " (" +
         std::string(info.formulation) + ")";
}

/// The active schemes of a role, or the role's default if none is active and it has one.
std::vector<std::string> methods_of(const Case &c, SchemeRole role, const std::string &fallback = "") {
  std::vector<std::string> m;
  for (const SchemeEntry &e : scheme_registry())
    if (e.info.role == role && e.active(c.isph.schemes)) m.push_back(method(e.info));
  if (m.empty() && !fallback.empty()) m.push_back(fallback);
  return m;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::vector<StageDescription> describe_step(const Case &c) {
  const IsphSettings &s = c.isph;
  const bool porous = !c.materials.empty();
  std::vector<StageDescription> d;
  d.push_back({"neighbours", "formulation §7; §11 step 1",
               {"cell list and Verlet list, radius 2h + " + number(s.neighbour_skin) + " h, re-sorted by Morton key " +
                std::to_string(s.reorder_interval) + " steps after the last re-sort (an open boundary's exchange re-sorts too)",
                "between builds, only the lists near particles that moved half the skin are renewed (with twice the skin)"}});
  if (porous)
    d.push_back({"porous state", "formulation §3–§5, §10.1",
                 {"φ, Dφ/Dt and V = V_0/φ by summation over the skeleton — the method paper, Eqs. 7, 8, 17" +
                      std::string(s.volume_variation ? "" : " (constant volume V_0: volume_variation false)"),
                  s.skeleton_sums == SkeletonSums::table
                      ? "the skeleton sums tabulated once on a grid of spacing h/16 and read by bicubic Hermite "
                        "interpolation, |Δφ| ≤ 1e-5 checked at set-up (skeleton_sums: table)"
                      : "the skeleton sums over each fluid particle's skeleton points every step (skeleton_sums: direct)",
                  "drag c1, c2 from the closure of each material, blended by skeleton share (formulation §3.2, §3.6)"}});
  d.push_back({"walls", "formulation §13.2",
               {"pressure extrapolated to wall particles and substituted into the PPE — Adami, Hu & Adams (2012), "
                "J. Comput. Phys. 231:7057 (option B, V-weighted)",
                "wall as a mirror of the fluid for the surface normal [derived]"}});
  auto gc = methods_of(c, SchemeRole::gradient_correction, "no gradient correction (L = I)");
  gc.insert(gc.begin(), "Shepard sum Γ_i, matrix B_i and λ_min(B_i) (formulation §9.4, §12.3), in the same pass over "
                        "the pairs as the velocity divergence (HS, ECS) and, at state k, the predictor's viscous sum");
  d.push_back({"kernel sums and GC", "formulation §9.4", gc});
  auto predictor = std::vector<std::string>{
      std::string(s.phi_weighted_viscosity ? "viscous term (ν/φ)∇·(φ∇u) (formulation §10.2)"
                                           : "viscous term ν∇²u, Morris, Fox & Zhu (1997)") +
      ", gravity" + (porous ? ", point-implicit drag (formulation §3.5, porous/drag.hpp)" : "")};
  d.push_back({"predictor", "formulation §11 step 4", predictor});
  d.push_back({"free surface", "formulation §12.4",
               {"λ_min(B_i) < " + number(s.free_surface.eigenvalue_threshold) + " and Γ/Γ_lat < " +
                    number(s.free_surface.shepard_threshold) + ", or fewer than half the lattice neighbours, then the "
                    "scan region — Marrone et al. (2010), J. Comput. Phys. 229:3652; isolated if λ_min ≤ " +
                    number(s.free_surface.isolated_threshold),
                std::string(s.free_surface.offset_dirichlet ? "offset Dirichlet pressure [derived]" : "p = 0 on the surface") +
                    (s.free_surface.band_eigenvalue > 0 ? ", surface band [derived]" : "")}});
  auto source = methods_of(c, SchemeRole::divergence_estimate,
                           "density invariance — Shao & Lo (2003), Adv. Water Resour. 26:787 (HS off)");
  if (s.volume_variation && porous) source.push_back("(1/φ) Dφ/Dt — the method paper, Eq. 12 (formulation §8.2)");
  for (const std::string &m : methods_of(c, SchemeRole::ppe_source)) source.push_back(m);
  d.push_back({"PPE source", "formulation §8.2", source});
  auto assembly = methods_of(c, SchemeRole::laplacian,
                             "Laplacian of Morris, Fox & Zhu (1997), J. Comput. Phys. 136:214 (HL off)");
  if (s.ppe.consistency_correction) assembly.push_back("first-moment consistency correction [derived]");
  d.push_back({"PPE assembly", "formulation §8.5", assembly});
  d.push_back({"PPE solve", "formulation §8.5",
               {s.ppe.solver + " with " + (s.ppe.preconditioner == "amg" ? "hypre BoomerAMG" : "Jacobi") +
                ", relative tolerance " + number(s.ppe.tolerance)}});
  d.push_back({"corrector", "formulation §10.3",
               {std::string("Taylor-consistent pressure gradient") + (porous ? ", drag-consistent" : "")}});
  d.push_back({"velocity correction", "formulation §11 step 8", methods_of(c, SchemeRole::velocity_correction, "none")});
  d.push_back({"divergence error (diagnostic)", "formulation §2.4",
               {"max |∇·u + (1/φ) Dφ/Dt| Δt over interior fluid particles, every " +
                std::to_string(s.divergence_check_interval) + (s.divergence_check_interval == 1 ? " step" : " steps")}});
  d.push_back({"time step", "formulation §15",
               {"Δt = min(" + number(s.cfl) + " d_0/max|u|, " + number(s.dt_max) + " s, 0.125 h²/ν, 0.25 √(h/|g|))"}});
  return d;
}

}  // namespace isph
