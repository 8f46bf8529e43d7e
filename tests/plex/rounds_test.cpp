// Local passes over a distributed DMPlex on 2 ranks: every vertex is free
// (in no frozen tet) in some round, the mesh comes back whole, and a pass
// that fails on one rank fails the rounds on every rank.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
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
// left: the unmarked vertices of frozen tets. A rank may have no cells.
PassResult mark_free_vertices_anywhere(PartitionInterior& part) {
  Mesh& m = part.mesh;
  const std::vector<char> in_frozen = vertices_of_frozen_tets(part);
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

// The same where every rank should have cells.
PassResult mark_free_vertices(PartitionInterior& part, int /*round*/) {
  EXPECT_GT(part.mesh.num_live_tets(), 0) << "rank " << comm_rank() << " was emptied";
  return mark_free_vertices_anywhere(part);
}

// decorated_box(n) distributed, the rounds run on it, the result gathered
// on rank 0.
struct Rounds {
  PetscErrorCode ierr = 0;
  PartitionRounds report;
  Mesh box, gathered;  // gathered: rank 0, when the rounds ran
  double max_x = 0;    // the largest x in the result's global coordinate vector
};
Rounds run_on_box(int n, const LocalPass& pass, int min_rounds, int max_rounds, const CellWork& work = CellWork()) {
  Rounds r;
  r.box = test::decorated_box(n);
  DM dm = test::distributed_from_root(r.box), out = nullptr;
  r.ierr = run_partition_rounds(dm, pass, min_rounds, max_rounds, &out, &r.report, work);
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

// After the marking pass: every vertex was free (marked) in some round,
// and with the marks taken off the mesh is the box.
void expect_every_vertex_marked_and_whole(Rounds& r) {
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

TEST(PartitionRounds, EveryVertexIsFreeInSomeRoundAndTheMeshComesBackWhole) {
  Rounds r = run_on_box(10, mark_free_vertices, 2, 6);
  ASSERT_EQ(r.ierr, 0);
  // Round 0 marks the interiors and leaves the interface zone; round 1 (the
  // interface moved) marks the rest and leaves nothing, which ends the rounds.
  const PartitionRounds& report = r.report;
  ASSERT_EQ(report.changes.size(), 2u);
  EXPECT_EQ(report.end, RoundsEnd::NothingLeft);
  EXPECT_GT(report.frozen[0], 0);
  EXPECT_GT(report.frozen[1], 0);
  EXPECT_GT(report.changes[0], 0);
  EXPECT_GT(report.left[0], 0);
  EXPECT_GT(report.changes[1], 0);
  EXPECT_EQ(report.left[1], 0);
  EXPECT_EQ(report.changes[0] + report.changes[1], r.box.num_verts());
  expect_every_vertex_marked_and_whole(r);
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
  EXPECT_EQ(r.report.end, RoundsEnd::NoChange);
}

// A pass that keeps changing things but leaves as much as it did two
// rounds before, when the interface was on the same side (work it declines
// whenever that work is free), ends the rounds too.
TEST(PartitionRounds, LeftNoLowerThanTwoRoundsBeforeEndsTheRounds) {
  auto declines = [](PartitionInterior&, int round) { return PassResult{1, round % 2 == 0 ? 1 : 4}; };
  const Rounds r = run_on_box(10, declines, 1, 8);
  ASSERT_EQ(r.ierr, 0);
  EXPECT_EQ(r.report.left, (std::vector<std::int64_t>{2, 8, 2}));
  EXPECT_EQ(r.report.end, RoundsEnd::NoProgress);
  // Going down, it goes on.
  auto shrinking = [](PartitionInterior&, int round) { return PassResult{1, round < 4 ? 4 - round : 0}; };
  const Rounds s = run_on_box(10, shrinking, 1, 8);
  ASSERT_EQ(s.ierr, 0);
  EXPECT_EQ(s.report.left, (std::vector<std::int64_t>{8, 6, 4, 2, 0}));
  EXPECT_EQ(s.report.end, RoundsEnd::NothingLeft);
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

// Heavy cells in one corner: a partition by cell count is far from even.
double cornered(const std::array<Vec3, 4>& p) {
  const double x = (p[0][0] + p[1][0] + p[2][0] + p[3][0]) / 4, y = (p[0][1] + p[1][1] + p[2][1] + p[3][1]) / 4;
  return x < 0.3 && y < 0.5 ? 40.0 : 1.0;
}

// The marking pass, recording per round this rank's work (`cornered` over
// its live tets), whether it ran gathered, and its frozen tets.
struct Recorder {
  std::vector<double> work;
  std::vector<int> gathered, frozen, tets;
  PassResult operator()(PartitionInterior& part, int round) {
    double w = 0;
    int f = 0;
    for (Index t = 0; t < part.mesh.num_tet_slots(); ++t) {
      if (!part.mesh.tet_alive(t)) continue;
      const Index* v = part.mesh.tet(t);
      w += cornered({part.mesh.point(v[0]), part.mesh.point(v[1]), part.mesh.point(v[2]), part.mesh.point(v[3])});
      f += part.tet2frozen[t];
    }
    work.resize(round + 1);
    gathered.resize(round + 1);
    frozen.resize(round + 1);
    tets.resize(round + 1);
    work[round] = w;
    gathered[round] = part.gathered;
    frozen[round] = f;
    tets[round] = part.mesh.num_live_tets();
    return mark_free_vertices_anywhere(part);
  }
};

// With a work estimate the first three rounds start from partitions
// balanced by it, cut along x, y and z, and every vertex is still free in
// some round.
TEST(PartitionRounds, WithWorkTheFirstRoundsAreBalanced) {
  Recorder rec;
  Rounds r = run_on_box(10, std::ref(rec), 2, 8, cornered);
  ASSERT_EQ(r.ierr, 0);
  const std::size_t n = r.report.changes.size();
  ASSERT_GE(n, 2u);
  std::vector<char> expected(n, 0);
  for (std::size_t k = 0; k < n && k < kBalancedRounds; ++k) expected[k] = 1;
  EXPECT_EQ(r.report.balanced, expected);
  EXPECT_GE(n, static_cast<std::size_t>(kBalancedRounds + 1));
  EXPECT_EQ(r.report.left.back(), 0);
  ASSERT_EQ(rec.work.size(), n);
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  for (std::size_t k = 0; k < n && k < kBalancedRounds; ++k) {
    double total = 0;
    MPI_Allreduce(&rec.work[k], &total, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
    EXPECT_NEAR(rec.work[k], total / size, 2 * 40.0) << "round " << k << ", rank " << comm_rank();
  }
  expect_every_vertex_marked_and_whole(r);
}

// A mesh of fewer than kGatherCellsPerRank cells per rank would have
// nearly every cell on a cut: round 0 runs with all of them on rank 0,
// nothing frozen, and the pass is told so.
TEST(PartitionRounds, WithWorkACoarseMeshRunsItsFirstRoundOnRankZero) {
  Recorder rec;
  Rounds r = run_on_box(4, std::ref(rec), 2, 8, cornered);
  ASSERT_EQ(r.ierr, 0);
  // Round 0 marks every vertex; the rounds after it find nothing left, but
  // with a work estimate kBalancedRounds + 1 rounds run at least.
  ASSERT_EQ(r.report.balanced.size(), 4u);
  EXPECT_EQ(r.report.balanced, (std::vector<char>{2, 1, 1, 0}));
  ASSERT_EQ(rec.gathered.size(), 4u);
  EXPECT_EQ(rec.gathered, (std::vector<int>{1, 0, 0, 0}));
  EXPECT_EQ(rec.frozen[0], 0);
  EXPECT_GT(rec.frozen[1] + rec.frozen[2], 0);
  EXPECT_EQ(rec.tets[0], comm_rank() == 0 ? 6 * 64 : 0);
  EXPECT_EQ(r.report.changes, (std::vector<std::int64_t>{r.box.num_verts(), 0, 0, 0}));
  EXPECT_EQ(r.report.end, RoundsEnd::NothingLeft);
  expect_every_vertex_marked_and_whole(r);
}

TEST(PartitionRounds, RoundsOutOfRangeAreRefused) {
  auto idle = [](PartitionInterior&, int) { return PassResult(); };
  EXPECT_NE(run_on_box_quietly(4, idle, 0, 4).ierr, 0);
  EXPECT_NE(run_on_box_quietly(4, idle, 3, 2).ierr, 0);
}

}  // namespace
}  // namespace lamina::plex
