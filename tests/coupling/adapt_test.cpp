// Metric-based adaptation of a distributed mesh on 2 ranks: the interiors
// first, the interface in a later round; the gathered result is valid,
// keeps the box, and is as unit in the metric as the serial run's.
#include "coupling/adapt.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <map>

#include "../plex/plex_test_util.hpp"
#include "adapt/analytic_metric.hpp"
#include "coupling/transfer.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"

namespace lamina::coupling {
namespace {

using plex::test::comm_rank;

struct Adapted {
  PetscErrorCode ierr = 0;
  DistributedAdaptReport report;
  Mesh gathered;  // rank 0
};

using MetricFunction = std::function<Metric(const Vec3&)>;

MetricFunction analytic(const AnalyticMetricSpec& spec) {
  return [spec](const Vec3& p) { return spec.at(p); };
}

Adapted adapt_on_two_ranks(const Mesh& whole, const MetricFunction& f, int max_rounds) {
  Adapted a;
  DM dm = plex::test::distributed_from_root(whole), out = nullptr;
  MetricAdaptOptions o;
  o.metric_function = f;
  a.ierr = adapt_distributed(dm, o, max_rounds, &out, &a.report);
  if (!a.ierr) {
    EXPECT_EQ(plex::test::check_dm(out), 0);
    EXPECT_EQ(plex::dmplex_to_mesh(out, &a.gathered, nullptr), 0);
  }
  if (comm_rank() == 0) std::cout << a.report.summary();
  DMDestroy(&out);
  DMDestroy(&dm);
  return a;
}

std::map<Index, double> area_by_tag(const Mesh& m) {
  std::map<Index, double> area;
  for (Index k = 0; k < m.num_tris(); ++k) {
    const Index* t = m.tri(k);
    const Vec3 a = m.point(t[0]), b = m.point(t[1]), c = m.point(t[2]);
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    area[m.tri2tag[k]] += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  }
  return area;
}

// Rank 0: the gathered result is valid, keeps the box's surfaces, and is as
// unit in the metric as the serial run on the same box (in_range_margin:
// how far below serial's share of edges in range it may be).
void expect_valid_and_close_to_serial(const Adapted& a, const Mesh& box, const MetricFunction& metric,
                                      double in_range_margin) {
  if (comm_rank() != 0) return;
  const ValidityReport v = check_mesh(a.gathered);
  ASSERT_TRUE(v.ok()) << v.summary();
  const auto before = area_by_tag(box), after = area_by_tag(a.gathered);
  ASSERT_EQ(after.size(), before.size());
  for (const auto& [tag, area] : before) EXPECT_NEAR(after.at(tag), area, 1e-12) << "tag " << tag;
  Mesh serial = box;
  std::vector<double> f = sample_metric(serial, metric);
  MetricAdaptOptions o;
  o.metric_function = metric;
  const MetricAdaptReport s = adapt_to_metric(serial, f, o);
  const MetricMeasures d = measure_in_metric(a.gathered, sample_metric(a.gathered, metric));
  std::cout << "distributed: " << d.verts << " vertices, " << 100 * d.in_range << " % in range, quality min "
            << d.min_quality << "; serial: " << s.after.verts << ", " << 100 * s.after.in_range << " %, "
            << s.after.min_quality << "\n";
  EXPECT_GT(d.in_range, s.after.in_range - in_range_margin);
  EXPECT_GT(d.min_quality, 0.5 * s.after.min_quality);
  EXPECT_NEAR(d.verts, s.after.verts, 0.15 * s.after.verts);
}

// A 162-tet box: every cell would touch any cut, so round 0 runs on rank
// 0 alone towards a coarser metric, and the balanced rounds after it finish
// the job: 98.3 % in range and a worst tet of 0.41, where serial makes
// 97.7 % and 0.41. Before (round 0 on the partition, a shift after): 95.6 % and 0.40,
// one rank doing nearly all of it; without the gradation away from the
// frozen interface, 93 % and 0.07.
TEST(DistributedAdapt, ACoarseInputStartsOnRankZeroAndTheResultMatchesSerial) {
  const Mesh box = generate_box(3);
  const AnalyticMetricSpec spec{AnalyticMetric::Linear, 0.04};
  const Adapted a = adapt_on_two_ranks(comm_rank() == 0 ? box : Mesh{}, analytic(spec), 6);
  ASSERT_EQ(a.ierr, 0);
  ASSERT_GE(a.report.rounds.changes.size(), 2u);
  EXPECT_EQ(a.report.rounds.balanced[0], 2);
  EXPECT_EQ(a.report.rounds.balanced[1], 1);
  EXPECT_GT(a.report.splits[0], 0);
  EXPECT_EQ(a.report.rounds.left[0], 0);  // no interface
  // Round 1 takes the mesh from the coarser metric to the true one.
  EXPECT_GT(a.report.splits[1], 0);
  EXPECT_LT(a.report.rounds.changes.size(), 6u);
  EXPECT_EQ(a.report.rounds.left.back(), 0);
  EXPECT_EQ(a.report.rounds.end, plex::RoundsEnd::NothingLeft);
  expect_valid_and_close_to_serial(a, box, analytic(spec), 0.02);
}

// A box of 3,072 tets is not coarse: round 0 runs on a balanced partition,
// adapts the interiors and leaves the edges at the interface, and a later
// round (the cut across it) takes them: usually the first shift, round 3,
// leaves nothing. In 2 runs of 16 one edge was left in the shift rounds
// and 21-35 (declined when free) in the shifts the other way between
// them: the rounds end there (RoundsEnd::NoProgress). 90.2 % in range
// against serial's 90.6 %, the worst tet 0.40 as serial's (0.34 before
// surface vertices were smoothed).
TEST(DistributedAdapt, TheInterfaceIsAdaptedInALaterRoundAndTheResultMatchesSerial) {
  const Mesh box = generate_box(8);
  const AnalyticMetricSpec spec{AnalyticMetric::Linear, 0.04};
  const Adapted a = adapt_on_two_ranks(comm_rank() == 0 ? box : Mesh{}, analytic(spec), 8);
  ASSERT_EQ(a.ierr, 0);
  ASSERT_GE(a.report.rounds.changes.size(), 2u);
  EXPECT_EQ(a.report.rounds.balanced[0], 1);
  EXPECT_GT(a.report.splits[0] + a.report.collapses[0], 0);
  EXPECT_GT(a.report.rounds.left[0], 0);
  EXPECT_GT(a.report.splits[1] + a.report.collapses[1], 0);
  EXPECT_LT(a.report.rounds.left.back(), a.report.rounds.left[0]);
  EXPECT_LT(a.report.rounds.changes.size(), 8u);
  EXPECT_TRUE(a.report.rounds.end == plex::RoundsEnd::NothingLeft || a.report.rounds.end == plex::RoundsEnd::NoProgress)
      << to_string(a.report.rounds.end);
  EXPECT_LE(a.report.rounds.left.back(), a.report.rounds.left[plex::kBalancedRounds - 1] / 10);
  expect_valid_and_close_to_serial(a, box, analytic(spec), 0.04);
}

// A metric given on a mesh (as a solver's, or a .sol file): every rank
// holds the background whole and interpolates it (background_metric). The
// linear metric sampled on a box of 8 cells a side, whose vertices hold its
// kink at z = 0.5.
TEST(DistributedAdapt, AMetricOnABackgroundMeshAdaptsAsInSerial) {
  const Mesh box = generate_box(3), background = generate_box(8);
  const AnalyticMetricSpec spec{AnalyticMetric::Linear, 0.04};
  const MetricFunction f = background_metric(background, sample_metric(background, analytic(spec)));
  const Adapted a = adapt_on_two_ranks(comm_rank() == 0 ? box : Mesh{}, f, 6);
  ASSERT_EQ(a.ierr, 0);
  EXPECT_EQ(a.report.rounds.balanced[0], 2);
  EXPECT_EQ(a.report.rounds.end, plex::RoundsEnd::NothingLeft);
  expect_valid_and_close_to_serial(a, box, f, 0.02);
  if (comm_rank() == 0) {  // and close to the analytic metric it samples
    const MetricMeasures d = measure_in_metric(a.gathered, evaluate_metric(a.gathered, spec));
    EXPECT_GT(d.in_range, 0.9);
  }
}

TEST(DistributedAdapt, BadOptionsAreRefusedOnEveryRank) {
  DM dm = plex::test::distributed_from_root(comm_rank() == 0 ? generate_box(2) : Mesh{}), out = nullptr;
  DistributedAdaptReport r;
  MetricAdaptOptions o;  // no metric function
  PetscPushErrorHandler(PetscIgnoreErrorHandler, nullptr);
  EXPECT_NE(adapt_distributed(dm, o, 3, &out, &r), 0);
  o.metric_function = [](const Vec3&) { return isotropic_metric(0.3); };
  EXPECT_NE(adapt_distributed(dm, o, 1, &out, &r), 0);
  PetscPopErrorHandler();
  DMDestroy(&dm);
}

}  // namespace
}  // namespace lamina::coupling
