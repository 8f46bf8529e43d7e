// Why a column was declined on a frozen tet: the layers of its own
// neighbourhood (a concave ridge or corner closing in), or the layers of
// another part of the wall that faces it across a gap narrower than the two
// stacks (a channel, a slot, a wing over a flap) where the gap fitting
// (gaps.cpp) is off or not enough. The second gets its own stop reason,
// ColumnStop::FacingLayers, so the report says what a user can change
// (--gap-fraction, or a thickness cap below half the gap) instead of
// "frozen".
#include <algorithm>

#include "layers/layers.hpp"
#include "mesh/vec3.hpp"

namespace lamina {

// Records s as column c's last insertion status; a Frozen decline also
// records whether the frozen tet the inserter met is a facing wall's layer.
void LayerBuilder::note_decline(Index c, Status s) {
  column_status_[c] = s;
  column_facing_[c] = s == Status::Frozen && blocked_by_facing_layers(c, inserter_.last_frozen_tet());
}

// The unit area-weighted normal of column c's wall faces, into the domain
// (wall triangles point out of it); a fan column's: its bounds' mean.
Vec3 LayerBuilder::column_wall_normal(Index c) const {
  if (is_fan_column(c)) return unit(add(column_wall_normal(fan_[c].lo), column_wall_normal(fan_[c].hi)));
  Vec3 n{0, 0, 0};
  for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k) {
    const Index* t = m_.tri(wall_tris_[wall2faces_[k]]);
    const Vec3 a = m_.point(t[0]);
    const Vec3 f = cross(sub(m_.point(t[1]), a), sub(m_.point(t[2]), a));
    for (int i = 0; i < 3; ++i) n[i] -= f[i];
  }
  return unit(n);
}

bool walls_face(const Vec3& wa, const Vec3& na, const Vec3& wb, const Vec3& nb) {
  const Vec3 ab = unit(sub(wb, wa));
  return dot(na, nb) < kWallsFacingCos && dot(ab, na) > kWallsFacingCone && -dot(ab, nb) > kWallsFacingCone;
}

// Vertex -> a column holding it (bottom, layer point or merged top), for
// the columns as they stood at the start of the current layer; built once
// per layer, only when a column is declined on a frozen tet.
Index LayerBuilder::column_of_vertex(Index v) {
  if (vert2col_layer_ != layer_) {
    vert2col_.assign(m_.num_verts(), kInvalid);
    for (Index c = 0; c < static_cast<Index>(columns_.size()); ++c)
      for (Index u : columns_[c])
        if (u < static_cast<Index>(vert2col_.size())) vert2col_[u] = c;
    vert2col_layer_ = layer_;
  }
  if (v < static_cast<Index>(vert2col_.size()) && vert2col_[v] != kInvalid) return vert2col_[v];
  for (Index c = 0; c < static_cast<Index>(new_top_.size()); ++c)  // a point of this layer
    if (new_top_[c] == v) return c;
  return kInvalid;
}

// True when frozen tet t belongs to the layers of a column u whose wall
// vertex faces c's (walls_face) and that is not c's neighbour on the wall
// (no shared wall face, not the same wall vertex).
bool LayerBuilder::blocked_by_facing_layers(Index c, Index t) {
  if (t == kInvalid || !m_.tet_alive(t)) return false;
  const Vec3 nc = column_wall_normal(c);
  const Vec3 wc = m_.point(columns_[c][0]);
  for (int i = 0; i < 4; ++i) {
    const Index u = column_of_vertex(m_.tet(t)[i]);
    if (u == kInvalid || u == c || columns_[u][0] == columns_[c][0]) continue;
    bool neighbour = false;
    for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1] && !neighbour; ++k) {
      const auto& cols = face2cols_[wall2faces_[k]];
      neighbour = std::find(cols.begin(), cols.end(), u) != cols.end();
    }
    if (neighbour) continue;
    if (walls_face(wc, nc, m_.point(columns_[u][0]), column_wall_normal(u))) return true;
  }
  return false;
}

}  // namespace lamina
