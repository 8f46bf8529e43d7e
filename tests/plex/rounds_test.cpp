// Local passes over a distributed DMPlex on 2 ranks: every vertex is free
// (in no frozen tet) in some round, the mesh comes back whole, and a pass
// that fails on one rank fails the rounds on every rank.
#include <gtest/gtest.h>

#include <vector>

#include "base/error.hpp"
#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

using test::comm_rank;

constexpr Index kMark = 1000;  // added to the "Vertex Sets" value of a visited vertex

// Marks the vertices of no frozen tet (the ones an operator may move);
// left: the unmarked vertices of frozen tets.
PassResult mark_free_vertices(PartitionInterior& part, int /*round*/) {
  Mesh& m = part.mesh;
  std::vector<char> in_frozen(m.num_verts(), 0);
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && part.tet2frozen[t])
      for (int k = 0; k < 4; ++k) in_frozen[m.tet(t)[k]] = 1;
  EXPECT_GT(m.num_live_tets(), 0) << "rank " << comm_rank() << " was emptied";
  PassResult result;
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (m.vert2ref[v] >= kMark) continue;
    if (in_frozen[v]) {
      ++result.left;
    } else {
      m.vert2ref[v] += kMark;
      ++result.changes;
    }
  }
  return result;
}

TEST(PartitionRounds, EveryVertexIsFreeInSomeRoundAndTheMeshComesBackWhole) {
  const Mesh box = test::decorated_box(10);
  DM dm = test::distributed_from_root(box);
  DM out = nullptr;
  PartitionRounds report;
  ASSERT_EQ(run_partition_rounds(dm, mark_free_vertices, 2, 6, &out, &report), 0);
  // Round 0 marks the interiors and leaves the interface zone; round 1 (the
  // interface moved) marks the rest and leaves nothing, which ends the rounds.
  ASSERT_EQ(report.changes.size(), 2u);
  EXPECT_GT(report.frozen[0], 0);
  EXPECT_GT(report.frozen[1], 0);
  EXPECT_GT(report.changes[0], 0);
  EXPECT_GT(report.left[0], 0);
  EXPECT_GT(report.changes[1], 0);
  EXPECT_EQ(report.left[1], 0);
  EXPECT_EQ(report.changes[0] + report.changes[1], box.num_verts());
  EXPECT_EQ(test::check_dm(out), 0);
  Mesh gathered;
  ASSERT_EQ(dmplex_to_mesh(out, &gathered), 0);
  if (comm_rank() == 0) {
    Index never_free = 0;  // no ASSERT on one rank: the other would wait in a collective call
    for (Index v = 0; v < gathered.num_verts(); ++v) {
      never_free += gathered.vert2ref[v] < kMark;
      gathered.vert2ref[v] -= gathered.vert2ref[v] < kMark ? 0 : kMark;
    }
    EXPECT_EQ(never_free, 0);
    EXPECT_EQ(test::canonical_difference(gathered, box), "");
  }
  DMDestroy(&out);
  DMDestroy(&dm);
}

// On a mesh a few cells across, moving the interface by three layers can
// take every cell of a rank; the rounds still end with the whole mesh.
TEST(PartitionRounds, ARankEmptiedByTheInterfaceMoveIsFine) {
  const Mesh box = test::decorated_box(2);
  DM dm = test::distributed_from_root(box);
  DM out = nullptr;
  PartitionRounds report;
  Index empty_rounds = 0;
  auto mark = [&](PartitionInterior& part, int round) {
    empty_rounds += part.mesh.num_live_tets() == 0;
    return PassResult{round == 0 ? 1 : 0, round == 0 ? 1 : 0};
  };
  ASSERT_EQ(run_partition_rounds(dm, mark, 1, 4, &out, &report), 0);
  EXPECT_EQ(report.changes.size(), 2u);
  EXPECT_EQ(test::check_dm(out), 0);
  Mesh gathered;
  ASSERT_EQ(dmplex_to_mesh(out, &gathered), 0);
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(gathered, box), "");
  }
  Index empty_anywhere = 0;
  MPI_Allreduce(&empty_rounds, &empty_anywhere, 1, MPI_INT32_T, MPI_SUM, PETSC_COMM_WORLD);
  EXPECT_GT(empty_anywhere, 0) << "no rank was emptied: the case does not test what it says";
  DMDestroy(&out);
  DMDestroy(&dm);
}

TEST(PartitionRounds, MinRoundsRunEvenWithNothingToDo) {
  const Mesh box = test::decorated_box(10);
  DM dm = test::distributed_from_root(box);
  DM out = nullptr;
  PartitionRounds report;
  auto idle = [](PartitionInterior&, int) { return PassResult(); };
  ASSERT_EQ(run_partition_rounds(dm, idle, 2, 6, &out, &report), 0);
  EXPECT_EQ(report.changes, (std::vector<std::int64_t>{0, 0}));
  Mesh gathered;
  ASSERT_EQ(dmplex_to_mesh(out, &gathered), 0);
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(gathered, box), "");
  }
  DMDestroy(&out);
  DMDestroy(&dm);
}

// A pass that always finds work it cannot do and does nothing stalls: two
// rounds without a change end the rounds before max_rounds.
TEST(PartitionRounds, TwoRoundsWithoutAChangeEndTheRounds) {
  const Mesh box = test::decorated_box(10);
  DM dm = test::distributed_from_root(box);
  DM out = nullptr;
  PartitionRounds report;
  auto stuck = [](PartitionInterior&, int round) { return PassResult{round == 0 ? 5 : 0, 1}; };
  ASSERT_EQ(run_partition_rounds(dm, stuck, 1, 6, &out, &report), 0);
  EXPECT_EQ(report.changes, (std::vector<std::int64_t>{10, 0, 0}));
  EXPECT_EQ(report.left, (std::vector<std::int64_t>{2, 2, 2}));
  DMDestroy(&out);
  DMDestroy(&dm);
}

TEST(PartitionRounds, AFailingPassFailsEveryRank) {
  const Mesh box = test::decorated_box(10);
  DM dm = test::distributed_from_root(box);
  DM out = nullptr;
  PartitionRounds report;
  auto fails_on_rank_1 = [](PartitionInterior&, int round) {
    if (round == 1 && comm_rank() == 1) throw Error("no projection for vertex 17");
    return PassResult{0, 1};
  };
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = run_partition_rounds(dm, fails_on_rank_1, 2, 6, &out, &report);
  PetscPopErrorHandler();
  EXPECT_NE(ierr, 0);
  EXPECT_EQ(out, nullptr);
  EXPECT_EQ(report.failure, comm_rank() == 1 ? "no projection for vertex 17" : "");
  DMDestroy(&dm);
}

TEST(PartitionRounds, RoundsOutOfRangeAreRefused) {
  const Mesh box = test::decorated_box(4);
  DM dm = test::distributed_from_root(box);
  DM out = nullptr;
  PartitionRounds report;
  auto idle = [](PartitionInterior&, int) { return PassResult(); };
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  EXPECT_NE(run_partition_rounds(dm, idle, 0, 4, &out, &report), 0);
  EXPECT_NE(run_partition_rounds(dm, idle, 3, 2, &out, &report), 0);
  PetscPopErrorHandler();
  EXPECT_EQ(out, nullptr);
  DMDestroy(&dm);
}

}  // namespace
}  // namespace lamina::plex
