#include "operators/relocate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh/predicates.hpp"
#include "mesh/quality.hpp"

namespace lamina {
namespace {

double worst_mean_ratio(const Mesh& m, const std::vector<Index>& ball) {
  double worst = INFINITY;
  for (Index t : ball) worst = std::min(worst, tet_mean_ratio(m, t));
  return worst;
}

// worst_mean_ratio(m, ball) < bound, stopping at the first tet below it
// (the running minimum only decreases: the same answer).
bool below(const Mesh& m, const std::vector<Index>& ball, double bound) {
  double worst = INFINITY;
  for (Index t : ball) {
    worst = std::min(worst, tet_mean_ratio(m, t));
    if (worst < bound) return true;
  }
  return false;
}

}  // namespace

Status relocate_vertex(Mesh& m, Index v, const Vec3& target, const RelocateOptions& options) {
  if (v < 0 || v >= m.num_verts() || !m.vert_alive(v) ||
      !(std::isfinite(target[0]) && std::isfinite(target[1]) && std::isfinite(target[2])))
    return Status::InvalidInput;
  thread_local std::vector<Index> ball;
  m.ball(v, ball);
  if (ball.empty()) return Status::InvalidInput;
  for (Index t : ball) {
    Vec3 p[4];
    for (int i = 0; i < 4; ++i) p[i] = m.tet(t)[i] == v ? target : m.point(m.tet(t)[i]);
    if (orient3d_sign(p[0], p[1], p[2], p[3]) <= 0) return Status::Inverted;
  }
  const Vec3 old = m.point(v);
  const double before = options.require_gain ? worst_mean_ratio(m, ball) : 0;
  m.set_point(v, target);
  if (options.require_gain && below(m, ball, before)) {
    m.set_point(v, old);
    return Status::NoGain;
  }
  return Status::Applied;
}

}  // namespace lamina
