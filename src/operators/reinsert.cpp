// Algorithm 1: cavity growth for a moving vertex (see reinsert.hpp).
#include "operators/reinsert.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "base/log.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

bool slides_on(const MoveConstraint& c, Index tag) {
  if (c.motion == Motion::Surface) return tag == c.tag;
  if (c.motion == Motion::Ridge) return tag == c.tag || tag == c.tag2;
  return false;
}

// The exact fallback of positive_with (out of line: rarely taken).
[[gnu::noinline]] bool positive_exact(const double* const q[4]) {
  Vec3 w[4];
  for (int k = 0; k < 4; ++k) w[k] = {q[k][0], q[k][1], q[k][2]};
  return detail::orient3d_sign_exact(w[0], w[1], w[2], w[3]) > 0;
}

// Tet tv (vertex ids into xyz) with local vertex i replaced by point:
// positive? orient3d_sign on the coordinates in place, no copies.
inline bool positive_with(const double* xyz, const Index* tv, int i, const Vec3& point) {
  const double* q[4] = {xyz + 3 * static_cast<std::size_t>(tv[0]), xyz + 3 * static_cast<std::size_t>(tv[1]),
                        xyz + 3 * static_cast<std::size_t>(tv[2]), xyz + 3 * static_cast<std::size_t>(tv[3])};
  q[i] = point.data();
  const detail::Orient3dFloat o = detail::orient3d_float(q[0], q[1], q[2], q[3]);
  if (__builtin_expect(std::fabs(o.det) > o.bound, 1)) return o.det > 0;
  return positive_exact(q);
}

}  // namespace

// A new point on a ridge (two sliding surfaces) collinear with a boundary
// edge (a, b) of a sliding component lies on the ridge line: inside the edge
// it splits it, beyond it the ridge vertex between them is swallowed (a layer
// column passing a mesh vertex of the ridge). Either way that edge gets no
// (degenerate) fan triangle.
bool Reinserter::on_ridge_line(Index a, Index b, const Vec3& q) const {
  const Vec3 pa = m_.point(a), ab = sub(m_.point(b), pa), aq = sub(q, pa);
  const double l2 = dot(ab, ab);
  if (!(l2 > 0)) return false;
  const double t = dot(aq, ab) / l2;
  const Vec3 off{aq[0] - t * ab[0], aq[1] - t * ab[1], aq[2] - t * ab[2]};
  return dot(off, off) <= 1e-18 * std::max(l2, dot(aq, aq));
}

void ReinsertStats::add_cavity(Index tets) {
  int bin = 0;
  while (bin < 30 && (Index{1} << (bin + 1)) <= tets) ++bin;
  if (static_cast<int>(cavity_log2.size()) <= bin) cavity_log2.resize(bin + 1, 0);
  ++cavity_log2[bin];
}

double ReinsertOptions::surface_turn_cos() const {
  return max_surface_turn_deg < 180.0 ? std::cos(max_surface_turn_deg * M_PI / 180.0) : -2.0;
}

Reinserter::Reinserter(Mesh& m, ReinsertOptions options)
    : m_(m),
      options_(options),
      turn_cos_(options.surface_turn_cos()),
      min_sin_(std::sin(options.min_surface_angle_deg * M_PI / 180.0)) {}

void Reinserter::finish(Status s) {
  stats_.status.add(s);
  if (s != Status::Frozen) frozen_tet_ = kInvalid;
}

// The tet of face f with its opposite vertex replaced by point: positive?
bool Reinserter::visible(FaceLink f, const Vec3& point) const {
  return positive_with(m_.vert2coords.data(), m_.tet(link_tet(f)), link_face(f), point);
}

// Whether q lies in the plane of the component's first triangle (within
// 1e-6 of its longest edge), when components are split by plane; else true.
bool Reinserter::in_plane(const SurfaceComponent& comp, const Vec3& q) const {
  if (turn_cos_ <= -1 || comp.faces.empty()) return true;
  const auto v = m_.face_verts(link_tet(comp.faces[0]), link_face(comp.faces[0]));
  const Vec3 a = m_.point(v[0]), b = m_.point(v[1]), c = m_.point(v[2]);
  const double len = std::max({norm(sub(b, a)), norm(sub(c, b)), norm(sub(a, c))});
  return std::abs(dot(sub(q, a), boundary_face_normal(m_, comp.faces[0]))) <= 1e-6 * len;
}

// New boundary triangle (a, b, target) replacing (a, b, c) on the same side:
// same orientation as the old one, turned by at most max_surface_turn_deg,
// and no angle below the bound.
bool Reinserter::good_triangle(Index a, Index b, Index c, const Vec3& target) const {
  const Vec3 pa = m_.point(a), pb = m_.point(b), pc = m_.point(c);
  const Vec3 n_old = cross(sub(pb, pa), sub(pc, pa)), n_new = cross(sub(pb, pa), sub(target, pa));
  if (!(dot(n_old, n_new) > 0)) return false;
  if (turn_cos_ > -1 && !(dot(n_old, n_new) >= turn_cos_ * norm(n_old) * norm(n_new))) return false;
  const Vec3 q[3] = {pa, pb, target};
  const double area2 = norm(n_new);
  if (!(area2 > 0)) return false;
  for (int k = 0; k < 3; ++k) {
    const double l1 = norm(sub(q[(k + 1) % 3], q[k])), l2 = norm(sub(q[(k + 2) % 3], q[k]));
    if (!(area2 >= min_sin_ * l1 * l2)) return false;  // sin(angle at k) = area2 / (l1 l2)
  }
  return true;
}

