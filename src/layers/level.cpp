// Layer optimisation: offset levelling (LayerBuilder::level_layer).
//
// A layer's top face stays parallel to its bottom face when its three
// columns offset the bottom plane by the same amount. The most-normal step
// offsets a vertex's active faces by exactly the height and its other faces
// by more, so on a curved wall the offsets along one face differ between its
// vertices and the top tilts: a little in each layer, and the next layer's
// least possible skew grows with the tilt (on the M6, where the wing meets
// its tip cap, from 11.5 deg at the wall to 12.6 deg in layer 20).
//
// Levelling lengthens a column's step so that on each of its faces its
// offset comes nearer the mean of the other two columns' offsets there: the
// least-squares scale s of the step over the faces, never shorter than what
// keeps every face at the height, at most kLevelMaxStretch of the step the
// layer inserted, in the step's direction (the column's skew in this layer
// does not change). Gauss-Seidel passes; a point moves only when its whole
// ball stays positive and its worst tet does not get worse
// (relocate_vertex).
//
// Only smooth columns level or count as neighbours: every face within
// kLevelMaxLeanDeg of the step, one column per top (no merged top) and not a
// fan column (it has no face). A multi-normal sub-column counts over its own
// sector's faces. Next to a ridge the offsets differ by the ridge's turn,
// not the curvature, and levelling there pulls the smooth side's tops up by
// the ridge's stretch. Columns fitted into a gap keep their fitted
// thickness, a thickness cap is kept with the stretch counted, and a step
// retried thinner (insert_thinning) is not lengthened. The first layer is
// not levelled (its height is the requested first height), nor the last (no
// layer stands on its top: levelling it would only reshape the volume tets
// on it).
#include <algorithm>
#include <cmath>
#include <vector>

#include "layers/layers.hpp"
#include "mesh/vec3.hpp"
#include "operators/relocate.hpp"

namespace lamina {

namespace {

constexpr double kLevelMaxStretch = 1.05;  // a levelled step is at most 5 % longer
constexpr double kLevelMaxLeanDeg = 30;    // smooth: every face within this of the step
constexpr double kLevelMinChange = 1e-3;   // smaller changes of the step are not made

}  // namespace

bool LayerBuilder::levels(Index c, const Vec3& step) const {
  if (new_top_[c] == kInvalid || !mates_[c].empty() || is_fan_column(c)) return false;
  if (std::isfinite(col_cap_[c])) return false;
  if (column_below(c, layer_ + 1) * kLevelMaxStretch > opt_.max_thickness) return false;
  const TopCol& tc = top_col_[new_top_[c]];
  if (tc.gen != top_col_stamp_ || tc.col != c) return false;
  // A step retried thinner (insert_thinning) stays as it went in.
  if (!keeps_height(c, step, column_height(c, layer_))) return false;
  const double lean_cos = std::cos(kLevelMaxLeanDeg * M_PI / 180) * norm(step);
  for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k)
    if (dot(face_up_[wall2faces_[k]], step) < lean_cos) return false;
  return wall2faces_start_[c + 1] > wall2faces_start_[c];
}

void LayerBuilder::level_layer(LayerStats& st) {
  if (layer_ == 0 || layer_ + 1 >= opt_.layers || opt_.level_passes == 0) return;
  const Index nc = static_cast<Index>(columns_.size());
  std::vector<Vec3> steps(nc, Vec3{0, 0, 0});
  std::vector<double> inserted(nc, 0.0);  // the step's length before levelling
  std::vector<char> smooth(nc, 0);
  for (Index c = 0; c < nc; ++c) {
    if (new_top_[c] == kInvalid) continue;
    steps[c] = sub(m_.point(new_top_[c]), m_.point(columns_[c][columns_[c].size() - 2]));
    inserted[c] = norm(steps[c]);
    smooth[c] = levels(c, steps[c]);
  }
  for (int pass = 0; pass < opt_.level_passes; ++pass)
    for (Index c = 0; c < nc; ++c) {
      if (!smooth[c]) continue;
      // min over s of sum_f (s o_f - t_f)^2: o_f its offset on face f, t_f
      // the mean of the other two columns' offsets there.
      double num = 0, den = 0, low = INFINITY;
      for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k) {
        const Index f = wall2faces_[k];
        const Vec3& n = face_up_[f];
        const double o = dot(n, steps[c]);
        low = std::min(low, o);
        double others = 0;
        int count = 0;
        for (Index u : face2cols_[f])
          if (u != c && smooth[u]) {
            others += dot(n, steps[u]);
            ++count;
          }
        if (count != 2) continue;
        num += o * others / 2;
        den += o * o;
      }
      if (!(den > 0) || !(low > 0)) continue;
      const double len = norm(steps[c]);
      const double s = std::max(std::min(num / den, kLevelMaxStretch * inserted[c] / len),
                                column_height(c, layer_) / low);
      if (std::abs(s - 1) < kLevelMinChange) continue;
      const Vec3 base = m_.point(columns_[c][columns_[c].size() - 2]);
      const Vec3 target{base[0] + s * steps[c][0], base[1] + s * steps[c][1], base[2] + s * steps[c][2]};
      if (relocate_vertex(m_, new_top_[c], target) != Status::Applied) continue;
      clearance_[c] -= (s - 1) * len;  // the top came that much nearer what lies ahead
      steps[c] = scale(steps[c], s);
      ++st.levelled;
    }
}

}  // namespace lamina
