// Fictive extrusion and merged normals (Algorithm 2, step 3).
//
// Before a layer is inserted, the element every wall face would get is
// predicted from the columns' tops and targets (a prism cut into three tets
// by the smallest-vertex rule). Where a predicted tet is not positive (the
// normals cross, typically at closed ridges), or where a face's top would
// shrink below LayerOptions::merge_min_top_area of its bottom (so that it
// would collapse in the next layer: thick layers closing in at concave
// ridges and corners), the two columns of that face whose targets are
// closest are merged: they get one common target (the mean of theirs) and
// one inserted point, so that face gives a pyramid (two columns merged) or
// a tet (three). Merging repeats until no predicted element is inverted or
// collapsing. The prediction follows the insertion order where it
// is fixed (merged groups first, by first column, then single columns):
// the cut of a face whose columns go in with different points is the one
// that order gives. A merged point is inserted with the cavity seeded by
// the union of the balls of the merged tops minus K; where that cavity
// needs a frozen tet (thick layers at concave ridges and corners: the mean
// target lies behind an earlier element of a face next to the group), it
// is tried closer to the tops, then at the group columns' own targets.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <string>

#include "base/log.hpp"
#include "layers/layers.hpp"
#include "layers/union_find.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

// Most columns one merged point may serve.
constexpr Index kMaxGroup = 6;


