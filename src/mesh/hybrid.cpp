// Splitting and recovering hybrid elements (see hybrid.hpp).
#include "mesh/hybrid.hpp"

#include <algorithm>

#include "base/error.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

// Orientation-preserving prism symmetries taking local vertex k to position 0.
constexpr int kPrismPerm[6][6] = {{0, 1, 2, 3, 4, 5}, {1, 2, 0, 4, 5, 3}, {2, 0, 1, 5, 3, 4},
                                  {3, 5, 4, 0, 2, 1}, {4, 3, 5, 1, 0, 2}, {5, 4, 3, 2, 1, 0}};

int argmin(const Index* v, int n) { return static_cast<int>(std::min_element(v, v + n) - v); }

}  // namespace

void prism_split(const Index* in, int rotation, bool diag15, Index out[3][4]) {
  Index v[6];
  const int* p = kPrismPerm[rotation];
  for (int i = 0; i < 6; ++i) v[i] = in[p[i]];
  // v[0] carries the diagonals of quads (0,1,4,3) and (2,0,3,5).
  const Index a[3][4] = {{v[0], v[1], v[2], v[5]}, {v[0], v[1], v[5], v[4]}, {v[0], v[4], v[5], v[3]}};
  const Index b[3][4] = {{v[0], v[1], v[2], v[4]}, {v[0], v[4], v[2], v[5]}, {v[0], v[4], v[5], v[3]}};
  for (int t = 0; t < 3; ++t) std::copy_n(diag15 ? a[t] : b[t], 4, out[t]);
}

namespace {

bool has_edge(const Index t[3][4], Index a, Index b) {
  for (int k = 0; k < 3; ++k)
    if (std::find(t[k], t[k] + 4, a) != t[k] + 4 && std::find(t[k], t[k] + 4, b) != t[k] + 4) return true;
  return false;
}

// (rotation, diag15) of prism_split for each diagonal signature d0 | d1 << 1
// | d2 << 2 (d_k: quad k cut from bottom k to top k+1); -1 where cyclic.
struct SplitTable {
  int code[8];
  SplitTable() {
    std::fill(code, code + 8, -1);
    const Index ids[6] = {0, 1, 2, 3, 4, 5};
    for (int r = 0; r < 6; ++r)
      for (int d15 = 0; d15 < 2; ++d15) {
        Index t[3][4];
        prism_split(ids, r, d15 != 0, t);
        int sig = 0;
        for (int k = 0; k < 3; ++k) sig |= has_edge(t, k, (k + 1) % 3 + 3) << k;
        code[sig] = 2 * r + d15;
      }
  }
};

}  // namespace

bool prism_split_with(const Index* verts, const std::array<bool, 3>& diag, Index out[3][4]) {
  static const SplitTable table;
  const int code = table.code[diag[0] | diag[1] << 1 | diag[2] << 2];
  if (code < 0) return false;
  prism_split(verts, code / 2, code % 2 != 0, out);
  return true;
}

