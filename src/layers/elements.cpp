// Layer elements recovered from K: prisms, pyramids and tets per wall face.
#include <algorithm>

#include "base/log.hpp"
#include "layers/layers.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"

namespace lamina {

// What stands on wall face f in this layer, from its columns' bottoms and
// new tops (equal tops: merged columns).
void LayerBuilder::collect_elements(LayerStats& st) {
  first_element_of_layer_ = static_cast<Index>(elements_.size());
  for (Index f = 0; f < static_cast<Index>(face2cols_.size()); ++f) {
    const auto& tets = face_tets_[f];
    if (tets.empty()) continue;
    const auto& cols = face2cols_[f];
    Index bottom[3], top[3];
    int ne = 0;
    for (int i = 0; i < 3; ++i) {
      const Index c = cols[i];
      const bool up = new_top_[c] != kInvalid;
      top[i] = up ? new_top_[c] : kInvalid;
      bottom[i] = up ? columns_[c][columns_[c].size() - 2] : columns_[c].back();
      ne += up;
    }
    // Distinct new vertices of the element.
    Index distinct[3];
    int nd = 0;
    for (int i = 0; i < 3; ++i)
      if (top[i] != kInvalid && std::find(distinct, distinct + nd, top[i]) == distinct + nd) distinct[nd++] = top[i];
    LayerElement e;
    e.wall_tri = wall_tris_[f];
    e.face = f;
    e.layer = layer_;
    std::copy_n(tets.begin(), std::min<std::size_t>(kMaxHybridParts, tets.size()), e.tets.begin());
    if (ne == 3 && nd == 3) {
      // Wall triangles point out of the domain: reverse them for the prism base.
      e.type = HybridType::Prism;
      e.verts = {bottom[0], bottom[2], bottom[1], top[0], top[2], top[1]};
      e.complete = tets.size() == 3;
      ++st.prisms;
    } else if (nd == 2) {
      // A pyramid: two columns extruded apart, the third still (apex: that
      // bottom), or three extruded with two merged (apex: the merged point).
      std::array<Index, 4> base;
      Index apex;
      if (ne == 2) {
        int i = -1, j = -1, k = -1;
        for (int x = 0; x < 3; ++x) (top[x] == kInvalid ? k : (i < 0 ? i : j)) = x;
        base = {bottom[i], bottom[j], top[j], top[i]};
        apex = bottom[k];
      } else {
        int i = -1, j = -1, k = -1;  // i, j merged
        for (int x = 0; x < 3 && i < 0; ++x)
          for (int y = x + 1; y < 3; ++y)
            if (top[x] == top[y]) i = x, j = y;
        k = 3 - i - j;
        base = {bottom[i], bottom[j], top[k], bottom[k]};
        apex = top[i];
        e.merged = true;
      }
      if (orient3d_value(m_.point(base[0]), m_.point(base[1]), m_.point(base[2]), m_.point(apex)) < 0)
        std::reverse(base.begin(), base.end());
      e.type = HybridType::Pyramid;
      e.verts = {base[0], base[1], base[2], base[3], apex, kInvalid};
      e.complete = tets.size() == 2;
      ++st.pyramids;
    } else {
      e.is_tet = true;
      if (!tets.empty()) std::copy_n(m_.tet(tets[0]), 4, e.verts.begin());
      e.complete = tets.size() == 1;
      ++st.tets;
    }
    elements_.push_back(e);
  }
}

Index LayerBuilder::record_hybrids() {
  split_transition_elements();
  settle_gap_elements();
  conform_hybrids();
  Index sheared = 0;
  for (const LayerElement& e : elements_) {
    if (e.is_tet || !e.complete) continue;
    bool alive = true;
    for (int p = 0; p < hybrid_num_parts(e.type); ++p) alive = alive && m_.tet_alive(e.tets[p]);
    // Only elements whose tets are the split every reader makes of them: a
    // prism written as one element is cut again on reading (smallest-vertex
    // rule), and another cut would not conform with its neighbours' tets.
    if (!alive || !split_matches(m_, e.type, e.verts.data(), e.tets.data())) continue;
    // A solver that takes the element whole must see no inverted corner
    // (thick layers can shear a prism that far while its tets stay positive).
    if (!hybrid_corners_consistent(m_, e.type, e.verts.data())) {
      ++sheared;
      continue;
    }
    record_hybrid(m_, e.type, e.verts.data(), e.tets.data(), m_.tet2tag[e.tets[0]], e.layer);
  }
  if (sheared > 0) log::info("hybrid output: layer elements with an inverted corner, written as their tets: ", sheared);
  return sheared;
}

}  // namespace lamina
