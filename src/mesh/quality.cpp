// Element quality measures and per-region summaries.
#include "mesh/quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();


// Smallest and largest dihedral angles (degrees) from the 4 outward face
// normals (area-weighted). The dihedral angle at the edge shared by faces k
// and l is pi minus the angle between their outward normals. A face of zero
// area makes the tet fully degenerate: 0 and 180.
void dihedral_range(const Vec3 (&n)[4], const double (&area2)[4], TetQuality& q) {
  double lo = kInf, hi = -kInf;
  for (int k = 0; k < 4; ++k) {
    for (int l = k + 1; l < 4; ++l) {
      const double denom = std::sqrt(area2[k] * area2[l]);
      if (!(denom > 0)) {
        lo = 0;
        hi = 180;
        continue;
      }
      const double cosine = std::clamp(dot(n[k], n[l]) / denom, -1.0, 1.0);
      const double angle = 180.0 - std::acos(cosine) * (180.0 / kPi);
      lo = std::min(lo, angle);
      hi = std::max(hi, angle);
    }
  }
  q.min_dihedral_deg = lo;
  q.max_dihedral_deg = hi;
}

// Mean ratio 12 (3V)^(2/3) / sum l^2, sign of V; 0 when flat or degenerate.
double mean_ratio_of(double volume, double sum_l2) {
  const double v3 = 3.0 * std::fabs(volume);
  if (!(sum_l2 > 0 && v3 > 0)) return 0;
  const double r = std::cbrt(v3);
  return std::copysign(12.0 * r * r / sum_l2, volume);
}

}  // namespace

double tet_mean_ratio(const Mesh& m, Index t) {
  const Index* v = m.tet(t);
  return tet_mean_ratio(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
}

bool regular_apex(const Vec3& a, const Vec3& b, const Vec3& c, Vec3* apex) {
  const Vec3 n = cross(sub(b, a), sub(c, a));
  const double len = norm(n);
  if (!(len > 0)) return false;
  const double h = (norm(sub(b, a)) + norm(sub(c, b)) + norm(sub(a, c))) / 3 * std::sqrt(2.0 / 3.0);
  for (int k = 0; k < 3; ++k) (*apex)[k] = (a[k] + b[k] + c[k]) / 3 - n[k] / len * h;
  return true;
}

double tet_mean_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 p[4] = {a, b, c, d};
  double sum_l2 = 0;
  for (const auto& e : kEdgeVerts) {
    const Vec3 dv = sub(p[e[1]], p[e[0]]);
    sum_l2 += dot(dv, dv);
  }
  return mean_ratio_of(orient3d_value(a, b, c, d) / 6.0, sum_l2);
}

TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 p[4] = {a, b, c, d};
  TetQuality q;
  q.volume = orient3d_value(a, b, c, d) / 6.0;

  double sum_l2 = 0, max_l2 = 0;
  for (const auto& e : kEdgeVerts) {
    const Vec3 v = sub(p[e[1]], p[e[0]]);
    const double l2 = dot(v, v);
    sum_l2 += l2;
    max_l2 = std::max(max_l2, l2);
  }

  Vec3 n[4];
  double area2[4]; // squared length of the normal = (2 area)^2
  double area_sum = 0;
  for (int i = 0; i < 4; ++i) {
    const Vec3& f0 = p[kFaceVerts[i][0]];
    n[i] = cross(sub(p[kFaceVerts[i][1]], f0), sub(p[kFaceVerts[i][2]], f0));
    area2[i] = dot(n[i], n[i]);
    area_sum += 0.5 * std::sqrt(area2[i]);
  }
  dihedral_range(n, area2, q);

  q.mean_ratio = mean_ratio_of(q.volume, sum_l2);
  const double v3 = 3.0 * std::fabs(q.volume);
  // Aspect ratio: longest edge / (2 sqrt 6 inradius), inradius = 3|V| / area.
  const double inradius = area_sum > 0 ? v3 / area_sum : 0.0;
  q.aspect_ratio = inradius > 0 ? std::sqrt(max_l2) / (2.0 * std::sqrt(6.0) * inradius) : kInf;
  return q;
}

TetQuality tet_quality(const Mesh& m, Index t) {
  const Index* v = m.tet(t);
  return tet_quality(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
}

void Histogram::add(double value) {
  const auto n = static_cast<std::int64_t>(counts.size());
  if (n == 0) return;
  std::int64_t bin = 0;
  if (value >= hi) {
    bin = n - 1;
  } else if (value > lo) { // NaN and values <= lo stay in bin 0
    bin = std::min<std::int64_t>(n - 1, static_cast<std::int64_t>((value - lo) / (hi - lo) * n));
  }
  ++counts[bin];
}

namespace {

MeasureSummary make_measure(double lo, double hi, int bins) {
  MeasureSummary s;
  s.histogram.lo = lo;
  s.histogram.hi = hi;
  s.histogram.counts.assign(bins, 0);
  s.min = kInf;
  s.max = -kInf;
  return s;
}

QualitySummary make_summary() {
  QualitySummary s;
  s.mean_ratio = make_measure(0, 1, 10);
  s.min_dihedral_deg = make_measure(0, 90, 9);
  s.max_dihedral_deg = make_measure(90, 180, 9);
  s.aspect_ratio = make_measure(0, 6, 12);
  return s;
}

// Accumulates value (mean holds the running sum until finish()).
void accumulate(MeasureSummary& s, double value, double histogram_value) {
  ++s.count;
  s.min = std::min(s.min, value);
  s.max = std::max(s.max, value);
  s.mean += value;
  s.histogram.add(histogram_value);
}

void finish(MeasureSummary& s) {
  if (s.count == 0) {
    s.min = s.max = s.mean = 0;
    return;
  }
  s.mean /= static_cast<double>(s.count);
}

void accumulate(QualitySummary& s, const TetQuality& q) {
  ++s.tets;
  accumulate(s.mean_ratio, q.mean_ratio, q.mean_ratio);
  accumulate(s.min_dihedral_deg, q.min_dihedral_deg, q.min_dihedral_deg);
  accumulate(s.max_dihedral_deg, q.max_dihedral_deg, q.max_dihedral_deg);
  accumulate(s.aspect_ratio, q.aspect_ratio, std::log10(q.aspect_ratio));
}

void finish(QualitySummary& s) {
  finish(s.mean_ratio);
  finish(s.min_dihedral_deg);
  finish(s.max_dihedral_deg);
  finish(s.aspect_ratio);
}

}  // namespace

QualityReport quality_report(const Mesh& m) {
  QualityReport report;
  report.all = make_summary();
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const TetQuality q = tet_quality(m, t);
    accumulate(report.all, q);
    const Index tag = t < static_cast<Index>(m.tet2tag.size()) ? m.tet2tag[t] : 0;
    auto it = report.by_region.find(tag);
    if (it == report.by_region.end()) it = report.by_region.emplace(tag, make_summary()).first;
    accumulate(it->second, q);
  }
  finish(report.all);
  for (auto& entry : report.by_region) finish(entry.second);
  return report;
}

}  // namespace lamina
