// Room for the next layer: volume vertices it would reach are moved out of
// its way first (the point reinsertion operator, Algorithm 1).
//
// Once the layers are as thick as the first volume cells off the wall, a
// volume vertex can lie below the next layer's top. The cavity of the first
// column point above it must then swallow its whole ball; when the
// neighbours went first, their new prisms border that ball, and the point
// would have to see their tops from below (declined: frozen). So before a
// layer's points go in, such vertices move up, to twice the layer step
// above the column top. In a sliding plane the move must keep the plane's
// new triangles above 1 degree (clear_inserter_): moved to one offset,
// several vertices of the plane could land on one line of it, leaving
// boundary triangles of no area and tets of no volume. Each scan notes how
// far ahead of the column the nearest volume vertex stays (clearance_), and
// each layer takes its step off that, so next_layer scans a column again
// only once the layers come within 3 steps of it (all columns in the first
// layer). The moved vertices ride ahead of the layers and end just above
// the last one.
#include <algorithm>
#include <limits>

#include "layers/layers.hpp"
#include "mesh/vec3.hpp"
#include "operators/slide.hpp"

namespace lamina {

// The volume vertices of the unfrozen tets around column c's top that lie
// ahead of it but less than 1.5 steps along its step (to q) go to 2 steps
// ahead of it (in their sliding plane, if on one); a declined move leaves
// the vertex where it was. clearance_[c] becomes how far ahead the nearest
// volume vertex of the ball now is. Returns the number of vertices moved.
Index LayerBuilder::clear_column(Index c, const Vec3& q) {
  const Index v = columns_[c].back();
  const Vec3 p = m_.point(v), d = sub(q, p);
  const double len = norm(d);
  if (!(len > 0)) return 0;
  const Vec3 n = scale(d, 1 / len);
  // How far ahead the nearest volume vertex of the unfrozen ball of v is;
  // those within 1.5 steps go to `near` when given.
  auto scan = [&](std::vector<Index>* near) {
    double ahead = std::numeric_limits<double>::infinity();
    m_.ball(v, ball_);
    for (Index t : ball_) {
      if (frozen_.contains(t)) continue;
      for (int i = 0; i < 4; ++i) {
        const Index w = m_.tet(t)[i];
        if (w == v || is_layer_vertex(w)) continue;
        const double s = dot(sub(m_.point(w), p), n);
        if (!(s > 0)) continue;
        ahead = std::min(ahead, s);
        if (near && s < 1.5 * len && std::find(near->begin(), near->end(), w) == near->end()) near->push_back(w);
      }
    }
    return ahead;
  };
  std::vector<Index> near;  // usually stays empty (no allocation)
  double ahead = scan(&near);
  Index moved = 0;
  for (Index w : near) {
    if (!m_.vert_alive(w)) continue;  // swallowed by an earlier move
    const Vec3 pw = m_.point(w);
    const double s = dot(sub(pw, p), n);
    if (s >= 1.5 * len) continue;  // an earlier move took it far enough
    m_.ball(w, seed_);
    Index tag = kInvalid;
    Vec3 plane{0, 0, 0};
    if (!vertex_slide_plane(m_, w, seed_, opt_.slide_tags, &tag, &plane)) continue;
    const MoveConstraint mc = tag == kInvalid ? MoveConstraint::interior() : MoveConstraint::surface(tag);
    Vec3 step = scale(n, 2 * len - s);
    if (tag != kInvalid) step = sub(step, scale(plane, dot(step, plane)));
    moved += clear_inserter_.move(w, add(pw, step), mc, &frozen_) == Status::Applied;
    sync_wall_tris();
  }
  if (moved > 0) ahead = scan(nullptr);  // the moves changed the ball
  cleared_ += moved;
  clearance_[c] = ahead;
  return moved;
}

}  // namespace lamina
