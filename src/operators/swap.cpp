#include "operators/swap.hpp"

#include <algorithm>
#include <cmath>

#include "mesh/predicates.hpp"
#include "mesh/quality.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

using Triple = std::array<Index, 3>;
using Quad = std::array<Index, 4>;

Triple sorted_key(std::array<Index, 3> f) {
  std::sort(f.begin(), f.end());
  return f;
}

bool positive(const Mesh& m, const Quad& t) {
  return orient3d_sign(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3])) > 0;
}

double mean_ratio(const Mesh& m, const Quad& t) {
  return tet_mean_ratio(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3]));
}

// The swaps' quality of a quad: `measure`, or the mean ratio.
double quality(const Mesh& m, const Quad& t, const TetMeasure* measure) {
  return measure ? (*measure)(m, t) : mean_ratio(m, t);
}

double quality(const Mesh& m, Index t, const TetMeasure* measure) {
  const Index* v = m.tet(t);
  return quality(m, Quad{v[0], v[1], v[2], v[3]}, measure);
}

bool usable(const Mesh& m, Index t, Index tag, const FrozenSet* frozen, Status* why) {
  if (frozen && frozen->contains(t)) {
    *why = Status::Frozen;
    return false;
  }
  if (m.tet2tag[t] != tag) {
    *why = Status::ConstrainedFace;
    return false;
  }
  return true;
}

// The other two vertices (c, d) of tet t, which contains a and b, ordered so
// that (a, b, c, d) is an even permutation of t (so positive like t).
std::array<Index, 2> opposite_pair(const Mesh& m, Index t, Index a, Index b) {
  const Index* v = m.tet(t);
  int pos[4], n = 2;
  for (int i = 0; i < 4; ++i) {
    if (v[i] == a) pos[0] = i;
    else if (v[i] == b) pos[1] = i;
    else pos[n++] = i;
  }
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += pos[i] > pos[j];
  if (inversions % 2 == 0) return {v[pos[2]], v[pos[3]]};
  return {v[pos[3]], v[pos[2]]};
}

// The ring of edge (a, b) in the order that makes each (a, b, r_i, r_i+1)
// positive; false when the shell does not close (a boundary edge).
bool shell_ring(const Mesh& m, Index a, Index b, const std::vector<Index>& shell, std::vector<Index>& ring) {
  const std::size_t n = shell.size();
  std::vector<std::array<Index, 2>> pairs(n);
  for (std::size_t i = 0; i < n; ++i) pairs[i] = opposite_pair(m, shell[i], a, b);
  ring.assign(1, pairs[0][0]);
  for (std::size_t k = 0; k < n; ++k) {
    const Index from = ring.back();
    const auto it = std::find_if(pairs.begin(), pairs.end(), [&](const auto& p) { return p[0] == from; });
    if (it == pairs.end()) return false;
    if (k + 1 == n) return (*it)[1] == ring.front();
    ring.push_back((*it)[1]);
  }
  return false;
}

// The best triangulation of the ring polygon 0..n-1 for edge removal: the
// worst mean ratio of the tets (a, r_i, r_j, r_k), (b, r_k, r_j, r_i) over
// its triangles (i < j < k) is largest. Fills tris (ring indices).
double best_ring_triangulation(const Mesh& m, Index a, Index b, const std::vector<Index>& ring,
                               const TetMeasure* measure, std::vector<std::array<int, 3>>& tris) {
  const int n = static_cast<int>(ring.size());
  double best[kMaxEdgeRemovalShell][kMaxEdgeRemovalShell];
  int split[kMaxEdgeRemovalShell][kMaxEdgeRemovalShell];
  auto tri_quality = [&](int i, int j, int k) {
    const Index ri = ring[i], rj = ring[j], rk = ring[k];
    return std::min(quality(m, {a, ri, rj, rk}, measure), quality(m, {b, rk, rj, ri}, measure));
  };
  for (int gap = 1; gap < n; ++gap)
    for (int i = 0; i + gap < n; ++i) {
      const int j = i + gap;
      best[i][j] = INFINITY;
      split[i][j] = -1;
      if (gap == 1) continue;
      best[i][j] = -INFINITY;
      for (int k = i + 1; k < j; ++k) {
        const double q = std::min({best[i][k], best[k][j], tri_quality(i, k, j)});
        if (q > best[i][j]) best[i][j] = q, split[i][j] = k;
      }
    }
  tris.clear();
  std::vector<std::array<int, 2>> todo{{0, n - 1}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j - i < 2) continue;
    const int k = split[i][j];
    tris.push_back({i, k, j});
    todo.push_back({i, k});
    todo.push_back({k, j});
  }
  return best[0][n - 1];
}

}  // namespace

