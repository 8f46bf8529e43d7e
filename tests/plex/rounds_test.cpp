// Local passes over a distributed DMPlex on 2 ranks: every vertex is free
// (in no frozen tet) in some round, the mesh comes back whole, and a pass
// that fails on one rank fails the rounds on every rank.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "base/error.hpp"
#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

using test::comm_rank;

constexpr Index kMark = 1000;  // added to the "Vertex Sets" value of a visited vertex

// 1 for each vertex of a frozen tet (the vertices no operator may move).
std::vector<char> vertices_of_frozen_tets(const PartitionInterior& part) {
  const Mesh& m = part.mesh;
  std::vector<char> in_frozen(m.num_verts(), 0);
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && part.tet2frozen[t])
      for (int k = 0; k < 4; ++k) in_frozen[m.tet(t)[k]] = 1;
  return in_frozen;
}

// Marks the vertices of no frozen tet (the ones an operator may move);
// left: the unmarked vertices of frozen tets.
PassResult mark_free_vertices(PartitionInterior& part, int /*round*/) {
  Mesh& m = part.mesh;
  const std::vector<char> in_frozen = vertices_of_frozen_tets(part);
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

// decorated_box(n) distributed, the rounds run on it, the result gathered
// on rank 0.
struct Rounds {
  PetscErrorCode ierr = 0;
  PartitionRounds report;
  Mesh box, gathered;  // gathered: rank 0, when the rounds ran
  double max_x = 0;    // the largest x in the result's global coordinate vector
};
Rounds run_on_box(int n, const LocalPass& pass, int min_rounds, int max_rounds) {
  Rounds r;
  r.box = test::decorated_box(n);
  DM dm = test::distributed_from_root(r.box), out = nullptr;
  r.ierr = run_partition_rounds(dm, pass, min_rounds, max_rounds, &out, &r.report);
  if (!r.ierr) {
    EXPECT_EQ(test::check_dm(out), 0);
    EXPECT_EQ(dmplex_to_mesh(out, &r.gathered), 0);
    Vec coords = nullptr;
    EXPECT_EQ(DMGetCoordinates(out, &coords), 0);
    EXPECT_EQ(VecStrideMax(coords, 0, nullptr, &r.max_x), 0);
  } else {
    EXPECT_EQ(out, nullptr);
  }
  Mesh input;  // the rounds leave their input DM as it was
  EXPECT_EQ(dmplex_to_mesh(dm, &input), 0);
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(input, r.box), "");
  }
  DMDestroy(&out);
  DMDestroy(&dm);
  return r;
}

// The same as run_on_box with PETSc's errors returned, not printed.
Rounds run_on_box_quietly(int n, const LocalPass& pass, int min_rounds, int max_rounds) {
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  Rounds r = run_on_box(n, pass, min_rounds, max_rounds);
  PetscPopErrorHandler();
  return r;
}

void expect_whole_on_root(const Rounds& r) {
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(r.gathered, r.box), "");
  }
}

TEST(PartitionRounds, EveryVertexIsFreeInSomeRoundAndTheMeshComesBackWhole) {
  Rounds r = run_on_box(10, mark_free_vertices, 2, 6);
  ASSERT_EQ(r.ierr, 0);
  // Round 0 marks the interiors and leaves the interface zone; round 1 (the
  // interface moved) marks the rest and leaves nothing, which ends the rounds.
  const PartitionRounds& report = r.report;
  ASSERT_EQ(report.changes.size(), 2u);
  EXPECT_GT(report.frozen[0], 0);
  EXPECT_GT(report.frozen[1], 0);
  EXPECT_GT(report.changes[0], 0);
  EXPECT_GT(report.left[0], 0);
  EXPECT_GT(report.changes[1], 0);
  EXPECT_EQ(report.left[1], 0);
  EXPECT_EQ(report.changes[0] + report.changes[1], r.box.num_verts());
  if (comm_rank() == 0) {
    Index never_free = 0;  // no ASSERT on one rank: the other would wait in a collective call
    for (Index v = 0; v < r.gathered.num_verts(); ++v) {
      never_free += r.gathered.vert2ref[v] < kMark;
      r.gathered.vert2ref[v] -= r.gathered.vert2ref[v] < kMark ? 0 : kMark;
    }
    EXPECT_EQ(never_free, 0);
  }
  expect_whole_on_root(r);
}