namespace {

// The 3 tets of a prism; every quad face is cut from its smallest vertex.
void split_prism(const Index* in, Index out[3][4]) {
  const int r = argmin(in, 6);
  Index v[6];
  for (int i = 0; i < 6; ++i) v[i] = in[kPrismPerm[r][i]];
  prism_split(in, r, std::min(v[1], v[5]) < std::min(v[2], v[4]), out);
}

void split_pyramid(const Index* v, Index out[2][4]) {
  int k = argmin(v, 4);
  if (k == 0 || k == 2) {
    const Index s[2][4] = {{v[0], v[1], v[2], v[4]}, {v[0], v[2], v[3], v[4]}};
    std::copy_n(&s[0][0], 8, &out[0][0]);
  } else {
    const Index s[2][4] = {{v[1], v[2], v[3], v[4]}, {v[1], v[3], v[0], v[4]}};
    std::copy_n(&s[0][0], 8, &out[0][0]);
  }
}

// Gmsh hex faces, outward: bottom, top, then the sides from edge 0-1 on.
constexpr int kHexFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                 {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

// The cone from local vertex s over the hex faces away from it, face k cut
// from f[k][0] to f[k][2] when d02[k]: 6 tets.
void hex_cone(const Index* v, int s, const std::array<bool, 6>& d02, Index out[6][4]) {
  int n = 0;
  for (int k = 0; k < 6; ++k) {
    const int* f = kHexFaces[k];
    if (f[0] == s || f[1] == s || f[2] == s || f[3] == s) continue;
    const Index q[4] = {v[f[0]], v[f[1]], v[f[2]], v[f[3]]};
    const int j = d02[k] ? 0 : 1;  // the diagonal q[j] - q[j+2]
    const Index a = q[j], b = q[j + 1], c = q[j + 2], d = q[(j + 3) % 4];
    // (a, b, c) is outward, so the apex lies below it: (b, a, c, apex).
    const Index t[2][4] = {{b, a, c, v[s]}, {c, a, d, v[s]}};
    std::copy_n(&t[0][0], 8, &out[n][0]);
    n += 2;
  }
}

// The hex's face cuts from the smallest-vertex rule.
std::array<bool, 6> hex_rule_cuts(const Index* v) {
  std::array<bool, 6> d{};
  for (int k = 0; k < 6; ++k) {
    const Index q[4] = {v[kHexFaces[k][0]], v[kHexFaces[k][1]], v[kHexFaces[k][2]], v[kHexFaces[k][3]]};
    d[k] = argmin(q, 4) % 2 == 0;
  }
  return d;
}

// Every face at local vertex s is cut through s.
bool cuts_through(int s, const std::array<bool, 6>& d02) {
  for (int k = 0; k < 6; ++k)
    for (int p = 0; p < 4; ++p)
      if (kHexFaces[k][p] == s && (p % 2 == 0) != d02[k]) return false;
  return true;
}

void split_quad(const Index* v, Index out[2][3]) {
  int k = argmin(v, 4);
  if (k == 0 || k == 2) {
    const Index s[2][3] = {{v[0], v[1], v[2]}, {v[0], v[2], v[3]}};
    std::copy_n(&s[0][0], 6, &out[0][0]);
  } else {
    const Index s[2][3] = {{v[1], v[2], v[3]}, {v[1], v[3], v[0]}};
    std::copy_n(&s[0][0], 6, &out[0][0]);
  }
}

bool subset(const Index* part, int n, const HybridElement& h) {
  const int nv = hybrid_num_verts(h.type);
  for (int i = 0; i < n; ++i)
    if (std::find(h.verts.begin(), h.verts.begin() + nv, part[i]) == h.verts.begin() + nv) return false;
  return true;
}

bool parts_cover(const Mesh& m, const HybridElement& h) {
  const int np = hybrid_num_parts(h.type), nv = hybrid_num_verts(h.type);
  std::vector<Index> seen;
  for (int p = 0; p < np; ++p) {
    Index id = h.parts[p];
    if (h.type == HybridType::Quad) {
      if (id < 0 || id >= m.num_tris() || !subset(m.tri(id), 3, h)) return false;
      seen.insert(seen.end(), m.tri(id), m.tri(id) + 3);
    } else {
      if (id < 0 || id >= m.num_tet_slots() || !m.tet_alive(id) || !subset(m.tet(id), 4, h)) return false;
      seen.insert(seen.end(), m.tet(id), m.tet(id) + 4);
    }
  }
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  return static_cast<int>(seen.size()) == nv;
}

}  // namespace

const int (&hex_faces())[6][4] { return kHexFaces; }

int hybrid_faces(HybridType type, std::array<int, 4> out[6]) {
  static const std::array<int, 4> prism[5] = {{0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}, {0, 1, 2, -1}, {3, 4, 5, -1}};
  static const std::array<int, 4> pyramid[5] = {{0, 1, 2, 3}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}};
  if (type == HybridType::Hex) {
    for (int k = 0; k < 6; ++k) std::copy_n(kHexFaces[k], 4, out[k].begin());
    return 6;
  }
  if (type == HybridType::Quad) return 0;
  const std::array<int, 4>* f = type == HybridType::Prism ? prism : pyramid;
  std::copy(f, f + 5, out);
  return 5;
}

