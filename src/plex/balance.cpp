// Work-balanced repartitioning: recursive coordinate bisection of the cells,
// weighted by the work a pass is expected to do on each, with the cut axes
// rotated by the caller so that successive partitions cut across each other.
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <numeric>
#include <string>
#include <vector>

#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

// Per local cell: its corners and its weight (finite, > 0).
PetscErrorCode cell_weights(DM dm, const CellWork& work, std::vector<std::array<double, 3>>* centroids,
                            std::vector<double>* weights) {
  PetscInt cStart, cEnd, vStart, vEnd;
  Vec coords;
  PetscSection section;
  const PetscScalar* x;
  std::vector<PetscInt> verts;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(DMGetCoordinatesLocal(dm, &coords));
  PetscCall(DMGetCoordinateSection(dm, &section));
  PetscCall(VecGetArrayRead(coords, &x));
  PetscCallCXX(centroids->assign(cEnd - cStart, {0, 0, 0}));
  PetscCallCXX(weights->assign(cEnd - cStart, 0));
  PetscErrorCode ierr = 0;
  std::string why = "is not a finite positive number";
  for (PetscInt c = cStart; c < cEnd && !ierr; ++c) {
    ierr = detail::closure_vertices(dm, c, &verts);
    if (ierr) break;
    std::array<Vec3, 4> corners{};
    for (std::size_t k = 0; k < 4 && k < verts.size(); ++k) {
      PetscInt off = 0;
      PetscCall(PetscSectionGetOffset(section, verts[k], &off));
      corners[k] = {x[off], x[off + 1], x[off + 2]};
      for (int d = 0; d < 3; ++d) (*centroids)[c - cStart][d] += 0.25 * x[off + d];
    }
    double w = 0;
    try {
      w = work(corners);
    } catch (const std::exception& e) {
      why = std::string("failed: ") + e.what();
      ierr = PETSC_ERR_LIB;
      break;
    }
    if (!(std::isfinite(w) && w > 0)) {
      ierr = PETSC_ERR_ARG_OUTOFRANGE;
      break;
    }
    (*weights)[c - cStart] = w;
  }
  PetscCall(VecRestoreArrayRead(coords, &x));
  PetscCheck(ierr == 0, PETSC_COMM_SELF, ierr, "repartition_balanced: the work of a cell %s", why.c_str());
  PetscFunctionReturn(0);
}

