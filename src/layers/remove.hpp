// Removing the boundary layers a mesh already has, so new ones can be built
// in their place (a regeneration cycle: `lamina layers --replace-layers`).
//
// The old layers are found from the layer index of the tets when the mesh
// came with one (Lamina's .msh output: $ElementData "lamina_layer"): a
// vertex of layer tets lies 1 + the lowest of their layers above the wall.
// Else from the mesh's prism records (a --hybrid output without the index,
// or another mesher's prism layers): breadth first from the wall vertices
// over the prisms' lateral edges, a vertex's depth is its layer; then across
// hexahedra two of whose lateral edges (i, i+4) are known to step one layer
// up (the ridge gaps, and their fan columns on no prism); other points are
// not found then. Each layer point is collapsed into a neighbour one
// layer lower (operators/collapse.hpp), the top layer first, so the volume
// above comes down onto the wall and every step keeps the mesh valid. A point
// no lower neighbour can take is then tried into any neighbour (its own
// layer's first). A point no collapse can take (every choice would invert a
// tet) stays in the mesh as a volume vertex and is counted.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "mesh/mesh.hpp"
#include "operators/status.hpp"

namespace lamina {

struct LayerRemoval {
  Index prisms = 0;    // prism, pyramid and hex records in the layers (dropped)
  Index pyramids = 0;
  Index hexes = 0;
  Index points = 0;    // their vertices off the wall
  Index removed = 0;   // collapsed away
  Index sideways = 0;  // ... of them into a neighbour not lower down (no lower one could take them)
  int depth = 0;       // the deepest layer found
  StatusCounts kept;   // per point left: the last reason its collapse was declined
};

// Per vertex: its layer above the wall (0 on the wall), -1 off the layers
// of these walls. tet2layer (per tet slot, -1 outside the layers) is used
// when non-empty, else the prism and hex records. Layer points may lie on the
// sliding tags; any other boundary is a wall (another wall's layers are not
// counted, also where it meets these).
std::vector<int> layer_depths(const Mesh& m, const std::vector<Index>& wall_tags,
                              const std::vector<Index>& slide_tags = {}, const std::vector<int>* tet2layer = nullptr);

// Removes the layers standing on the wall tags. Points on a sliding tag
// collapse within it; points on any other boundary stay. m stays valid
// (adjacency kept up to date); removed vertices are Dead until compact().
LayerRemoval remove_layers(Mesh& m, const std::vector<Index>& wall_tags, const std::vector<Index>& slide_tags,
                           const std::vector<int>* tet2layer = nullptr);

// The layer index across an operator that moves vertices and re-meshes
// cavities (surface reprojection): tets keep their index when the same
// vertices still form a tet, new tets get -1. Vertex ids must not change in
// between (compact afterwards).
class LayerIndexByVertices {
 public:
  LayerIndexByVertices(const Mesh& m, const std::vector<int>& tet2layer);
  // Per tet slot of m: the index of the tet with the same vertices, or -1.
  std::vector<int> after(const Mesh& m) const;
  bool empty() const { return by_verts_.empty(); }

 private:
  std::vector<std::pair<std::array<Index, 4>, int>> by_verts_;  // sorted
};

}  // namespace lamina
