// Generalized point reinsertion (the paper's Algorithm 1) and the point
// inserter built on the same cavity machinery.
//
//   H_{k+1} = H_k - C_P + B_P
//
// move(): P goes to P_new in one call. The cavity starts as the ball of P and
// grows (volume part) until P_new sees every internal external face; the
// boundary triangles of the cavity are grouped into surface components:
//   (i)/(ii) not containing P: kept, they must see P_new (else the move
//            exits on a constrained face and a Steiner point is tried);
//   (iii)    containing P, on a surface P may slide on: re-triangulated as a
//            fan from P_new over the component's boundary edges; each new
//            triangle is tested for orientation, minimum angle and topology,
//            and the shell of a failing edge joins the cavity.
// Either the mesh changes into a valid mesh, or the call declines with a
// Status and the mesh is bit-identical.
//
// insert(): a new vertex at a point inside the mesh, same algorithm with the
// cavity seeded by the tet containing the point (used for Steiner points and
// by the layer inserter).
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "mesh/mesh.hpp"
#include "operators/cavity.hpp"
#include "operators/frozen.hpp"
#include "operators/status.hpp"

namespace lamina {

// How the moving vertex is constrained.
enum class Motion : std::uint8_t {
  Interior,  // a volume vertex: no boundary triangle may contain it
  Surface,   // slides on surface `tag`
  Ridge,     // slides along the ridge between surfaces `tag` and `tag2`
  Corner,    // never moves
};

struct MoveConstraint {
  Motion motion = Motion::Interior;
  Index tag = kInvalid;
  Index tag2 = kInvalid;
  static MoveConstraint interior() { return {}; }
  static MoveConstraint surface(Index t) { return {Motion::Surface, t, kInvalid}; }
  static MoveConstraint ridge(Index a, Index b) { return {Motion::Ridge, a, b}; }
  static MoveConstraint corner() { return {Motion::Corner, kInvalid, kInvalid}; }
};

struct ReinsertOptions {
  double min_surface_angle_deg = 1.0;  // smallest angle of a new boundary triangle
  Index max_cavity_tets = 50000;       // larger cavities are declined
  int max_rounds = 64;                 // volume/surface alternations
  bool steiner = true;                 // try a Steiner point on a constrained exit
  // Sliding surfaces as planes: below 180, a new boundary triangle may turn
  // at most this much from the one it replaces, boundary triangles of one
  // tag form one component per plane (they join only within this angle),
  // and a new point slides only on the planes it lies in; the others are
  // kept. So one tag on several planes (a box's sides, a symmetry tag at a
  // corner) is never fanned across their edges. 180: any turn that keeps
  // the orientation, one component per tag (a move onto a curved CAD
  // surface needs this).
  double max_surface_turn_deg = 180.0;
  // cos(max_surface_turn_deg) below 180 deg, else -2 (never binding).
  double surface_turn_cos() const;
};

struct ReinsertStats {
  StatusCounts status;
  std::int64_t steiner_points = 0;       // Steiner points that unblocked a move
  std::int64_t enlargements = 0;         // tets added beyond the initial ball
  std::int64_t removed_vertices = 0;     // vertices swallowed by cavities
  std::vector<std::int64_t> cavity_log2; // histogram of applied cavity sizes: bin k holds [2^k, 2^(k+1))
  void add_cavity(Index tets);
};

class Reinserter {
 public:
  using EdgeKey = std::pair<Index, Index>;

  explicit Reinserter(Mesh& m, ReinsertOptions options = {});

  // Moves vertex p to target. frozen may be null.
  Status move(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen = nullptr);
  // Inserts a new vertex at `point`; seed is a tet near it (kInvalid: any).
  Status insert(const Vec3& point, Index seed, const FrozenSet* frozen = nullptr, Index* new_vertex = nullptr);
  // Constrained insertion (Section 3): the cavity starts as `seed` (e.g. the
  // ball of P minus K, or a union of balls or shells: the caller chooses),
  // which must be face-connected and unfrozen; enlargement that needs a
  // frozen tet exits with Frozen. `c` says where the new point lies:
  // Interior, Surface(tag) for a point on a symmetry plane, or Ridge(a, b)
  // for a point on two of them; the components of those surfaces are
  // re-triangulated as fans (type iii).
  Status insert_seeded(const std::vector<Index>& seed, const Vec3& point, const MoveConstraint& c,
                       const FrozenSet* frozen, Index* new_vertex = nullptr);

