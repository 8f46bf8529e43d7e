// The UGAWG adaptation benchmark's analytic metrics
// (../shared/cases/ugawg/README.md), h0 = 0.001 unless given:
//  - linear:  h_x = h_y = 0.1, h_z = h0 + 2 (0.1 - h0) |z - 0.5|;
//  - polar-1: about the z axis, h_r = h0 + 2 (0.1 - h0) |r - 0.5|,
//             h_t = h_z = 0.1;
//  - polar-2: polar-1 with h_t = 0.1 d0 + 0.025 (1 - d0),
//             d0 = min(10 |r - 0.5|, 1);
//  - uniform: h0 in every direction (a test and a default case).
#pragma once

#include <string>

#include "adapt/metric.hpp"

namespace lamina {

enum class AnalyticMetric { Uniform, Linear, Polar1, Polar2 };

struct AnalyticMetricSpec {
  AnalyticMetric kind = AnalyticMetric::Linear;
  double h0 = 0.001;
  Metric at(const Vec3& p) const;
};

// "uniform", "linear", "polar-1", "polar-2": true and *kind set, else false.
bool parse_analytic_metric(const std::string& name, AnalyticMetric* kind);
const char* to_string(AnalyticMetric kind);

// The spec's metric at every vertex slot (dead ones too), stride 6.
std::vector<double> evaluate_metric(const Mesh& m, const AnalyticMetricSpec& spec);

}  // namespace lamina
