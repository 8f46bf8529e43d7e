// The second half of the reinserter: checking the plan, H - C_P + B_P, the
// Steiner fallback, point insertion and point location.
#include <algorithm>
#include <array>
#include <cmath>

#include "mesh/predicates.hpp"
#include "operators/reinsert.hpp"

namespace lamina {
namespace {

using EdgeKey = Reinserter::EdgeKey;
EdgeKey edge_key(Index a, Index b) { return {std::min(a, b), std::max(a, b)}; }

// kOtherSlots[s][j]: the two local vertices other than s and j (s != j).
constexpr int kOtherSlots[4][4][2] = {
    {{-1, -1}, {2, 3}, {1, 3}, {1, 2}},
    {{2, 3}, {-1, -1}, {0, 3}, {0, 2}},
    {{1, 3}, {0, 3}, {-1, -1}, {0, 1}},
    {{1, 2}, {0, 2}, {0, 1}, {-1, -1}},
};

}  // namespace

// Checks that the cone over the kept faces closes exactly onto the fans and
// lists the vertices that disappear; nothing is changed.
Status Reinserter::make_plan(Index p, const Vec3& target, const MoveConstraint& c) {
  plan_.cone.clear();
  plan_.slide.clear();
  plan_.fan.clear();
  plan_.dead.clear();
  if (p != kInvalid)
    for (FaceLink f : internal_) {
      auto v = m_.face_verts(link_tet(f), link_face(f));
      if (v[0] == p || v[1] == p || v[2] == p) return Status::Topology;
    }
  plan_.cone.assign(internal_.begin(), internal_.end());
  auto& ridge_line = scratch_.ridge_line;
  ridge_line.clear();
  for (const auto& comp : comps_) {
    auto& dst = comp.slides ? plan_.slide : plan_.cone;
    dst.insert(dst.end(), comp.faces.begin(), comp.faces.end());
    if (!comp.slides) continue;
    const std::vector<Index> edges = component_boundary_edges(m_, comp);
    for (std::size_t e = 0; e < edges.size(); e += 3) {
      const Index a = edges[e], b = edges[e + 1];
      if (p == kInvalid && c.motion == Motion::Ridge && on_ridge_line(a, b, target)) {
        ridge_line.insert(ridge_line.end(), {a, b});
        continue;
      }
      if (p == kInvalid || (a != p && b != p)) plan_.fan.insert(plan_.fan.end(), {a, b, comp.tag});
    }
  }
  std::sort(ridge_line.begin(), ridge_line.end());
  // Edges of the cone base used once must be exactly the fan edges.
  auto& cone_edges = scratch_.cone_edges;
  auto& fan_edges = scratch_.fan_edges;
  auto& single = scratch_.single;
  cone_edges.clear();
  fan_edges.clear();
  single.clear();
  // Count the uses of every cone edge (hash table: no sort of the whole list)
  // and mark the cone's vertices (the cavity's others disappear, below).
  // An edge's entry holds the side (4 k + j: cone face k, local face j of
  // its new tet, the face with P opposite slot j) of its first user, -1 once
  // a second user paired with it (plan_.pairs, for commit).
  const std::uint32_t gen = next_vertex_generation();
  edges_.reset(3 * plan_.cone.size());
  plan_.pairs.resize(3 * plan_.cone.size());  // at most every side paired
  int* pairs = plan_.pairs.data();
  std::size_t npairs = 0;  // entries written (2 per pair)
  std::size_t once = 0;    // edges used once so far
  std::uint32_t* vmark = vmark_.data();
  for (std::size_t k = 0; k < plan_.cone.size(); ++k) {
    const FaceLink f = plan_.cone[k];
    const int s = link_face(f);
    const Index* tv = m_.tet(link_tet(f));
    const int* fv = kFaceVerts[s];
    const Index v[3] = {tv[fv[0]], tv[fv[1]], tv[fv[2]]};
    for (int e = 0; e < 3; ++e) {
      const Index a = v[e], b = v[e == 2 ? 0 : e + 1];
      vmark[a] = gen;
      const int side = static_cast<int>(4 * k) + fv[e == 0 ? 2 : e - 1];
      bool fresh = false;
      int& first = edges_.get(a < b ? a : b, a < b ? b : a, side, &fresh);
      if (fresh) {
        ++once;
        continue;
      }
      if (first < 0) return Status::Topology;  // a third user
      pairs[npairs++] = first;
      pairs[npairs++] = side;
      first = -1;
      --once;
    }
  }
  plan_.pairs.resize(npairs);
  if (once != plan_.fan.size() / 3) return Status::Topology;
  if (once > 0) {
    for (std::size_t e = 0; e < plan_.fan.size(); e += 3) fan_edges.push_back(edge_key(plan_.fan[e], plan_.fan[e + 1]));
    for (FaceLink f : plan_.cone) {
      auto v = m_.face_verts(link_tet(f), link_face(f));
      for (int e = 0; e < 3; ++e) cone_edges.push_back(edge_key(v[e], v[(e + 1) % 3]));
    }
    for (const EdgeKey& k : cone_edges) {
      bool fresh = false;
      if (edges_.get(k.first, k.second, 0, &fresh) >= 0) single.push_back(k);
    }
    std::sort(single.begin(), single.end());
    std::sort(fan_edges.begin(), fan_edges.end());
    if (single != fan_edges) return Status::Topology;
  }

  // Vertices of the cavity on no cone face disappear; features must not.
  for (Index t : cavity_.tets())
    for (int i = 0; i < 4; ++i) {
      const Index v = m_.tet(t)[i];
      if (v != p && vmark_[v] != gen) {
        vmark_[v] = gen;  // once
        plan_.dead.push_back(v);
      }
    }
  std::sort(plan_.dead.begin(), plan_.dead.end());
  for (Index v : plan_.dead) {
    VertexClass k = m_.vert2class[v];
    // Features must not disappear, except a ridge vertex on the line of a
    // new ridge point (the ridge stays the same line without it).
    if (k == VertexClass::Corner) return Status::Topology;
    if (k == VertexClass::Ridge && !std::binary_search(ridge_line.begin(), ridge_line.end(), v))
      return Status::Topology;
  }
  if (!plan_.dead.empty() && !m_.edge2verts.empty()) {
    for (Index v : m_.edge2verts)
      if (std::binary_search(plan_.dead.begin(), plan_.dead.end(), v)) return Status::Topology;
  }
  return Status::Applied;
}

// H - C_P + B_P. p == kInvalid inserts a new vertex at target.
void Reinserter::commit(Index p, const Vec3& target) {
  auto& cone = scratch_.cone;
  cone.clear();
  for (FaceLink f : plan_.cone) {
    const Index t = link_tet(f);
    ConeFace cf;
    std::copy_n(m_.tet(t), 4, cf.verts.begin());
    cf.tag = m_.tet2tag[t];
    cf.slot = link_face(f);
    cf.outside = m_.mirror(t, cf.slot);
    cone.push_back(cf);
  }
  auto& slide_tris = scratch_.slide_tris;
  slide_tris.clear();
  for (FaceLink f : plan_.slide) slide_tris.push_back(link_tri_index(m_.mirror(link_tet(f), link_face(f))));
  last_cavity_ = cavity_.size();
  stats_.add_cavity(last_cavity_);
  for (Index t : cavity_.tets()) m_.remove_tet(t);
  new_tets_.clear();
  if (p == kInvalid)
    p = m_.add_vertex(target);
  else
    m_.set_point(p, target);

  // The new tets' side faces (P, a, b) sharing an edge (a, b) were paired
  // by make_plan (plan_.pairs); the unpaired ones get fan triangles,
  // created in edge order.
  for (ConeFace& cf : cone) {
    cf.verts[cf.slot] = p;
    const Index nt = m_.add_tet(cf.verts[0], cf.verts[1], cf.verts[2], cf.verts[3], cf.tag);
    new_tets_.push_back(nt);
    if (link_is_tet(cf.outside))
      m_.set_adjacency(nt, cf.slot, link_tet(cf.outside), link_face(cf.outside));
    else if (link_is_tri(cf.outside))
      m_.link_boundary(nt, cf.slot, link_tri_index(cf.outside));
  }
  for (std::size_t k = 0; k < plan_.pairs.size(); k += 2) {
    const int x = plan_.pairs[k], y = plan_.pairs[k + 1];
    m_.set_adjacency(new_tets_[x >> 2], x & 3, new_tets_[y >> 2], y & 3);
  }
  const std::size_t singles = 3 * cone.size() - plan_.pairs.size();
  if (singles > 0) {
    auto& open = scratch_.open_sides;
    open.clear();
    for (std::size_t k = 0; k < cone.size(); ++k) {
      const Index nt = new_tets_[k];
      for (int j = 0; j < 4; ++j) {
        if (j == cone[k].slot || m_.mirror(nt, j) != kNoLink) continue;
        const int* o = kOtherSlots[cone[k].slot][j];
        open.push_back({edge_key(cone[k].verts[o[0]], cone[k].verts[o[1]]), nt, j});
      }
    }
    std::sort(open.begin(), open.end());
    for (const Side& sd : open) {
      Index tag = 0;
      for (std::size_t e = 0; e < plan_.fan.size(); e += 3)
        if (edge_key(plan_.fan[e], plan_.fan[e + 1]) == sd.key) tag = plan_.fan[e + 2];
      auto v = m_.face_verts(sd.tet, sd.face);
      m_.link_boundary(sd.tet, sd.face, m_.add_tri(v[0], v[1], v[2], tag));
    }
  }
  std::sort(slide_tris.rbegin(), slide_tris.rend());
  for (Index k : slide_tris) m_.remove_tri(k);
  for (Index v : plan_.dead) m_.kill_vertex(v);
  stats_.removed_vertices += static_cast<std::int64_t>(plan_.dead.size());
}

std::uint32_t Reinserter::next_vertex_generation() {
  if (vmark_.size() < static_cast<std::size_t>(m_.num_verts())) vmark_.resize(m_.num_verts() + 1024, 0);
  if (++vgen_ == 0) {
    std::fill(vmark_.begin(), vmark_.end(), 0);
    vgen_ = 1;
  }
  return vgen_;
}

Status Reinserter::insert(const Vec3& point, Index seed, const FrozenSet* frozen, Index* new_vertex) {
  Status s = insert_impl(point, seed, frozen, new_vertex);
  finish(s);
  return s;
}

Status Reinserter::insert_impl(const Vec3& point, Index seed, const FrozenSet* frozen, Index* new_vertex) {
  if (!std::isfinite(point[0]) || !std::isfinite(point[1]) || !std::isfinite(point[2])) return Status::InvalidInput;
  const Index t0 = locate_point(m_, point, seed);
  if (t0 == kInvalid) return Status::Outside;
  if (frozen && frozen->contains(t0)) return Status::Frozen;
  cavity_.reset(m_);
  cavity_.add(t0);
  return insert_grown(point, MoveConstraint::interior(), frozen, new_vertex);
}

Status Reinserter::insert_seeded(const std::vector<Index>& seed, const Vec3& point, const MoveConstraint& c,
                                 const FrozenSet* frozen, Index* new_vertex) {
  Status s = Status::InvalidInput;
  if (!seed.empty() && std::isfinite(point[0]) && std::isfinite(point[1]) && std::isfinite(point[2]) &&
      c.motion != Motion::Corner) {
    cavity_.reset(m_);
    s = Status::Applied;
    for (Index t : seed) {
      if (t < 0 || t >= m_.num_tet_slots() || !m_.tet_alive(t)) s = Status::InvalidInput;
      else if (frozen && frozen->contains(t)) s = Status::Frozen;
      else cavity_.add(t);
    }
    if (s == Status::Applied && !cavity_.connected(m_)) s = Status::Disconnected;
    if (s == Status::Applied) s = insert_grown(point, c, frozen, new_vertex);
  }
  finish(s);
  return s;
}

// Grows the seeded cavity for a new vertex at point, plans and commits.
Status Reinserter::insert_grown(const Vec3& point, const MoveConstraint& c, const FrozenSet* frozen,
                                Index* new_vertex) {
  std::vector<FaceLink> blocking;
  Status s = enlarge(kInvalid, point, c, frozen, &blocking);
  if (s != Status::Applied) return s;
  s = make_plan(kInvalid, point, c);
  if (s != Status::Applied) return s;
  commit(kInvalid, point);
  if (new_vertex) *new_vertex = m_.num_verts() - 1;
  return Status::Applied;
}

Index locate_point(const Mesh& m, const Vec3& point, Index seed, bool scan_fallback) {
  auto inside = [&](Index t, int* exit_face) {
    const Index* v = m.tet(t);
    for (int i = 0; i < 4; ++i) {
      Vec3 q[4];
      for (int k = 0; k < 4; ++k) q[k] = k == i ? point : m.point(v[k]);
      if (orient3d_sign(q[0], q[1], q[2], q[3]) < 0) {
        *exit_face = i;
        return false;
      }
    }
    return true;
  };
  Index t = seed;
  if (t < 0 || t >= m.num_tet_slots() || !m.tet_alive(t)) {
    t = kInvalid;
    for (Index u = 0; u < m.num_tet_slots() && t == kInvalid; ++u)
      if (m.tet_alive(u)) t = u;
    if (t == kInvalid) return kInvalid;
  }
  for (int step = 0; step < 10000; ++step) {
    int face = -1;
    if (inside(t, &face)) return t;
    FaceLink l = m.mirror(t, face);
    if (!link_is_tet(l)) break;  // left the domain (or non-convex): scan
    t = link_tet(l);
  }
  if (!scan_fallback) return kInvalid;
  for (Index u = 0; u < m.num_tet_slots(); ++u) {
    int face = -1;
    if (m.tet_alive(u) && inside(u, &face)) return u;
  }
  return kInvalid;
}

}  // namespace lamina
