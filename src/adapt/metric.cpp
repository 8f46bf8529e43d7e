#include "adapt/metric.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "base/error.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

Eigen::Matrix3d to_matrix(const Metric& m) {
  Eigen::Matrix3d a;
  a << m[0], m[1], m[3], m[1], m[2], m[4], m[3], m[4], m[5];
  return a;
}

Metric from_matrix(const Eigen::Matrix3d& a) {
  return {a(0, 0), 0.5 * (a(1, 0) + a(0, 1)), a(1, 1), 0.5 * (a(2, 0) + a(0, 2)), 0.5 * (a(2, 1) + a(1, 2)), a(2, 2)};
}

}  // namespace

Metric metric_from_sizes(const std::array<Vec3, 3>& axes, const Vec3& h) {
  Metric m{0, 0, 0, 0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const Vec3& e = axes[k];
    const double s = 1.0 / (h[k] * h[k]);
    m[0] += s * e[0] * e[0];
    m[1] += s * e[1] * e[0];
    m[2] += s * e[1] * e[1];
    m[3] += s * e[2] * e[0];
    m[4] += s * e[2] * e[1];
    m[5] += s * e[2] * e[2];
  }
  return m;
}

bool implied_metric(const std::array<Vec3, 4>& p, Metric* out) {
  // e^T N e = 1 for the six edges: six equations in N's six entries.
  Eigen::Matrix<double, 6, 6> a;
  int row = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j, ++row) {
      const Vec3 e = sub(p[j], p[i]);
      a.row(row) << e[0] * e[0], 2 * e[0] * e[1], e[1] * e[1], 2 * e[0] * e[2], 2 * e[1] * e[2], e[2] * e[2];
    }
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(a);
  if (!lu.isInvertible()) return false;
  const Eigen::Matrix<double, 6, 1> n = lu.solve(Eigen::Matrix<double, 6, 1>::Ones());
  const Metric m{n[0], n[1], n[2], n[3], n[4], n[5]};
  if (!metric_is_spd(m)) return false;
  *out = m;
  return true;
}

namespace {

// b's eigenvalues relative to a (b v = lambda a v) and the vectors, which
// are a-orthonormal.
Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> reduce(const Metric& a, const Metric& b) {
  return Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d>(to_matrix(b), to_matrix(a));
}

}  // namespace

Metric metric_union(const Metric& a, const Metric& b) {
  const auto es = reduce(a, b);
  // V^T a V = I and V^T b V = diag(lambda): the union is V^-T diag(min(1, lambda)) V^-1.
  const Eigen::Matrix3d v_inv = es.eigenvectors().inverse();
  const Eigen::Vector3d d = es.eigenvalues().cwiseMin(1.0);
  return from_matrix(v_inv.transpose() * d.asDiagonal() * v_inv);
}

bool metric_within(const Metric& a, const Metric& b) {
  return reduce(a, b).eigenvalues().minCoeff() >= 1.0 - 1e-10;  // a union's equal directions come out 1 - ulp
}

Metric scale_metric(const Metric& m, double s) {
  Metric r = m;
  for (double& x : r) x /= s * s;
  return r;
}

Metric isotropic_metric(double h) { return {1 / (h * h), 0, 1 / (h * h), 0, 0, 1 / (h * h)}; }

double metric_norm2(const Metric& m, const Vec3& v) {
  return m[0] * v[0] * v[0] + m[2] * v[1] * v[1] + m[5] * v[2] * v[2] +
         2 * (m[1] * v[0] * v[1] + m[3] * v[0] * v[2] + m[4] * v[1] * v[2]);
}

double metric_det(const Metric& m) {
  return m[0] * (m[2] * m[5] - m[4] * m[4]) - m[1] * (m[1] * m[5] - m[4] * m[3]) + m[3] * (m[1] * m[4] - m[2] * m[3]);
}

bool metric_is_spd(const Metric& m) {
  for (double x : m)
    if (!std::isfinite(x)) return false;
  return m[0] > 0 && m[0] * m[2] - m[1] * m[1] > 0 && metric_det(m) > 0;
}

double metric_edge_length(const Metric& a, const Metric& b, const Vec3& v) {
  const double la = std::sqrt(metric_norm2(a, v)), lb = std::sqrt(metric_norm2(b, v));
  if (std::abs(la - lb) > 1e-3) return (la - lb) / std::log(la / lb);
  return 0.5 * (la + lb);
}

