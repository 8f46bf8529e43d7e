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
  const Index* tet2verts = m_.tet2verts.data();
  // One use of edge (a, b) by side `side`; false on a third user.
  auto use = [&](Index a, Index b, int side) {
    bool fresh = false;
    int& first = edges_.get(a < b ? a : b, a < b ? b : a, side, &fresh);
    if (fresh) {
      ++once;
      return true;
    }
    if (first < 0) return false;
    pairs[npairs] = first;
    pairs[npairs + 1] = side;
    npairs += 2;
    first = -1;
    --once;
    return true;
  };
  const std::size_t ncone = plan_.cone.size();
  for (std::size_t k = 0; k < ncone; ++k) {
    const FaceLink f = plan_.cone[k];
    const int* fv = kFaceVerts[link_face(f)];
    const Index* tv = tet2verts + (f & ~3);  // f = 4 t + s: the tet's vertices
    const Index v0 = tv[fv[0]], v1 = tv[fv[1]], v2 = tv[fv[2]];
    vmark[v0] = vmark[v1] = vmark[v2] = gen;
    // Edge (v_e, v_e+1) is the side of the new tet opposite the face's
    // third vertex.
    const int base = static_cast<int>(4 * k);
    if (!use(v0, v1, base + fv[2]) || !use(v1, v2, base + fv[0]) || !use(v2, v0, base + fv[1]))
      return Status::Topology;  // a third user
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
  for (Index t : cavity_.tets()) {
    const Index* tv = tet2verts + 4 * static_cast<std::size_t>(t);
    for (int i = 0; i < 4; ++i) {
      const Index v = tv[i];
      if (v != p && vmark[v] != gen) {
        vmark[v] = gen;  // once
        plan_.dead.push_back(v);
      }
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
  const std::size_t nnew = plan_.cone.size();
  cone.resize(nnew);
  {
    const Index* tet2verts = m_.tet2verts.data();
    const FaceLink* tet2tets = m_.tet2tets.data();
    for (std::size_t k = 0; k < nnew; ++k) {
      const FaceLink f = plan_.cone[k];
      const Index t = link_tet(f);
      ConeFace& cf = cone[k];
      std::copy_n(tet2verts + 4 * static_cast<std::size_t>(t), 4, cf.verts.begin());
      cf.tag = m_.tet2tag[t];
      cf.slot = link_face(f);
      cf.outside = tet2tets[f];  // mirror(t, slot): f == 4 t + slot
    }
  }
  auto& slide_tris = scratch_.slide_tris;
  slide_tris.clear();
  for (FaceLink f : plan_.slide) slide_tris.push_back(link_tri_index(m_.mirror(link_tet(f), link_face(f))));
  last_cavity_ = cavity_.size();
  stats_.add_cavity(last_cavity_);
  // Removing every cavity tet and adding the new ones with add_tet would
  // hand the new tets the freed slots last-freed first, then the slots
  // already free (last first), then new slots at the end: the same slots are
  // taken here directly, the end ones in one resize. Reused slots' vert2tet
  // entries need no clearing: every vertex of the cavity is on a new tet
  // (which rewrites it) or dies (plan_.dead).
  const std::vector<Index>& old = cavity_.tets();
  const std::size_t nold = old.size();
  const std::size_t reused = std::min(nold, nnew);
  for (std::size_t k = 0; k + reused < nold; ++k) m_.remove_tet(old[k]);
  const std::size_t popped = std::min(m_.free_tets().size(), nnew - reused);  // by add_tet
  const std::size_t appended = nnew - reused - popped;
  const Index first_appended = m_.num_tet_slots();
  if (appended > 0) {
    const std::size_t slots = static_cast<std::size_t>(first_appended) + appended;
    m_.tet2verts.resize(4 * slots, kInvalid);
    m_.tet2tets.resize(4 * slots, kNoLink);
    m_.tet2tag.resize(slots, 0);
  }
  if (p == kInvalid)
    p = m_.add_vertex(target);
  else
    m_.set_point(p, target);

  // The new tets' side faces (P, a, b) sharing an edge (a, b) were paired
  // by make_plan (plan_.pairs); the unpaired ones get fan triangles,
  // created in edge order.
  if (m_.vert2tet.size() < static_cast<std::size_t>(m_.num_verts())) m_.vert2tet.resize(m_.num_verts(), kInvalid);
  new_tets_.resize(nnew);
  Index* nts = new_tets_.data();
  for (std::size_t k = reused; k < reused + popped; ++k) {
    ConeFace& cf = cone[k];
    cf.verts[cf.slot] = p;
    nts[k] = m_.add_tet(cf.verts[0], cf.verts[1], cf.verts[2], cf.verts[3], cf.tag);  // vert2tet as below
  }
  Index* vert2tet = m_.vert2tet.data();  // add_tet does not resize it now
  Index* tet2verts = m_.tet2verts.data();
  FaceLink* tet2tets = m_.tet2tets.data();
  Index* tet2tag = m_.tet2tag.data();
  for (std::size_t k = 0; k < nnew; ++k) {
    ConeFace& cf = cone[k];
    Index nt;
    if (k >= reused && k < reused + popped) {
      nt = nts[k];
      for (Index v : cf.verts) vert2tet[v] = nt;  // the order add_tet would have left
    } else {
      cf.verts[cf.slot] = p;
      nt = k < reused ? old[nold - 1 - k] : first_appended + static_cast<Index>(k - reused - popped);
      nts[k] = nt;
      const std::size_t at = 4 * static_cast<std::size_t>(nt);
      std::copy_n(cf.verts.begin(), 4, tet2verts + at);
      std::fill_n(tet2tets + at, 4, kNoLink);
      tet2tag[nt] = cf.tag;
      for (Index v : cf.verts) vert2tet[v] = nt;
    }
    const FaceLink out = cf.outside;
    if (link_is_tet(out)) {
      tet2tets[4 * static_cast<std::size_t>(nt) + cf.slot] = out;
      tet2tets[out] = link_tet_face(nt, cf.slot);
    } else if (link_is_tri(out)) {
      m_.link_boundary(nt, cf.slot, link_tri_index(out));
    }
  }
  const int* pairs = plan_.pairs.data();
  for (std::size_t k = 0; k < plan_.pairs.size(); k += 2) {
    const int x = pairs[k], y = pairs[k + 1];
    const FaceLink lx = link_tet_face(nts[x >> 2], x & 3), ly = link_tet_face(nts[y >> 2], y & 3);
    tet2tets[lx] = ly;
    tet2tets[ly] = lx;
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
  if (frozen && frozen->contains(t0)) return blocked_by(t0);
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
      else if (frozen && frozen->contains(t)) s = blocked_by(t);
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