Status Reinserter::move(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen) {
  if (p < 0 || p >= m_.num_verts() || !m_.vert_alive(p) || m_.vert2tet[p] == kInvalid || !finite(target)) {
    finish(Status::InvalidInput);
    return Status::InvalidInput;
  }
  if (c.motion == Motion::Corner) {
    finish(Status::Corner);
    return Status::Corner;
  }
  std::vector<FaceLink> blocking;
  Status s = move_once(p, target, c, frozen, &blocking);
  if (s == Status::ConstrainedFace && options_.steiner) s = try_steiner(p, target, c, frozen, blocking);
  finish(s);
  return s;
}

Status Reinserter::move_once(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                             std::vector<FaceLink>* blocking) {
  Status s = grow(p, target, c, frozen, blocking);
  if (s != Status::Applied) return s;
  s = make_plan(p, target, c);
  if (s != Status::Applied) return s;
  commit(p, target);
  return Status::Applied;
}

Status Reinserter::grow(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                        std::vector<FaceLink>* blocking) {
  cavity_.reset(m_);
  m_.ball(p, walk_);
  for (Index t : walk_) {
    if (frozen && frozen->contains(t)) return blocked_by(t);
    cavity_.add(t);
  }
  return enlarge(p, target, c, frozen, blocking);
}

// Alternates the volume and surface parts until the cavity stops changing.
Status Reinserter::enlarge(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                           std::vector<FaceLink>* blocking) {
  const Index initial = cavity_.size();
  std::size_t next = 0;
  for (int round = 0; round < options_.max_rounds; ++round) {
    Status s = grow_volume(p, target, frozen, next);
    if (s != Status::Applied) return s;
    bool changed = false;
    s = surface_part(p, target, c, frozen, blocking, changed);
    if (s != Status::Applied) return s;
    if (!changed) {
      stats_.enlargements += cavity_.size() - initial;
      return Status::Applied;
    }
  }
  return Status::Topology;
}

// Volume part: add the tet behind every internal face P_new does not see.
Status Reinserter::grow_volume(Index p, const Vec3& target, const FrozenSet* frozen, std::size_t& next) {
  // A pass over the whole cavity that adds nothing has seen exactly the
  // external faces: record them for surface_part (same order as
  // Cavity::external_faces).
  faces_ready_ = next == 0;
  internal_.clear();
  boundary_.clear();
  const double* xyz = m_.vert2coords.data();  // the mesh does not change here
  const Index* tet2verts = m_.tet2verts.data();
  const FaceLink* tet2tets = m_.tet2tets.data();
  for (; next < cavity_.tets().size(); ++next) {
    const Index t = cavity_.tets()[next];
    const Index* tv = tet2verts + 4 * static_cast<std::size_t>(t);
    const FaceLink* links = tet2tets + 4 * static_cast<std::size_t>(t);
    const int lp = p != kInvalid ? m_.local_vertex(t, p) : -1;
    for (int i = 0; i < 4; ++i) {
      const FaceLink l = links[i];
      if (link_is_tri(l)) {  // surface part
        boundary_.push_back(link_tet_face(t, i));
        continue;
      }
      if (link_is_tet(l) && cavity_.contains(link_tet(l))) continue;
      if ((lp >= 0 && lp != i) ||  // face holds P
          positive_with(xyz, tv, i, target)) {
        internal_.push_back(link_tet_face(t, i));
        continue;
      }
      if (!link_is_tet(l)) return Status::Topology;  // open face: not a closed mesh
      faces_ready_ = false;
      const Index n = link_tet(l);
      if (frozen && frozen->contains(n)) {
        if (log::enabled(LogLevel::Debug)) {
          auto f = m_.face_verts(t, i);
          log::debug("cavity needs frozen tet ", n, " behind face (", f[0], " ", f[1], " ", f[2], ") of tet ", t);
        }
        return blocked_by(n);
      }
      cavity_.add(n);
      if (cavity_.size() > options_.max_cavity_tets) return Status::CavityTooLarge;
    }
  }
  return Status::Applied;
}

