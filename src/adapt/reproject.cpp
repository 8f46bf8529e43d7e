// Surface reprojection through the reinsertion operator (see reproject.hpp).
#include "adapt/reproject.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include "adapt/constraints.hpp"
#include "base/log.hpp"
#include "geometry/discrete.hpp"
#include "geometry/ridge.hpp"

namespace lamina {
namespace {

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// vert2curve[v]: the curve tag of v's feature edges; kInvalid when none,
// -2 when they carry different tags (a curve end).
std::vector<Index> vertex_curves(const Mesh& m) {
  std::vector<Index> vert2curve(m.num_verts(), kInvalid);
  for (Index e = 0; e < m.num_edges(); ++e)
    for (int i = 0; i < 2; ++i) {
      Index& c = vert2curve[m.edge2verts[2 * e + i]];
      const Index tag = m.edge2tag[e];
      c = c == kInvalid ? tag : (c == tag ? c : -2);
    }
  return vert2curve;
}

// The geometry's curve for ridge vertex v, or kInvalid.
Index ridge_curve(const geom::Geometry& g, const ReprojectOptions& o, const MoveConstraint& c, Index curve_of_v) {
  if (curve_of_v >= 0 && g.has_curve(curve_of_v)) return curve_of_v;
  const auto key = std::make_pair(std::min(c.tag, c.tag2), std::max(c.tag, c.tag2));
  auto it = o.ridge_curves.find(key);
  if (it != o.ridge_curves.end()) return g.has_curve(it->second) ? it->second : kInvalid;
  if (const auto* d = dynamic_cast<const geom::DiscreteGeometry*>(&g)) {
    if (c.tag == c.tag2) return kInvalid;
    const Index tag = d->ridge_curve(c.tag, c.tag2);
    return g.has_curve(tag) ? tag : kInvalid;
  }
  return kInvalid;
}

struct Candidate {
  Index v;
  MoveConstraint constraint;
  Index curve;  // Ridge: the curve to project on
};

// The candidate's target: on its curve (Ridge) or its surface. A curve
// point that is not on the ridge of the vertex's two surfaces means the
// curve is another ridge's (the model numbers its curves unlike the mesh's
// feature edges): the target is then where the two surfaces meet.
geom::Projection project(const geom::Geometry& g, const Candidate& c, const Vec3& p) {
  if (c.constraint.motion != Motion::Ridge) return g.project_surface(c.constraint.tag, p);
  const geom::Projection onto = g.project_curve(c.curve, p);
  const Index s0 = c.constraint.tag, s1 = c.constraint.tag2;
  if (!onto.ok || s0 == s1 || !g.has_surface(s0) || !g.has_surface(s1)) return onto;
  if (geom::curve_point_on_ridge(g, s0, s1, onto, p)) return onto;
  return geom::project_to_ridge(g, s0, s1, p);
}

enum class Outcome { Moved, AlreadyOn, NoEntity, Declined, Swallowed };

class Projector {
 public:
  Projector(Mesh& m, const geom::Geometry& g, const ReprojectOptions& o, ReprojectReport& r)
      : m_(m), g_(g), o_(o), r_(r), skip_(o.skip_distance < 0 ? g.tolerance() : o.skip_distance),
        reinserter_(m, o.reinsert), relaxed_(m, relaxed(o)) {}

