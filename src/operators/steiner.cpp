// The Steiner fallback of Algorithm 1.
//
// When kept faces of the cavity cannot see P_new (a constrained exit), a
// volume point S = P + alpha (P_new - P) that sees those faces is inserted
// first (the point inserter, same cavity machinery), which replaces the tets
// on the blocking faces by tets with S; then the move is tried again, and the
// retried cavity no longer needs the blocking faces when it meets the tets
// (S, F) only through faces P_new sees.
//
// Only alpha > 1 can work. The retried cavity is star-shaped from P_new and
// contains P, so it contains the segment P P_new; a surviving S on that
// segment would be a boundary point of the cavity with P behind it on the ray
// from P_new, which strict star-shapedness forbids. So S lies beyond P_new,
// which helps exactly when P_new sees the blocking faces better than P does
// (P_new closer to their planes' good side): alpha is the smallest value that
// puts S on the good side of every blocking plane, times a few margins.
// (A single re-triangulation of the cavity with the two apexes S and P_new
// cannot work either: P_new would have to see every face of the closed
// polyhedron S + blocked faces from outside.)
// If the retry fails the mesh is restored, bit-identical.
#include <algorithm>
#include <memory>

#include "base/log.hpp"
#include "mesh/vec3.hpp"
#include "operators/reinsert.hpp"

namespace lamina {

// Six times the signed volume of face f's tet with its opposite vertex at x.
double Reinserter::face_volume(FaceLink f, const Vec3& x) const {
  const Index* v = m_.tet(link_tet(f));
  const int i = link_face(f);
  Vec3 p[4];
  for (int k = 0; k < 4; ++k) p[k] = k == i ? x : m_.point(v[k]);
  return dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0])));
}

// Smallest alpha >= 1 putting P + alpha (P_new - P) on the good side of every
// blocking face; 0 when some face gets worse along the ray (no alpha works).
double Reinserter::steiner_alpha(const Vec3& from, const Vec3& target, const std::vector<FaceLink>& blocking) const {
  double alpha = 1;
  for (FaceLink f : blocking) {
    const double vp = face_volume(f, from), vt = face_volume(f, target);
    if (!(vt > vp)) return 0;
    alpha = std::max(alpha, -vp / (vt - vp));
  }
  return alpha;
}

Status Reinserter::try_steiner(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                               const std::vector<FaceLink>& blocking) {
  if (blocking.empty()) return Status::SteinerFailed;
  const Vec3 from = m_.point(p);
  const double alpha_min = steiner_alpha(from, target, blocking);
  if (!(alpha_min >= 1)) {
    log::debug("steiner: a blocking face is seen worse from P_new than from P; no Steiner point helps");
    return Status::SteinerFailed;
  }
  for (FaceLink f : blocking)
    if (frozen && frozen->contains(link_tet(f))) return Status::SteinerFailed;
  const Index seed = link_tet(blocking.front());
  std::unique_ptr<Mesh> backup;
  for (double margin : {1.1, 1.5, 2.5, 4.0, 6.0, 10.0, 16.0, 25.0}) {
    const double alpha = 1 + (alpha_min - 1) * margin + 1e-3;
    Vec3 s;
    for (int d = 0; d < 3; ++d) s[d] = from[d] + alpha * (target[d] - from[d]);
    if (!std::all_of(blocking.begin(), blocking.end(), [&](FaceLink f) { return visible(f, s); })) continue;
    if (!backup) backup = std::make_unique<Mesh>(m_);
    const ReinsertStats stats_backup = stats_;
    // The Steiner cavity starts on the blocking faces' tets, so that S takes them.
    cavity_.reset(m_);
    for (FaceLink f : blocking) cavity_.add(link_tet(f));
    Status inserted = cavity_.connected(m_) ? insert_grown(s, MoveConstraint::interior(), frozen, nullptr)
                                            : Status::Disconnected;
    if (inserted != Status::Applied) inserted = insert_impl(s, seed, frozen, nullptr);  // from the tet holding S
    if (inserted != Status::Applied) {  // declined: the mesh is unchanged
      log::debug("steiner: alpha ", alpha, ": inserting the Steiner point ends ", to_string(inserted));
      continue;
    }
    const Status retry = move_once(p, target, c, frozen, nullptr);
    if (retry == Status::Applied) {
      ++stats_.steiner_points;
      return Status::Applied;
    }
    log::debug("steiner: alpha ", alpha, ": the move after the Steiner point ends ", to_string(retry));
    m_ = *backup;
    stats_ = stats_backup;
  }
  log::debug("steiner: no point beyond P_new unblocked the move");
  return Status::SteinerFailed;
}

}  // namespace lamina
