// Distributed DMPlex bridge on 2 ranks: extraction of partition interiors,
// rebuild after local changes, repartition, gather.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>
#include <vector>

#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

using test::comm_rank;

// generate_box(n) read on rank 0 and distributed with overlap 0.
DM distributed_box(const Mesh& box) { return test::distributed_from_root(box); }

int sum_over_ranks(int local) {
  int total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
  return total;
}

// A tet identified by its vertex coordinates (independent of numbering).
using TetKey = std::array<Vec3, 4>;
TetKey tet_key(const Mesh& m, Index t) {
  TetKey k{m.point(m.tet(t)[0]), m.point(m.tet(t)[1]), m.point(m.tet(t)[2]), m.point(m.tet(t)[3])};
  std::sort(k.begin(), k.end());
  return k;
}

// Keys of this rank's tets with frozen == want, gathered on every rank.
std::set<TetKey> all_tets_with_frozen(const PartitionInterior& part, char want) {
  std::vector<double> mine;
  for (Index t = 0; t < part.mesh.num_tet_slots(); ++t) {
    if (!part.mesh.tet_alive(t) || part.tet2frozen[t] != want) continue;
    for (const Vec3& p : tet_key(part.mesh, t)) mine.insert(mine.end(), p.begin(), p.end());
  }
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(size), displs(size);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, PETSC_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < size; ++r) {
    displs[r] = total;
    total += counts[r];
  }
  std::vector<double> all(total);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, PETSC_COMM_WORLD);
  std::set<TetKey> keys;
  for (int k = 0; k + 12 <= total; k += 12)
    keys.insert({Vec3{all[k], all[k + 1], all[k + 2]}, Vec3{all[k + 3], all[k + 4], all[k + 5]},
                 Vec3{all[k + 6], all[k + 7], all[k + 8]}, Vec3{all[k + 9], all[k + 10], all[k + 11]}});
  return keys;
}

ValidityReport check_part(const PartitionInterior& part) {
  CheckOptions options;
  options.open_face_ok = part.face2interface;
  return check_mesh(part.mesh, options);
}

TEST(PlexDistributed, ExtractGivesValidInteriorsWithConsistentNumbering) {
  const Mesh box = generate_box(4);
  DM dm = distributed_box(box);
  PartitionInterior part;
  ASSERT_EQ(extract_partition_interior(dm, &part), 0);
  const Mesh& m = part.mesh;
  EXPECT_EQ(sum_over_ranks(m.num_live_tets()), box.num_live_tets());
  EXPECT_GT(m.num_live_tets(), 0);
  const ValidityReport report = check_part(part);
  EXPECT_TRUE(report.ok()) << report.summary();
  // Interface faces exist, have no triangle, and every tet on one is frozen.
  int interface_faces = 0, frozen = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    frozen += part.tet2frozen[t];
    for (int i = 0; i < 4; ++i) {
      if (!part.face2interface[4 * t + i]) continue;
      ++interface_faces;
      EXPECT_FALSE(link_is_tri(m.mirror(t, i)));
      EXPECT_EQ(part.tet2frozen[t], 1);
    }
  }
  EXPECT_GT(interface_faces, 0);
  EXPECT_GT(frozen, 0);
  EXPECT_LT(frozen, m.num_live_tets());
  EXPECT_EQ(sum_over_ranks(m.num_tris()), box.num_tris());
  // Global numbers: in range, each owned exactly once, same point on every rank.
  const int nv_global = box.num_verts();
  std::vector<double> coords(3 * nv_global, 0.0), all_coords(3 * nv_global, 0.0);
  std::vector<int> owned(nv_global, 0), all_owned(nv_global, 0);
  for (Index v = 0; v < m.num_verts(); ++v) {
    const PetscInt g = part.vert2global[v];
    ASSERT_TRUE(g >= 0 && g < nv_global);
    if (part.vert2owner[v] != comm_rank()) continue;
    owned[g] += 1;
    for (int d = 0; d < 3; ++d) coords[3 * g + d] = m.point(v)[d];
  }
  MPI_Allreduce(owned.data(), all_owned.data(), nv_global, MPI_INT, MPI_SUM, PETSC_COMM_WORLD);
  MPI_Allreduce(coords.data(), all_coords.data(), 3 * nv_global, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  EXPECT_EQ(std::count(all_owned.begin(), all_owned.end(), 1), nv_global);
  for (Index v = 0; v < m.num_verts(); ++v) {
    const PetscInt g = part.vert2global[v];
    const Vec3 p = m.point(v);
    EXPECT_EQ((Vec3{all_coords[3 * g], all_coords[3 * g + 1], all_coords[3 * g + 2]}), p) << "global vertex " << g;
  }
  DMDestroy(&dm);
}