void replace_tets(Mesh& m, const std::vector<Index>& old, const std::vector<std::array<Index, 4>>& fresh,
                  std::vector<Index>* created) {
  struct Face {
    Triple key;
    FaceLink link;  // outside: the link across; open: the new tet's own half-face
    bool used;
  };
  thread_local std::vector<Face> outside, open;
  outside.clear();
  open.clear();
  const Index tag = m.tet2tag[old[0]];
  for (Index t : old)
    for (int i = 0; i < 4; ++i) {
      const FaceLink l = m.mirror(t, i);
      if (link_is_tet(l) && std::find(old.begin(), old.end(), link_tet(l)) != old.end()) continue;
      const Triple k = sorted_key(m.face_verts(t, i));
      auto it = std::find_if(outside.begin(), outside.end(), [&](const Face& f) { return f.key == k; });
      if (it == outside.end()) outside.push_back({k, l, false});
      else it->link = l;
    }
  for (Index t : old) m.remove_tet(t);
  if (created) created->clear();
  for (const auto& q : fresh) {
    const Index nt = m.add_tet(q[0], q[1], q[2], q[3], tag);
    if (created) created->push_back(nt);
    for (int j = 0; j < 4; ++j) {
      const Triple k = sorted_key(m.face_verts(nt, j));
      auto out = std::find_if(outside.begin(), outside.end(), [&](const Face& f) { return f.key == k; });
      if (out != outside.end()) {
        if (link_is_tet(out->link)) m.set_adjacency(nt, j, link_tet(out->link), link_face(out->link));
        else if (link_is_tri(out->link)) m.link_boundary(nt, j, link_tri_index(out->link));
        continue;
      }
      auto in = std::find_if(open.begin(), open.end(), [&](const Face& f) { return !f.used && f.key == k; });
      if (in == open.end()) {
        open.push_back({k, link_tet_face(nt, j), false});
      } else {
        m.set_adjacency(nt, j, link_tet(in->link), link_face(in->link));
        in->used = true;
      }
    }
  }
}

Status remove_edge(Mesh& m, Index a, Index b, const FrozenSet* frozen, const TetMeasure* measure) {
  if (a < 0 || b < 0 || a >= m.num_verts() || b >= m.num_verts() || a == b) return Status::InvalidInput;
  thread_local std::vector<Index> shell, ring;
  m.shell(a, b, shell);
  if (shell.empty()) return Status::InvalidInput;
  Status why = Status::Applied;
  double worst_old = INFINITY;
  for (Index t : shell) {
    if (!usable(m, t, m.tet2tag[shell[0]], frozen, &why)) return why;
    for (int i = 0; i < 4; ++i)  // the faces around the edge (those with a and b) must be interior
      if (m.tet(t)[i] != a && m.tet(t)[i] != b && !link_is_tet(m.mirror(t, i))) return Status::ConstrainedFace;
    worst_old = std::min(worst_old, quality(m, t, measure));
  }
  if (shell.size() < 3 || shell.size() > static_cast<std::size_t>(kMaxEdgeRemovalShell)) return Status::NoGain;
  if (!shell_ring(m, a, b, shell, ring)) return Status::ConstrainedFace;
  thread_local std::vector<std::array<int, 3>> tris;
  if (!(best_ring_triangulation(m, a, b, ring, measure, tris) > worst_old)) return Status::NoGain;
  thread_local std::vector<Quad> fresh;
  fresh.clear();
  for (const auto& t : tris) {
    const Index ri = ring[t[0]], rj = ring[t[1]], rk = ring[t[2]];
    fresh.push_back({a, ri, rj, rk});
    fresh.push_back({b, rk, rj, ri});
  }
  for (const Quad& q : fresh)
    if (!positive(m, q)) return Status::Inverted;
  replace_tets(m, shell, fresh);
  return Status::Applied;
}