// The six orders in which a face's three tops can go in (face vertex ids).
constexpr int kOrders[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

// The six cuts of the identity prism (0..5), in the order predicted_valid
// tries them (rotation 0..2, diagonal 1-5 first), and the cut each
// insertion order of kOrders gives (-1 if none).
struct PrismCuts {
  Index tets[6][3][4];
  int order_cut[6];
  PrismCuts() {
    const Index ids[6] = {0, 1, 2, 3, 4, 5};
    int k = 0;
    for (int rotation = 0; rotation < 3; ++rotation)
      for (bool diag15 : {true, false}) prism_split(ids, rotation, diag15, tets[k++]);
    for (int o = 0; o < 6; ++o) order_cut[o] = ordered_cut(kOrders[o]);
  }
  // Tet k of cut c as a vertex bit set (bits 0..5 of the identity prism).
  int tet_bits(int c, int k) const {
    int bits = 0;
    for (Index i : tets[c][k]) bits |= 1 << i;
    return bits;
  }
  // The cut that inserting the tops in the order o (face vertex ids, wall
  // order) gives: [B, q_o0], [q_o0, q_o1, b_o1, b_o2], [q_o0, q_o1, q_o2,
  // b_o2] (K1, K2, K3 of layers.hpp). Prism ids: bottom of face vertex i is
  // w2p[i], its top w2p[i] + 3.
  int ordered_cut(const int o[3]) const {
    static const int w2p[3] = {0, 2, 1};
    const int b0 = 1 << w2p[o[0]], b1 = 1 << w2p[o[1]], b2 = 1 << w2p[o[2]];
    const int q0 = b0 << 3, q1 = b1 << 3, q2 = b2 << 3;
    const int want[3] = {b0 | b1 | b2 | q0, q0 | q1 | b1 | b2, q0 | q1 | q2 | b2};
    for (int c = 0; c < 6; ++c) {
      int found = 0;
      for (int k = 0; k < 3; ++k)
        for (int w : want) found += tet_bits(c, k) == w;
      if (found == 3) return c;
    }
    return -1;
  }
};

// Whether a face whose three tops move apart from each other would have
// its top shrink below min_top_area of its bottom: it would collapse in the
// next layer (thick layers closing in at concave ridges and corners), and
// merging one layer early leaves its neighbours less bent.
bool shrinks(const Vec3 b[3], const Vec3 q[3], const bool moves[3], double min_top_area) {
  if (!(min_top_area > 0) || !moves[0] || !moves[1] || !moves[2] || q[0] == q[1] || q[1] == q[2] || q[0] == q[2])
    return false;
  const double top = norm(cross(sub(q[1], q[0]), sub(q[2], q[0])));
  const double bottom = norm(cross(sub(b[1], b[0]), sub(b[2], b[0])));
  return top < min_top_area * bottom;
}

// The predicted element of a face with bottoms b and tops q (tops may
// coincide where columns are merged) is valid when some cut of the prism
// into three tets has every tet that touches a moving top positive;
// collapsed tets of merged faces are skipped. The insertion order decides
// the cut: rank[i] orders the face's moving tops (merged groups go in
// first, in the order of their first column: the smaller rank first; equal
// ranks, e.g. two single columns, in either order), so only the cuts of
// the orders it allows count.
bool predicted_valid(const Vec3 b[3], const Vec3 q[3], const bool moves[3], const Index rank[3]) {
  // Wall order points out of the domain: the prism is (b0, b2, b1 / q0, q2, q1).
  const Vec3 v[6] = {b[0], b[2], b[1], q[0], q[2], q[1]};
  const bool up[6] = {false, false, false, moves[0], moves[2], moves[1]};
  static const PrismCuts cuts;
  // Moving tops of one rank (the usual face: single columns) allow every order.
  const bool one_rank = (!moves[0] || !moves[1] || rank[0] == rank[1]) && (!moves[1] || !moves[2] || rank[1] == rank[2]) &&
                        (!moves[0] || !moves[2] || rank[0] == rank[2]);
  bool allowed[6] = {one_rank, one_rank, one_rank, one_rank, one_rank, one_rank};
  for (int k = 0; k < 6 && !one_rank; ++k) {
    const int* o = kOrders[k];
    bool fits = true;
    for (int i = 0; i < 3 && fits; ++i)
      for (int j = i + 1; j < 3 && fits; ++j)
        fits = !moves[o[i]] || !moves[o[j]] || rank[o[i]] <= rank[o[j]];
    if (fits && cuts.order_cut[k] >= 0) allowed[cuts.order_cut[k]] = true;
  }
  for (int c = 0; c < 6; ++c) {
    if (!allowed[c]) continue;
    bool ok = true;
    for (auto& tet : cuts.tets[c]) {
      bool degenerate = false;
      for (int i = 0; i < 4 && !degenerate; ++i)
        for (int j = i + 1; j < 4 && !degenerate; ++j) degenerate = v[tet[i]] == v[tet[j]];
      bool any_top = false;
      for (Index k : tet) any_top |= k >= 3 && up[k];
      if (degenerate || !any_top) continue;
      if (orient3d_value(v[tet[0]], v[tet[1]], v[tet[2]], v[tet[3]]) <= 0) ok = false;
    }
    if (ok) return true;
  }
  return false;
}

}  // namespace