  const ReinsertStats& stats() const { return stats_; }
  Index last_cavity_size() const { return last_cavity_; }
  // The tets created by the last applied call (its new ball).
  const std::vector<Index>& last_new_tets() const { return new_tets_; }
  // The frozen tet the last call declined on (Status::Frozen), else kInvalid.
  Index last_frozen_tet() const { return frozen_tet_; }
  const ReinsertOptions& options() const { return options_; }

 private:
  struct Plan {
    std::vector<FaceLink> cone;   // faces that get a new tet with P
    std::vector<FaceLink> slide;  // faces on type (iii) triangles, removed
    std::vector<Index> fan;       // stride 3: a, b, tag of each new triangle (a, b, P)
    std::vector<Index> dead;      // vertices that disappear
    std::vector<int> pairs;       // stride 2: the two sides (4 k + j) of the new tets sharing an edge
  };

  Status move_once(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                   std::vector<FaceLink>* blocking);
  Status grow(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
              std::vector<FaceLink>* blocking);
  Status enlarge(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                 std::vector<FaceLink>* blocking);
  Status insert_grown(const Vec3& point, const MoveConstraint& c, const FrozenSet* frozen, Index* new_vertex);
  Status grow_volume(Index p, const Vec3& target, const FrozenSet* frozen, std::size_t& next);
  Status surface_part(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                      std::vector<FaceLink>* blocking, bool& changed);
  void find_components(Index p, const MoveConstraint& c);
  Status make_plan(Index p, const Vec3& target, const MoveConstraint& c);
  bool on_ridge_line(Index a, Index b, const Vec3& q) const;
  void commit(Index p, const Vec3& target);
  Status insert_impl(const Vec3& point, Index seed, const FrozenSet* frozen, Index* new_vertex);
  Status try_steiner(Index p, const Vec3& target, const MoveConstraint& c, const FrozenSet* frozen,
                     const std::vector<FaceLink>& blocking);
  double face_volume(FaceLink f, const Vec3& x) const;
  double steiner_alpha(const Vec3& from, const Vec3& target, const std::vector<FaceLink>& blocking) const;
  bool visible(FaceLink f, const Vec3& point) const;
  bool good_triangle(Index a, Index b, Index c, const Vec3& target) const;
  bool in_plane(const SurfaceComponent& comp, const Vec3& q) const;
  void finish(Status s);
  Status blocked_by(Index frozen_tet) {
    frozen_tet_ = frozen_tet;
    return Status::Frozen;
  }

  struct ConeFace {
    std::array<Index, 4> verts;
    Index tag;
    int slot;  // the local vertex replaced by P
    FaceLink outside;
  };
  struct Side {
    EdgeKey key;
    Index tet;
    int face;
    bool operator<(const Side& o) const { return key < o.key; }
  };
  // Buffers reused across calls (no allocation in the steady state).
  struct Scratch {
    std::vector<EdgeKey> cone_edges, fan_edges, single;
    std::vector<Index> keep, slide_tris;
    std::vector<Index> ridge_line;  // make_plan: vertices of ridge edges a new ridge point lies on
    std::vector<ConeFace> cone;
    std::vector<Side> open_sides;  // commit: unpaired sides (fan triangles)
  };

  Mesh& m_;
  ReinsertOptions options_;
  double turn_cos_;  // options_.surface_turn_cos(), fixed with the options
  double min_sin_;   // sin(options_.min_surface_angle_deg)
  Scratch scratch_;
  ReinsertStats stats_;
  Cavity cavity_;
  EdgeTable edges_;  // make_plan / commit: edge counts and side pairing
  Plan plan_;
  std::vector<Index> walk_;
  std::vector<FaceLink> internal_, boundary_;
  bool faces_ready_ = false;  // internal_/boundary_ hold the cavity's external faces (grow_volume)
  std::vector<SurfaceComponent> comps_;
  Index last_cavity_ = 0;
  std::vector<Index> new_tets_;
  Index frozen_tet_ = kInvalid;  // see last_frozen_tet
  std::vector<std::uint32_t> vmark_;  // per-vertex generation marks (plan)
  std::uint32_t vgen_ = 0;
  std::uint32_t next_vertex_generation();

};

// Tet containing point (exact orientation walk from seed, then a linear
// scan if the walk leaves the domain and scan_fallback is set); kInvalid
// when the point is outside the mesh (or the walk left it, without scan).
Index locate_point(const Mesh& m, const Vec3& point, Index seed, bool scan_fallback = true);

}  // namespace lamina