  Outcome run(const Candidate& c, Status& last) {
    if (!m_.vert_alive(c.v) || m_.vert2tet[c.v] == kInvalid) return Outcome::Swallowed;
    const Vec3 p = m_.point(c.v);
    const geom::Projection proj = project(g_, c, p);
    if (!proj.ok) return Outcome::NoEntity;
    if (distance(p, proj.point) <= skip_) return Outcome::AlreadyOn;
    last = call(reinserter_, c, proj.point);
    if (last == Status::Applied) return Outcome::Moved;
    if (last == Status::Corner || last == Status::InvalidInput) return Outcome::Declined;
    if (o_.substeps > 1 && substeps(c, p, proj.point)) {
      ++r_.by_substeps;
      last = Status::Applied;
      return Outcome::Moved;
    }
    if (o_.relaxed_min_angle_deg > 0 && o_.relaxed_min_angle_deg < o_.reinsert.min_surface_angle_deg &&
        call(relaxed_, c, proj.point) == Status::Applied) {
      ++r_.by_relaxed_angle;
      last = Status::Applied;
      return Outcome::Moved;
    }
    log::debug("reproject: vertex ", c.v, " at (", p[0], ", ", p[1], ", ", p[2], ") to (", proj.point[0], ", ",
               proj.point[1], ", ", proj.point[2], "), distance ", distance(p, proj.point), ", ",
               c.constraint.motion == Motion::Ridge ? "curve " : "surface ",
               c.constraint.motion == Motion::Ridge ? c.curve : c.constraint.tag, ": ", to_string(last));
    return Outcome::Declined;
  }
  std::int64_t removed_vertices() const {
    return reinserter_.stats().removed_vertices + relaxed_.stats().removed_vertices;
  }
  std::int64_t steiner_points() const { return reinserter_.stats().steiner_points + relaxed_.stats().steiner_points; }

 private:
  static ReinsertOptions relaxed(const ReprojectOptions& o) {
    ReinsertOptions r = o.reinsert;
    r.min_surface_angle_deg = o.relaxed_min_angle_deg;
    return r;
  }
  Status call(Reinserter& reinserter, const Candidate& c, const Vec3& target) {
    const Status s = reinserter.move(c.v, target, c.constraint, o_.frozen);
    r_.calls.add(s);
    return s;
  }
  // p -> target in o_.substeps equal steps; the last one lands exactly.
  bool substeps(const Candidate& c, const Vec3& p, const Vec3& target) {
    for (int k = 1; k <= o_.substeps; ++k) {
      const double a = static_cast<double>(k) / o_.substeps;
      Vec3 q = target;
      if (k < o_.substeps)
        for (int d = 0; d < 3; ++d) q[d] = p[d] + a * (target[d] - p[d]);
      if (call(reinserter_, c, q) != Status::Applied) return false;
    }
    return true;
  }

  Mesh& m_;
  const geom::Geometry& g_;
  const ReprojectOptions& o_;
  ReprojectReport& r_;
  double skip_;
  Reinserter reinserter_, relaxed_;
};

// 1 for the vertices of frozen tets (none without a frozen set).
std::vector<char> frozen_vertices(const Mesh& m, const FrozenSet* frozen) {
  std::vector<char> vert2frozen(m.num_verts(), 0);
  if (!frozen) return vert2frozen;
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && frozen->contains(t))
      for (int k = 0; k < 4; ++k) vert2frozen[m.tet(t)[k]] = 1;
  return vert2frozen;
}

std::vector<Candidate> candidates(const Mesh& m, const geom::Geometry& g, const ReprojectOptions& o,
                                  ReprojectReport& r) {
  const std::vector<MoveConstraint> vert2constraint = vertex_constraints(m);
  const std::vector<Index> vert2curve = vertex_curves(m);
  const VertexTags vt = vertex_tags(m);
  const std::vector<char> vert2frozen = frozen_vertices(m, o.frozen);
  std::vector<Candidate> out;
  const double skip = o.skip_distance < 0 ? g.tolerance() : o.skip_distance;
  auto take = [&](const Candidate& c) {
    if (!vert2frozen[c.v]) {
      out.push_back(c);
      return;
    }
    const Vec3 p = m.point(c.v);
    const geom::Projection proj = project(g, c, p);
    if (proj.ok && distance(p, proj.point) <= skip)
      ++r.already_on;
    else
      ++r.frozen;
  };
  for (Index v = 0; v < m.num_verts(); ++v) {
    const MoveConstraint& c = vert2constraint[v];
    const bool in_tag_feature = o.smooth_within_tag && vt.count(v) == 1 && vert2curve[v] == kInvalid &&
                                (m.vert2class[v] == VertexClass::Ridge || m.vert2class[v] == VertexClass::Corner);
    if (in_tag_feature) {
      ++r.candidates;
      if (g.has_surface(vt.begin(v)[0])) {
        ++r.within_tag;
        take({v, MoveConstraint::surface(vt.begin(v)[0]), kInvalid});
      } else {
        ++r.no_entity;
      }
    } else if (c.motion == Motion::Surface) {
      ++r.candidates;
      if (g.has_surface(c.tag))
        take({v, c, kInvalid});
      else
        ++r.no_entity;
    } else if (c.motion == Motion::Ridge) {
      ++r.candidates;
      const Index curve = o.move_ridges ? ridge_curve(g, o, c, vert2curve[v]) : kInvalid;
      if (curve != kInvalid)
        take({v, c, curve});
      else
        ++r.ridges_left;
    }
  }
  return out;
}

// One pass over `pending`; returns the vertices still to move.
std::vector<Candidate> run_pass(Projector& proj, const std::vector<Candidate>& pending, ReprojectReport& r,
                                std::vector<Status>& vert2last) {
  std::vector<Candidate> left;
  Progress progress("reprojection pass " + std::to_string(r.passes), static_cast<std::int64_t>(pending.size()));
  for (std::size_t i = 0; i < pending.size(); ++i) {
    const Candidate& c = pending[i];
    Status last = Status::Applied;
    switch (proj.run(c, last)) {
      case Outcome::Moved: ++r.moved; break;
      case Outcome::AlreadyOn: ++r.already_on; break;
      case Outcome::NoEntity: ++r.no_entity; break;
      case Outcome::Swallowed: ++r.swallowed; break;
      case Outcome::Declined:
        vert2last[c.v] = last;
        left.push_back(c);
        break;
    }
    progress.step(static_cast<std::int64_t>(i + 1));
  }
  progress.finish();
  return left;
}

}  // namespace