TEST(PlexDistributed, RebuildWithoutChangeGivesTheSameMesh) {
  const Mesh box = test::decorated_box(4);
  DM dm = distributed_box(box);
  PartitionInterior part;
  ASSERT_EQ(extract_partition_interior(dm, &part), 0);
  EXPECT_TRUE(part.tet2layer.empty());  // no layer label, no index
  DM rebuilt = nullptr;
  ASSERT_EQ(rebuild_distributed(PETSC_COMM_WORLD, part, &rebuilt), 0);
  EXPECT_EQ(test::check_dm(rebuilt), 0);
  PetscBool has_layers = PETSC_TRUE;
  DMHasLabel(rebuilt, "lamina_layer", &has_layers);
  EXPECT_FALSE(has_layers);
  EXPECT_EQ(test::global_stratum_sizes(rebuilt, "Face Sets"), test::global_stratum_sizes(dm, "Face Sets"));
  EXPECT_EQ(test::global_stratum_sizes(rebuilt, "Cell Sets"), test::global_stratum_sizes(dm, "Cell Sets"));
  EXPECT_EQ(test::global_stratum_sizes(rebuilt, "Edge Sets"), test::global_stratum_sizes(dm, "Edge Sets"));
  EXPECT_EQ(test::global_stratum_sizes(rebuilt, "Vertex Sets"), test::global_stratum_sizes(dm, "Vertex Sets"));
  EXPECT_EQ(test::global_stratum_sizes(dm, "Edge Sets").size(), 3u);
  // Cells keep their rank.
  PetscInt c0, c1, r0, r1;
  DMPlexGetHeightStratum(dm, 0, &c0, &c1);
  DMPlexGetHeightStratum(rebuilt, 0, &r0, &r1);
  EXPECT_EQ(r1 - r0, c1 - c0);
  Mesh gathered;
  ASSERT_EQ(dmplex_to_mesh(rebuilt, &gathered), 0);
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(gathered, box), "");
    EXPECT_TRUE(check_mesh(gathered).ok()) << check_mesh(gathered).summary();
  } else {
    EXPECT_EQ(gathered.num_verts(), 0);
  }
  DMDestroy(&rebuilt);
  DMDestroy(&dm);
}

// An interior vertex of the partition whose ball is not frozen and which is
// not on the boundary, or kInvalid.
Index movable_vertex(const PartitionInterior& part) {
  const Mesh& m = part.mesh;
  std::vector<char> bad(m.num_verts(), 0);
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int j = 0; j < 3; ++j) bad[m.tri(k)[j]] = 1;
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && part.tet2frozen[t])
      for (int j = 0; j < 4; ++j) bad[m.tet(t)[j]] = 1;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (!bad[v]) return v;
  return kInvalid;
}

