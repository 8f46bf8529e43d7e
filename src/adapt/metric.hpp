// Riemannian metrics on the vertices, and the lengths and qualities measured
// in them, with the UGAWG benchmark's definitions
// (../shared/cases/ugawg/MEASURES.md, Omega_h's formulas).
//
// A metric is a symmetric positive definite 3x3 tensor M; a vector v has
// length sqrt(v^T M v) in it, so a unit edge in M has Euclidean length h
// along an eigenvector of eigenvalue h^-2. A field is one metric per vertex
// slot (`vert2metric`, stride 6), in the medit order of io/sol.hpp.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

// m11 m21 m22 m31 m32 m33 (medit's SolAtVertices order).
using Metric = std::array<double, 6>;

// R diag(h^-2) R^T for orthonormal axes (the columns of R) and sizes h > 0.
Metric metric_from_sizes(const std::array<Vec3, 3>& axes, const Vec3& h);
Metric isotropic_metric(double h);
double metric_norm2(const Metric& m, const Vec3& v);  // v^T M v
double metric_det(const Metric& m);
// Finite and positive definite (leading minors > 0).
bool metric_is_spd(const Metric& m);

// Omega_h's edge length from the two endpoint metrics:
// (la - lb) / log(la / lb), or their mean when they are within 1e-3.
double metric_edge_length(const Metric& a, const Metric& b, const Vec3& v);
// Omega_h's mean ratio in metric space (1 for the unit regular tet, signed
// like the volume): the metric of largest determinant of the four measures
// the volume and the mean squared edge length.
double metric_mean_ratio(const std::array<Vec3, 4>& p, const std::array<const Metric*, 4>& m);

// The tensor with m's eigenvectors and the eigenvalues f makes of its own
// (ascending; f changes them in place): |H|, log M, exp L, clamped sizes.
Metric map_eigenvalues(const Metric& m, const std::function<void(std::array<double, 3>&)>& f);

// Log-Euclidean interpolation: exp(sum_i w_i log M_i), for weights summing
// to 1 (a new point on an edge, or a point in a tet of another mesh).
Metric interpolate_metric(const Metric* const* m, const double* w, int n);

// The metric in which tet p is the unit regular tet (its six edges of
// length 1): the size the mesh has there. false when the tet is flat.
bool implied_metric(const std::array<Vec3, 4>& p, Metric* out);

// The union of two metrics: in the basis that reduces both, the smaller
// eigenvalue (the larger size) in each direction; its unit ball holds both
// unit balls. a must be SPD, b SPD.
Metric metric_union(const Metric& a, const Metric& b);
// True when b asks for a size at most a's in every direction (its unit ball
// lies within a's: metric_union(a, b) is a), to a relative 1e-10.
bool metric_within(const Metric& a, const Metric& b);

// About how many unit regular tets of metric f tet p holds (its volume
// in f over sqrt(2)/12): |volume| times the mean of sqrt(det f) at its
// corners, edge midpoints and centroid. The work of refining p to f.
double metric_tet_count(const std::array<Vec3, 4>& p, const std::function<Metric(const Vec3&)>& f);

// Summed over m's live tets: the unit tets of metric f the mesh holds.
double metric_mesh_count(const Mesh& m, const std::function<Metric(const Vec3&)>& f);

// f at every vertex slot of m (a field, stride 6).
std::vector<double> sample_metric(const Mesh& m, const std::function<Metric(const Vec3&)>& f);

// m / s^2: the metric whose unit edges are s times as long.
Metric scale_metric(const Metric& m, double s);

// The metric of vertex v in a field.
inline Metric metric_at(const std::vector<double>& vert2metric, Index v) {
  const double* p = vert2metric.data() + 6 * static_cast<std::size_t>(v);
  return {p[0], p[1], p[2], p[3], p[4], p[5]};
}
inline void set_metric(std::vector<double>& vert2metric, Index v, const Metric& m) {
  std::copy(m.begin(), m.end(), vert2metric.begin() + 6 * static_cast<std::ptrdiff_t>(v));
}

// Throws Error when the field does not have one metric per vertex, or a
// live vertex's metric is not SPD; the message names `source` and the
// vertex (1-based, as in the mesh file) and its values.
void check_metric_field(const Mesh& m, const std::vector<double>& vert2metric, const std::string& source);

}  // namespace lamina
