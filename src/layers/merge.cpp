// Fictive extrusion and merged normals (Algorithm 2, step 3).
//
// Before a layer is inserted, the element every wall face would get is
// predicted from the columns' tops and targets (a prism cut into three tets
// by the smallest-vertex rule). Where a predicted tet is not positive (the
// normals cross, typically at closed ridges), the two columns of that face
// whose targets are closest are merged: they get one common target (the mean
// of theirs) and one inserted point, so that face gives a pyramid (two
// columns merged) or a tet (three). Merging repeats until no predicted
// element is inverted. A merged point is inserted with the cavity seeded by
// the union of the balls of the merged tops minus K.
#include <algorithm>
#include <cstdint>
#include <numeric>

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


// The six cuts of the identity prism (0..5), in the order predicted_valid
// tries them (rotation 0..2, diagonal 1-5 first).
struct PrismCuts {
  Index tets[6][3][4];
  PrismCuts() {
    const Index ids[6] = {0, 1, 2, 3, 4, 5};
    int k = 0;
    for (int rotation = 0; rotation < 3; ++rotation)
      for (bool diag15 : {true, false}) prism_split(ids, rotation, diag15, tets[k++]);
  }
};

// The predicted element of a face with bottoms b and tops q (tops may
// coincide where columns are merged) is valid when some cut of the prism
// into three tets (the insertion order decides which) has every tet that
// touches a moving top positive; collapsed tets of merged faces are skipped.
bool predicted_valid(const Vec3 b[3], const Vec3 q[3], const bool moves[3]) {
  // Wall order points out of the domain: the prism is (b0, b2, b1 / q0, q2, q1).
  const Vec3 v[6] = {b[0], b[2], b[1], q[0], q[2], q[1]};
  const bool up[6] = {false, false, false, moves[0], moves[2], moves[1]};
  static const PrismCuts cuts;
  for (const auto& t : cuts.tets) {
    bool ok = true;
    for (auto& tet : t) {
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
      for (int i = 0; i < 3; ++i) {
        b[i] = m_.point(columns_[cols[i]].back());
        moves[i] = moving[cols[i]] != 0;
        q[i] = moves[i] ? target[groups.find(cols[i])] : b[i];
      }
      // A face whose bottom collapsed (columns merged before) has no element.
      if (b[0] == b[1] || b[1] == b[2] || b[2] == b[0]) continue;
      if (!(moves[0] || moves[1] || moves[2]) || predicted_valid(b, q, moves)) continue;
      // Merge the closest pair of moving, not yet merged columns of the face.
      int bi = -1, bj = -1;
      double best = INFINITY;
      for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) {
          if (!moves[i] || !moves[j] || groups.find(cols[i]) == groups.find(cols[j])) continue;
          // Only columns with the same sliding planes share a point (it stays in them).
          if (col_slide_[cols[i]] != col_slide_[cols[j]]) continue;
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

// One point for a group of merged columns: cavity = union of their top
// balls minus K.
bool LayerBuilder::insert_group(const std::vector<Index>& group, const Vec3& q) {
  seed_.clear();
  for (Index c : group) {
    m_.ball(columns_[c].back(), ball_);
    for (Index t : ball_)
      if (!frozen_.contains(t) && std::find(seed_.begin(), seed_.end(), t) == seed_.end()) seed_.push_back(t);
  }
  Index nv = kInvalid;
  const Status s = inserter_.insert_seeded(seed_, q, slide_constraint(group[0]), &frozen_, &nv);
  for (Index c : group) column_status_[c] = s;
  if (s != Status::Applied) return false;
  for (Index c : group) {
    new_top_[c] = nv;
    set_top_col(nv, c);
  }
  // K: new tets inside the (collapsed) prism of a face of the group.
  for (Index c : group) freeze_new_tets(c);
  return true;
}

}  // namespace lamina
