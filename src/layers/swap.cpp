// Layer optimisation, second half: diagonal swaps of the quad faces shared
// by two prisms of the same layer.
//
// A lateral quad (a, b, b', a') of two neighbouring prisms is cut by a-b' or
// b-a' depending on the insertion order. Swapping it re-cuts both prisms
// (each keeps its other two diagonals; a cyclic choice, Schonhardt's prism,
// has no cut and is skipped). The swap is applied only when the six new tets
// are positive (exact) and the worst mean ratio of the two prisms improves;
// the external faces of the pair are unchanged, so the rest of the mesh and
// its links are untouched.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "layers/layers.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"
#include "operators/swap.hpp"

namespace lamina {
namespace {

using Tet = std::array<Index, 4>;
using Split = std::array<Tet, 3>;

bool has(const Tet& t, Index v) { return t[0] == v || t[1] == v || t[2] == v || t[3] == v; }

bool has_edge(const Split& s, Index a, Index b) {
  for (const Tet& t : s)
    if (has(t, a) && has(t, b)) return true;
  return false;
}

// The diagonal of each lateral quad (i, i+1, i+4, i+3) of prism v: true when
// it joins bottom i to top i+1.
std::array<bool, 3> diagonals(const std::array<Index, kMaxHybridVerts>& v, const Split& s) {
  std::array<bool, 3> d{};
  for (int i = 0; i < 3; ++i) d[i] = has_edge(s, v[i], v[(i + 1) % 3 + 3]);
  return d;
}

// The split of prism v with the given diagonals, if one exists.
bool split_with(const std::array<Index, kMaxHybridVerts>& v, const std::array<bool, 3>& want, Split* out) {
  Index t[3][4];
  if (!prism_split_with(v.data(), want, t)) return false;
  for (int k = 0; k < 3; ++k) std::copy_n(t[k], 4, (*out)[k].begin());
  return true;
}

// Mean ratio cubed, up to a constant: V^2 / (sum of squared edges)^3 (no
// cube root, no angles); the same order as the mean ratio for positive tets.
double shape(const Mesh& m, const Tet& t) {
  const Vec3 p[4] = {m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3])};
  const double v = dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0])));
  double l2 = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) l2 += dot(sub(p[j], p[i]), sub(p[j], p[i]));
  return v > 0 ? v * v / (l2 * l2 * l2) : -1;
}

double worst_ratio(const Mesh& m, const Split& a, const Split& b) {
  double w = INFINITY;
  for (const Split* s : {&a, &b})
    for (const Tet& t : *s) w = std::min(w, shape(m, t));
  return w;
}

// worst_ratio(m, a, b) > bound, stopping at the first tet that reaches the
// bound (the running minimum only decreases: the same answer).
bool worst_above(const Mesh& m, const Split& a, const Split& b, double bound) {
  double w = INFINITY;
  for (const Split* s : {&a, &b})
    for (const Tet& t : *s) {
      w = std::min(w, shape(m, t));
      if (w <= bound) return false;
    }
  return !(w <= bound);
}

bool all_positive(const Mesh& m, const Split& s) {
  for (const Tet& t : s)
    if (orient3d_sign(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3])) <= 0) return false;
  return true;
}

}  // namespace

// Replaces the tets of two prisms by new splits (replace_tets relinks
// their faces), keeping them in K.
static void replace_pair(Mesh& m, FrozenSet& frozen, LayerElement& e1, LayerElement& e2, const Split& s1,
                         const Split& s2) {
  thread_local std::vector<Index> old, created;
  thread_local std::vector<std::array<Index, 4>> fresh;
  old.clear();
  fresh.clear();
  for (LayerElement* e : {&e1, &e2}) old.insert(old.end(), e->tets.begin(), e->tets.begin() + 3);
  for (const Split* s : {&s1, &s2})
    for (const Tet& t : *s) fresh.push_back(t);
  for (Index t : old) frozen.erase(t);
  replace_tets(m, old, fresh, &created);
  for (int k = 0; k < 3; ++k) {
    e1.tets[k] = created[k];
    e2.tets[k] = created[3 + k];
  }
  for (Index t : created) frozen.insert(t);
}

