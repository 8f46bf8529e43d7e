// Layer elements recovered from K: prisms, pyramids and tets per wall face.
#include <algorithm>

#include "layers/layers.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"

namespace lamina {

void LayerBuilder::collect_elements(LayerStats& st) {
  first_element_of_layer_ = static_cast<Index>(elements_.size());
  for (Index f = 0; f < static_cast<Index>(face2cols_.size()); ++f) {
    const auto& tets = face_tets_[f];
    if (tets.empty()) continue;
    const auto& cols = face2cols_[f];
    Index bottom[3], top[3];
    int extruded[3], ne = 0, still = -1;
    for (int i = 0; i < 3; ++i) {
      const Index c = cols[i];
      const bool up = new_top_[c] != kInvalid;
      top[i] = up ? new_top_[c] : kInvalid;
      bottom[i] = up ? columns_[c][columns_[c].size() - 2] : columns_[c].back();
      if (up) extruded[ne++] = i;
      else still = i;
    }
    LayerElement e;
    e.wall_tri = wall_tris_[f];
    e.layer = layer_;
    const std::size_t expect = ne == 3 ? 3 : (ne == 2 ? 2 : 1);
    e.complete = tets.size() == expect;
    std::copy_n(tets.begin(), std::min<std::size_t>(3, tets.size()), e.tets.begin());
    if (ne == 3) {
      // Wall triangles point out of the domain: reverse them for the prism base.
      const Index b[3] = {bottom[0], bottom[2], bottom[1]}, t[3] = {top[0], top[2], top[1]};
      e.type = HybridType::Prism;
      e.verts = {b[0], b[1], b[2], t[0], t[1], t[2]};
      ++st.prisms;
    } else if (ne == 2) {
      const int i = extruded[0], j = extruded[1];
      std::array<Index, 4> base = {bottom[i], bottom[j], top[j], top[i]};
      const Index apex = bottom[still];
      if (orient3d_value(m_.point(base[0]), m_.point(base[1]), m_.point(base[2]), m_.point(apex)) < 0)
        std::reverse(base.begin(), base.end());
      e.type = HybridType::Pyramid;
      e.verts = {base[0], base[1], base[2], base[3], apex, kInvalid};
      ++st.pyramids;
    } else {
      e.is_tet = true;
      if (!tets.empty()) std::copy_n(m_.tet(tets[0]), 4, e.verts.begin());
      ++st.tets;
    }
    elements_.push_back(e);
  }
}

void LayerBuilder::record_hybrids() const {
  for (const LayerElement& e : elements_) {
    if (e.is_tet || !e.complete) continue;
    bool alive = true;
    for (int p = 0; p < hybrid_num_parts(e.type); ++p) alive = alive && m_.tet_alive(e.tets[p]);
    if (!alive) continue;
    record_hybrid(m_, e.type, e.verts.data(), e.tets.data(), m_.tet2tag[e.tets[0]], e.layer);
  }
}

}  // namespace lamina
