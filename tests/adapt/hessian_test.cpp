// Hessian recovery (exact for quadratics, boundary vertices included) and
// the multiscale metric (the requested complexity, |H|'s anisotropy, bad
// input refused).
#include "adapt/hessian.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "adapt/metric.hpp"
#include "base/error.hpp"
#include "mesh/generate.hpp"

namespace lamina {
namespace {

std::vector<double> sample(const Mesh& m, double (*f)(const Vec3&)) {
  std::vector<double> out(m.num_verts());
  for (Index v = 0; v < m.num_verts(); ++v) out[v] = f(m.point(v));
  return out;
}

double quadratic(const Vec3& p) { return p[0] * p[0] + 3 * p[1] * p[1] + p[0] * p[2] + 2 * p[0] - p[1] + 5; }
double bowl(const Vec3& p) { return p[0] * p[0] + 3 * p[1] * p[1] + 5 * p[2] * p[2]; }

TEST(Hessian, QuadraticsAreRecoveredExactlyEverywhere) {
  const Mesh m = generate_box(4, {-1, 0, 0}, {1, 2, 0.5});
  const std::vector<double> h = recover_hessians(m, sample(m, quadratic));
  // xx xy yy xz yz zz
  const Metric want{2, 0, 6, 1, 0, 0};
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Metric got = metric_at(h, v);
    for (int k = 0; k < 6; ++k) ASSERT_NEAR(got[k], want[k], 1e-9) << "vertex " << v << " component " << k;
  }
}

TEST(Hessian, MultiscaleMetricHasTheComplexityAndTheHessiansShape) {
  const Mesh m = generate_box(4);
  const std::vector<double> h = recover_hessians(m, sample(m, bowl));
  MultiscaleOptions o;
  o.complexity = 2000;
  const std::vector<double> metric = multiscale_metric(m, h, o);
  EXPECT_NEAR(metric_complexity(m, metric), 2000, 1e-8 * 2000);
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Metric x = metric_at(metric, v);
    ASSERT_TRUE(metric_is_spd(x));
    EXPECT_NEAR(x[2] / x[0], 3, 1e-9);
    EXPECT_NEAR(x[5] / x[0], 5, 1e-9);
  }
  // Eight times the complexity halves every size: the metric grows 4 times.
  o.complexity = 16000;
  const std::vector<double> finer = multiscale_metric(m, h, o);
  EXPECT_NEAR(finer[0] / metric[0], 4, 1e-9);
  // The size bound below caps it.
  o.h_min = 0.2;
  const std::vector<double> capped = multiscale_metric(m, h, o);
  for (Index v = 0; v < m.num_verts(); ++v) EXPECT_LE(metric_at(capped, v)[5], 1 / 0.04 * (1 + 1e-12));
}

TEST(Hessian, BadInputIsRefused) {
  const Mesh m = generate_box(2);
  std::vector<double> f = sample(m, bowl);
  f[3] = std::nan("");
  try {
    recover_hessians(m, f);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(recover_hessians(m, std::vector<double>(3, 0.0)), Error);
  // A linear field has no curvature to size a mesh by.
  std::vector<double> linear(m.num_verts());
  for (Index v = 0; v < m.num_verts(); ++v) linear[v] = m.point(v)[0] - 2 * m.point(v)[2];
  EXPECT_THROW(multiscale_metric(m, recover_hessians(m, linear)), Error);
  const std::vector<double> h = recover_hessians(m, sample(m, bowl));
  MultiscaleOptions o;
  o.p = 0.5;
  EXPECT_THROW(multiscale_metric(m, h, o), Error);
  o = {};
  o.h_min = 2;
  o.h_max = 1;
  EXPECT_THROW(multiscale_metric(m, h, o), Error);
}

}  // namespace
}  // namespace lamina