std::vector<std::vector<Index>> LayerBuilder::merge_groups(const std::vector<Index>& todo, std::vector<Vec3>& targets) {
  const Index nc = static_cast<Index>(columns_.size());
  std::vector<char> moving(nc, 0);
  for (Index c : todo) moving[c] = 1;
  UnionFind groups(nc);
  std::vector<Vec3> target = targets;
  // Columns merged in an earlier layer share their top: they stay one.
  {
    std::vector<Index> head;
    shared_top_heads(todo, head);
    int shared = 0;
    for (std::size_t k = 0; k < todo.size(); ++k)
      if (head[k] != todo[k]) {
        groups.unite(todo[k], head[k]);
        ++shared;
      }
    log::debug("merge: ", shared, " columns share a top with another");
    std::vector<Vec3> sum(nc, Vec3{0, 0, 0});
    std::vector<int> count(nc, 0);
    for (Index c : todo) {
      const Index r = groups.find(c);
      sum[r] = add(sum[r], targets[c]);
      ++count[r];
    }
    for (Index c : todo) {
      const Index r = groups.find(c);
      if (count[r] > 1) target[r] = scale(sum[r], 1.0 / count[r]);
    }
  }
  std::vector<Index> size(nc, 0);  // columns per group (at roots)
  for (Index c : todo) ++size[groups.find(c)];
  // Insertion rank of a group (at roots): its first column; single columns
  // go in after every group, in any order among themselves.
  std::vector<Index> first(nc, nc);
  for (Index c : todo) first[groups.find(c)] = std::min(first[groups.find(c)], c);
  auto rank_of = [&](Index c) {
    const Index r = groups.find(c);
    return size[r] >= 2 ? first[r] : nc;
  };
  bool changed = opt_.merge_normals;
  // A face's outcome depends only on the groups (root, size, target) of its
  // columns: it is evaluated again only when one of them changed since its
  // last evaluation (clock stamps; same merges in the same order).
  const Index nfaces = static_cast<Index>(face2cols_.size());
  std::vector<std::int64_t> seen_at(changed ? nfaces : 0, -1);
  std::vector<std::int64_t> root_mod(changed ? nc : 0, 0);
  std::int64_t clock = 0;
  for (int round = 0; changed && round < 8; ++round) {
    changed = false;
    for (Index f = 0; f < nfaces; ++f) {
      const auto& cols = face2cols_[f];
      if (seen_at[f] >= 0 && root_mod[groups.find(cols[0])] <= seen_at[f] &&
          root_mod[groups.find(cols[1])] <= seen_at[f] && root_mod[groups.find(cols[2])] <= seen_at[f])
        continue;
      seen_at[f] = clock;
      Vec3 b[3], q[3];
      bool moves[3];
      Index rank[3];
      for (int i = 0; i < 3; ++i) {
        b[i] = m_.point(columns_[cols[i]].back());
        moves[i] = moving[cols[i]] != 0;
        rank[i] = moves[i] ? rank_of(cols[i]) : nc;
        q[i] = moves[i] ? target[groups.find(cols[i])] : b[i];
      }
      // A face whose bottom collapsed (columns merged before) has no element.
      if (b[0] == b[1] || b[1] == b[2] || b[2] == b[0]) continue;
      if (!(moves[0] || moves[1] || moves[2])) continue;
      if (predicted_valid(b, q, moves, rank) && !shrinks(b, q, moves, opt_.merge_min_top_area)) continue;
      // Merge the closest pair of moving, not yet merged columns of the face.
      int bi = -1, bj = -1;
      double best = INFINITY;
      for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) {
          if (!moves[i] || !moves[j] || groups.find(cols[i]) == groups.find(cols[j])) continue;
          // Only columns with the same sliding planes share a point (it stays in them).
          if (!same_slides(cols[i], cols[j])) continue;
          const double d = norm(sub(q[i], q[j]));
          if (d < best) best = d, bi = i, bj = j;
        }
      if (bi < 0) continue;
      const Index ri = groups.find(cols[bi]), rj = groups.find(cols[bj]);
      // Merging is local (a face, a ridge vertex and its neighbours): chains
      // of merges along a ridge would pull many columns onto one far point.
      const Index total = size[ri] + size[rj];
      if (total > kMaxGroup) continue;
      groups.unite(ri, rj);
      const Index r = groups.find(ri);
      size[r] = total;
      first[r] = std::min(first[ri], first[rj]);
      target[r] = scale(add(target[ri], target[rj]), 0.5);
      root_mod[r] = ++clock;
      changed = true;
    }
  }
  // The groups of two columns or more, in the order of their first column.
  std::vector<std::vector<Index>> merged;
  std::vector<Index> root2group(nc, kInvalid);
  for (Index c : todo) {
    const Index r = groups.find(c);
    if (size[r] < 2) continue;
    if (root2group[r] == kInvalid) {
      root2group[r] = static_cast<Index>(merged.size());
      merged.emplace_back();
    }
    merged[root2group[r]].push_back(c);
    targets[c] = target[r];
  }
  return merged;
}

