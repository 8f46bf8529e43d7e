// medit .sol / .solb vertex fields: scalars and symmetric 3x3 metrics.
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::io {

enum class SolType : int { Scalar = 1, Vector = 2, SymMatrix = 3 };

// One field on the vertices. Values are stored per vertex with stride
// components(): 1 (scalar), 3 (vector) or 6 (metric, in medit order
// m11 m21 m22 m31 m32 m33).
struct SolField {
  SolType type = SolType::Scalar;
  std::vector<double> values;
  int components() const;
  Index num_verts() const { return static_cast<Index>(values.size() / components()); }
};

// A .sol / .solb file holds one or more fields on SolAtVertices.
std::vector<SolField> read_sol(const std::string& path);
std::vector<SolField> parse_sol(const std::string& contents, const std::string& source, bool binary);
// By extension (.sol / .solb), atomically. All fields share one vertex count.
void write_sol(const std::vector<SolField>& fields, const std::string& path);

}  // namespace lamina::io