TEST(PlexDistributed, LocalChangesSurviveRebuild) {
  const Mesh box = generate_box(6);
  DM dm = distributed_box(box);
  PartitionInterior part;
  ASSERT_EQ(extract_partition_interior(dm, &part), 0);
  Mesh& m = part.mesh;
  // 1. Move one interior vertex slightly.
  const Index v = movable_vertex(part);
  ASSERT_NE(v, kInvalid);
  Vec3 moved = m.point(v);
  moved[0] += 0.01;
  moved[1] -= 0.005;
  m.set_point(v, moved);
  // 2. Split one non-frozen tet at its centroid (new vertex, vert2global -1).
  Index t = 0;
  while (!m.tet_alive(t) || part.tet2frozen[t]) ++t;
  const Index p = test::split_tet(m, t);
  part.vert2global.push_back(-1);
  part.vert2owner.push_back(comm_rank());
  const Vec3 centroid = m.point(p);
  m.build_adjacency();
  part.tet2frozen.resize(m.num_tet_slots(), 0);
  part.face2interface.resize(4 * m.num_tet_slots(), 0);
  EXPECT_TRUE(check_part(part).ok()) << check_part(part).summary();

  DM rebuilt = nullptr;
  ASSERT_EQ(rebuild_distributed(PETSC_COMM_WORLD, part, &rebuilt), 0);
  EXPECT_EQ(test::check_dm(rebuilt), 0);
  EXPECT_EQ(test::global_stratum_sizes(rebuilt, "Face Sets"), test::global_stratum_sizes(dm, "Face Sets"));
  Mesh gathered;
  ASSERT_EQ(dmplex_to_mesh(rebuilt, &gathered), 0);
  // Every rank's moved point and centroid, on rank 0.
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  std::vector<double> mine{moved[0], moved[1], moved[2], centroid[0], centroid[1], centroid[2]}, all(6 * size);
  MPI_Gather(mine.data(), 6, MPI_DOUBLE, all.data(), 6, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  if (comm_rank() == 0) {
    EXPECT_EQ(gathered.num_verts(), box.num_verts() + size);
    EXPECT_EQ(gathered.num_live_tets(), box.num_live_tets() + 3 * size);
    EXPECT_EQ(test::tri_tag_counts(gathered), test::tri_tag_counts(box));
    const ValidityReport report = check_mesh(gathered);
    EXPECT_TRUE(report.ok()) << report.summary();
    std::set<Vec3> points;
    for (Index w = 0; w < gathered.num_verts(); ++w) points.insert(gathered.point(w));
    for (int k = 0; k < 2 * size; ++k)
      EXPECT_TRUE(points.count(Vec3{all[3 * k], all[3 * k + 1], all[3 * k + 2]})) << "point " << k << " missing";
  }
  DMDestroy(&rebuilt);
  DMDestroy(&dm);
}

TEST(PlexDistributed, NewVerticesBeyondTheGlobalNumbersAreNew) {
  // The contract: a vertex past the end of vert2global is new. Many of them
  // (an adaptation's splits), vert2global left as extracted: the rebuild
  // must not read past its end (it did, and answered another rank's
  // request for an old vertex with a new one's number).
  const Mesh box = generate_box(5);
  DM dm = distributed_box(box);
  PartitionInterior part;
  ASSERT_EQ(extract_partition_interior(dm, &part), 0);
  Mesh& m = part.mesh;
  std::vector<Vec3> centroids;
  const Index slots = m.num_tet_slots();
  for (Index t = 0; t < slots && centroids.size() < 60; ++t) {
    if (!m.tet_alive(t) || part.tet2frozen[t]) continue;
    centroids.push_back(m.point(test::split_tet(m, t)));
  }
  ASSERT_GE(centroids.size(), 30u);
  m.build_adjacency();
  part.tet2frozen.resize(m.num_tet_slots(), 0);
  part.face2interface.resize(4 * m.num_tet_slots(), 0);
  DM rebuilt = nullptr;
  ASSERT_EQ(rebuild_distributed(PETSC_COMM_WORLD, part, &rebuilt), 0);
  EXPECT_EQ(test::check_dm(rebuilt), 0);
  Mesh gathered;
  ASSERT_EQ(dmplex_to_mesh(rebuilt, &gathered), 0);
  int size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  long mine = static_cast<long>(centroids.size()), all = 0;
  MPI_Reduce(&mine, &all, 1, MPI_LONG, MPI_SUM, 0, PETSC_COMM_WORLD);
  if (comm_rank() == 0) {
    EXPECT_EQ(gathered.num_verts(), box.num_verts() + all);
    const ValidityReport report = check_mesh(gathered);
    EXPECT_TRUE(report.ok()) << report.summary();
    std::set<Vec3> points;
    for (Index w = 0; w < gathered.num_verts(); ++w) points.insert(gathered.point(w));
    for (Index w = 0; w < box.num_verts(); ++w) EXPECT_TRUE(points.count(box.point(w))) << "box vertex " << w;
    for (const Vec3& c : centroids) EXPECT_TRUE(points.count(c));
  }
  DMDestroy(&rebuilt);
  DMDestroy(&dm);
}

TEST(PlexDistributed, RebuiltMeshCanBeExtractedAndRebuiltAgain) {
  const Mesh box = generate_box(4);
  DM dm = distributed_box(box);
  PartitionInterior part, again;
  ASSERT_EQ(extract_partition_interior(dm, &part), 0);
  test::split_tet(part.mesh, std::find(part.tet2frozen.begin(), part.tet2frozen.end(), 0) - part.tet2frozen.begin());
  part.vert2global.push_back(-1);
  part.vert2owner.push_back(comm_rank());
  DM first = nullptr, second = nullptr;
  ASSERT_EQ(rebuild_distributed(PETSC_COMM_WORLD, part, &first), 0);
  ASSERT_EQ(extract_partition_interior(first, &again), 0);
  EXPECT_EQ(again.mesh.num_live_tets(), part.mesh.num_live_tets());
  EXPECT_TRUE(check_part(again).ok()) << check_part(again).summary();
  ASSERT_EQ(rebuild_distributed(PETSC_COMM_WORLD, again, &second), 0);
  EXPECT_EQ(test::check_dm(second), 0);
  Mesh a, b;
  ASSERT_EQ(dmplex_to_mesh(first, &a), 0);
  ASSERT_EQ(dmplex_to_mesh(second, &b), 0);
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(a, b), "");
  }
  DMDestroy(&first);
  DMDestroy(&second);
  DMDestroy(&dm);
}

