#include "adapt/analytic_metric.hpp"

#include <algorithm>
#include <cmath>

namespace lamina {

Metric AnalyticMetricSpec::at(const Vec3& p) const {
  switch (kind) {
    case AnalyticMetric::Uniform:
      return isotropic_metric(h0);
    case AnalyticMetric::Linear: {
      const double hz = h0 + 2 * (0.1 - h0) * std::abs(p[2] - 0.5);
      return metric_from_sizes({Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}, {0.1, 0.1, hz});
    }
    case AnalyticMetric::Polar1:
    case AnalyticMetric::Polar2: {
      const double r = std::sqrt(p[0] * p[0] + p[1] * p[1]), t = std::atan2(p[1], p[0]);
      const double hr = h0 + 2 * (0.1 - h0) * std::abs(r - 0.5);
      double ht = 0.1;
      if (kind == AnalyticMetric::Polar2) {
        const double d0 = std::min(10 * std::abs(r - 0.5), 1.0);
        ht = 0.1 * d0 + 0.025 * (1 - d0);
      }
      const double c = std::cos(t), s = std::sin(t);
      return metric_from_sizes({Vec3{c, s, 0}, Vec3{-s, c, 0}, Vec3{0, 0, 1}}, {hr, ht, 0.1});
    }
  }
  return isotropic_metric(h0);
}

bool parse_analytic_metric(const std::string& name, AnalyticMetric* kind) {
  for (AnalyticMetric k : {AnalyticMetric::Uniform, AnalyticMetric::Linear, AnalyticMetric::Polar1, AnalyticMetric::Polar2})
    if (name == to_string(k)) {
      *kind = k;
      return true;
    }
  return false;
}

const char* to_string(AnalyticMetric kind) {
  switch (kind) {
    case AnalyticMetric::Uniform: return "uniform";
    case AnalyticMetric::Linear: return "linear";
    case AnalyticMetric::Polar1: return "polar-1";
    case AnalyticMetric::Polar2: return "polar-2";
  }
  return "?";
}

std::vector<double> evaluate_metric(const Mesh& m, const AnalyticMetricSpec& spec) {
  return sample_metric(m, [&spec](const Vec3& x) { return spec.at(x); });
}

}  // namespace lamina