Status swap_face(Mesh& m, Index t, int face, const FrozenSet* frozen, const TetMeasure* measure) {
  if (t < 0 || t >= m.num_tet_slots() || !m.tet_alive(t) || face < 0 || face > 3) return Status::InvalidInput;
  const FaceLink l = m.mirror(t, face);
  if (!link_is_tet(l)) return Status::ConstrainedFace;
  const Index u = link_tet(l);
  Status why = Status::Applied;
  if (!usable(m, t, m.tet2tag[t], frozen, &why) || !usable(m, u, m.tet2tag[t], frozen, &why)) return why;
  const Index e = m.tet(u)[link_face(l)];
  const Quad tv{m.tet(t)[0], m.tet(t)[1], m.tet(t)[2], m.tet(t)[3]};
  // Each new tet is t with one vertex of the shared face replaced by e.
  thread_local std::vector<Quad> fresh;
  fresh.clear();
  double worst_new = INFINITY;
  for (int i = 0; i < 4; ++i) {
    if (i == face) continue;
    Quad q = tv;
    q[i] = e;
    if (!positive(m, q)) return Status::Inverted;
    worst_new = std::min(worst_new, quality(m, q, measure));
    fresh.push_back(q);
  }
  const double worst_old = std::min(quality(m, t, measure), quality(m, u, measure));
  if (!(worst_new > worst_old)) return Status::NoGain;
  replace_tets(m, {t, u}, fresh);
  return Status::Applied;
}