std::vector<HexSplit> hex_splits_with(const Index* v, const std::array<bool, 6>& d02) {
  std::vector<HexSplit> out;
  HexSplit t;
  auto take = [&](const Index (*tets)[4], int from, int n) {
    for (int k = 0; k < n; ++k) std::copy_n(tets[k], 4, t[from + k].begin());
  };
  // Cones from a vertex all of whose faces are cut through it.
  for (int s = 0; s < 8; ++s)
    if (cuts_through(s, d02)) {
      Index c[6][4];
      hex_cone(v, s, d02, c);
      take(c, 0, 6);
      out.push_back(t);
    }
  // Two prisms across a diagonal plane: for each pair of opposite faces
  // (as bottom 0-3 and top 4-7 of an orientation-preserving renumbering),
  // the plane through a diagonal of both.
  static const int frame[3][8] = {{0, 1, 2, 3, 4, 5, 6, 7}, {0, 4, 5, 1, 3, 7, 6, 2}, {0, 3, 7, 4, 1, 2, 6, 5}};
  std::vector<std::array<Index, 2>> cut;  // the prescribed diagonals
  for (int k = 0; k < 6; ++k) {
    const int* f = kHexFaces[k];
    const Index a = v[d02[k] ? f[0] : f[1]], b = v[d02[k] ? f[2] : f[3]];
    cut.push_back({std::min(a, b), std::max(a, b)});
  }
  auto is_cut = [&](Index a, Index b) {
    return std::find(cut.begin(), cut.end(), std::array<Index, 2>{std::min(a, b), std::max(a, b)}) != cut.end();
  };
  for (const auto& fr : frame) {
    Index w[8];
    for (int i = 0; i < 8; ++i) w[i] = v[fr[i]];
    for (int p = 0; p < 2; ++p) {
      // Plane through w[p]-w[p+2] and w[p+4]-w[p+6].
      if (!is_cut(w[p], w[p + 2]) || !is_cut(w[p + 4], w[p + 6])) continue;
      const int r = p, s1 = p + 1, s2 = p + 2, s3 = (p + 3) % 4;
      const Index A[6] = {w[r], w[s1], w[s2], w[r + 4], w[s1 + 4], w[s2 + 4]};
      const Index B[6] = {w[r], w[s2], w[s3], w[r + 4], w[s2 + 4], w[s3 + 4]};
      for (bool inner : {false, true}) {
        // Quad k of a prism (k, k+1, k+4, k+3) is cut 0-2 when its k - k+4
        // diagonal is prescribed; the inner quad (A's 2, B's 0) takes `inner`.
        const std::array<bool, 3> da{is_cut(A[0], A[4]), is_cut(A[1], A[5]), inner};
        const std::array<bool, 3> db{!inner, is_cut(B[1], B[5]), is_cut(B[2], B[3])};
        Index ta[3][4], tb[3][4];
        if (!prism_split_with(A, da, ta) || !prism_split_with(B, db, tb)) continue;
        take(ta, 0, 3);
        take(tb, 3, 3);
        out.push_back(t);
      }
    }
  }
  return out;
}

int canonical_split(HybridType type, const Index* verts, Index out[kMaxHybridParts][4]) {
  if (type == HybridType::Hex) {
    // Every face is cut from its smallest vertex s, so the three faces at s
    // are cut through s and the hex is the cone from s over the other three.
    hex_cone(verts, argmin(verts, 8), hex_rule_cuts(verts), out);
    return 6;
  }
  if (type == HybridType::Prism) {
    split_prism(verts, out);
    return 3;
  }
  if (type == HybridType::Pyramid) {
    Index p[2][4];
    split_pyramid(verts, p);
    std::copy_n(&p[0][0], 8, &out[0][0]);
    return 2;
  }
  return 0;
}

namespace {

// The corners of a prism, pyramid (its base corners, with the apex) or hex:
// a vertex and three neighbours, positive for the element as written.
int corners_of(HybridType type, const int (**out)[4]) {
  static const int prism[6][4] = {{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5}, {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}};
  static const int pyramid[4][4] = {{0, 1, 3, 4}, {1, 2, 0, 4}, {2, 3, 1, 4}, {3, 0, 2, 4}};
  static const int hex[8][4] = {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}};
  *out = type == HybridType::Prism ? prism : type == HybridType::Hex ? hex : pyramid;
  return type == HybridType::Prism ? 6 : type == HybridType::Pyramid ? 4 : type == HybridType::Hex ? 8 : 0;
}

}  // namespace

bool hybrid_corners_consistent(const Mesh& m, HybridType type, const Index* verts) {
  const int(*corners)[4];
  const int n = corners_of(type, &corners);
  if (n == 0) return false;
  int first = 0;
  for (int k = 0; k < n; ++k) {
    const int* c = corners[k];
    const int s = orient3d_sign(m.point(verts[c[0]]), m.point(verts[c[1]]), m.point(verts[c[2]]), m.point(verts[c[3]]));
    if (s == 0 || (first != 0 && s != first)) return false;
    first = s;
  }
  return true;
}

