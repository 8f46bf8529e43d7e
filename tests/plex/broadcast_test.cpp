// Rank 0's mesh and field on every rank (plex/broadcast.cpp), on 2 ranks.
#include <gtest/gtest.h>

#include <vector>

#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

using test::comm_rank;

TEST(Broadcast, EveryRankGetsRankZerosMeshAndField) {
  const Mesh box = test::decorated_box(3);
  Mesh m = comm_rank() == 0 ? box : Mesh();
  std::vector<double> field;
  if (comm_rank() == 0)
    for (Index v = 0; v < box.num_verts(); ++v) field.push_back(box.point(v)[0] + 10 * v);
  ASSERT_EQ(broadcast_mesh(PETSC_COMM_WORLD, &m), 0);
  ASSERT_EQ(broadcast_field(PETSC_COMM_WORLD, &field), 0);
  EXPECT_EQ(test::canonical_difference(m, box), "");
  EXPECT_EQ(m.num_verts(), box.num_verts());
  ASSERT_EQ(field.size(), static_cast<std::size_t>(box.num_verts()));
  // Vertex slots keep their numbers: the field still belongs to them.
  for (Index v = 0; v < m.num_verts(); ++v) EXPECT_EQ(field[v], m.point(v)[0] + 10 * v);
  // Adjacency is built: every boundary triangle lies on a tet face.
  for (Index k = 0; k < m.num_tris(); ++k) EXPECT_TRUE(link_is_tet(m.tri2face[k]));
}

TEST(Broadcast, DeadTetSlotsAreNotSent) {
  Mesh box = test::decorated_box(2);
  const Index live = box.num_live_tets();
  Mesh m = comm_rank() == 0 ? box : Mesh();
  if (comm_rank() == 0) m.remove_tet(0);  // a hole: tets only, no triangles on it
  ASSERT_EQ(broadcast_mesh(PETSC_COMM_WORLD, &m), 0);
  EXPECT_EQ(m.num_live_tets(), live - 1);
}

TEST(Broadcast, AnEmptyMeshIsEmptyEverywhere) {
  Mesh m;
  std::vector<double> field;
  ASSERT_EQ(broadcast_mesh(PETSC_COMM_WORLD, &m), 0);
  ASSERT_EQ(broadcast_field(PETSC_COMM_WORLD, &field), 0);
  EXPECT_EQ(m.num_verts(), 0);
  EXPECT_EQ(m.num_live_tets(), 0);
  EXPECT_TRUE(field.empty());
}

}  // namespace
}  // namespace lamina::plex