// The pair of prisms e1 < e2 sharing bottom edge (lo, hi): swap their
// common quad's diagonal when it gets shorter and the pair's worst tet better.
static bool try_swap(Mesh& m, FrozenSet& frozen, LayerElement& e1, LayerElement& e2, Index lo, Index hi) {
  // The shared quad's index in each prism; flip its diagonal in both.
  auto quad_of = [&](const LayerElement& e) {
    for (int i = 0; i < 3; ++i) {
      const Index a = e.verts[i], b = e.verts[(i + 1) % 3];
      if (std::min(a, b) == lo && std::max(a, b) == hi) return i;
    }
    return -1;
  };
  const int q1 = quad_of(e1), q2 = quad_of(e2);
  if (q1 < 0 || q2 < 0) return false;
  // Only a shorter diagonal is worth a try (the paper's criterion for the
  // insertion order); its quality is checked below. The second prism's tets
  // are read only past this test (most pairs stop here).
  Split s1, s2;
  for (int k = 0; k < 3; ++k) std::copy_n(m.tet(e1.tets[k]), 4, s1[k].begin());
  {
    const Index a = e1.verts[q1], b = e1.verts[(q1 + 1) % 3];
    const Index ta = e1.verts[q1 + 3], tb = e1.verts[(q1 + 1) % 3 + 3];
    const bool a_tb = has_edge(s1, a, tb);  // the current diagonal joins a and tb
    const double now = norm(sub(m.point(a_tb ? a : b), m.point(a_tb ? tb : ta)));
    const double other = norm(sub(m.point(a_tb ? b : a), m.point(a_tb ? ta : tb)));
    if (!(other < now)) return false;
  }
  for (int k = 0; k < 3; ++k) std::copy_n(m.tet(e2.tets[k]), 4, s2[k].begin());
  auto d1 = diagonals(e1.verts, s1), d2 = diagonals(e2.verts, s2);
  d1[q1] = !d1[q1];
  d2[q2] = !d2[q2];
  Split n1, n2;
  if (!split_with(e1.verts, d1, &n1) || !split_with(e2.verts, d2, &n2)) return false;
  if (!all_positive(m, n1) || !all_positive(m, n2)) return false;
  if (!worst_above(m, n1, n2, worst_ratio(m, s1, s2) * (1 + 1e-6))) return false;
  replace_pair(m, frozen, e1, e2, n1, n2);
  return true;
}

// The wall faces across each face's edges, by column pair (faces of a
// split vertex's different sectors do not share columns, so the prisms
// beside a multi-normal gap are no neighbours); kInvalid at a wall border
// or where more than two faces share the columns. Found from column a's
// faces (wall2faces_), once face2cols_ is final (end of construction).
void LayerBuilder::find_face_neighbours() {
  const Index nf = static_cast<Index>(face2cols_.size());
  face2faces_.assign(3 * static_cast<std::size_t>(nf), kInvalid);
  for (Index f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e) {
      const Index a = face2cols_[f][e], b = face2cols_[f][(e + 1) % 3];
      Index other = kInvalid;
      int users = 0;
      for (Index k = wall2faces_start_[a]; k < wall2faces_start_[a + 1]; ++k) {
        const Index g = wall2faces_[k];
        const auto& gc = face2cols_[g];
        if (g == f || (gc[0] != b && gc[1] != b && gc[2] != b)) continue;
        other = g;
        ++users;
      }
      if (users == 1) face2faces_[3 * static_cast<std::size_t>(f) + e] = other;
    }
}

// Each pair of complete prisms of this layer on neighbouring wall faces,
// once, in wall-face order (the prisms were created in that order too, so
// the walk reads them in turn).
void LayerBuilder::swap_diagonals(LayerStats& st) {
  const Index nf = static_cast<Index>(face2cols_.size());
  face2elem_.assign(nf, kInvalid);
  for (Index k = first_element_of_layer_; k < static_cast<Index>(elements_.size()); ++k) {
    const LayerElement& e = elements_[k];
    if (e.base == ElementBase::Face && !e.is_tet && e.type == HybridType::Prism && e.complete) face2elem_[e.face] = k;
  }
  for (Index f = 0; f < nf; ++f) {
    if (face2elem_[f] == kInvalid) continue;
    for (int e = 0; e < 3; ++e) {
      const Index g = face2faces_[3 * f + e];
      if (g == kInvalid || g < f || face2elem_[g] == kInvalid) continue;
      // The shared edge's bottoms: its columns' vertices below this layer's tops.
      const Index a = face2cols_[f][e], b = face2cols_[f][(e + 1) % 3];
      const Index va = columns_[a][columns_[a].size() - 2], vb = columns_[b][columns_[b].size() - 2];
      if (try_swap(m_, frozen_, elements_[face2elem_[f]], elements_[face2elem_[g]], std::min(va, vb),
                   std::max(va, vb)))
        ++st.swaps;
    }
  }
}

}  // namespace lamina
