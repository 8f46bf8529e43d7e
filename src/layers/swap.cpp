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
#include <map>

#include "layers/layers.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

using Tet = std::array<Index, 4>;
using Split = std::array<Tet, 3>;
using Triple = std::array<Index, 3>;

bool has_edge(const Split& s, Index a, Index b) {
  for (const Tet& t : s)
    if (std::find(t.begin(), t.end(), a) != t.end() && std::find(t.begin(), t.end(), b) != t.end()) return true;
  return false;
}

// The diagonal of each lateral quad (i, i+1, i+4, i+3) of prism v: true when
// it joins bottom i to top i+1.
std::array<bool, 3> diagonals(const std::array<Index, 6>& v, const Split& s) {
  std::array<bool, 3> d{};
  for (int i = 0; i < 3; ++i) d[i] = has_edge(s, v[i], v[(i + 1) % 3 + 3]);
  return d;
}

// The (rotation, diag15) of prism_split giving each diagonal signature, for
// the identity labelling; -1 where the signature is cyclic (Schonhardt).
struct SplitTable {
  int code[8];
  SplitTable() {
    std::fill(code, code + 8, -1);
    const std::array<Index, 6> ids{0, 1, 2, 3, 4, 5};
    for (int r = 0; r < 6; ++r)
      for (int d15 = 0; d15 < 2; ++d15) {
        Index t[3][4];
        prism_split(ids.data(), r, d15 != 0, t);
        Split sp;
        for (int k = 0; k < 3; ++k) std::copy_n(t[k], 4, sp[k].begin());
        const auto d = diagonals(ids, sp);
        code[d[0] | d[1] << 1 | d[2] << 2] = 2 * r + d15;
      }
  }
};

// The split of prism v with the given diagonals, if one exists.
bool split_with(const std::array<Index, 6>& v, const std::array<bool, 3>& want, Split* out) {
  static const SplitTable table;
  const int code = table.code[want[0] | want[1] << 1 | want[2] << 2];
  if (code < 0) return false;
  Index t[3][4];
  prism_split(v.data(), code / 2, code % 2 != 0, t);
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

bool all_positive(const Mesh& m, const Split& s) {
  for (const Tet& t : s)
    if (orient3d_sign(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3])) <= 0) return false;
  return true;
}

Triple key(Index a, Index b, Index c) {
  Triple k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

}  // namespace

// Replaces the tets of two prisms by new splits, relinking their faces.
static void replace_pair(Mesh& m, FrozenSet& frozen, LayerElement& e1, LayerElement& e2, const Split& s1,
                         const Split& s2) {
  std::map<Triple, FaceLink> outside;
  std::vector<Index> old;
  for (LayerElement* e : {&e1, &e2})
    for (Index t : e->tets) old.push_back(t);
  const Index tag = m.tet2tag[old[0]];
  for (Index t : old)
    for (int i = 0; i < 4; ++i) {
      const FaceLink l = m.mirror(t, i);
      if (link_is_tet(l) && std::find(old.begin(), old.end(), link_tet(l)) != old.end()) continue;
      auto f = m.face_verts(t, i);
      outside[key(f[0], f[1], f[2])] = l;
    }
  for (Index t : old) {
    frozen.erase(t);
    m.remove_tet(t);
  }
  std::map<Triple, std::pair<Index, int>> open;
  auto place = [&](const Split& s, LayerElement& e) {
    for (int k = 0; k < 3; ++k) {
      const Index nt = m.add_tet(s[k][0], s[k][1], s[k][2], s[k][3], tag);
      frozen.insert(nt);
      e.tets[k] = nt;
      for (int j = 0; j < 4; ++j) {
        auto f = m.face_verts(nt, j);
        const Triple kf = key(f[0], f[1], f[2]);
        auto out = outside.find(kf);
        if (out != outside.end()) {
          if (link_is_tet(out->second))
            m.set_adjacency(nt, j, link_tet(out->second), link_face(out->second));
          else if (link_is_tri(out->second))
            m.link_boundary(nt, j, link_tri_index(out->second));
          continue;
        }
        auto it = open.find(kf);
        if (it == open.end()) {
          open.emplace(kf, std::make_pair(nt, j));
        } else {
          m.set_adjacency(nt, j, it->second.first, it->second.second);
          open.erase(it);
        }
      }
    }
  };
  place(s1, e1);
  place(s2, e2);
}

void LayerBuilder::swap_diagonals(LayerStats& st) {
  // Complete prisms of this layer by their bottom edges.
  std::map<std::pair<Index, Index>, std::vector<Index>> edge2elements;
  for (Index k = first_element_of_layer_; k < static_cast<Index>(elements_.size()); ++k) {
    const LayerElement& e = elements_[k];
    if (e.is_tet || e.type != HybridType::Prism || !e.complete) continue;
    for (int i = 0; i < 3; ++i) {
      const Index a = e.verts[i], b = e.verts[(i + 1) % 3];
      edge2elements[{std::min(a, b), std::max(a, b)}].push_back(k);
    }
  }
  for (const auto& [edge, pair] : edge2elements) {
    if (pair.size() != 2) continue;
    LayerElement& e1 = elements_[pair[0]];
    LayerElement& e2 = elements_[pair[1]];
    Split s1, s2;
    for (int k = 0; k < 3; ++k) {
      std::copy_n(m_.tet(e1.tets[k]), 4, s1[k].begin());
      std::copy_n(m_.tet(e2.tets[k]), 4, s2[k].begin());
    }
    auto d1 = diagonals(e1.verts, s1), d2 = diagonals(e2.verts, s2);
    // The shared quad's index in each prism; flip its diagonal in both.
    auto quad_of = [&](const LayerElement& e) {
      for (int i = 0; i < 3; ++i) {
        const Index a = e.verts[i], b = e.verts[(i + 1) % 3];
        if (std::min(a, b) == edge.first && std::max(a, b) == edge.second) return i;
      }
      return -1;
    };
    const int q1 = quad_of(e1), q2 = quad_of(e2);
    // Only a shorter diagonal is worth a try (the paper's criterion for the
    // insertion order); its quality is checked below.
    {
      const Index a = e1.verts[q1], b = e1.verts[(q1 + 1) % 3];
      const Index ta = e1.verts[q1 + 3], tb = e1.verts[(q1 + 1) % 3 + 3];
      const bool a_tb = d1[q1];  // the current diagonal joins a and tb
      const double now = norm(sub(m_.point(a_tb ? a : b), m_.point(a_tb ? tb : ta)));
      const double other = norm(sub(m_.point(a_tb ? b : a), m_.point(a_tb ? ta : tb)));
      if (!(other < now)) continue;
    }
    d1[q1] = !d1[q1];
    d2[q2] = !d2[q2];
    Split n1, n2;
    if (!split_with(e1.verts, d1, &n1) || !split_with(e2.verts, d2, &n2)) continue;
    if (!all_positive(m_, n1) || !all_positive(m_, n2)) continue;
    if (worst_ratio(m_, n1, n2) <= worst_ratio(m_, s1, s2) * (1 + 1e-6)) continue;
    replace_pair(m_, frozen_, e1, e2, n1, n2);
    ++st.swaps;
  }
}

}  // namespace lamina