namespace {

constexpr std::size_t kMaxSplitRegion = 16;  // split_tet_region takes in at most this many tets

// The faces of the region (outward) and its vertices; false when the
// boundary is not a sphere (F = 2V - 4 over its vertices) or a vertex of the
// region is not on it (the star would drop it).
bool region_faces(const Mesh& m, const std::vector<Index>& region, std::vector<FaceLink>& faces,
                  std::vector<Index>& verts) {
  faces.clear();
  verts.clear();
  std::vector<Index> on_boundary;
  for (Index u : region) {
    for (int i = 0; i < 4; ++i) {
      const FaceLink l = m.mirror(u, i);
      if (link_is_tet(l) && std::find(region.begin(), region.end(), link_tet(l)) != region.end()) continue;
      faces.push_back(link_tet_face(u, i));
      const Triple f = m.face_verts(u, i);
      on_boundary.insert(on_boundary.end(), f.begin(), f.end());
    }
    verts.insert(verts.end(), m.tet(u), m.tet(u) + 4);
  }
  for (auto* v : {&verts, &on_boundary}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  return on_boundary.size() == verts.size() && faces.size() + 4 == 2 * verts.size();
}

// The tet on outward face f of a region with the apex x.
Quad star_tet(const Mesh& m, FaceLink f, Index x) {
  const Triple v = m.face_verts(link_tet(f), link_face(f));
  return {v[0], v[2], v[1], x};
}

bool sees(const Mesh& m, FaceLink f, const Vec3& x) {
  const Triple v = m.face_verts(link_tet(f), link_face(f));
  return orient3d_sign(m.point(v[0]), m.point(v[2]), m.point(v[1]), x) > 0;
}

// Grows region (from t and its neighbours) until x sees every face: the
// tet across each face x does not see joins, if usable. False when such a
// face is a boundary triangle, frozen, of another region, or the region
// would pass kMaxSplitRegion tets or stop being a ball.
bool grow_split_region(const Mesh& m, const Vec3& x, const FrozenSet* frozen, std::vector<Index>& region,
                       std::vector<FaceLink>& faces, std::vector<Index>& verts) {
  Status why = Status::Applied;
  while (region_faces(m, region, faces, verts)) {
    bool grown = false;
    for (FaceLink f : faces) {
      if (sees(m, f, x)) continue;
      const FaceLink across = m.mirror(link_tet(f), link_face(f));
      if (!link_is_tet(across) || !usable(m, link_tet(across), m.tet2tag[region[0]], frozen, &why)) return false;
      if (std::find(region.begin(), region.end(), link_tet(across)) != region.end()) continue;
      if (region.size() == kMaxSplitRegion) return false;
      region.push_back(link_tet(across));
      grown = true;
    }
    if (!grown) return true;
  }
  return false;
}

}  // namespace

Status split_tet_region(Mesh& m, Index t, const FrozenSet* frozen, Index* new_vertex) {
  if (t < 0 || t >= m.num_tet_slots() || !m.tet_alive(t)) return Status::InvalidInput;
  Status why = Status::Applied;
  if (!usable(m, t, m.tet2tag[t], frozen, &why)) return why;
  // The first region: t and its neighbours across faces between tets,
  // unfrozen and of its tag.
  std::vector<Index> first{t};
  for (int i = 0; i < 4; ++i) {
    const FaceLink l = m.mirror(t, i);
    if (link_is_tet(l) && usable(m, link_tet(l), m.tet2tag[t], frozen, &why)) first.push_back(link_tet(l));
  }
  if (first.size() < 2) return Status::NoGain;
  std::vector<FaceLink> faces;
  std::vector<Index> verts;
  if (!region_faces(m, first, faces, verts)) return Status::NoGain;
  // Candidates: the mean of the points that make each face's tet regular
  // (the improvement's vertex target), the centroid of the region's
  // vertices, and half way between them.
  Vec3 regular{0, 0, 0}, centroid{0, 0, 0};
  for (FaceLink fl : faces) {
    const Triple f = m.face_verts(link_tet(fl), link_face(fl));
    Vec3 apex;
    if (!regular_apex(m.point(f[0]), m.point(f[1]), m.point(f[2]), &apex)) return Status::NoGain;
    regular = add(regular, apex);
  }
  for (Index v : verts)
    for (int k = 0; k < 3; ++k) centroid[k] += m.point(v)[k];
  regular = scale(regular, 1.0 / static_cast<double>(faces.size()));
  centroid = scale(centroid, 1.0 / static_cast<double>(verts.size()));
  const Vec3 candidates[3] = {regular, centroid, scale(add(regular, centroid), 0.5)};
  // The best candidate: its star's worst tet against the region's.
  double gain = 0;
  int best = -1;
  std::vector<Index> region, best_region;
  for (int k = 0; k < 3; ++k) {
    region = first;
    if (!grow_split_region(m, candidates[k], frozen, region, faces, verts)) continue;
    double worst_old = INFINITY, worst_new = INFINITY;
    for (Index u : region) worst_old = std::min(worst_old, tet_mean_ratio(m, u));
    for (FaceLink f : faces) {
      const Triple v = m.face_verts(link_tet(f), link_face(f));
      worst_new = std::min(worst_new, tet_mean_ratio(m.point(v[0]), m.point(v[2]), m.point(v[1]), candidates[k]));
    }
    if (worst_new - worst_old > gain) {
      gain = worst_new - worst_old;
      best = k;
      best_region = region;
    }
  }
  if (best < 0) return Status::NoGain;
  region_faces(m, best_region, faces, verts);
  const Index x = m.add_vertex(candidates[best]);
  std::vector<Quad> fresh;
  for (FaceLink f : faces) fresh.push_back(star_tet(m, f, x));
  replace_tets(m, best_region, fresh);
  if (new_vertex) *new_vertex = x;
  return Status::Applied;
}

}  // namespace lamina
