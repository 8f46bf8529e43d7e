// Per-vertex move constraints (see constraints.hpp).
#include "adapt/constraints.hpp"

#include "mesh/classify.hpp"

namespace lamina {

std::vector<MoveConstraint> vertex_constraints(const Mesh& m) {
  const VertexTags vt = vertex_tags(m);
  std::vector<MoveConstraint> vert2constraint(m.num_verts(), MoveConstraint::corner());
  for (Index v = 0; v < m.num_verts(); ++v) {
    const VertexClass k = v < static_cast<Index>(m.vert2class.size()) ? m.vert2class[v] : VertexClass::Unknown;
    const Index ntags = vt.count(v);
    const Index* tags = vt.begin(v);
    if (k == VertexClass::Interior) {
      vert2constraint[v] = MoveConstraint::interior();
    } else if (k == VertexClass::Surface && ntags >= 1) {
      vert2constraint[v] = MoveConstraint::surface(tags[0]);
    } else if (k == VertexClass::Ridge && ntags >= 1) {
      vert2constraint[v] = MoveConstraint::ridge(tags[0], ntags >= 2 ? tags[1] : tags[0]);
    }
  }
  return vert2constraint;
}

}  // namespace lamina
