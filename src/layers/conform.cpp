// Hybrid output: bring layer elements to the cut every reader makes.
//
// A prism, pyramid or hex (a multi-normal gap cell) written as one element
// is cut again on reading, each quad face from its smallest vertex
// (Dompierre's rule). The layer's own cuts follow the insertion order and
// the swaps, so before writing, every element that can be is re-cut to that
// rule: all its new tets must be
// positive, and each quad face it shares with something that keeps its cut
// (plain tets, boundary triangles on a sliding plane) must already follow
// the rule. Elements that cannot stay tets in the output; a prism or hex
// among them is re-cut as tets to the rule where it meets written elements,
// so the fallback does not spread. The mesh the reader rebuilds is then
// exactly this one.
#include <algorithm>
#include <array>

#include "layers/layers.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"
#include "mesh/quality.hpp"

namespace lamina {
namespace {

using Quad = std::array<Index, 4>;

constexpr int kMaxQuads = 6;

// The element's quads (hybrid_faces order), as vertex ids.
int quads_of(const LayerElement& e, Quad out[kMaxQuads]) {
  std::array<int, 4> f[6];
  int nq = 0;
  for (int k = 0, nf = hybrid_faces(e.type, f); k < nf; ++k)
    if (f[k][3] >= 0) out[nq++] = {e.verts[f[k][0]], e.verts[f[k][1]], e.verts[f[k][2]], e.verts[f[k][3]]};
  return nq;
}

Quad key(const Quad& q) {
  Quad k = q;
  std::sort(k.begin(), k.end());
  return k;
}

// Does the quad's cut in these tets join q0-q2 (true) or q1-q3?
bool cut_02(const Mesh& m, const LayerElement& e, const Quad& q) {
  for (Index t : e.tets) {
    if (t == kInvalid) continue;
    const Index* tv = m.tet(t);
    if (std::find(tv, tv + 4, q[0]) != tv + 4 && std::find(tv, tv + 4, q[2]) != tv + 4) return true;
  }
  return false;
}

// All n tets positive (exact).
bool all_positive(const Mesh& m, const Index t[][4], int n) {
  for (int k = 0; k < n; ++k)
    if (orient3d_sign(m.point(t[k][0]), m.point(t[k][1]), m.point(t[k][2]), m.point(t[k][3])) <= 0) return false;
  return true;
}

bool rule_02(const Quad& q) {
  const int k = static_cast<int>(std::min_element(q.begin(), q.end()) - q.begin());
  return k % 2 == 0;
}

// The two tets outside K across the quad's triangles, when they stand on
// it with one apex (a pyramid the quad's cut splits): they can take either
// cut by a 2-2 flip. tets[0] == kInvalid when not.
struct VolumeFlip {
  Index tets[2] = {kInvalid, kInvalid};
  Index apex = kInvalid;
};

VolumeFlip volume_flip(const Mesh& m, const FrozenSet& frozen, const LayerElement& e, const Quad& q) {
  VolumeFlip f;
  int n = 0;
  auto in_quad = [&](Index v) { return std::find(q.begin(), q.end(), v) != q.end(); };
  for (Index t : e.tets) {
    if (t == kInvalid) continue;
    for (int i = 0; i < 4; ++i) {
      const Index* tv = m.tet(t);
      bool on = true;
      for (int k = 0; k < 4; ++k) on = on && (k == i || in_quad(tv[k]));
      const FaceLink l = m.mirror(t, i);
      if (!on || !link_is_tet(l)) continue;
      const Index across = link_tet(l);
      if (n == 2 || frozen.contains(across)) return {};
      const Index* av = m.tet(across);
      const Index apex = *std::find_if(av, av + 4, [&](Index v) { return !in_quad(v); });
      if (n == 1 && (apex != f.apex || across == f.tets[0])) return {};
      f.tets[n++] = across;
      f.apex = apex;
    }
  }
  return n == 2 ? f : VolumeFlip{};
}

// The flip's tets for the cut q0-q2 (cut02) or q1-q3, oriented as the tets
// it has for the other cut; false unless all four are strictly of one sign.
bool flip_tets(const Mesh& m, const VolumeFlip& f, const Quad& q, bool cut02, Index out[2][4]) {
  auto tris = [&](bool c02, Index t[2][3]) {
    const int a = c02 ? 0 : 1;
    const Index x[2][3] = {{q[a], q[a + 1], q[a + 2]}, {q[a + 2], q[(a + 3) % 4], q[a]}};
    std::copy_n(&x[0][0], 6, &t[0][0]);
  };
  auto sign = [&](const Index* t) {
    return orient3d_sign(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(f.apex));
  };
  Index now[2][3], next[2][3];
  tris(!cut02, now);
  tris(cut02, next);
  const int s = sign(now[0]);
  if (s == 0 || sign(now[1]) != s || sign(next[0]) != s || sign(next[1]) != s) return false;
  for (int k = 0; k < 2; ++k) {
    const Index* t = next[k];
    const Index o[4] = {s > 0 ? t[0] : t[1], s > 0 ? t[1] : t[0], t[2], f.apex};
    std::copy_n(o, 4, out[k]);
  }
  return true;
}

// Per element quad, found once: the element across (or none), the quad's
// id, whether it lies on the boundary, and the cut it has now.
struct Side {
  Index partner = kInvalid, quad = kInvalid;
  bool boundary = false, cut02 = false;
};
using Sides = std::vector<std::array<Side, kMaxQuads>>;

// Quads only the volume's tets share (a ridge's top hex), per quad id:
// where those tets can take the rule's cut (volume_flip, flip_tets) and the
// pair gets no worse in mean ratio (the volume's quality the layer report
// gave stands for the hybrid output too), the flip, and the quad then
// follows the rule as if another hybrid shared it; a tet across two such
// quads flips neither. open: the elements not fixed.
std::vector<VolumeFlip> volume_flips(const Mesh& m, const FrozenSet& frozen, const std::vector<LayerElement>& elements,
                                     const std::vector<char>& open, const Sides& sides, Index nquads) {
  std::vector<VolumeFlip> flips(nquads);
  std::vector<Index> across;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (!open[i]) continue;
    Quad q[kMaxQuads];
    for (int k = 0, nq = quads_of(elements[i], q); k < nq; ++k) {
      const Side& sd = sides[i][k];
      Index t[2][4];
      if (sd.partner != kInvalid || sd.boundary || sd.cut02 == rule_02(q[k])) continue;
      const VolumeFlip f = volume_flip(m, frozen, elements[i], q[k]);
      if (f.tets[0] == kInvalid || !flip_tets(m, f, q[k], rule_02(q[k]), t)) continue;
      auto ratio = [&](const Index* x) {
        return tet_mean_ratio(m.point(x[0]), m.point(x[1]), m.point(x[2]), m.point(x[3]));
      };
      const double before = std::min(tet_mean_ratio(m, f.tets[0]), tet_mean_ratio(m, f.tets[1]));
      if (std::min(ratio(t[0]), ratio(t[1])) < before) continue;
      flips[sd.quad] = f;
      across.insert(across.end(), f.tets, f.tets + 2);
    }
  }
  std::sort(across.begin(), across.end());
  for (VolumeFlip& f : flips)
    for (Index t : {f.tets[0], f.tets[1]})
      if (t != kInvalid &&
          std::upper_bound(across.begin(), across.end(), t) - std::lower_bound(across.begin(), across.end(), t) > 1)
        f = VolumeFlip{};
  return flips;
}

// The two boundary triangles tris of quad q replaced by the two of the
// rule's cut (from its smallest vertex), outward as they were.
void recut_boundary_quad(Mesh& m, const Index tris[2], const Quad& q) {
  const Index* a = m.tri(tris[0]);
  const Index tri_tag = m.tri2tag[tris[0]];
  // The outward cycle of the quad: a has three of its vertices in outward
  // order; the missing one goes between the two a-vertices that are
  // opposite in the quad.
  Index cyc[4];
  const Index missing = *std::find_if(q.begin(), q.end(), [&](Index v) { return v != a[0] && v != a[1] && v != a[2]; });
  int pos = 0;
  for (int c = 0; c < 3; ++c) {
    cyc[pos++] = a[c];
    const Index next = a[(c + 1) % 3];
    const int ic = static_cast<int>(std::find(q.begin(), q.end(), a[c]) - q.begin());
    const int in = static_cast<int>(std::find(q.begin(), q.end(), next) - q.begin());
    if ((ic + 2) % 4 == in) cyc[pos++] = missing;
  }
  const int r = static_cast<int>(std::min_element(cyc, cyc + 4) - cyc);
  const Index c0 = cyc[r], c1 = cyc[(r + 1) % 4], c2 = cyc[(r + 2) % 4], c3 = cyc[(r + 3) % 4];
  m.remove_tri(std::max(tris[0], tris[1]));
  m.remove_tri(std::min(tris[0], tris[1]));
  m.add_tri(c0, c1, c2, tri_tag);
  m.add_tri(c0, c2, c3, tri_tag);
}

}  // namespace

