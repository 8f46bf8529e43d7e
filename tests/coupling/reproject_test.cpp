// CAD reprojection of a distributed mesh on 2 ranks: the refined sphere goes
// back onto the sphere, with and without a thin layer of cells on the wall,
// the vertices near the partition interface in a later round.
#include "coupling/reproject.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "../adapt/adapt_test_util.hpp"
#include "../plex/plex_test_util.hpp"
#include "mesh/check.hpp"
#include "mesh/classify.hpp"

namespace lamina::coupling {
namespace {

using plex::test::comm_rank;

// Largest |r - R| / R over the sphere's vertices.
double sphere_error(const Mesh& m) {
  double worst = 0;
  for (Index v : surface_vertices(m, test::kSphereTag))
    worst = std::max(worst, std::abs(test::radius(m.point(v)) - test::kSphereRadius) / test::kSphereRadius);
  return worst;
}

// Projects `whole` (read on rank 0, with its layer index when given) on 2
// ranks; rank 0 gets the result back.
struct Projected {
  PetscErrorCode ierr = 0;
  DistributedReprojectReport report;
  Mesh gathered;                // rank 0
  std::vector<int> tet2layer;   // rank 0, per tet of gathered (empty without a layer index)
};
Projected project_on_two_ranks(const Mesh& whole, const std::vector<int>* tet2layer = nullptr) {
  Projected p;
  DM serial = nullptr, dm = nullptr, out = nullptr;
  EXPECT_EQ(plex::mesh_to_dmplex(PETSC_COMM_WORLD, whole, &serial, tet2layer), 0);
  EXPECT_EQ(DMPlexDistribute(serial, 0, nullptr, &dm), 0);
  DMDestroy(&serial);
  ReprojectOptions o;
  const geom::AnalyticGeometry g = test::sphere_box_model(&o.ridge_curves);
  p.ierr = reproject_distributed(dm, g, o, &out, &p.report);
  if (!p.ierr) {
    EXPECT_EQ(plex::test::check_dm(out), 0);
    EXPECT_EQ(plex::dmplex_to_mesh(out, &p.gathered, &p.tet2layer), 0);
  }
  if (comm_rank() == 0) std::cout << p.report.summary();
  DMDestroy(&out);
  DMDestroy(&dm);
  return p;
}

void expect_valid_on_root(const Mesh& m) {
  if (comm_rank() != 0) return;
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
}

TEST(DistributedReproject, RefinedSphereGoesBackOntoTheSphere) {
  Mesh whole;
  if (comm_rank() == 0) {
    whole = io::read_mesh(test::sphere_case(0.25, "coupling_refined").fine);
    EXPECT_GT(sphere_error(whole), 1e-3);
  }
  const Projected p = project_on_two_ranks(whole);
  ASSERT_EQ(p.ierr, 0);
  EXPECT_GT(p.report.before_max, 1e-3);
  EXPECT_LT(p.report.after_max, 1e-12);
  // Round 0 moves the partition interiors; the vertices at the interface
  // wait (frozen, off the model) and move in round 1, which leaves nothing.
  ASSERT_EQ(p.report.rounds.changes.size(), 2u);
  EXPECT_GT(p.report.rounds.changes[0], 0);
  EXPECT_GT(p.report.rounds.left[0], 0);
  EXPECT_GT(p.report.rounds.changes[1], 0);
  EXPECT_EQ(p.report.rounds.left[1], 0);
  // Every move kept its ball's connectivity: the DM only got new coordinates.
  EXPECT_EQ(p.report.rounds.rebuilt, (std::vector<char>{0, 0}));
  EXPECT_EQ(p.report.totals.final_status.declined(), 0);
  EXPECT_EQ(p.report.totals.ridges_left, 0);
  if (comm_rank() == 0) {
    EXPECT_LE(sphere_error(p.gathered), 1e-12);
    EXPECT_EQ(surface_vertices(p.gathered, test::kSphereTag).size(), surface_vertices(whole, test::kSphereTag).size());
  }
  expect_valid_on_root(p.gathered);
}

TEST(DistributedReproject, ThroughAThinLayerOfAspectRatio1e4) {
  Mesh whole;
  double h = 0;
  if (comm_rank() == 0) {
    whole = io::read_mesh(test::sphere_case(0.25, "coupling_layer").fine);
    h = 1e-5;  // the wall edges are about 0.1 long: aspect ratio about 1e4
    StatusCounts inserted;
    const Index wall = static_cast<Index>(surface_vertices(whole, test::kSphereTag).size());
    EXPECT_GE(test::add_wall_layer(whole, h, inserted), wall * 9 / 10) << inserted.summary();
    EXPECT_TRUE(check_mesh(whole).ok());
  }
  const Projected p = project_on_two_ranks(whole);
  ASSERT_EQ(p.ierr, 0);
  MPI_Bcast(&h, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  EXPECT_GT(p.report.before_max, 100 * h);  // the moves are much larger than the layer
  EXPECT_LT(p.report.after_max, 1e-12);
  EXPECT_GT(p.report.totals.removed_vertices, 0);  // layer points in the way were swallowed
  EXPECT_GT(p.report.rounds.changes[1], 0);
  EXPECT_EQ(p.report.rounds.rebuilt[0], 1);  // so the DM was rebuilt
  EXPECT_EQ(p.report.totals.final_status.declined(), 0);
  if (comm_rank() == 0) {
    EXPECT_LE(sphere_error(p.gathered), 1e-12);
  }
  expect_valid_on_root(p.gathered);
}

// A made-up layer index from the tet's centroid (every tet has one).
int layer_at(const Mesh& m, Index t) {
  double x = 0;
  for (int k = 0; k < 4; ++k) x += m.point(m.tet(t)[k])[0] / 4;
  return static_cast<int>(std::floor(4 * (x + 1))) % 3;
}

// Tets with every vertex this far from the centre are out of the moves' way.
bool far_from_the_sphere(const Mesh& m, Index t) {
  for (int k = 0; k < 4; ++k)
    if (test::radius(m.point(m.tet(t)[k])) < 0.75) return false;
  return true;
}

TEST(DistributedReproject, KeptTetsKeepTheirLayerIndexAndRemeshedOnesLoseIt) {
  Mesh whole;
  std::vector<int> layers;
  Index far_before = 0;
  if (comm_rank() == 0) {
    // With a thin layer on the wall, so the moves swallow its points and
    // re-mesh their cavities.
    whole = io::read_mesh(test::sphere_case(0.25, "coupling_labels").fine);
    StatusCounts inserted;
    EXPECT_GT(test::add_wall_layer(whole, 1e-5, inserted), 0);
    for (Index t = 0; t < whole.num_tet_slots(); ++t) {
      layers.push_back(layer_at(whole, t));
      far_before += far_from_the_sphere(whole, t);
    }
  }
  const Projected p = project_on_two_ranks(whole, comm_rank() == 0 ? &layers : nullptr);
  ASSERT_EQ(p.ierr, 0);
  if (comm_rank() == 0) {
    ASSERT_EQ(p.tet2layer.size(), static_cast<std::size_t>(p.gathered.num_tet_slots()));
    Index far_after = 0, far_wrong = 0, lost = 0;
    for (Index t = 0; t < p.gathered.num_tet_slots(); ++t) {
      if (far_from_the_sphere(p.gathered, t)) {
        ++far_after;
        far_wrong += p.tet2layer[t] != layer_at(p.gathered, t);
      }
      lost += p.tet2layer[t] < 0;
    }
    EXPECT_GT(far_before, 100);
    EXPECT_EQ(far_after, far_before);
    EXPECT_EQ(far_wrong, 0);
    EXPECT_GT(lost, 0);  // the cavities' new tets have none
    EXPECT_LT(lost, p.gathered.num_live_tets() / 4);
  }
  expect_valid_on_root(p.gathered);
}

TEST(DistributedReproject, AFrozenSetOfTheCallerIsRefused) {
  DM dm = plex::test::distributed_from_root(comm_rank() == 0 ? generate_box(4) : Mesh()), out = nullptr;
  const FrozenSet frozen;
  ReprojectOptions o;
  o.frozen = &frozen;
  const geom::AnalyticGeometry g = test::sphere_box_model();
  DistributedReprojectReport report;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  EXPECT_NE(reproject_distributed(dm, g, o, &out, &report), 0);
  PetscPopErrorHandler();
  EXPECT_EQ(out, nullptr);
  DMDestroy(&dm);
}

}  // namespace
}  // namespace lamina::coupling
