// Work-balanced repartitioning (plex/balance.cpp), on any number of ranks
// (registered on 2 and on 3, where the bisection is uneven): each rank's
// work is its share to within a cell's, the cuts are planes of the asked
// axis, lattice ties are shared out, and bad work is an error everywhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

using test::comm_rank;

int comm_size() {
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  return size;
}

Vec3 centroid(const std::array<Vec3, 4>& p) {
  return {(p[0][0] + p[1][0] + p[2][0] + p[3][0]) / 4, (p[0][1] + p[1][1] + p[2][1] + p[3][1]) / 4,
          (p[0][2] + p[1][2] + p[2][2] + p[3][2]) / 4};
}

// Heavy cells in the corner x < 0.3, y < 0.5: a partition by cell count
// would be far from balanced.
double cornered(const std::array<Vec3, 4>& p) {
  const Vec3 c = centroid(p);
  return c[0] < 0.3 && c[1] < 0.5 ? 40.0 : 1.0;
}

// The local cells' corners (in closure order: only centroids are used).
std::vector<std::array<Vec3, 4>> cell_corners(DM dm) {
  PetscInt cStart, cEnd, vStart, vEnd;
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd);
  Vec coords;
  PetscSection section;
  const PetscScalar* x;
  DMGetCoordinatesLocal(dm, &coords);
  DMGetCoordinateSection(dm, &section);
  VecGetArrayRead(coords, &x);
  std::vector<std::array<Vec3, 4>> out;
  for (PetscInt c = cStart; c < cEnd; ++c) {
    PetscInt n = 0, *pts = nullptr;
    DMPlexGetTransitiveClosure(dm, c, PETSC_TRUE, &n, &pts);
    std::array<Vec3, 4> corners{};
    int k = 0;
    for (PetscInt i = 0; i < n; ++i) {
      PetscInt off = 0;
      if (pts[2 * i] < vStart || pts[2 * i] >= vEnd || k == 4) continue;
      PetscSectionGetOffset(section, pts[2 * i], &off);
      corners[k++] = {x[off], x[off + 1], x[off + 2]};
    }
    DMPlexRestoreTransitiveClosure(dm, c, PETSC_TRUE, &n, &pts);
    out.push_back(corners);
  }
  VecRestoreArrayRead(coords, &x);
  return out;
}

