// Relocation: move a vertex without changing the topology, when every tet
// of its ball stays positive (exact orientation) and, optionally, the worst
// quality of the ball does not get worse. Used to smooth layer points, whose
// tets are frozen in K and cannot be re-cavitied.
#pragma once

#include "mesh/mesh.hpp"
#include "operators/status.hpp"

namespace lamina {

struct RelocateOptions {
  bool require_gain = true;  // decline when the ball's smallest mean ratio would drop
};

Status relocate_vertex(Mesh& m, Index v, const Vec3& target, const RelocateOptions& options = {});

}  // namespace lamina