Index LayerBuilder::conform_hybrids() {
  const Index ne = static_cast<Index>(elements_.size());
  // Hybrid: written whole, cut to the rule. Flexible: a complete prism
  // written as its tets, cut to the rule where it meets another hybrid or
  // flexible element and as it is where it meets fixed tets. Fixed: keeps
  // its tets.
  enum : char { kFixed, kFlexible, kHybrid };
  std::vector<char> state(ne, kFixed);
  struct QuadEntry {
    Quad key;
    Index element;
    int side;
    bool operator<(const QuadEntry& o) const { return key < o.key; }
  };
  std::vector<QuadEntry> quad_entries;
  for (Index i = 0; i < ne; ++i) {
    const LayerElement& e = elements_[i];
    if (e.is_tet || !e.complete || e.merged) continue;
    bool alive = true;
    for (int p = 0; p < hybrid_num_parts(e.type); ++p) alive = alive && m_.tet_alive(e.tets[p]);
    if (!alive) continue;
    Index t[kMaxHybridParts][4];
    const bool positive = all_positive(m_, t, canonical_split(e.type, e.verts.data(), t));
    state[i] = positive ? kHybrid : e.type != HybridType::Pyramid ? kFlexible : kFixed;
    if (state[i] == kFixed) continue;
    Quad q[kMaxQuads];
    for (int k = 0, nq = quads_of(e, q); k < nq; ++k) quad_entries.push_back({key(q[k]), i, k});
  }
  std::sort(quad_entries.begin(), quad_entries.end());
  // Quads on the boundary (two boundary triangles) are re-cut with them.
  auto boundary_tris = [&](const LayerElement& e, const Quad& q, Index out[2]) {
    int n = 0;
    for (Index t : e.tets) {
      if (t == kInvalid) continue;
      for (int i = 0; i < 4; ++i) {
        const FaceLink l = m_.mirror(t, i);
        if (!link_is_tri(l)) continue;
        const Index* tv = m_.tri(link_tri_index(l));
        bool in = true;
        for (int c = 0; c < 3; ++c) in = in && std::find(q.begin(), q.end(), tv[c]) != q.end();
        if (in && n < 2) out[n++] = link_tri_index(l);
      }
    }
    return n;
  };
  Sides sides(ne);
  Index nquads = 0;
  for (std::size_t a = 0; a < quad_entries.size(); ++nquads) {
    std::size_t b = a + 1;
    while (b < quad_entries.size() && quad_entries[b].key == quad_entries[a].key) ++b;
    for (std::size_t x = a; x < b; ++x) {
      const Index i = quad_entries[x].element;
      const int c = quad_entries[x].side;
      Quad q[kMaxQuads];
      quads_of(elements_[i], q);
      Side& sd = sides[i][c];
      sd.quad = nquads;
      for (std::size_t y = a; y < b; ++y)
        if (y != x) sd.partner = quad_entries[y].element;
      Index tris[2];
      sd.boundary = sd.partner == kInvalid && boundary_tris(elements_[i], q[c], tris) == 2;
      sd.cut02 = cut_02(m_, elements_[i], q[c]);
    }
    a = b;
  }
  // Quads whose cut a flexible prism settled on where the rule left it no
  // split (its partner across takes the same): the pinned diagonal.
  std::vector<std::array<Index, 2>> pinned(nquads, {kInvalid, kInvalid});
  auto diagonal_02 = [](const Quad& q, bool c02) {
    return c02 ? std::array<Index, 2>{std::min(q[0], q[2]), std::max(q[0], q[2])}
               : std::array<Index, 2>{std::min(q[1], q[3]), std::max(q[1], q[3])};
  };
  std::vector<char> open(ne);
  for (Index i = 0; i < ne; ++i) open[i] = state[i] != kFixed;
  const std::vector<VolumeFlip> flips = volume_flips(m_, frozen_, elements_, open, sides, nquads);
  auto flippable = [&](const Side& sd) { return sd.quad != kInvalid && flips[sd.quad].tets[0] != kInvalid; };
  auto is_pinned = [&](const Side& sd) { return pinned[sd.quad][0] != kInvalid; };
  auto shared_open = [&](const Side& sd) { return sd.partner != kInvalid && state[sd.partner] != kFixed; };
  // The cut element i needs on its quad c (q): a pinned one; the rule where
  // another hybrid or flexible element shares it (or, for a hybrid, where it
  // lies on the boundary: its triangles are re-cut too); else the cut it has
  // (what fixed tets on the other side have).
  auto wanted_02 = [&](Index i, int c, const Quad& q) {
    const Side& sd = sides[i][c];
    if (is_pinned(sd)) return diagonal_02(q, true) == pinned[sd.quad];
    if (shared_open(sd)) return rule_02(q);
    if (state[i] == kHybrid && sd.boundary) return rule_02(q);
    if (flippable(sd)) return rule_02(q);
    return sd.cut02;
  };
  using Cuts = std::array<bool, kMaxQuads>;
  // A positive split of prism or hex i with these cuts (quads_of order).
  auto positive_split = [&](Index i, const Cuts& d, Index t[kMaxHybridParts][4]) {
    const Index* v = elements_[i].verts.data();
    if (elements_[i].type == HybridType::Prism)
      return prism_split_with(v, {d[0], d[1], d[2]}, t) && all_positive(m_, t, 3);
    for (const HexSplit& s : hex_splits_with(v, {d[0], d[1], d[2], d[3], d[4], d[5]})) {
      for (int k = 0; k < 6; ++k) std::copy(s[k].begin(), s[k].end(), t[k]);
      if (all_positive(m_, t, 6)) return true;
    }
    return false;
  };
  auto wanted = [&](Index i, const Quad q[kMaxQuads], int nq) {
    Cuts d{};
    for (int k = 0; k < nq; ++k) d[k] = wanted_02(i, k, q[k]);
    return d;
  };
  // The flexible split of element i, if its wanted cuts allow a positive one.
  auto flexible_split = [&](Index i, Index t[kMaxHybridParts][4]) {
    Quad q[kMaxQuads];
    const int nq = quads_of(elements_[i], q);
    return positive_split(i, wanted(i, q, nq), t);
  };
  // Where the wanted cuts give no split, the other cut of one quad shared
  // with a hybrid or flexible element may: pin it there.
  auto settle = [&](Index i) {
    Quad q[kMaxQuads];
    const int nq = quads_of(elements_[i], q);
    const Cuts want = wanted(i, q, nq);
    for (int k = 0; k < nq; ++k) {
      const Side& sd = sides[i][k];
      if (is_pinned(sd) || !shared_open(sd)) continue;
      Cuts d = want;
      d[k] = !d[k];
      Index t[kMaxHybridParts][4];
      if (!positive_split(i, d, t)) continue;
      pinned[sd.quad] = diagonal_02(q[k], d[k]);
      return true;
    }
    return false;
  };
  // Fixed: it keeps its cuts, and pins on its quads follow them.
  auto make_fixed = [&](Index i) {
    state[i] = kFixed;
    Quad q[kMaxQuads];
    for (int k = 0, nq = quads_of(elements_[i], q); k < nq; ++k) {
      const Side& sd = sides[i][k];
      if (is_pinned(sd)) pinned[sd.quad] = diagonal_02(q[k], sd.cut02);
    }
  };
  // Hybrid -> flexible -> fixed, until every element can be cut as it wants:
  // passes in element order, as if every element were looked at in each,
  // but only those a change can affect are (what an element wants depends
  // on its quads' partners and pins alone): the element that changed, in
  // the next pass, and its partners, later in this pass or in the next. The
  // ladders of hexahedra at trailing-edge fans took 19 full passes.
  std::vector<char> dirty(ne, 1), next_dirty(ne, 0);
  for (bool any = true; any;) {
    any = false;
    for (Index i = 0; i < ne; ++i) {
      if (!dirty[i]) continue;
      dirty[i] = 0;
      bool changed = false;
      if (state[i] == kHybrid) {
        Quad q[kMaxQuads];
        for (int k = 0, nq = quads_of(elements_[i], q); k < nq; ++k)
          if (wanted_02(i, k, q[k]) != rule_02(q[k])) {
            if (elements_[i].type != HybridType::Pyramid) state[i] = kFlexible;
            else make_fixed(i);
            changed = true;
            break;
          }
      }
      Index t[kMaxHybridParts][4];
      if (state[i] == kFlexible && !flexible_split(i, t)) {
        changed = true;
        if (!settle(i)) make_fixed(i);
      }
      if (!changed) continue;
      any = true;
      next_dirty[i] = 1;
      for (const Side& sd : sides[i])
        if (sd.partner != kInvalid) (sd.partner > i ? dirty : next_dirty)[sd.partner] = 1;
    }
    dirty.swap(next_dirty);
  }
  Index recut = 0;
  for (Index i = 0; i < ne; ++i) {
    LayerElement& e = elements_[i];
    if (state[i] == kFixed) continue;
    Index t[kMaxHybridParts][4];
    const int n = state[i] == kHybrid ? canonical_split(e.type, e.verts.data(), t)
                                      : (flexible_split(i, t), hybrid_num_parts(e.type));
    if (parts_are(m_, e.tets.data(), t, n)) continue;
    const Index tag = m_.tet2tag[e.tets[0]];
    // The volume's tets across a flippable quad take the rule's cut with it.
    Quad fq[kMaxQuads];
    for (int k = 0, nq = quads_of(e, fq); k < nq; ++k) {
      const Side& sd = sides[i][k];
      if (!flippable(sd)) continue;
      const VolumeFlip& f = flips[sd.quad];
      Index ft[2][4];
      flip_tets(m_, f, fq[k], rule_02(fq[k]), ft);
      const Index vtag = m_.tet2tag[f.tets[0]];
      m_.remove_tet(f.tets[0]);
      m_.remove_tet(f.tets[1]);
      for (const auto& x : ft) m_.add_tet(x[0], x[1], x[2], x[3], vtag);
    }
    // Boundary quads of a hybrid: their triangles follow the new cut (a
    // flexible element keeps the cut it has there).
    Quad q[kMaxQuads];
    for (int k = 0, nq = state[i] == kHybrid ? quads_of(e, q) : 0; k < nq; ++k) {
      Index tris[2];
      if (boundary_tris(e, q[k], tris) != 2 || cut_02(m_, e, q[k]) == rule_02(q[k])) continue;
      recut_boundary_quad(m_, tris, q[k]);
    }
    for (int k = 0; k < n; ++k) {
      frozen_.erase(e.tets[k]);
      m_.remove_tet(e.tets[k]);
    }
    for (int k = 0; k < n; ++k) {
      e.tets[k] = m_.add_tet(t[k][0], t[k][1], t[k][2], t[k][3], tag);
      frozen_.insert(e.tets[k]);
    }
    if (!e.gap_tets.empty()) e.gap_tets.assign(e.tets.begin(), e.tets.begin() + n);
    ++recut;
  }
  if (recut > 0) m_.build_adjacency();
  sync_wall_tris();
  return recut;
}

}  // namespace lamina
