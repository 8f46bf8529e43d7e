// The cycle on a solver's distributed DMPlex and Vecs, on 2 ranks: the mesh
// and two vertex fields (a solution, the position) go in, a valid
// distributed DM with the layers' label and the fields on it come out, the
// position exactly where it was; twice round, so the second cycle finds the
// first one's layers in the label; the result does not depend on the
// partition. Bad indices and a failing cycle are errors on every rank (bad
// field layouts: tests/plex/fields_test.cpp).
#include "coupling/plex_cycle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>

#include "../plex/plex_test_util.hpp"
#include "geometry/analytic.hpp"
#include "layers/run.hpp"
#include "mesh/canonical.hpp"
#include "mesh/generate.hpp"

namespace lamina::coupling {
namespace {

using plex::test::comm_rank;
using plex::test::vertex_field;

constexpr Index kWall = 7;

double solution(const double* p) {
  return std::tanh((std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 0.8) / 0.15) + 0.1 * p[0];
}

// Over the owned vertices of the field's DM: the largest |value - position|.
double position_error(DM dm, Vec field) {
  DM fdm;
  VecGetDM(field, &fdm);
  Vec local, coords;
  PetscSection lsec, csec;
  PetscInt vStart, vEnd;
  DMGetLocalVector(fdm, &local);
  DMGlobalToLocal(fdm, field, INSERT_VALUES, local);
  DMGetLocalSection(fdm, &lsec);
  DMGetCoordinatesLocal(dm, &coords);
  DMGetCoordinateSection(dm, &csec);
  DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd);
  const PetscScalar *u, *x;
  VecGetArrayRead(local, &u);
  VecGetArrayRead(coords, &x);
  double err = 0;
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt cu, cx, dof;
    PetscSectionGetDof(lsec, v, &dof);
    EXPECT_EQ(dof, 3);
    PetscSectionGetOffset(lsec, v, &cu);
    PetscSectionGetOffset(csec, v, &cx);
    for (int d = 0; d < 3; ++d) err = std::max(err, std::abs(PetscRealPart(u[cu + d]) - PetscRealPart(x[cx + d])));
  }
  VecRestoreArrayRead(coords, &x);
  VecRestoreArrayRead(local, &u);
  DMRestoreLocalVector(fdm, &local);
  MPI_Allreduce(MPI_IN_PLACE, &err, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  return err;
}

PetscInt global_sum(PetscInt n) {
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  return n;
}

CycleOptions options(const geom::Geometry& g) {
  CycleOptions o;
  o.geometry = &g;
  o.metric.complexity = 500;
  o.metric.h_min = 0.03;
  o.layers.layers = 3;
  o.layers.first_height = 0.01;
  o.layers.wall_tags = {kWall};
  return o;
}

// The sphere case with layers, distributed with its layer label.
DM sphere_case_with_layers(const CycleOptions& o) {
  Mesh m;
  std::vector<int> tet2layer;
  if (comm_rank() == 0) {
    m = generate_sphere_in_box({0.5, 2.0, 6});
    tet2layer = build_layers(m, o.layers, false).tet2layer;
  }
  DM serial = nullptr, dist = nullptr;
  EXPECT_EQ(plex::mesh_to_dmplex(PETSC_COMM_WORLD, m, &serial, &tet2layer), 0);
  EXPECT_EQ(DMPlexDistribute(serial, 0, nullptr, &dist), 0);
  DMDestroy(&serial);
  return dist;
}

TEST(PlexCycle, TwiceRoundOnADistributedDMWithItsFields) {
  const geom::AnalyticGeometry g = geom::sphere_in_box_model({0.5, 2.0, 6});
  const CycleOptions o = options(g);
  DM dm = sphere_case_with_layers(o);
  ASSERT_NE(dm, nullptr);
  std::vector<Vec> fields = {vertex_field(dm, 1, [](const double* x, double* u) { u[0] = solution(x); }),
                             vertex_field(dm, 3, [](const double* x, double* u) { std::copy(x, x + 3, u); })};
  for (int cycle = 0; cycle < 2; ++cycle) {
    DM next = nullptr;
    std::vector<Vec> next_fields;
    CycleReport r;
    ASSERT_EQ(run_cycle_plex(dm, fields, 0, 0, o, &next, &next_fields, &r), 0);
    if (comm_rank() == 0) std::cout << "cycle " << cycle + 1 << ":\n" << r.summary();
    ASSERT_NE(next, nullptr);
    ASSERT_EQ(next_fields.size(), 2u);
    EXPECT_EQ(plex::test::check_dm(next), 0);
    // Distributed again: cells on both ranks.
    PetscInt cStart, cEnd;
    DMPlexGetHeightStratum(next, 0, &cStart, &cEnd);
    PetscInt with_cells = cEnd > cStart ? 1 : 0;
    EXPECT_EQ(global_sum(with_cells), 2);
    // The fields: the layout, and the position exactly (every new vertex is
    // inside the old mesh or on its boundary).
    PetscInt vStart, vEnd, n0, n1;
    DMPlexGetDepthStratum(next, 0, &vStart, &vEnd);
    PetscInt owned = 0;
    IS numbering;
    const PetscInt* gnum;
    DMPlexGetVertexNumbering(next, &numbering);
    ISGetIndices(numbering, &gnum);
    for (PetscInt v = 0; v < vEnd - vStart; ++v) owned += gnum[v] >= 0;
    ISRestoreIndices(numbering, &gnum);
    VecGetSize(next_fields[0], &n0);
    VecGetSize(next_fields[1], &n1);
    EXPECT_EQ(n0, global_sum(owned));
    EXPECT_EQ(n1, 3 * global_sum(owned));
    EXPECT_LT(position_error(next, next_fields[1]), 1e-9);
    // The layers are in the label, and the cycle took the old ones off.
    const auto layer_cells = plex::test::global_stratum_sizes(next, "lamina_layer");
    EXPECT_EQ(layer_cells.size(), 3u);
    if (comm_rank() == 0) {
      EXPECT_GT(r.removal.removed, 0);
      EXPECT_TRUE(r.layers.valid);
      EXPECT_GT(r.layers.coverage.at(kWall).full_fraction, 0.9);
    }
    for (Vec& f : fields) VecDestroy(&f);
    DMDestroy(&dm);
    dm = next;
    fields = next_fields;
  }
  for (Vec& f : fields) VecDestroy(&f);
  DMDestroy(&dm);
}

// The result does not depend on how the solver's DM was partitioned: the
// same mesh distributed two ways gives the same new mesh and fields.
TEST(PlexCycle, TheResultDoesNotDependOnThePartition) {
  const geom::AnalyticGeometry g = geom::sphere_in_box_model({0.5, 2.0, 6});
  const CycleOptions o = options(g);
  DM dm = sphere_case_with_layers(o), shifted = nullptr;
  ASSERT_EQ(plex::repartition_shift(dm, PETSC_TRUE, &shifted, 2), 0);
  PetscInt cStart, cEnd, sStart, sEnd;
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  DMPlexGetHeightStratum(shifted, 0, &sStart, &sEnd);
  PetscInt differs = (cEnd - cStart) != (sEnd - sStart) ? 1 : 0;
  ASSERT_GT(global_sum(differs), 0) << "the shift did not change the partition";
  Mesh result[2];
  std::vector<double> field[2];
  DM inputs[2] = {dm, shifted};
  for (int k = 0; k < 2; ++k) {
    std::vector<Vec> fields = {vertex_field(inputs[k], 1, [](const double* x, double* u) { u[0] = solution(x); })};
    DM next = nullptr;
    std::vector<Vec> next_fields;
    CycleReport r;
    ASSERT_EQ(run_cycle_plex(inputs[k], fields, 0, 0, o, &next, &next_fields, &r), 0);
    ASSERT_EQ(plex::dmplex_to_mesh(next, &result[k], nullptr), 0);
    PetscInt components = 0;
    ASSERT_EQ(plex::gather_vertex_field(next, next_fields[0], &components, &field[k]), 0);
    EXPECT_EQ(components, 1);
    // In the output's own order (its partition is PT-Scotch's): canonical here.
    if (comm_rank() == 0) {
      const CanonicalOrder c = canonical_order(result[k]);
      std::vector<double> f(field[k].size());
      for (std::size_t v = 0; v < c.old2new_verts.size(); ++v) f[c.old2new_verts[v]] = field[k][v];
      result[k] = c.mesh;
      field[k] = f;
    }
    for (Vec& f : fields) VecDestroy(&f);
    for (Vec& f : next_fields) VecDestroy(&f);
    DMDestroy(&next);
  }
  if (comm_rank() == 0) {
    std::string why;
    EXPECT_TRUE(result[0].same_content(result[1], &why)) << why;
    EXPECT_EQ(field[0], field[1]);
    EXPECT_GT(result[0].num_verts(), 500);
  }
  DMDestroy(&shifted);
  DMDestroy(&dm);
}

TEST(PlexCycle, BadIndicesAndAFailingCycleAreErrorsOnEveryRank) {
  const geom::AnalyticGeometry g = geom::sphere_in_box_model({0.5, 2.0, 6});
  CycleOptions o = options(g);
  o.layers.layers = 0;
  Mesh m = comm_rank() == 0 ? generate_sphere_in_box({0.5, 2.0, 6}) : Mesh{};
  DM dm = plex::test::distributed_from_root(m);
  Vec good = vertex_field(dm, 1, [](const double* x, double* u) { u[0] = solution(x); });
  DM next = nullptr;
  std::vector<Vec> next_fields;
  CycleReport r;
  PetscPushErrorHandler(PetscIgnoreErrorHandler, nullptr);
  EXPECT_NE(run_cycle_plex(dm, {good}, 1, 0, o, &next, &next_fields, &r), 0);  // no field 1
  EXPECT_NE(run_cycle_plex(dm, {good}, 0, 1, o, &next, &next_fields, &r), 0);  // no component 1
  // A linear sensor has no Hessian: the cycle's Error, on rank 0, fails every rank.
  Vec linear = vertex_field(dm, 1, [](const double* x, double* u) { u[0] = x[0]; });
  EXPECT_NE(run_cycle_plex(dm, {linear}, 0, 0, o, &next, &next_fields, &r), 0);
  PetscPopErrorHandler();
  EXPECT_EQ(next, nullptr);
  EXPECT_TRUE(next_fields.empty());
  VecDestroy(&linear);
  VecDestroy(&good);
  DMDestroy(&dm);
}

}  // namespace
}  // namespace lamina::coupling