// One level of the bisection. Cells of part range [lo, hi) (group2lo/hi,
// per cell) with hi - lo > 1 go to [lo, lo + (hi - lo) / 2) when their key
// is below the group's cut, where the weight below the cut is the lower
// half's share of the group's weight; cells on the cut are shared out in
// rank order (an exclusive scan) so lattice meshes, whose centroids tie,
// split as evenly as the others.
PetscErrorCode bisect_level(MPI_Comm comm, PetscMPIInt size, const std::vector<double>& keys,
                            const std::vector<double>& weights, std::vector<PetscInt>* cell2lo,
                            std::vector<PetscInt>* cell2hi) {
  const std::size_t n = keys.size();
  PetscFunctionBeginUser;
  // Cells sorted by (group, key) with prefix weights.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if ((*cell2lo)[a] != (*cell2lo)[b]) return (*cell2lo)[a] < (*cell2lo)[b];
    return keys[a] < keys[b];
  });
  std::vector<double> prefix(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + weights[order[i]];
  // Per group (indexed by lo): [begin, end) in order.
  std::vector<std::size_t> begin(size, n), end(size, n);
  for (std::size_t i = n; i-- > 0;) begin[(*cell2lo)[order[i]]] = i;
  for (std::size_t i = 0; i < n; ++i) end[(*cell2lo)[order[i]]] = i + 1;
  std::vector<PetscInt> group_hi(size, 0);
  for (std::size_t i = 0; i < n; ++i) group_hi[(*cell2lo)[i]] = (*cell2hi)[i];
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, group_hi.data(), size, MPIU_INT, MPI_MAX, comm));
  // The weight with key < x in group g, on this rank.
  auto below = [&](PetscInt g, double x) {
    if (begin[g] >= end[g]) return 0.0;
    auto first = order.begin() + begin[g], last = order.begin() + end[g];
    auto it = std::lower_bound(first, last, x, [&](std::size_t c, double v) { return keys[c] < v; });
    return prefix[it - order.begin()] - prefix[begin[g]];
  };
  // Group bounds, totals and targets.
  std::vector<double> lo_key(size, INFINITY), hi_key(size, -INFINITY), total(size, 0);
  for (PetscInt g = 0; g < size; ++g) {
    if (begin[g] >= end[g]) continue;
    lo_key[g] = keys[order[begin[g]]];
    hi_key[g] = keys[order[end[g] - 1]];
    total[g] = prefix[end[g]] - prefix[begin[g]];
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, lo_key.data(), size, MPI_DOUBLE, MPI_MIN, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, hi_key.data(), size, MPI_DOUBLE, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, total.data(), size, MPI_DOUBLE, MPI_SUM, comm));
  std::vector<double> target(size, 0), a(size, 0), b(size, 0);
  std::vector<char> splits(size, 0);
  for (PetscInt g = 0; g < size; ++g) {
    splits[g] = group_hi[g] - g > 1 && total[g] > 0;
    if (!splits[g]) continue;
    target[g] = total[g] * static_cast<double>((group_hi[g] - g) / 2) / static_cast<double>(group_hi[g] - g);
    a[g] = lo_key[g];                                 // weight below a <= target
    b[g] = std::nextafter(hi_key[g], INFINITY);       // weight below b = total > target
  }
  // Bisection on the cut: every group at once, one reduction per step.
  std::vector<double> mid(size, 0), w(size, 0);
  for (int step = 0; step < 64; ++step) {
    for (PetscInt g = 0; g < size; ++g) {
      mid[g] = 0.5 * (a[g] + b[g]);
      w[g] = splits[g] ? below(g, mid[g]) : 0;
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, w.data(), size, MPI_DOUBLE, MPI_SUM, comm));
    for (PetscInt g = 0; g < size; ++g) {
      if (!splits[g] || mid[g] <= a[g] || mid[g] >= b[g]) continue;
      (w[g] <= target[g] ? a[g] : b[g]) = mid[g];
    }
  }
  // Below a: lower half. In [a, b): the tied cells, shared out in order.
  std::vector<double> below_a(size, 0), tied(size, 0), before(size, 0);
  for (PetscInt g = 0; g < size; ++g) {
    if (!splits[g]) continue;
    below_a[g] = below(g, a[g]);
    tied[g] = below(g, b[g]) - below_a[g];
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, below_a.data(), size, MPI_DOUBLE, MPI_SUM, comm));
  PetscCallMPI(MPI_Exscan(tied.data(), before.data(), size, MPI_DOUBLE, MPI_SUM, comm));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) std::fill(before.begin(), before.end(), 0.0);  // MPI_Exscan leaves rank 0's undefined
  for (PetscInt g = 0; g < size; ++g) {
    if (!splits[g]) continue;
    const PetscInt half = g + (group_hi[g] - g) / 2;
    double taken = below_a[g] + before[g];
    for (std::size_t i = begin[g]; i < end[g]; ++i) {
      const std::size_t c = order[i];
      bool lower = keys[c] < a[g];
      if (!lower && keys[c] < b[g]) {
        lower = taken + 0.5 * weights[c] <= target[g];
        taken += weights[c];
      }
      (lower ? (*cell2hi)[c] : (*cell2lo)[c]) = half;
    }
  }
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode balanced_targets(DM dm, const CellWork& work, int axis, std::vector<PetscInt>* cell2target) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscMPIInt size;
  std::vector<std::array<double, 3>> centroids;
  std::vector<double> weights, keys;
  PetscFunctionBeginUser;
  PetscCheck(axis >= 0, comm, PETSC_ERR_ARG_OUTOFRANGE, "repartition_balanced: axis %d is negative", axis);
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(detail::agree(comm, cell_weights(dm, work, &centroids, &weights)));
  const std::size_t n = weights.size();
  std::vector<PetscInt> lo(n, 0), hi(n, size);
  for (int level = 0; (PetscInt{1} << level) < size; ++level) {
    const int d = (axis + level) % 3;
    PetscCallCXX(keys.resize(n));
    for (std::size_t c = 0; c < n; ++c) keys[c] = centroids[c][d];
    PetscCall(bisect_level(comm, size, keys, weights, &lo, &hi));
  }
  PetscCallCXX(*cell2target = lo);
  PetscFunctionReturn(0);
}

PetscErrorCode repartition_balanced(DM dm, const CellWork& work, int axis, DM* moved) {
  std::vector<PetscInt> target;
  PetscFunctionBeginUser;
  *moved = nullptr;
  PetscCall(balanced_targets(dm, work, axis, &target));
  PetscCall(detail::migrate(dm, target, moved));
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
