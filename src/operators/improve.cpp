#include "operators/improve.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "base/error.hpp"
#include "mesh/quality.hpp"
#include "mesh/vec3.hpp"
#include "operators/relocate.hpp"
#include "operators/slide.hpp"
#include "operators/swap.hpp"

namespace lamina {
namespace {

class Improver {
 public:
  Improver(Mesh& m, const FrozenSet* frozen, const ImproveOptions& o) : m_(m), frozen_(frozen), o_(o) {}

  // The unfrozen tets below the target, worst first; returns the smallest
  // mean ratio of an unfrozen tet (1 when there is none).
  double scan(std::vector<std::pair<double, Index>>& bad) const {
    bad.clear();
    double worst = 1;
    for (Index t = 0; t < m_.num_tet_slots(); ++t) {
      if (!m_.tet_alive(t) || is_frozen(t)) continue;
      const double q = tet_mean_ratio(m_, t);
      worst = std::min(worst, q);
      if (q < o_.target_mean_ratio) bad.emplace_back(q, t);
    }
    std::sort(bad.begin(), bad.end());
    return worst;
  }

  // One step on tet t: the first of its edges, faces and free vertices whose
  // change is applied.
  bool attack(Index t, ImproveStats& st) {
    const std::array<Index, 4> tv{m_.tet(t)[0], m_.tet(t)[1], m_.tet(t)[2], m_.tet(t)[3]};
    for (const auto& e : kEdgeVerts)
      if (remove_edge(m_, tv[e[0]], tv[e[1]], frozen_) == Status::Applied) {
        ++st.edge_removals;
        return true;
      }
    for (int i = 0; i < 4; ++i)
      if (swap_face(m_, t, i, frozen_) == Status::Applied) {
        ++st.face_swaps;
        return true;
      }
    bool any_free = false;
    for (Index v : tv) {
      bool free = false;
      if (move_free_vertex(v, &free)) {
        ++st.moves;
        return true;
      }
      any_free = any_free || free;
    }
    // No vertex of t may move (all on frozen tets, as four column tops on
    // the layers): a new vertex in t and its neighbours.
    if (!any_free && split_tet_region(m_, t, frozen_) == Status::Applied) {
      ++st.insertions;
      return true;
    }
    return false;
  }

 private:
  bool is_frozen(Index t) const { return frozen_ && frozen_->contains(t); }

  // v is free when no tet of its ball is frozen and it may slide
  // (vertex_slide_plane: a volume vertex, or one in a sliding plane, whose
  // unit normal goes to *plane).
  bool free_vertex(Index v, Vec3* plane) const {
    for (Index t : ball_)
      if (is_frozen(t)) return false;
    Index tag = kInvalid;
    return vertex_slide_plane(m_, v, ball_, o_.slide_tags, &tag, plane);
  }

  // A free vertex moves towards the mean of the points that would make each
  // tet of its ball regular over its opposite face (in its plane if on a
  // sliding one; half way if the whole step does not pay). *free says
  // whether v was free.
  bool move_free_vertex(Index v, bool* free) {
    m_.ball(v, ball_);
    Vec3 plane{0, 0, 0};
    *free = !ball_.empty() && free_vertex(v, &plane);
    if (!*free) return false;
    Vec3 sum{0, 0, 0};
    for (Index t : ball_) {
      const Index* tv = m_.tet(t);
      const int i = static_cast<int>(std::find(tv, tv + 4, v) - tv);
      const auto f = m_.face_verts(t, i);  // its normal points away from v
      Vec3 apex;
      if (!regular_apex(m_.point(f[0]), m_.point(f[1]), m_.point(f[2]), &apex)) return false;
      sum = add(sum, apex);
    }
    const double inv = 1.0 / static_cast<double>(ball_.size());
    const Vec3 p = m_.point(v);
    Vec3 step{sum[0] * inv - p[0], sum[1] * inv - p[1], sum[2] * inv - p[2]};
    step = sub(step, scale(plane, dot(step, plane)));
    const double before = worst_of_ball();
    for (double s : {1.0, 0.5, 0.25}) {
      const Vec3 target = add(p, scale(step, s));
      if (relocate_vertex(m_, v, target) != Status::Applied) continue;
      if (worst_of_ball() > before) return true;
      m_.set_point(v, p);  // relocate_vertex also takes a move that only keeps the worst: no churn here
    }
    return false;
  }

  double worst_of_ball() const {
    double w = INFINITY;
    for (Index t : ball_) w = std::min(w, tet_mean_ratio(m_, t));
    return w;
  }

  Mesh& m_;
  const FrozenSet* frozen_;
  ImproveOptions o_;
  std::vector<Index> ball_;
};

}  // namespace

ImproveStats improve_unfrozen(Mesh& m, const FrozenSet* frozen, const ImproveOptions& options) {
  if (!(options.target_mean_ratio > 0 && options.target_mean_ratio <= 1))
    throw_error("improve_unfrozen: target mean ratio ", options.target_mean_ratio, " is not in (0, 1]");
  if (options.max_passes < 0) throw_error("improve_unfrozen: max_passes ", options.max_passes, " is negative");
  Improver im(m, frozen, options);
  ImproveStats st;
  std::vector<std::pair<double, Index>> bad;
  st.worst_before = st.worst_after = im.scan(bad);
  st.below_before = st.below_after = static_cast<Index>(bad.size());
  while (st.passes < options.max_passes && !bad.empty()) {
    Index changed = 0;
    for (const auto& [q, t] : bad) {
      // Earlier steps of this pass may have removed t or reused its slot.
      if (!m.tet_alive(t) || (frozen && frozen->contains(t)) || tet_mean_ratio(m, t) >= options.target_mean_ratio)
        continue;
      changed += im.attack(t, st);
    }
    ++st.passes;
    st.worst_after = im.scan(bad);
    st.below_after = static_cast<Index>(bad.size());
    if (changed == 0) break;
  }
  return st;
}

}  // namespace lamina