double metric_mean_ratio(const std::array<Vec3, 4>& p, const std::array<const Metric*, 4>& m) {
  const Metric* best = m[0];
  double best_det = metric_det(*m[0]);
  for (int i = 1; i < 4; ++i) {
    const double d = metric_det(*m[i]);
    if (d > best_det) best_det = d, best = m[i];
  }
  const Vec3 e1 = sub(p[1], p[0]), e2 = sub(p[2], p[0]), e3 = sub(p[3], p[0]);
  const double volume = dot(e1, cross(e2, e3)) / 6.0;
  double lsq = 0;
  for (const auto& e : kEdgeVerts) lsq += metric_norm2(*best, sub(p[e[1]], p[e[0]]));
  lsq /= 6.0;
  if (!(lsq > 0)) return 0;
  const double v_eq = std::sqrt(2.0) / 12.0;
  const double vm = std::abs(volume) * std::sqrt(best_det) / v_eq;
  const double q = std::cbrt(vm * vm) / lsq;
  return volume < 0 ? -q : q;
}

double metric_tet_count(const std::array<Vec3, 4>& p, const std::function<Metric(const Vec3&)>& f) {
  double root_det = 0;
  Vec3 centroid{0, 0, 0};
  for (const Vec3& x : p) {
    root_det += std::sqrt(std::max(metric_det(f(x)), 0.0));
    centroid = add(centroid, scale(x, 0.25));
  }
  for (const auto& e : kEdgeVerts) root_det += std::sqrt(std::max(metric_det(f(scale(add(p[e[0]], p[e[1]]), 0.5))), 0.0));
  root_det += std::sqrt(std::max(metric_det(f(centroid)), 0.0));
  const double volume = std::abs(dot(sub(p[1], p[0]), cross(sub(p[2], p[0]), sub(p[3], p[0])))) / 6.0;
  return volume * root_det / 11.0 / (std::sqrt(2.0) / 12.0);
}

double metric_mesh_count(const Mesh& m, const std::function<Metric(const Vec3&)>& f) {
  double cells = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const Index* v = m.tet(t);
    cells += metric_tet_count({m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])}, f);
  }
  return cells;
}

std::vector<double> sample_metric(const Mesh& m, const std::function<Metric(const Vec3&)>& f) {
  std::vector<double> out(6 * static_cast<std::size_t>(m.num_verts()));
  for (Index v = 0; v < m.num_verts(); ++v) set_metric(out, v, f(m.point(v)));
  return out;
}

Metric map_eigenvalues(const Metric& m, const std::function<void(std::array<double, 3>&)>& f) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(to_matrix(m));
  std::array<double, 3> l{eig.eigenvalues()[0], eig.eigenvalues()[1], eig.eigenvalues()[2]};
  f(l);
  const Eigen::Vector3d d(l[0], l[1], l[2]);
  return from_matrix(eig.eigenvectors() * d.asDiagonal() * eig.eigenvectors().transpose());
}

Metric interpolate_metric(const Metric* const* m, const double* w, int n) {
  auto log_of = [](std::array<double, 3>& l) {
    for (double& x : l) x = std::log(x);
  };
  Metric sum{0, 0, 0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    const Metric lg = map_eigenvalues(*m[i], log_of);
    for (int k = 0; k < 6; ++k) sum[k] += w[i] * lg[k];
  }
  return map_eigenvalues(sum, [](std::array<double, 3>& l) {
    for (double& x : l) x = std::exp(x);
  });
}

void check_metric_field(const Mesh& m, const std::vector<double>& vert2metric, const std::string& source) {
  if (vert2metric.size() != 6 * static_cast<std::size_t>(m.num_verts()))
    throw_error(source, ": the metric has ", vert2metric.size() / 6.0, " values (6 per vertex) for a mesh of ",
                m.num_verts(), " vertices");
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (!m.vert_alive(v)) continue;
    const Metric x = metric_at(vert2metric, v);
    if (!metric_is_spd(x))
      throw_error(source, ": vertex ", v + 1, ": the metric (", x[0], ' ', x[1], ' ', x[2], ' ', x[3], ' ', x[4], ' ',
                  x[5], ") is not symmetric positive definite");
  }
}

}  // namespace lamina
