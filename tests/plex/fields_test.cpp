// Vertex fields between a DMPlex's Vecs and Mesh-ordered arrays, on 2
// ranks: a field of the coordinates gathers onto rank 0 in dmplex_to_mesh's
// vertex order; fields laid on a serial DM come back, distributed, with
// each vertex's own values; bad layouts are refused on every rank.
#include <gtest/gtest.h>

#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

using test::comm_rank;
using test::vertex_field;

TEST(PlexFields, AGatheredFieldFollowsTheGatheredMesh) {
  DM dm = test::distributed_from_root(comm_rank() == 0 ? generate_box(3) : Mesh{});
  Vec f = vertex_field(dm, 4, [](const double* x, double* u) {
    for (int d = 0; d < 3; ++d) u[d] = x[d];
    u[3] = x[0] * x[1] - x[2];
  });
  Mesh m;
  ASSERT_EQ(dmplex_to_mesh(dm, &m, nullptr), 0);
  PetscInt components = 0;
  std::vector<double> values;
  ASSERT_EQ(gather_vertex_field(dm, f, &components, &values), 0);
  EXPECT_EQ(components, 4);
  if (comm_rank() == 0) {
    ASSERT_EQ(values.size(), 4 * static_cast<std::size_t>(m.num_verts()));
    for (Index v = 0; v < m.num_verts(); ++v) {
      const Vec3 p = m.point(v);
      for (int d = 0; d < 3; ++d) ASSERT_EQ(values[4 * v + d], p[d]) << "vertex " << v;
      ASSERT_EQ(values[4 * v + 3], p[0] * p[1] - p[2]);
    }
  } else {
    EXPECT_TRUE(values.empty());
  }
  VecDestroy(&f);
  DMDestroy(&dm);
}

TEST(PlexFields, FieldsGoWithTheDistributedMesh) {
  const Mesh box = comm_rank() == 0 ? generate_box(3) : Mesh{};
  std::vector<std::vector<double>> fields(2);
  if (comm_rank() == 0)
    for (Index v = 0; v < box.num_verts(); ++v) {
      const Vec3 p = box.point(v);
      fields[0].push_back(p[0] + 2 * p[1] + 3 * p[2]);
      fields[1].insert(fields[1].end(), {p[0], p[1], p[2]});
    }
  DM serial = nullptr, dist = nullptr;
  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_WORLD, box, &serial), 0);
  std::vector<Vec> out;
  ASSERT_EQ(distribute_with_fields(serial, fields, {1, 3}, &dist, &out), 0);
  ASSERT_EQ(out.size(), 2u);
  PetscInt cStart, cEnd;
  DMPlexGetHeightStratum(dist, 0, &cStart, &cEnd);
  EXPECT_GT(cEnd, cStart) << "rank " << comm_rank() << " got no cells";
  // Gathered again, each vertex has its own values.
  Mesh m;
  ASSERT_EQ(dmplex_to_mesh(dist, &m, nullptr), 0);
  std::vector<double> a, b;
  PetscInt ca = 0, cb = 0;
  ASSERT_EQ(gather_vertex_field(dist, out[0], &ca, &a), 0);
  ASSERT_EQ(gather_vertex_field(dist, out[1], &cb, &b), 0);
  EXPECT_EQ(ca, 1);
  EXPECT_EQ(cb, 3);
  if (comm_rank() == 0) {
    ASSERT_EQ(m.num_verts(), box.num_verts());
    for (Index v = 0; v < m.num_verts(); ++v) {
      const Vec3 p = m.point(v);
      ASSERT_EQ(a[v], p[0] + 2 * p[1] + 3 * p[2]) << "vertex " << v;
      for (int d = 0; d < 3; ++d) ASSERT_EQ(b[3 * v + d], p[d]);
    }
  }
  for (Vec& v : out) VecDestroy(&v);
  DMDestroy(&dist);
  DMDestroy(&serial);
}

TEST(PlexFields, BadLayoutsAreRefusedOnEveryRank) {
  DM dm = test::distributed_from_root(comm_rank() == 0 ? generate_box(2) : Mesh{});
  PetscPushErrorHandler(PetscIgnoreErrorHandler, nullptr);
  // A Vec without a DM.
  Vec bare;
  VecCreateMPI(PETSC_COMM_WORLD, 4, PETSC_DETERMINE, &bare);
  PetscInt components = 0;
  std::vector<double> values;
  EXPECT_NE(gather_vertex_field(dm, bare, &components, &values), 0);
  // Dofs on the cells too.
  DM cdm;
  DMClone(dm, &cdm);
  PetscSection section;
  PetscInt pStart, pEnd, vStart, vEnd;
  DMPlexGetChart(dm, &pStart, &pEnd);
  DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd);
  PetscSectionCreate(PETSC_COMM_WORLD, &section);
  PetscSectionSetChart(section, pStart, pEnd);
  for (PetscInt p = pStart; p < pEnd; ++p) PetscSectionSetDof(section, p, p >= vStart && p < vEnd ? 1 : 2);
  PetscSectionSetUp(section);
  DMSetLocalSection(cdm, section);
  PetscSectionDestroy(&section);
  Vec mixed;
  DMCreateGlobalVector(cdm, &mixed);
  EXPECT_NE(gather_vertex_field(dm, mixed, &components, &values), 0);
  Vec none = nullptr;
  EXPECT_NE(create_vertex_field(dm, 0, [](const PetscReal*, PetscScalar*) {}, &none), 0);
  EXPECT_EQ(none, nullptr);
  PetscPopErrorHandler();
  VecDestroy(&mixed);
  VecDestroy(&bare);
  DMDestroy(&cdm);
  DMDestroy(&dm);
}

}  // namespace
}  // namespace lamina::plex