ReprojectReport reproject_surface(Mesh& m, const geom::Geometry& g, const ReprojectOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  ReprojectReport r;
  if (options.classify) classify_vertices(m, options.classify_options);
  r.before = geom::distance_report(m, g);
  std::vector<Candidate> pending = candidates(m, g, options, r);
  std::vector<Status> vert2last(m.num_verts(), Status::Applied);
  Projector proj(m, g, options, r);
  while (!pending.empty() && r.passes < options.max_passes) {
    ++r.passes;
    const Index moved_before = r.moved;
    pending = run_pass(proj, pending, r, vert2last);
    log::info("reprojection pass ", r.passes, ": ", r.moved - moved_before, " moved, ", pending.size(), " declined");
    if (r.moved == moved_before) break;
  }
  for (Index k = 0; k < r.moved; ++k) r.final_status.add(Status::Applied);
  for (const Candidate& c : pending) {
    r.final_status.add(vert2last[c.v]);
    r.declined_vertices.push_back(c.v);
  }
  r.removed_vertices = proj.removed_vertices();
  r.steiner_points = proj.steiner_points();
  r.after = geom::distance_report(m, g);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string ReprojectReport::summary() const {
  std::ostringstream os;
  os << "distance to the geometry: before max " << before.max << " mean " << before.mean << ", after max "
     << after.max << " mean " << after.mean << "\n";
  os << "vertices: " << candidates << " candidates, " << moved << " moved (" << by_substeps << " in sub-steps, " << by_relaxed_angle
     << " with the relaxed angle bound), "
     << already_on << " already on, " << no_entity << " without entity, " << ridges_left
     << " ridge vertices without curve, " << within_tag << " in-tag creases put on their surface, " << swallowed
     << " swallowed";
  if (frozen > 0) os << ", " << frozen << " in frozen tets";
  os << "\n";
  os << "final status per vertex: " << final_status.summary() << "\n";
  os << "declined per vertex: " << final_status.declined() << "; calls: " << calls.summary() << "\n";
  os << "removed vertices " << removed_vertices << ", Steiner points " << steiner_points << ", passes " << passes
     << ", " << seconds << " s\n";
  return os.str();
}

}  // namespace lamina
