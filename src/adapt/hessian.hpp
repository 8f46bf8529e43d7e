// From a solution to a metric: Hessians recovered on the vertices and the
// multiscale metric of Loseille & Alauzet that minimises the Lp norm of the
// linear interpolation error for a given complexity.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

// The Hessian of a scalar vertex field at each vertex slot (stride 6, medit
// order; zeros at dead slots) by a least-squares quadratic fit
// f(x_j) - f(x_i) = g.d + d^T H d / 2, d = x_j - x_i, over the vertex's
// neighbours by edges, widened to their neighbours when there are fewer than
// 12 (boundary vertices): exact for quadratic fields; second-order terms
// below 1e-10 of the neighbours' variation are taken as roundoff (zero for a
// linear field). Throws Error when the
// field does not have one value per vertex or one is not finite (naming the
// vertex, 1-based).
std::vector<double> recover_hessians(const Mesh& m, const std::vector<double>& field);

struct MultiscaleOptions {
  double p = 2;             // the Lp norm of the error that is minimised (p >= 1)
  double complexity = 1e4;  // target N = integral of sqrt(det M); the vertex count is of its order
  double h_min = 0;         // sizes clamped to [h_min, h_max]; 0: no bound below
  double h_max = 0;         // 0: the mesh's bounding-box diagonal
  double max_ratio = 1e4;   // largest ratio of two sizes at one vertex
};

// M = D (det|H|)^(-1/(2p+3)) |H| with D set so that the complexity is N
// (before the size bounds): |H| takes absolute eigenvalues, floored at
// 1e-12 of the largest one in the mesh and at 1/max_ratio^2 of the largest
// at the vertex. Throws Error for options out of range or a Hessian field
// of the wrong size, or a zero Hessian everywhere (no size to derive).
std::vector<double> multiscale_metric(const Mesh& m, const std::vector<double>& hessians,
                                      const MultiscaleOptions& options = {});

// Integral of sqrt(det M) over the mesh (vertex values, a quarter of each
// tet's volume to each of its vertices).
double metric_complexity(const Mesh& m, const std::vector<double>& metric);

}  // namespace lamina