// comps_ = surface_components(m_, boundary_, p), without its sorts and
// allocations for the usual few boundary triangles (same components, same
// order: by first face, faces in boundary order).
void Reinserter::find_components(Index p, const MoveConstraint& c) {
  comps_.clear();
  const int n = static_cast<int>(boundary_.size());
  if (n == 0) return;
  // Split by plane: the tags a new point slides on (the moving vertex's own
  // surface is not split).
  const double split = p == kInvalid ? turn_cos_ : -2.0;
  const std::array<Index, 2> split_tags{c.motion == Motion::Interior ? kInvalid : c.tag, c.tag2};
  if (n > 32) {
    comps_ = surface_components(m_, boundary_, p, split, split_tags);
    return;
  }
  std::array<Index, 3> v[32];
  Index tag[32];
  int parent[32];
  Vec3 normal[32];
  bool split_face[32];  // a face of a tag split by plane: joins only within the turn bound
  for (int f = 0; f < n; ++f) {
    const Index t = link_tet(boundary_[f]);
    const int i = link_face(boundary_[f]);
    v[f] = m_.face_verts(t, i);
    tag[f] = m_.tri2tag[link_tri_index(m_.mirror(t, i))];
    parent[f] = f;
    split_face[f] = split > -1 && (tag[f] == split_tags[0] || tag[f] == split_tags[1]);
    if (split_face[f]) normal[f] = boundary_face_normal(m_, boundary_[f]);
  }
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto has = [&](int f, Index a, Index b) {
    const auto& w = v[f];
    return (w[0] == a || w[1] == a || w[2] == a) && (w[0] == b || w[1] == b || w[2] == b);
  };
  // As surface_components: faces consecutive (in face order) among the
  // users of an edge are joined when their tags agree.
  for (int f = 0; f < n; ++f)
    for (int e = 0; e < 3; ++e) {
      const Index a = v[f][e], b = v[f][(e + 1) % 3];
      int g = f + 1;
      while (g < n && !has(g, a, b)) ++g;
      if (g < n && tag[f] == tag[g] && (!split_face[f] || dot(normal[f], normal[g]) >= split)) parent[find(f)] = find(g);
    }
  int root2comp[32];
  for (int f = 0; f < n; ++f) root2comp[f] = -1;
  for (int f = 0; f < n; ++f) {
    const int r = find(f);
    if (root2comp[r] < 0) {
      root2comp[r] = static_cast<int>(comps_.size());
      comps_.emplace_back();
      comps_.back().tag = tag[f];
    }
    SurfaceComponent& comp = comps_[root2comp[r]];
    comp.faces.push_back(boundary_[f]);
    if (p != kInvalid && (v[f][0] == p || v[f][1] == p || v[f][2] == p)) comp.contains_vertex = true;
  }
}

// Surface part: type the boundary components, test the kept ones for
// visibility and the sliding ones' new triangles; enlarge by shells.
Status Reinserter::surface_part(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                                std::vector<FaceLink>* blocking, bool& changed) {
  if (!faces_ready_) cavity_.external_faces(m_, internal_, boundary_);
  faces_ready_ = false;  // surface_part may grow the cavity
  find_components(p, c);
  std::vector<FaceLink> local;
  std::vector<FaceLink>& blocked = blocking ? *blocking : local;
  blocked.clear();
  if (comps_.empty())  // no boundary triangle: nothing below applies
    return cavity_.size() > options_.max_cavity_tets ? Status::CavityTooLarge : Status::Applied;
  for (auto& comp : comps_) {
    // Type (iii): a moving P's own surface, or the surface a new point lies
    // on (where components are split by plane: the planes through it).
    comp.slides = p != kInvalid ? comp.contains_vertex : slides_on(c, comp.tag) && in_plane(comp, target);
    if (comp.slides) {
      if (!slides_on(c, comp.tag)) return Status::InvalidInput;  // P lies on a surface it may not leave
      continue;
    }
    for (FaceLink f : comp.faces)
      if (!visible(f, target)) blocked.push_back(f);
  }
  if (!blocked.empty()) return Status::ConstrainedFace;

  std::vector<Index> fan_keys;  // (min, max) of every new triangle's base edge
  Status failure = Status::Applied;
  for (const auto& comp : comps_) {
    if (!comp.slides) continue;
    const std::vector<Index> edges = component_boundary_edges(m_, comp);
    for (std::size_t e = 0; e < edges.size(); e += 3) {
      const Index a = edges[e], b = edges[e + 1], o = edges[e + 2];
      if (p != kInvalid && (a == p || b == p)) continue;
      if (p == kInvalid && c.motion == Motion::Ridge && on_ridge_line(a, b, target)) continue;
      fan_keys.insert(fan_keys.end(), {std::min(a, b), std::max(a, b)});
      if (good_triangle(a, b, o, target)) continue;
      m_.shell(a, b, walk_);
      bool grew = false;
      for (Index t : walk_) {
        if (frozen && frozen->contains(t)) return blocked_by(t);
        grew |= cavity_.add(t);
      }
      if (!grew) failure = Status::SurfaceQuality;
      changed |= grew;
    }
  }
  // Topology: a base edge of two new triangles would carry three.
  std::vector<std::pair<Index, Index>> keys;
  for (std::size_t k = 0; k < fan_keys.size(); k += 2) keys.emplace_back(fan_keys[k], fan_keys[k + 1]);
  std::sort(keys.begin(), keys.end());
  if (std::adjacent_find(keys.begin(), keys.end()) != keys.end() && !changed) return Status::Topology;
  if (cavity_.size() > options_.max_cavity_tets) return Status::CavityTooLarge;
  return changed ? Status::Applied : failure;
}

}  // namespace lamina
