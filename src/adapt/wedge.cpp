// The moving-bottom demo of the paper's Fig. 5 (see wedge.hpp).
#include "adapt/wedge.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "adapt/constraints.hpp"
#include "base/error.hpp"
#include "base/log.hpp"
#include "mesh/check.hpp"
#include "mesh/classify.hpp"
#include "mesh/generate.hpp"

namespace lamina {

const char* to_string(WedgeProfile p) { return p == WedgeProfile::Sine ? "sine" : "parabola"; }

double wedge_profile(WedgeProfile p, double a, double x, double x0, double x1) {
  const double t = (x - x0) / (x1 - x0);
  if (t <= 0 || t >= 1) return 0;  // exactly 0 at the ends (sin(pi) is not)
  return p == WedgeProfile::Sine ? a * std::sin(M_PI * t) : 4 * a * t * (1 - t);
}

Mesh make_wedge_box(const WedgeOptions& o) { return generate_box(o.nx, o.ny, o.nz, o.lower, o.upper); }

WedgeStepReport move_bottom(Mesh& m, WedgeProfile profile, double amplitude, const WedgeOptions& o,
                            const std::string& name) {
  WedgeStepReport r;
  r.name = name.empty() ? std::string(to_string(profile)) : name;
  r.profile = profile;
  r.amplitude = amplitude;
  r.tets_before = m.num_live_tets();
  classify_vertices(m);
  const std::vector<MoveConstraint> vert2constraint = vertex_constraints(m);
  const std::vector<Index> bottom = surface_vertices(m, o.bottom_tag);
  std::vector<std::pair<Index, Vec3>> targets;
  for (Index v : bottom) {
    const Vec3 p = m.point(v);
    const Vec3 target{p[0], p[1], o.lower[2] + wedge_profile(profile, amplitude, p[0], o.lower[0], o.upper[0])};
    if (target != p && vert2constraint[v].motion != Motion::Corner) targets.emplace_back(v, target);
  }
  r.bottom_vertices = static_cast<Index>(targets.size());
  Reinserter reinserter(m, o.reinsert);
  for (const auto& [v, target] : targets) {
    if (!m.vert_alive(v)) {
      r.status.add(Status::Topology);  // swallowed by a neighbour's cavity (not expected: it is on the surface)
      continue;
    }
    const Status s = reinserter.move(v, target, vert2constraint[v]);
    r.status.add(s);
    if (s != Status::Applied)
      log::debug("wedge ", r.name, ": vertex ", v, " at (", m.point(v)[0], ", ", m.point(v)[1], ", ", m.point(v)[2],
                 ") declined: ", to_string(s));
    if (s == Status::Applied) {
      ++r.applied;
      r.largest_cavity = std::max(r.largest_cavity, reinserter.last_cavity_size());
    }
  }
  for (const auto& [v, target] : targets) r.on_profile += m.vert_alive(v) && m.point(v) == target;
  r.removed_vertices = reinserter.stats().removed_vertices;
  r.steiner_points = reinserter.stats().steiner_points;
  r.tets_after = m.num_live_tets();
  const ValidityReport check = check_mesh(m);
  r.valid = check.ok();
  if (!r.valid) r.validity = check.summary();
  log::info("wedge ", r.name, ": ", r.summary());
  return r;
}

std::string WedgeStepReport::summary() const {
  std::ostringstream os;
  os << name << " (" << to_string(profile) << ", a = " << amplitude << "): " << applied << "/" << bottom_vertices
     << " moves applied (" << status.summary() << "), " << on_profile << " on the profile, " << removed_vertices
     << " vertices removed, largest cavity " << largest_cavity << " tets, tets " << tets_before << " -> "
     << tets_after << ", Steiner points " << steiner_points << ", " << (valid ? "valid" : "INVALID");
  return os.str();
}

std::vector<WedgeRun> run_wedge_demo(const WedgeOptions& o, double amplitude) {
  std::vector<WedgeRun> runs(2);
  runs[0].name = "sine";
  runs[0].mesh = make_wedge_box(o);
  runs[0].steps.push_back(move_bottom(runs[0].mesh, WedgeProfile::Sine, amplitude, o, "sine inward"));
  runs[1].name = "parabola";
  runs[1].mesh = make_wedge_box(o);
  runs[1].steps.push_back(move_bottom(runs[1].mesh, WedgeProfile::Parabola, amplitude, o, "parabola inward"));
  runs[1].steps.push_back(move_bottom(runs[1].mesh, WedgeProfile::Parabola, -amplitude, o, "parabola outward"));
  for (WedgeRun& run : runs) run.mesh.compact();
  return runs;
}

}  // namespace lamina
