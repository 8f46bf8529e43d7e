// Quality improvement of the tets outside a frozen set (after boundary
// layers: the volume above K).
//
// Every unfrozen tet whose mean ratio is below a bound is attacked, worst
// first: removal of one of its edges (swap.hpp), a swap of one of its
// faces, or a move of one of its free vertices (interior vertices whose
// ball has no frozen tet, or vertices of one sliding plane, in it) towards
// the position each tet of the ball would make regular; when none of its
// vertices is free (a flat tet on four column tops of the layers), a new
// vertex in it and its neighbours (split_tet_region). Each step is applied only when the worst tet of the region
// it changes gets better, so the mesh is valid after every step and the
// smallest mean ratio outside K never drops. Frozen tets, boundary
// triangles and region interfaces are never touched.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"
#include "operators/frozen.hpp"
#include "operators/status.hpp"

namespace lamina {

struct ImproveOptions {
  double target_mean_ratio = 0.2;  // tets below are attacked (0..1)
  int max_passes = 4;              // sweeps over the tets still below it
  // Surfaces (planes: symmetry, sliding) whose vertices may move in them.
  std::vector<Index> slide_tags;
};

struct ImproveStats {
  Index below_before = 0, below_after = 0;  // unfrozen tets below the target
  double worst_before = 0, worst_after = 0; // smallest mean ratio of an unfrozen tet
  Index edge_removals = 0, face_swaps = 0, moves = 0;
  Index insertions = 0;  // split_tet_region: tets none of whose vertices may move
  int passes = 0;
};

// Throws Error when target_mean_ratio is not in (0, 1] or max_passes < 0.
ImproveStats improve_unfrozen(Mesh& m, const FrozenSet* frozen, const ImproveOptions& options = {});

}  // namespace lamina