TEST(PlexDistributed, RepartitionUnfreezesFormerlyFrozenTets) {
  const Mesh box = test::decorated_box(4);
  DM dm = distributed_box(box);
  PartitionInterior before, after;
  ASSERT_EQ(extract_partition_interior(dm, &before), 0);
  const std::set<TetKey> frozen_before = all_tets_with_frozen(before, 1);
  DM moved = nullptr;
  ASSERT_EQ(repartition(dm, &moved), 0);
  EXPECT_EQ(test::check_dm(moved), 0);
  EXPECT_EQ(test::global_stratum_sizes(moved, "Face Sets"), test::global_stratum_sizes(dm, "Face Sets"));
  ASSERT_EQ(extract_partition_interior(moved, &after), 0);
  EXPECT_EQ(sum_over_ranks(after.mesh.num_live_tets()), box.num_live_tets());
  EXPECT_GT(after.mesh.num_live_tets(), 0);
  const std::set<TetKey> interior_after = all_tets_with_frozen(after, 0);
  int unfrozen = 0;
  for (const TetKey& k : frozen_before) unfrozen += interior_after.count(k) ? 1 : 0;
  EXPECT_GT(unfrozen, 0);
  Mesh gathered;
  ASSERT_EQ(dmplex_to_mesh(moved, &gathered), 0);
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(gathered, box), "");
  }
  DMDestroy(&moved);
  DMDestroy(&dm);
}

TEST(PlexDistributed, OverlapIsRejectedOnEveryRank) {
  const Mesh box = generate_box(3);
  DM serial = nullptr, overlapped = nullptr;
  const Mesh empty;
  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_WORLD, comm_rank() == 0 ? box : empty, &serial), 0);
  ASSERT_EQ(DMPlexDistribute(serial, 1, nullptr, &overlapped), 0);
  PartitionInterior part;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = extract_partition_interior(overlapped, &part);
  PetscPopErrorHandler();
  EXPECT_NE(ierr, 0);
  DMDestroy(&overlapped);
  DMDestroy(&serial);
}

// The local vertex with the smallest (sign -1) or largest (+1) x + y + z.
Index extreme_vertex(const Mesh& m, double sign) {
  Index best = 0;
  auto key = [&](Index v) { return sign * (m.point(v)[0] + m.point(v)[1] + m.point(v)[2]); };
  for (Index v = 1; v < m.num_verts(); ++v)
    if (key(v) > key(best)) best = v;
  return best;
}

TEST(PlexDistributed, BadTriangleOnOneRankFailsEveryRank) {
  const Mesh box = generate_box(4);
  DM dm = distributed_box(box);
  PartitionInterior part;
  ASSERT_EQ(extract_partition_interior(dm, &part), 0);
  if (comm_rank() == 1) {
    // Far-apart vertices: no face of the mesh.
    const Index a = extreme_vertex(part.mesh, -1), b = extreme_vertex(part.mesh, 1);
    const Index c = a == 0 || b == 0 ? (a == 1 || b == 1 ? 2 : 1) : 0;
    part.mesh.add_tri(a, b, c, 99);
  }
  DM rebuilt = nullptr;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = rebuild_distributed(PETSC_COMM_WORLD, part, &rebuilt);
  PetscPopErrorHandler();
  EXPECT_NE(ierr, 0);
  EXPECT_EQ(rebuilt, nullptr);
  DMDestroy(&dm);
}

// The layer label migrates with DMPlexDistribute and comes back with each
// tet when the distributed DM is gathered (tets matched by their centroid).
// A layer index made up from the tet's centroid: 0, 1, 2 near x = 0, none beyond.
int layer_at(const Mesh& m, Index t) {
  double x = 0;
  for (int k = 0; k < 4; ++k) x += m.point(m.tet(t)[k])[0] / 4;
  return x < 0.5 ? static_cast<int>(x * 6) : -1;
}

