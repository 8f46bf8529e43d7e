// The Steiner fallback of Algorithm 1.
//
// When kept faces of the cavity cannot see P_new (a constrained exit), a
// volume point S = P + alpha (P_new - P) that sees those faces is inserted
// first (the point inserter, same cavity machinery), which replaces the tets
// on the blocking faces by tets with S; then the move is tried again. The
// retried cavity no longer needs the blocking faces when it touches the tets
// (S, F) through faces P_new can see. (A single re-triangulation of the
// cavity with the two apexes S and P_new cannot work: P_new would have to
// see every face of the closed polyhedron S + blocked faces from outside.)
// If the retry fails the mesh is restored, bit-identical.
#include <algorithm>
#include <memory>

#include "base/log.hpp"
#include "operators/reinsert.hpp"

namespace lamina {

Status Reinserter::try_steiner(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                               const std::vector<FaceLink>& blocking) {
  if (blocking.empty()) return Status::SteinerFailed;
  // A target outside the mesh can never be seen by the kept boundary. The
  // walk from P decides in O(distance); where it leaves a non-convex domain
  // the target may still be inside, but a linear scan would cost O(mesh)
  // per declined move, so the Steiner attempt is skipped then too.
  if (locate_point(m_, target, m_.vert2tet[p], false) == kInvalid) {
    log::debug("steiner: the walk from P to the target leaves the mesh");
    return Status::SteinerFailed;
  }
  const Vec3 from = m_.point(p);
  const Index seed = link_tet(blocking.front());
  std::unique_ptr<Mesh> backup;
  for (double alpha : {0.5, 0.25, 0.75, 1.5}) {
    Vec3 s;
    for (int d = 0; d < 3; ++d) s[d] = from[d] + alpha * (target[d] - from[d]);
    if (!std::all_of(blocking.begin(), blocking.end(), [&](FaceLink f) { return visible(f, s); })) continue;
    if (!backup) backup = std::make_unique<Mesh>(m_);
    const ReinsertStats stats_backup = stats_;
    const Status inserted = insert_impl(s, seed, frozen, nullptr);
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
  log::debug("steiner: no point on the segment unblocked the move");
  return Status::SteinerFailed;
}

}  // namespace lamina
