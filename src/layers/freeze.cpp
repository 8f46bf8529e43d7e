// K, the frozen layer tets: after each insertion the new tets that lie in a
// prism (or gap cell) around the column are frozen and filed under their
// wall face (or gap cell), for the element recovery of collect_elements.
#include <algorithm>
#include <cstdint>

#include "layers/layers.hpp"

namespace lamina {

namespace {
constexpr Index kSharedTop = -2;  // top_col_ of a vertex that is the bottom or top of several columns
}  // namespace

// A fresh stamp for the per-vertex scratch slots (vslot_gen_[v] == stamp:
// vslot_[v] was set since), sized to the mesh; no clearing between uses.
std::uint32_t LayerBuilder::vertex_stamp() {
  if (vslot_.size() < static_cast<std::size_t>(m_.num_verts())) {
    vslot_.resize(m_.num_verts() + 1024, 0);
    vslot_gen_.resize(vslot_.size(), 0);
  }
  if (++vslot_stamp_ == 0) {
    std::fill(vslot_gen_.begin(), vslot_gen_.end(), 0);
    vslot_stamp_ = 1;
  }
  return vslot_stamp_;
}

// The new tets of column c's last insertion that lie inside the prism (or
// pyramid, tet) of one of its wall faces or gap cells join K (the paper's
// K1, K2, K3): a tet lies in the first one whose vertex set holds all four
// of its vertices.
void LayerBuilder::freeze_new_tets(Index c) {
  if (freeze_by_columns(c)) return;
  // The vertex sets of the prisms around the column, as one bit per prism
  // on each vertex (a tet lies in the first prism whose bit all its
  // vertices carry).
  Index faces[64];
  std::uint64_t umask[64 * 16 + 2];
  int nsets = 0, nu = 0;
  // Vertex -> its slot in umask: stamped per call (no clearing).
  const std::uint32_t stamp = vertex_stamp();
  std::uint32_t* vgen = vslot_gen_.data();
  int* vslot = vslot_.data();
  auto slot = [&](Index v) { return vgen[v] == stamp ? vslot[v] : -1; };
  auto add = [&](Index v) {
    vgen[v] = stamp;
    vslot[v] = nu;
    umask[nu] = 0;
    return nu++;
  };
  for (Index v : {columns_[c].back(), new_top_[c]})  // in every set
    if (v != kInvalid && slot(v) < 0) add(v);
  // Wall faces of c, then its gap cells (ids offset by the face count).
  const Index nfaces = static_cast<Index>(face2cols_.size());
  const Index ngaps = col2gaps_start_[c + 1] - col2gaps_start_[c];
  for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1] + ngaps && nsets < 64; ++k) {
    const int s = nsets++;
    const bool gap = k >= wall2faces_start_[c + 1];
    faces[s] = gap ? nfaces + col2gaps_[col2gaps_start_[c] + k - wall2faces_start_[c + 1]] : wall2faces_[k];
    const Index* cb = gap ? gaps_[faces[s] - nfaces].cols.data() : face2cols_[faces[s]].data();
    const Index* ce = gap ? cb + gaps_[faces[s] - nfaces].cols.size() : cb + 3;
    for (const Index* col = cb; col != ce; ++col)
      for (Index v : {columns_[*col].back(), new_top_[*col]}) {
        if (v == kInvalid) continue;
        int u = slot(v);
        if (u < 0) u = add(v);
        umask[u] |= std::uint64_t{1} << s;
      }
  }
  for (Index t : inserter_.last_new_tets()) {
    if (frozen_.contains(t)) continue;  // taken by another column of a merged point
    const Index* tv = m_.tet(t);
    std::uint64_t in = ~std::uint64_t{0};
    for (int i = 0; i < 4 && in; ++i) {
      const int u = slot(tv[i]);
      in &= u < 0 ? 0 : umask[u];
    }
    if (!in) continue;
    frozen_.insert(t);
    const Index id = faces[__builtin_ctzll(in)];
    auto& tets = id < nfaces ? face_tets_[id] : gap_tets_[id - nfaces];
    if (tets.capacity() == 0) tets.reserve(3);  // a prism's three tets: one allocation
    tets.push_back(t);
  }
}

// The current layer's map from a column's bottom (its top so far) and new
// top to the column: set at the layer's start for every column, and for
// each new top as it is inserted. A vertex of several columns (merged tops,
// the bottom of multi-normal sub-columns) maps to kSharedTop.
void LayerBuilder::map_column_tops() {
  if (++top_col_stamp_ == 0) {
    for (auto& e : top_col_) e.gen = 0;
    top_col_stamp_ = 1;
  }
  if (top_col_.size() < static_cast<std::size_t>(m_.num_verts())) top_col_.resize(m_.num_verts() + 4096);
  for (Index c = 0; c < static_cast<Index>(columns_.size()); ++c) set_top_col(columns_[c].back(), c);
}

void LayerBuilder::set_top_col(Index v, Index c) {
  if (static_cast<std::size_t>(v) >= top_col_.size()) top_col_.resize(static_cast<std::size_t>(m_.num_verts()) + 4096);
  if (static_cast<std::size_t>(v) >= layer_vertex_.size()) layer_vertex_.resize(top_col_.size(), 0);
  layer_vertex_[v] = 1;
  TopCol& e = top_col_[v];
  if (e.gen == top_col_stamp_ && e.col != c) {
    e.col = kSharedTop;
    return;
  }
  e = {top_col_stamp_, c};
}

// freeze_new_tets for the usual column (no gap cells, every vertex of the
// new tets the bottom or new top of one column at most): a tet lies in the
// prism of the first wall face of c that holds the columns of all its
// vertices, as the general path finds it. False, with nothing changed, when
// a vertex belongs to several columns (the general path decides).
bool LayerBuilder::freeze_by_columns(Index c) {
  if (col2gaps_start_[c + 1] != col2gaps_start_[c]) return false;
  const std::vector<Index>& fresh = inserter_.last_new_tets();
  if (fresh.size() > 64 || top_col_.size() < static_cast<std::size_t>(m_.num_verts())) return false;
  Index picked_tet[64], picked_face[64];
  int npicked = 0;
  const TopCol* top_col = top_col_.data();
  const std::uint32_t stamp = top_col_stamp_;
  for (Index t : fresh) {
    if (frozen_.contains(t)) continue;  // taken by another column of a merged point
    const Index* tv = m_.tet(t);
    Index cols[4];
    bool outside = false;
    for (int i = 0; i < 4 && !outside; ++i) {
      const TopCol e = top_col[tv[i]];
      const Index u = e.gen == stamp ? e.col : kInvalid;
      if (u == kSharedTop) return false;
      outside = u == kInvalid;
      cols[i] = u;
    }
    if (outside) continue;
    for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k) {
      const auto& fc = face2cols_[wall2faces_[k]];
      bool all = true;
      for (int i = 0; i < 4 && all; ++i) all = cols[i] == fc[0] || cols[i] == fc[1] || cols[i] == fc[2];
      if (!all) continue;
      picked_tet[npicked] = t;
      picked_face[npicked++] = wall2faces_[k];
      break;
    }
  }
  for (int k = 0; k < npicked; ++k) {
    frozen_.insert(picked_tet[k]);
    auto& tets = face_tets_[picked_face[k]];
    if (tets.capacity() == 0) tets.reserve(3);  // a prism's three tets: one allocation
    tets.push_back(picked_tet[k]);
  }
  return true;
}

}  // namespace lamina