// A pass that only moves vertices: every free vertex moves once by the same
// small vector, so after the rounds the mesh is the box translated.
constexpr double kShift = 1e-3;
PassResult translate_free_vertices(PartitionInterior& part, int /*round*/) {
  Mesh& m = part.mesh;
  const std::vector<char> in_frozen = vertices_of_frozen_tets(part);
  PassResult result;
  for (Index v = 0; v < m.num_verts(); ++v) {
    // Moved ones are off the lattice of spacing 0.1 in x.
    const double x = m.vert2coords[3 * v];
    if (std::abs(x * 10 - std::round(x * 10)) > 1e-9) continue;
    if (in_frozen[v]) {
      ++result.left;
    } else {
      m.vert2coords[3 * v] += kShift;
      ++result.changes;
    }
  }
  return result;
}

TEST(PartitionRounds, RoundsThatOnlyMoveVerticesKeepTheTopologyAndAreNotRebuilt) {
  Mesh translated = test::decorated_box(10);
  for (Index v = 0; v < translated.num_verts(); ++v) translated.vert2coords[3 * v] += kShift;
  Rounds r = run_on_box(10, translate_free_vertices, 1, 6);
  ASSERT_EQ(r.ierr, 0);
  ASSERT_EQ(r.report.changes.size(), 2u);
  EXPECT_EQ(r.report.rebuilt, (std::vector<char>{0, 0}));
  EXPECT_EQ(r.report.left[1], 0);
  EXPECT_EQ(r.report.changes[0] + r.report.changes[1], r.box.num_verts());
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(r.gathered, translated), "");
  }
  EXPECT_EQ(r.max_x, 1 + kShift);  // the global coordinates moved too
}

// The mark pass changes vertex references: a topology change, so rebuilt.
TEST(PartitionRounds, ARoundThatChangesALabelIsRebuilt) {
  const Rounds r = run_on_box(10, mark_free_vertices, 1, 6);
  ASSERT_EQ(r.ierr, 0);
  EXPECT_EQ(r.report.rebuilt, (std::vector<char>{1, 1}));
}

// On a mesh a few cells across, moving the interface by three layers can
// take every cell of a rank; the rounds still end with the whole mesh.
TEST(PartitionRounds, ARankEmptiedByTheInterfaceMoveIsFine) {
  Index empty_rounds = 0;
  auto mark = [&](PartitionInterior& part, int round) {
    empty_rounds += part.mesh.num_live_tets() == 0;
    return PassResult{round == 0 ? 1 : 0, round == 0 ? 1 : 0};
  };
  const Rounds r = run_on_box(2, mark, 1, 4);
  ASSERT_EQ(r.ierr, 0);
  EXPECT_EQ(r.report.changes.size(), 2u);
  expect_whole_on_root(r);
  Index empty_anywhere = 0;
  MPI_Allreduce(&empty_rounds, &empty_anywhere, 1, MPI_INT32_T, MPI_SUM, PETSC_COMM_WORLD);
  EXPECT_GT(empty_anywhere, 0) << "no rank was emptied: the case does not test what it says";
}

TEST(PartitionRounds, MinRoundsRunEvenWithNothingToDo) {
  const Rounds r = run_on_box(10, [](PartitionInterior&, int) { return PassResult(); }, 2, 6);
  ASSERT_EQ(r.ierr, 0);
  EXPECT_EQ(r.report.changes, (std::vector<std::int64_t>{0, 0}));
  expect_whole_on_root(r);
}

// A pass that always finds work it cannot do and does nothing stalls: two
// rounds without a change end the rounds before max_rounds.
TEST(PartitionRounds, TwoRoundsWithoutAChangeEndTheRounds) {
  auto stuck = [](PartitionInterior&, int round) { return PassResult{round == 0 ? 5 : 0, 1}; };
  const Rounds r = run_on_box(10, stuck, 1, 6);
  ASSERT_EQ(r.ierr, 0);
  EXPECT_EQ(r.report.changes, (std::vector<std::int64_t>{10, 0, 0}));
  EXPECT_EQ(r.report.left, (std::vector<std::int64_t>{2, 2, 2}));
}

TEST(PartitionRounds, AFailingPassFailsEveryRank) {
  auto fails_on_rank_1 = [](PartitionInterior&, int round) {
    if (round == 1 && comm_rank() == 1) throw Error("no projection for vertex 17");
    return PassResult{0, 1};
  };
  const Rounds r = run_on_box_quietly(10, fails_on_rank_1, 2, 6);
  EXPECT_NE(r.ierr, 0);
  EXPECT_EQ(r.report.failure, comm_rank() == 1 ? "no projection for vertex 17" : "");
}

TEST(PartitionRounds, RoundsOutOfRangeAreRefused) {
  auto idle = [](PartitionInterior&, int) { return PassResult(); };
  EXPECT_NE(run_on_box_quietly(4, idle, 0, 4).ierr, 0);
  EXPECT_NE(run_on_box_quietly(4, idle, 3, 2).ierr, 0);
}

}  // namespace
}  // namespace lamina::plex