// For each of cols (increasing ids), the first column of cols with the same
// top vertex (itself when none comes before). Sub-columns still sharing
// their wall vertex (multi-normals) never match. Linear: stamped vertex slots.
void LayerBuilder::shared_top_heads(const std::vector<Index>& cols, std::vector<Index>& head) {
  const std::uint32_t stamp = vertex_stamp();
  head.resize(cols.size());
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const Index c = cols[k], top = columns_[c].back();
    head[k] = c;
    if (shares_bottom(c)) continue;
    if (vslot_gen_[top] == stamp) {
      head[k] = vslot_[top];
    } else {
      vslot_gen_[top] = stamp;
      vslot_[top] = c;
    }
  }
}

// Active columns that share their top vertex (merged in an earlier layer):
// each one's list holds all of them (itself too) in increasing order.
void LayerBuilder::find_mates() {
  const Index nc = static_cast<Index>(columns_.size());
  mates_.assign(nc, {});
  std::vector<Index> active, head;
  for (Index c = 0; c < nc; ++c)
    if (column_stop_[c] == ColumnStop::Active) active.push_back(c);
  shared_top_heads(active, head);
  for (std::size_t k = 0; k < active.size(); ++k)
    if (head[k] != active[k]) {
      auto& g = mates_[head[k]];
      if (g.empty()) g.push_back(head[k]);
      g.push_back(active[k]);
    }
  for (Index c = 0; c < nc; ++c)
    if (mates_[c].size() > 1 && mates_[c][0] == c)
      for (std::size_t i = 1; i < mates_[c].size(); ++i) mates_[mates_[c][i]] = mates_[c];
}

// One point for a group of merged columns at q, the mean of their targets,
// with the cavity seeded by the union of their top balls minus K. Where
// that needs a frozen tet (the mean lies behind an earlier layer element of
// a face next to the group, typically across a convex edge or corner the
// group straddles), the point is tried at the group columns' own targets,
// the closest to q first; each try may thin the layer (insert_thinning).
bool LayerBuilder::insert_group(const std::vector<Index>& group, const Vec3& q) {
  seed_.clear();
  Vec3 base{0, 0, 0};  // the tops' centroid
  for (Index c : group) {
    const Index v = columns_[c].back();
    base = add(base, m_.point(v));
    m_.ball(v, ball_);
    for (Index t : ball_)
      if (!frozen_.contains(t) && std::find(seed_.begin(), seed_.end(), t) == seed_.end()) seed_.push_back(t);
  }
  base = scale(base, 1.0 / static_cast<double>(group.size()));
  const MoveConstraint mc = slide_constraint(group[0]);
  Index nv = kInvalid;
  Status s = insert_thinning(base, q, mc, &nv);
  if (s == Status::Frozen) {  // a declined try leaves the mesh, and so the seed, as it was
    std::vector<std::pair<double, Vec3>> own;
    for (Index c : group) {
      bool ok = false;
      const Vec3 x = step(c, &ok);
      const Vec3 p = add(m_.point(columns_[c].back()), scale(x, column_height(c, layer_)));
      if (ok) own.push_back({norm(sub(p, q)), p});
    }
    std::sort(own.begin(), own.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t k = 0; k < own.size() && s == Status::Frozen; ++k) s = insert_thinning(base, own[k].second, mc, &nv);
  }
  for (Index c : group) note_decline(c, s);
  if (s != Status::Applied) {
    log::debug("merge: the point of ", group.size(), " columns from column ", group[0], " declined: ", to_string(s));
    return false;
  }
  for (Index c : group) {
    new_top_[c] = nv;
    set_top_col(nv, c);
  }
  // K: new tets inside the (collapsed) prism of a face of the group.
  for (Index c : group) freeze_new_tets(c);
  return true;
}

}  // namespace lamina
