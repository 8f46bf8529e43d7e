// Element quality measures, histograms and summaries per region tag.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

struct TetQuality {
  double volume = 0;           // signed, 1/6 det
  double mean_ratio = 0;       // 1 for the regular tet, 0 when flat, < 0 when inverted
  double min_dihedral_deg = 0; // smallest of the 6 dihedral angles, degrees
  double max_dihedral_deg = 0; // largest
  double aspect_ratio = 0;     // longest edge / (2 sqrt(6) inradius): 1 for regular, inf when flat
};

// Degenerate tets give no NaN: zero volume gives mean_ratio 0 and
// aspect_ratio +inf; a face of zero area gives dihedral angles 0 and 180.
// Inverted tets have the angles and aspect ratio of their mirror image.
TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
TetQuality tet_quality(const Mesh& m, Index t);
// tet_quality(m, t).mean_ratio alone (the same value, without the angles).
double tet_mean_ratio(const Mesh& m, Index t);
// The mean ratio of the tet (a, b, c, d), for tets not in a mesh yet.
double tet_mean_ratio(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// The apex over triangle (a, b, c), on the side its normal (b - a) x (c - a)
// points away from, at the height of a regular tet of its mean edge: where
// the improvement moves a vertex towards. False for a triangle of no area.
bool regular_apex(const Vec3& a, const Vec3& b, const Vec3& c, Vec3* apex);

struct Histogram {
  double lo = 0, hi = 1;                // range of the bins; values outside go to the end bins
  std::vector<std::int64_t> counts;     // equal-width bins over [lo, hi]
  // Counts value in its bin: hi itself and above (+inf) in the last bin, lo
  // and below (-inf, NaN) in the first. No-op while counts is empty.
  void add(double value);
};

// min, max and mean (arithmetic) are of the measure itself (0 when count is
// 0); the aspect-ratio histogram bins log10 of the measure.
struct MeasureSummary {
  std::int64_t count = 0;
  double min = 0, max = 0, mean = 0;
  Histogram histogram;
};

struct QualitySummary {
  std::int64_t tets = 0;
  MeasureSummary mean_ratio;       // histogram over [0, 1], 10 bins
  MeasureSummary min_dihedral_deg; // histogram over [0, 90], 9 bins
  MeasureSummary max_dihedral_deg; // histogram over [90, 180], 9 bins
  MeasureSummary aspect_ratio;     // histogram of log10 over [0, 6], 12 bins
};

struct QualityReport {
  QualitySummary all;
  std::map<Index, QualitySummary> by_region; // keyed by tet2tag
};

// Over all live tets.
QualityReport quality_report(const Mesh& m);

}  // namespace lamina