double hybrid_scaled_jacobian(const Mesh& m, HybridType type, const Index* verts) {
  const int(*corners)[4];
  const int n = corners_of(type, &corners);
  double worst = n == 0 ? 0.0 : 1.0;
  for (int k = 0; k < n; ++k) {
    const int* c = corners[k];
    const Vec3 o = m.point(verts[c[0]]);
    Vec3 e[3];
    for (int i = 0; i < 3; ++i) {
      const Vec3 d = sub(m.point(verts[c[i + 1]]), o);
      const double len = norm(d);
      if (!(len > 0)) return 0.0;
      e[i] = {d[0] / len, d[1] / len, d[2] / len};
    }
    worst = std::min(worst, dot(cross(e[0], e[1]), e[2]));
  }
  return worst;
}

std::vector<double> hybrid_scaled_jacobians(const Mesh& m, HybridType type) {
  std::vector<double> out;
  for (const HybridElement& h : m.hybrids)
    if (h.type == type) out.push_back(hybrid_scaled_jacobian(m, h.type, h.verts.data()));
  return out;
}

bool parts_are(const Mesh& m, const Index* parts, const Index t[][4], int n) {
  if (n == 0) return false;
  std::vector<std::array<Index, 4>> want, have;
  for (int k = 0; k < n; ++k) {
    std::array<Index, 4> a{t[k][0], t[k][1], t[k][2], t[k][3]};
    std::sort(a.begin(), a.end());
    want.push_back(a);
    if (parts[k] < 0 || parts[k] >= m.num_tet_slots() || !m.tet_alive(parts[k])) return false;
    std::array<Index, 4> b;
    std::copy_n(m.tet(parts[k]), 4, b.begin());
    std::sort(b.begin(), b.end());
    have.push_back(b);
  }
  std::sort(want.begin(), want.end());
  std::sort(have.begin(), have.end());
  return want == have;
}

bool split_matches(const Mesh& m, HybridType type, const Index* verts, const Index* parts) {
  Index t[kMaxHybridParts][4];
  const int n = canonical_split(type, verts, t);
  return parts_are(m, parts, t, n);
}

Index add_hybrid(Mesh& m, HybridType type, const Index* verts, Index tag, Index layer) {
  HybridElement h;
  h.type = type;
  h.tag = tag;
  h.layer = layer;
  std::copy_n(verts, hybrid_num_verts(type), h.verts.begin());
  if (type != HybridType::Quad) {
    Index t[kMaxHybridParts][4];
    const int n = canonical_split(type, verts, t);
    for (int k = 0; k < n; ++k) h.parts[k] = m.add_tet(t[k][0], t[k][1], t[k][2], t[k][3], tag);
  } else {
    Index t[2][3];
    split_quad(verts, t);
    for (int k = 0; k < 2; ++k) h.parts[k] = m.add_tri(t[k][0], t[k][1], t[k][2], tag);
  }
  m.hybrids.push_back(h);
  return static_cast<Index>(m.hybrids.size()) - 1;
}

Index record_hybrid(Mesh& m, HybridType type, const Index* verts, const Index* parts, Index tag, Index layer) {
  HybridElement h;
  h.type = type;
  h.tag = tag;
  h.layer = layer;
  std::copy_n(verts, hybrid_num_verts(type), h.verts.begin());
  std::copy_n(parts, hybrid_num_parts(type), h.parts.begin());
  if (!parts_cover(m, h)) throw_error("record_hybrid: the given parts do not form the element");
  m.hybrids.push_back(h);
  return static_cast<Index>(m.hybrids.size()) - 1;
}

bool hybrid_intact(const Mesh& m, Index h) { return parts_cover(m, m.hybrids[h]); }

Index drop_broken_hybrids(Mesh& m) {
  std::vector<HybridElement> kept;
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h)
    if (hybrid_intact(m, h)) kept.push_back(m.hybrids[h]);
  Index dropped = static_cast<Index>(m.hybrids.size() - kept.size());
  m.hybrids = std::move(kept);
  return dropped;
}

std::vector<Index> tet2hybrid(const Mesh& m) {
  std::vector<Index> out(m.num_tet_slots(), kInvalid);
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) {
    const auto& e = m.hybrids[h];
    if (e.type == HybridType::Quad) continue;
    for (int p = 0; p < hybrid_num_parts(e.type); ++p)
      if (e.parts[p] >= 0 && e.parts[p] < m.num_tet_slots()) out[e.parts[p]] = h;
  }
  return out;
}

std::vector<Index> tri2hybrid(const Mesh& m) {
  std::vector<Index> out(m.num_tris(), kInvalid);
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) {
    const auto& e = m.hybrids[h];
    if (e.type != HybridType::Quad) continue;
    for (int p = 0; p < 2; ++p)
      if (e.parts[p] >= 0 && e.parts[p] < m.num_tris()) out[e.parts[p]] = h;
  }
  return out;
}

}  // namespace lamina