// box on rank 0 with the layer_at index, distributed with overlap 0.
DM distributed_layered_box(const Mesh& box) {
  std::vector<int> layers(box.num_tet_slots());
  for (Index t = 0; t < box.num_tet_slots(); ++t) layers[t] = layer_at(box, t);
  DM serial = nullptr, dist = nullptr;
  const Mesh empty;
  EXPECT_EQ(mesh_to_dmplex(PETSC_COMM_WORLD, comm_rank() == 0 ? box : empty, &serial,
                           comm_rank() == 0 ? &layers : nullptr), 0);
  EXPECT_EQ(DMPlexDistribute(serial, 0, nullptr, &dist), 0);
  DMDestroy(&serial);
  return dist;
}

TEST(PlexDistributed, LayerLabelMigratesAndGathers) {
  const Mesh box = generate_box(3);
  DM dist = distributed_layered_box(box);
  ASSERT_NE(dist, nullptr);
  // Both ranks hold labelled cells.
  DMLabel label = nullptr;
  DMGetLabel(dist, "lamina_layer", &label);
  PetscInt local = 0;
  if (label) DMLabelGetNumValues(label, &local);
  EXPECT_GT(local, 0) << "rank " << comm_rank();
  Mesh gathered;
  std::vector<int> back;
  ASSERT_EQ(dmplex_to_mesh(dist, &gathered, &back), 0);
  DMDestroy(&dist);
  if (comm_rank() == 0) {
    ASSERT_EQ(back.size(), static_cast<std::size_t>(gathered.num_tet_slots()));
    for (Index t = 0; t < gathered.num_tet_slots(); ++t) EXPECT_EQ(back[t], layer_at(gathered, t)) << "tet " << t;
  }
}

// Partition interiors carry the index, and a rebuild labels the cells again.
TEST(PlexDistributed, LayerLabelSurvivesExtractAndRebuild) {
  const Mesh box = generate_box(3);
  DM dm = distributed_layered_box(box);
  PartitionInterior part;
  ASSERT_EQ(extract_partition_interior(dm, &part), 0);
  ASSERT_EQ(part.tet2layer.size(), static_cast<std::size_t>(part.mesh.num_tet_slots()));
  for (Index t = 0; t < part.mesh.num_tet_slots(); ++t) EXPECT_EQ(part.tet2layer[t], layer_at(part.mesh, t));
  DM rebuilt = nullptr;
  ASSERT_EQ(rebuild_distributed(PETSC_COMM_WORLD, part, &rebuilt), 0);
  EXPECT_EQ(test::global_stratum_sizes(rebuilt, "lamina_layer"), test::global_stratum_sizes(dm, "lamina_layer"));
  Mesh gathered;
  std::vector<int> back;
  ASSERT_EQ(dmplex_to_mesh(rebuilt, &gathered, &back), 0);
  if (comm_rank() == 0) {
    ASSERT_EQ(back.size(), static_cast<std::size_t>(gathered.num_tet_slots()));
    for (Index t = 0; t < gathered.num_tet_slots(); ++t) EXPECT_EQ(back[t], layer_at(gathered, t)) << "tet " << t;
  }
  DMDestroy(&rebuilt);
  DMDestroy(&dm);
}

TEST(PlexDistributed, ParallelH5WriteReadsBackOnRankZero) {
  const Mesh box = generate_box(3);
  DM dm = distributed_box(box);
  const std::string path = std::string(LAMINA_BINARY_DIR) + "/tests/plex_distributed_box.h5";
  ASSERT_EQ(write_dmplex_h5(dm, path), 0);
  DM loaded = nullptr;
  ASSERT_EQ(read_dmplex_h5(PETSC_COMM_WORLD, path, &loaded), 0);
  EXPECT_EQ(test::check_dm(loaded), 0);
  EXPECT_EQ(test::global_stratum_sizes(loaded, "Face Sets"), test::global_stratum_sizes(dm, "Face Sets"));
  Mesh gathered;
  ASSERT_EQ(dmplex_to_mesh(loaded, &gathered), 0);
  if (comm_rank() == 0) {
    EXPECT_EQ(test::canonical_difference(gathered, box), "");
    std::remove(path.c_str());
    std::remove((path.substr(0, path.size() - 3) + ".xmf").c_str());
  }
  DMDestroy(&loaded);
  DMDestroy(&dm);
}

}  // namespace
}  // namespace lamina::plex
