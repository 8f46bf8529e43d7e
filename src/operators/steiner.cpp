// The Steiner fallback of Algorithm 1.
//
// When kept faces B of the cavity cannot see P_new, a volume point
// S = P + alpha (P_new - P) that sees them is added in the same operation:
// the cavity is re-triangulated as the cone from S over B, the cone from
// P_new over the other faces, and one tet (a, S, b, P_new) on every edge
// (a, b) of B's silhouette (oriented as in its face of B) joining the two
// cones. Every new tet must be positive (exact predicates) and the faces
// must pair up exactly, else the move is declined with the mesh untouched.
#include <algorithm>
#include <array>
#include <map>

#include "mesh/predicates.hpp"
#include "operators/reinsert.hpp"

namespace lamina {
namespace {

using Triple = std::array<Index, 3>;
Triple sorted(Index a, Index b, Index c) {
  Triple t{a, b, c};
  std::sort(t.begin(), t.end());
  return t;
}

}  // namespace

Status Reinserter::try_steiner(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                               const std::vector<FaceLink>& first_blocking) {
  if (first_blocking.empty()) return Status::SteinerFailed;
  // A target the walk from P cannot reach inside the mesh is outside it: no
  // Steiner point can make the kept boundary see it.
  if (locate_point(m_, target, m_.vert2tet[p], false) == kInvalid) return Status::SteinerFailed;
  // The whole cavity, growing past the blocked faces.
  tolerate_blocked_ = true;
  std::vector<FaceLink> blocked;
  Status s = grow(p, target, c, frozen, &blocked);
  tolerate_blocked_ = false;
  if (s != Status::Applied || blocked.empty()) return Status::SteinerFailed;
  if (make_plan(p, target, c) != Status::Applied) return Status::SteinerFailed;
  const Vec3 from = m_.point(p);
  for (double alpha : {0.5, 0.25, 0.75, 0.1, 0.9, 0.05, 0.95}) {
    Vec3 st;
    for (int d = 0; d < 3; ++d) st[d] = from[d] + alpha * (target[d] - from[d]);
    if (!steiner_tets(p, target, st, blocked)) continue;
    commit_steiner(p, target, st);
    ++stats_.steiner_points;
    return Status::Applied;
  }
  return Status::SteinerFailed;
}

// Plans the two-apex re-triangulation into steiner_new_ (verts of each new
// tet; -1 stands for P_new's vertex p, -2 for S) and checks it; nothing is
// changed.
bool Reinserter::steiner_tets(Index p, const Vec3& target, const Vec3& s, const std::vector<FaceLink>& blocked) {
  for (FaceLink f : blocked)
    if (!visible(f, s)) return false;
  std::vector<char> is_blocked(plan_.cone.size(), 0);
  std::map<std::pair<Index, Index>, int> edge_use;  // oriented edge -> +1 blocked face, -1 other cone face
  for (std::size_t k = 0; k < plan_.cone.size(); ++k) {
    is_blocked[k] = std::find(blocked.begin(), blocked.end(), plan_.cone[k]) != blocked.end();
    auto v = m_.face_verts(link_tet(plan_.cone[k]), link_face(plan_.cone[k]));
    for (int e = 0; e < 3; ++e) edge_use[{v[e], v[(e + 1) % 3]}] = is_blocked[k] ? 1 : -1;
  }
  steiner_new_.clear();
  auto point = [&](Index v) { return v == -1 ? target : (v == -2 ? s : m_.point(v)); };
  auto positive = [&](const std::array<Index, 4>& t) {
    return orient3d_sign(point(t[0]), point(t[1]), point(t[2]), point(t[3])) > 0;
  };
  // Silhouette: an edge of a blocked face whose twin lies on another cone face.
  for (std::size_t k = 0; k < plan_.cone.size(); ++k) {
    if (!is_blocked[k]) continue;
    auto v = m_.face_verts(link_tet(plan_.cone[k]), link_face(plan_.cone[k]));
    for (int e = 0; e < 3; ++e) {
      const Index a = v[e], b = v[(e + 1) % 3];
      auto twin = edge_use.find({b, a});
      if (twin == edge_use.end()) return false;  // borders a fan: not handled
      if (twin->second == 1) continue;           // inside B
      const std::array<Index, 4> join{a, -2, b, -1};
      if (!positive(join)) return false;
      steiner_new_.push_back({a, -2, b, -1, 0});
    }
  }
  if (steiner_new_.empty()) return false;
  (void)p;
  return true;
}

void Reinserter::commit_steiner(Index p, const Vec3& target, const Vec3& s) {
  // Cone faces with their apex: S for blocked (visible from S, recorded by
  // steiner_tets' check), P otherwise.
  struct Cone {
    std::array<Index, 4> verts;
    Index tag;
    int slot;
    FaceLink outside;
    bool steiner;
  };
  std::vector<Cone> cones;
  std::vector<Index> slide_tris;
  for (FaceLink f : plan_.cone) {
    const Index t = link_tet(f);
    Cone c{};
    std::copy_n(m_.tet(t), 4, c.verts.begin());
    c.tag = m_.tet2tag[t];
    c.slot = link_face(f);
    c.outside = m_.mirror(t, c.slot);
    Vec3 q[4];
    for (int i = 0; i < 4; ++i) q[i] = i == c.slot ? target : m_.point(c.verts[i]);
    c.steiner = orient3d_sign(q[0], q[1], q[2], q[3]) <= 0;
    cones.push_back(c);
  }
  for (FaceLink f : plan_.slide) slide_tris.push_back(link_tri_index(m_.mirror(link_tet(f), link_face(f))));
  const Index tag0 = cones.empty() ? 0 : cones[0].tag;
  last_cavity_ = cavity_.size();
  stats_.add_cavity(last_cavity_);
  for (Index t : cavity_.tets()) m_.remove_tet(t);
  m_.set_point(p, target);
  const Index sv = m_.add_vertex(s);
  std::map<Triple, std::pair<Index, int>> open;  // unmatched new faces
  auto pair_faces = [&](Index nt, int skip) {
    for (int j = 0; j < 4; ++j) {
      if (j == skip) continue;
      auto v = m_.face_verts(nt, j);
      const Triple key = sorted(v[0], v[1], v[2]);
      auto it = open.find(key);
      if (it == open.end()) {
        open.emplace(key, std::make_pair(nt, j));
      } else {
        m_.set_adjacency(nt, j, it->second.first, it->second.second);
        open.erase(it);
      }
    }
  };
  for (Cone& c : cones) {
    c.verts[c.slot] = c.steiner ? sv : p;
    const Index nt = m_.add_tet(c.verts[0], c.verts[1], c.verts[2], c.verts[3], c.tag);
    if (link_is_tet(c.outside))
      m_.set_adjacency(nt, c.slot, link_tet(c.outside), link_face(c.outside));
    else if (link_is_tri(c.outside))
      m_.link_boundary(nt, c.slot, link_tri_index(c.outside));
    pair_faces(nt, c.slot);
  }
  for (const auto& j : steiner_new_) {
    const Index nt = m_.add_tet(j[0], sv, j[2], p, tag0);
    pair_faces(nt, -1);
  }
  // What is left open lies on the sliding surfaces: the fan triangles.
  for (const auto& [key, side] : open) {
    Index tag = 0;
    for (std::size_t e = 0; e < plan_.fan.size(); e += 3)
      if (std::find(key.begin(), key.end(), plan_.fan[e]) != key.end() &&
          std::find(key.begin(), key.end(), plan_.fan[e + 1]) != key.end())
        tag = plan_.fan[e + 2];
    auto v = m_.face_verts(side.first, side.second);
    m_.link_boundary(side.first, side.second, m_.add_tri(v[0], v[1], v[2], tag));
  }
  std::sort(slide_tris.rbegin(), slide_tris.rend());
  for (Index k : slide_tris) m_.remove_tri(k);
  for (Index v : plan_.dead) m_.kill_vertex(v);
  stats_.removed_vertices += static_cast<std::int64_t>(plan_.dead.size());
}

}  // namespace lamina