// Per target rank, summed over the ranks: the work, the least and the
// largest centroid coordinate along `axis`.
struct Shares {
  std::vector<double> work, lo, hi;
  double total = 0, heaviest = 0;
};
Shares shares(DM dm, const CellWork& work, const std::vector<PetscInt>& target, int axis) {
  const int size = comm_size();
  Shares s{std::vector<double>(size, 0), std::vector<double>(size, INFINITY), std::vector<double>(size, -INFINITY)};
  const auto corners = cell_corners(dm);
  EXPECT_EQ(corners.size(), target.size());
  for (std::size_t c = 0; c < corners.size() && c < target.size(); ++c) {
    const double w = work(corners[c]);
    const double x = centroid(corners[c])[axis];
    s.work[target[c]] += w;
    s.lo[target[c]] = std::min(s.lo[target[c]], x);
    s.hi[target[c]] = std::max(s.hi[target[c]], x);
    s.heaviest = std::max(s.heaviest, w);
  }
  MPI_Allreduce(MPI_IN_PLACE, s.work.data(), size, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, s.lo.data(), size, MPI_DOUBLE, MPI_MIN, PETSC_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, s.hi.data(), size, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  MPI_Allreduce(MPI_IN_PLACE, &s.heaviest, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  for (double w : s.work) s.total += w;
  return s;
}

// Every rank's share of the work is within (ranks - 1) cells of its even
// share: each of the <= 2 bisection levels misses by at most one cell.
void expect_balanced(const Shares& s) {
  const int size = comm_size();
  for (int r = 0; r < size; ++r)
    EXPECT_NEAR(s.work[r], s.total / size, 2 * s.heaviest) << "rank " << r << " of " << size;
}

TEST(BalancedTargets, UnevenWorkIsSharedEvenly) {
  DM dm = test::distributed_from_root(test::decorated_box(10));
  std::vector<PetscInt> target;
  ASSERT_EQ(balanced_targets(dm, cornered, 0, &target), 0);
  const Shares s = shares(dm, cornered, target, 0);
  expect_balanced(s);
  EXPECT_NEAR(s.total, 6000 + 39.0 * 6 * 3 * 5 * 10, 1e-9);  // the test's own arithmetic
  DMDestroy(&dm);
}

// On 2 ranks the one cut is a plane across the asked axis: rank 0's
// centroids all lie at or below rank 1's along it, along x for axis 0, y
// for axis 1, z for axis 2 (and axis 3 is x again).
TEST(BalancedTargets, TheCutIsAcrossTheAskedAxis) {
  if (comm_size() != 2) GTEST_SKIP() << "one cut only on 2 ranks";
  DM dm = test::distributed_from_root(test::decorated_box(10));
  for (int axis : {0, 1, 2, 3}) {
    std::vector<PetscInt> target;
    ASSERT_EQ(balanced_targets(dm, cornered, axis, &target), 0);
    const Shares s = shares(dm, cornered, target, axis % 3);
    EXPECT_LE(s.hi[0], s.lo[1]) << "axis " << axis;
    // Along another axis the two ranks overlap.
    const Shares across = shares(dm, cornered, target, (axis + 1) % 3);
    EXPECT_GT(across.hi[0], across.lo[1]) << "axis " << axis;
    expect_balanced(s);
  }
  DMDestroy(&dm);
}

// The box's Kuhn tets share centroid coordinates in whole planes: the
// cells on a cut are shared out, so even count balance is reached.
TEST(BalancedTargets, TiedCentroidsAreSharedOut) {
  DM dm = test::distributed_from_root(test::decorated_box(6));
  auto unit = [](const std::array<Vec3, 4>&) { return 1.0; };
  std::vector<PetscInt> target;
  ASSERT_EQ(balanced_targets(dm, unit, 1, &target), 0);
  const Shares s = shares(dm, unit, target, 1);
  EXPECT_EQ(s.total, 6 * 216);
  for (int r = 0; r < comm_size(); ++r) EXPECT_NEAR(s.work[r], s.total / comm_size(), 2.0) << "rank " << r;
  DMDestroy(&dm);
}

TEST(BalancedTargets, RepartitionMovesTheCellsAndKeepsTheMesh) {
  const Mesh box = test::decorated_box(8);
  DM dm = test::distributed_from_root(box), moved = nullptr;
  ASSERT_EQ(repartition_balanced(dm, cornered, 2, &moved), 0);
  EXPECT_EQ(test::check_dm(moved), 0);
  // Now every rank's cells carry about its share.
  double mine = 0, total = 0;
  for (const auto& corners : cell_corners(moved)) mine += cornered(corners);
  MPI_Allreduce(&mine, &total, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  EXPECT_NEAR(mine, total / comm_size(), 2 * 40.0);
  Mesh gathered;
  EXPECT_EQ(dmplex_to_mesh(moved, &gathered), 0);
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(gathered, box), "");
  }
  DMDestroy(&moved);
  DMDestroy(&dm);
}

TEST(BalancedTargets, BadWorkOnOneRankIsAnErrorOnEveryRank) {
  DM dm = test::distributed_from_root(test::decorated_box(4));
  const bool last = comm_rank() == comm_size() - 1;
  const CellWork nan_on_last = [last](const std::array<Vec3, 4>&) {
    return last ? std::numeric_limits<double>::quiet_NaN() : 1.0;
  };
  const CellWork zero = [](const std::array<Vec3, 4>&) { return 0.0; };
  const CellWork throws_on_last = [last](const std::array<Vec3, 4>&) -> double {
    if (last) throw std::runtime_error("no metric here");
    return 1.0;
  };
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  std::vector<PetscInt> target;
  EXPECT_NE(balanced_targets(dm, nan_on_last, 0, &target), 0);
  EXPECT_NE(balanced_targets(dm, zero, 0, &target), 0);
  EXPECT_NE(balanced_targets(dm, throws_on_last, 0, &target), 0);
  EXPECT_NE(balanced_targets(dm, zero, -1, &target), 0);
  DM moved = nullptr;
  EXPECT_NE(repartition_balanced(dm, nan_on_last, 0, &moved), 0);
  EXPECT_EQ(moved, nullptr);
  PetscPopErrorHandler();
  DMDestroy(&dm);
}

}  // namespace
}  // namespace lamina::plex
