#include "adapt/hessian.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "adapt/metric.hpp"
#include "base/error.hpp"
#include "mesh/predicates.hpp"

namespace lamina {
namespace {

// |H| with its eigenvalues floored: at `floor`, and at `ratio2` times the
// largest (so no size exceeds max_ratio times the smallest).
Metric abs_floored(const Metric& h, double floor, double ratio2) {
  return map_eigenvalues(h, [&](std::array<double, 3>& l) {
    for (double& x : l) x = std::abs(x);
    const double top = std::max({l[0], l[1], l[2]});
    for (double& x : l) x = std::max({x, floor, ratio2 * top});
  });
}

// A quarter of the volume of each live tet, to each of its vertices.
std::vector<double> vertex_volumes(const Mesh& m) {
  std::vector<double> vol(m.num_verts(), 0.0);
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const Index* v = m.tet(t);
    const double w = orient3d_value(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])) / 24.0;
    for (int i = 0; i < 4; ++i) vol[v[i]] += w;
  }
  return vol;
}

}  // namespace

std::vector<double> recover_hessians(const Mesh& m, const std::vector<double>& field) {
  if (field.size() != static_cast<std::size_t>(m.num_verts()))
    throw_error("hessian: the field has ", field.size(), " values for ", m.num_verts(), " vertices");
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.vert_alive(v) && !std::isfinite(field[v])) throw_error("hessian: vertex ", v + 1, ": value ", field[v]);
  const VertexGraph adj = tet_vertex_graph(m);
  std::vector<double> out(6 * static_cast<std::size_t>(m.num_verts()), 0.0);
  std::vector<Index> ring;
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (!m.vert_alive(v) || adj.vert2first[v] == adj.vert2first[v + 1]) continue;
    ring.assign(adj.vert2nbr.begin() + adj.vert2first[v], adj.vert2nbr.begin() + adj.vert2first[v + 1]);
    if (ring.size() < 12) {
      const std::size_t first = ring.size();
      for (std::size_t k = 0; k < first; ++k)
        ring.insert(ring.end(), adj.vert2nbr.begin() + adj.vert2first[ring[k]], adj.vert2nbr.begin() + adj.vert2first[ring[k] + 1]);
      std::sort(ring.begin(), ring.end());
      ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
      ring.erase(std::remove(ring.begin(), ring.end(), v), ring.end());
    }
    // Offsets scaled by the ring's size for conditioning.
    const Vec3 x = m.point(v);
    double h = 0;
    for (Index w : ring)
      for (int k = 0; k < 3; ++k) h = std::max(h, std::abs(m.point(w)[k] - x[k]));
    if (!(h > 0)) continue;
    Eigen::MatrixXd a(ring.size(), 9);
    Eigen::VectorXd b(ring.size());
    for (std::size_t r = 0; r < ring.size(); ++r) {
      const Vec3 y = m.point(ring[r]);
      const double dx = (y[0] - x[0]) / h, dy = (y[1] - x[1]) / h, dz = (y[2] - x[2]) / h;
      a.row(static_cast<Eigen::Index>(r)) << dx, dy, dz, 0.5 * dx * dx, dx * dy, dx * dz, 0.5 * dy * dy, dy * dz, 0.5 * dz * dz;
      b[static_cast<Eigen::Index>(r)] = field[ring[r]] - field[v];
    }
    Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
    // Second-order terms below 1e-10 of the ring's variation are roundoff
    // (a linear field must give H = 0, not noise that would size a mesh).
    const double variation = b.cwiseAbs().maxCoeff();
    for (int k = 3; k < 9; ++k)
      if (std::abs(c[k]) <= 1e-10 * variation) c[k] = 0;
    const double s = 1.0 / (h * h);
    // c: gradient (3), then H's xx, xy, xz, yy, yz, zz.
    set_metric(out, v, {c[3] * s, c[4] * s, c[6] * s, c[5] * s, c[7] * s, c[8] * s});
  }
  return out;
}

std::vector<double> multiscale_metric(const Mesh& m, const std::vector<double>& hessians, const MultiscaleOptions& o) {
  if (!(o.p >= 1) || !(o.complexity > 0) || !(o.h_min >= 0) || !(o.h_max >= 0) || !(o.max_ratio >= 1) ||
      (o.h_max > 0 && o.h_min > o.h_max))
    throw_error("multiscale metric: p must be >= 1, the complexity > 0, 0 <= h_min <= h_max, the ratio >= 1");
  if (hessians.size() != 6 * static_cast<std::size_t>(m.num_verts()))
    throw_error("multiscale metric: ", hessians.size() / 6.0, " Hessians for ", m.num_verts(), " vertices");
  double largest = 0;
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (!m.vert_alive(v)) continue;
    for (double x : metric_at(hessians, v)) largest = std::max(largest, std::abs(x));
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], m.point(v)[k]), hi[k] = std::max(hi[k], m.point(v)[k]);
  }
  if (!(largest > 0)) throw_error("multiscale metric: the Hessian is zero everywhere (a linear field): no size follows");
  const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                    (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double h_max = o.h_max > 0 ? o.h_max : diagonal;
  const double floor = 1e-12 * largest, ratio2 = 1.0 / (o.max_ratio * o.max_ratio);
  const double e_local = -1.0 / (2 * o.p + 3), e_sum = o.p / (2 * o.p + 3);
  std::vector<double> out(hessians.size(), 0.0);
  const std::vector<double> vol = vertex_volumes(m);
  double sum = 0;
  std::vector<Metric> abs_h(m.num_verts());
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (!m.vert_alive(v)) continue;
    abs_h[v] = abs_floored(metric_at(hessians, v), floor, ratio2);
    sum += vol[v] * std::pow(metric_det(abs_h[v]), e_sum);
  }
  const double d = std::pow(o.complexity, 2.0 / 3.0) * std::pow(sum, -2.0 / 3.0);
  const double lambda_max = o.h_min > 0 ? 1.0 / (o.h_min * o.h_min) : INFINITY, lambda_min = 1.0 / (h_max * h_max);
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (!m.vert_alive(v)) continue;
    const double s = d * std::pow(metric_det(abs_h[v]), e_local);
    set_metric(out, v, map_eigenvalues(abs_h[v], [&](std::array<double, 3>& l) {
                 for (double& x : l) x = std::clamp(s * x, lambda_min, lambda_max);
               }));
  }
  return out;
}

double metric_complexity(const Mesh& m, const std::vector<double>& metric) {
  const std::vector<double> vol = vertex_volumes(m);
  double c = 0;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.vert_alive(v)) c += vol[v] * std::sqrt(std::max(0.0, metric_det(metric_at(metric, v))));
  return c;
}

}  // namespace lamina
