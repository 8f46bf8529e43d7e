// Mesh <-> DMPlex conversion on one rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/predicates.hpp"
#include "plex/local.hpp"
#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

// m as a DMPlex (PETSc's checks must pass) and back.
Mesh checked_round_trip(const Mesh& m) {
  DM dm = nullptr;
  Mesh back;
  EXPECT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, m, &dm), 0);
  EXPECT_EQ(test::check_dm(dm), 0);
  EXPECT_EQ(dmplex_to_mesh(dm, &back), 0);
  DMDestroy(&dm);
  return back;
}

TEST(PlexConvert, BoxRoundTripIsExact) {
  const Mesh box = generate_box(4);
  DM dm = nullptr;
  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, box, &dm), 0);
  PetscInt cStart, cEnd, vStart, vEnd;
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd);
  EXPECT_EQ(cEnd - cStart, box.num_live_tets());
  EXPECT_EQ(vEnd - vStart, box.num_verts());
  EXPECT_EQ(test::check_dm(dm), 0);

  Mesh back;
  ASSERT_EQ(dmplex_to_mesh(dm, &back), 0);
  DMDestroy(&dm);
  // Vertex order is the global vertex number, i.e. the original order.
  EXPECT_EQ(back.vert2coords, box.vert2coords);
  EXPECT_EQ(test::canonical_difference(back, box), "");
  // Exactly the same content (tet vertex order included) but the tag names,
  // which a DM does not carry.
  Mesh unnamed = box;
  unnamed.region_names.clear();
  unnamed.surface_names.clear();
  std::string why;
  EXPECT_TRUE(back.same_content(unnamed, &why)) << why;
  const ValidityReport report = check_mesh(back);
  EXPECT_TRUE(report.ok()) << report.summary();
}

// A tet whose floating-point determinant is negative (-1.4e-17) though it
// is positive in exact arithmetic: the conversion back must not flip it.
TEST(PlexConvert, AThinTetKeepsItsExactOrientation) {
  Mesh m;
  m.add_vertex({0.39837051216532393, 0.19035710899955932, 0.59699075038410954});
  m.add_vertex({0.88842031245570918, 0.37060545027006264, 0.038438150678162898});
  m.add_vertex({0.28326488067922861, 0.88530455675050668, 0.26177481299450028});
  m.add_vertex({0.65118709764054739, 0.29773995609095116, 0.29972861807471912});
  ASSERT_GT(orient3d_sign(m.point(0), m.point(1), m.point(2), m.point(3)), 0);
  // Each of the 12 even orderings: the DM's closure order follows the input's.
  const int even[12][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 0, 3, 2}, {1, 2, 0, 3}, {1, 3, 2, 0},
                           {2, 0, 1, 3}, {2, 1, 3, 0}, {2, 3, 0, 1}, {3, 0, 2, 1}, {3, 1, 0, 2}, {3, 2, 1, 0}};
  for (const auto& o : even) {
    Mesh one = m;
    one.add_tet(o[0], o[1], o[2], o[3], 1);
    one.build_adjacency();
    close_boundary(one, [](const Vec3&) { return Index{1}; });
    DM dm = nullptr;
    ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, one, &dm), 0);
    Mesh back;
    ASSERT_EQ(dmplex_to_mesh(dm, &back), 0);
    DMDestroy(&dm);
    ASSERT_EQ(back.num_live_tets(), 1);
    const Index* t = back.tet(0);
    EXPECT_GT(orient3d_sign(back.point(t[0]), back.point(t[1]), back.point(t[2]), back.point(t[3])), 0)
        << "input order " << o[0] << o[1] << o[2] << o[3];
  }
}

// 2,000 tets round one edge: its ends have 2,000 edges. Labelling faces through
// DMPlexGetFullJoin needed work arrays of the support size to the depth and
// failed to allocate them.
TEST(PlexConvert, AVertexOfThousandsOfEdgesConverts) {
  constexpr int n = 2000;
  Mesh m;
  const Index top = m.add_vertex({0, 0, 1}), bottom = m.add_vertex({0, 0, -1});
  for (int i = 0; i < n; ++i) m.add_vertex({std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0});
  for (int i = 0; i < n; ++i) {
    Index r0 = 2 + i, r1 = 2 + (i + 1) % n;
    if (orient3d_sign(m.point(top), m.point(bottom), m.point(r0), m.point(r1)) < 0) std::swap(r0, r1);
    m.add_tet(top, bottom, r0, r1, 1);
  }
  m.build_adjacency();
  close_boundary(m, [](const Vec3& c) { return Index{c[2] > 0 ? 1 : 2}; });
  ASSERT_TRUE(check_mesh(m).ok());
  EXPECT_EQ(test::canonical_difference(checked_round_trip(m), m), "");
}

TEST(PlexConvert, VertexRefsAndFeatureEdgesRoundTrip) {
  const Mesh box = test::decorated_box(3);
  ASSERT_EQ(box.num_edges(), 12 * 3);
  DM dm = nullptr;
  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, box, &dm), 0);
  const auto edge_sets = test::global_stratum_sizes(dm, "Edge Sets");
  EXPECT_EQ(edge_sets.size(), 3u);
  for (const auto& [tag, n] : edge_sets) EXPECT_EQ(n, 4 * 3) << "Edge Sets " << tag;
  Mesh back;
  ASSERT_EQ(dmplex_to_mesh(dm, &back), 0);
  DMDestroy(&dm);
  EXPECT_EQ(back.vert2ref, box.vert2ref);
  EXPECT_EQ(test::canonical_difference(back, box), "");
  // Edges come back lower vertex first, as decorated_box stores them.
  Mesh unnamed = box;
  unnamed.region_names.clear();
  unnamed.surface_names.clear();
  std::string why;
  EXPECT_TRUE(back.same_content(unnamed, &why)) << why;
}

TEST(PlexConvert, LabelsCarryTags) {
  Mesh box = generate_box(3);
  for (Index t = 0; t < box.num_tet_slots(); ++t) box.tet2tag[t] = 10 + t % 3;
  DM dm = nullptr;
  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, box, &dm), 0);
  const auto faces = test::global_stratum_sizes(dm, "Face Sets");
  const auto cells = test::global_stratum_sizes(dm, "Cell Sets");
  const auto tri_counts = test::tri_tag_counts(box);
  ASSERT_EQ(faces.size(), tri_counts.size());
  for (const auto& [tag, n] : tri_counts) EXPECT_EQ(faces.at(tag), n) << "Face Sets " << tag;
  ASSERT_EQ(cells.size(), 3u);
  Index total = 0;
  for (const auto& [tag, n] : cells) total += n;
  EXPECT_EQ(total, box.num_live_tets());
  // Labelled faces are faces (height 1).
  DMLabel label;
  DMGetLabel(dm, "Face Sets", &label);
  IS is;
  DMLabelGetStratumIS(label, 1, &is);
  PetscInt n;
  const PetscInt* pts;
  ISGetLocalSize(is, &n);
  ISGetIndices(is, &pts);
  PetscInt fStart, fEnd;
  DMPlexGetHeightStratum(dm, 1, &fStart, &fEnd);
  for (PetscInt k = 0; k < n; ++k) EXPECT_TRUE(pts[k] >= fStart && pts[k] < fEnd);
  ISRestoreIndices(is, &pts);
  ISDestroy(&is);

  Mesh back;
  ASSERT_EQ(dmplex_to_mesh(dm, &back), 0);
  DMDestroy(&dm);
  EXPECT_EQ(test::canonical_difference(back, box), "");
}

// The boundary-layer index as the cell label "lamina_layer": set where a tet
// has one (>= 0), read back per tet; no label without an index.
TEST(PlexConvert, LayerIndexIsACellLabel) {
  const Mesh box = generate_box(3);
  std::vector<int> layers(box.num_tet_slots());
  for (Index t = 0; t < box.num_tet_slots(); ++t) layers[t] = t % 4 - 1;
  DM dm = nullptr;
  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, box, &dm, &layers), 0);
  const auto strata = test::global_stratum_sizes(dm, "lamina_layer");
  ASSERT_EQ(strata.size(), 3u);
  Index labelled = 0;
  for (const auto& [value, n] : strata) labelled += n;
  EXPECT_EQ(labelled, static_cast<Index>(std::count_if(layers.begin(), layers.end(), [](int l) { return l >= 0; })));
  Mesh back;
  std::vector<int> back_layers;
  ASSERT_EQ(dmplex_to_mesh(dm, &back, &back_layers), 0);
  DMDestroy(&dm);
  EXPECT_EQ(test::canonical_difference(back, box), "");
  EXPECT_EQ(back_layers, layers);  // serial: the cells keep the tet order

  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, box, &dm), 0);
  PetscBool has = PETSC_TRUE;
  DMHasLabel(dm, "lamina_layer", &has);
  EXPECT_FALSE(has);
  back_layers.assign(3, 7);
  ASSERT_EQ(dmplex_to_mesh(dm, &back, &back_layers), 0);
  DMDestroy(&dm);
  EXPECT_TRUE(back_layers.empty());
}

TEST(PlexConvert, SplitTetRoundTrip) {
  Mesh box = generate_box(2);
  const Index before = box.num_live_tets();
  test::split_tet(box, 0);  // tet 0 has a boundary face
  box.build_adjacency();
  ASSERT_TRUE(check_mesh(box).ok()) << check_mesh(box).summary();
  const Mesh back = checked_round_trip(box);
  EXPECT_EQ(back.num_live_tets(), before + 3);
  EXPECT_EQ(test::canonical_difference(back, box), "");
}

TEST(PlexConvert, SerialExtractAndRebuild) {
  const Mesh box = test::decorated_box(3);
  DM dm = nullptr, rebuilt = nullptr;
  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, box, &dm), 0);
  PartitionInterior part;
  ASSERT_EQ(extract_partition_interior(dm, &part), 0);
  // One rank: no interface, nothing frozen, global numbers are the original ones.
  EXPECT_EQ(std::count(part.tet2frozen.begin(), part.tet2frozen.end(), 1), 0);
  EXPECT_EQ(std::count(part.face2interface.begin(), part.face2interface.end(), 1), 0);
  for (Index v = 0; v < part.mesh.num_verts(); ++v) EXPECT_EQ(part.vert2global[v], v);
  EXPECT_EQ(test::canonical_difference(part.mesh, box), "");
  test::split_tet(part.mesh, 5);
  part.vert2global.push_back(-1);
  ASSERT_EQ(rebuild_distributed(PETSC_COMM_SELF, part, &rebuilt), 0);
  EXPECT_EQ(test::check_dm(rebuilt), 0);
  Mesh back;
  ASSERT_EQ(dmplex_to_mesh(rebuilt, &back), 0);
  EXPECT_EQ(test::canonical_difference(back, part.mesh), "");
  EXPECT_EQ(back.num_verts(), box.num_verts() + 1);
  DM moved = nullptr;
  ASSERT_EQ(repartition(rebuilt, &moved), 0);
  EXPECT_EQ(moved, rebuilt);  // nothing to move on one rank
  DMDestroy(&moved);
  DMDestroy(&rebuilt);
  DMDestroy(&dm);
}

TEST(PlexConvert, TriangleOffTheMeshIsAnError) {
  Mesh box = generate_box(2);
  // Three vertices that do not span a face: the corners (0,0,0), (1,0,0), (0,1,1).
  Index v0 = kInvalid, v1 = kInvalid, v2 = kInvalid;
  for (Index v = 0; v < box.num_verts(); ++v) {
    const Vec3 p = box.point(v);
    if (p == Vec3{0, 0, 0}) v0 = v;
    if (p == Vec3{1, 0, 0}) v1 = v;
    if (p == Vec3{0, 1, 1}) v2 = v;
  }
  ASSERT_NE(v2, kInvalid);
  box.tri2verts.insert(box.tri2verts.end(), {v0, v1, v2});
  box.tri2tag.push_back(9);
  DM dm = nullptr;
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = mesh_to_dmplex(PETSC_COMM_SELF, box, &dm);
  PetscPopErrorHandler();
  EXPECT_NE(ierr, 0);
  DMDestroy(&dm);
}

// Our face and edge numbering (detail::build_interpolated_tets, which
// mesh_to_dmplex uses) gives the very DM PETSc's interpolation gives: the
// same points, cones, cone orientations and cell types.
std::string interpolation_difference(const Mesh& m) {
  std::vector<PetscInt> cells;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const Index* v = m.tet(t);
    cells.insert(cells.end(), {v[1], v[0], v[2], v[3]});
  }
  const PetscInt nc = static_cast<PetscInt>(cells.size() / 4), nv = m.num_verts();
  DM ref = nullptr, ours = nullptr;
  EXPECT_EQ(DMPlexCreateFromCellListPetsc(PETSC_COMM_SELF, 3, nc, nv, 4, PETSC_TRUE, cells.data(), 3,
                                          m.vert2coords.data(), &ref), 0);
  EXPECT_EQ(DMCreate(PETSC_COMM_SELF, &ours), 0);
  EXPECT_EQ(DMSetType(ours, DMPLEX), 0);
  EXPECT_EQ(DMSetDimension(ours, 3), 0);
  EXPECT_EQ(detail::build_interpolated_tets(ours, nc, nv, cells.data()), 0);
  EXPECT_EQ(DMPlexBuildCoordinatesFromCellList(ours, 3, m.vert2coords.data()), 0);
  EXPECT_EQ(test::check_dm(ours), 0);
  PetscInt a0, a1, b0, b1;
  DMPlexGetChart(ref, &a0, &a1);
  DMPlexGetChart(ours, &b0, &b1);
  std::string diff;
  if (a0 != b0 || a1 != b1) diff = "charts differ";
  for (PetscInt p = a0; diff.empty() && p < a1; ++p) {
    PetscInt na, nb;
    const PetscInt *ca, *cb, *oa, *ob;
    DMPolytopeType ta, tb;
    DMPlexGetConeSize(ref, p, &na);
    DMPlexGetConeSize(ours, p, &nb);
    DMPlexGetCone(ref, p, &ca);
    DMPlexGetCone(ours, p, &cb);
    DMPlexGetConeOrientation(ref, p, &oa);
    DMPlexGetConeOrientation(ours, p, &ob);
    DMPlexGetCellType(ref, p, &ta);
    DMPlexGetCellType(ours, p, &tb);
    bool same = na == nb && ta == tb;
    for (PetscInt i = 0; same && i < na; ++i) same = ca[i] == cb[i] && oa[i] == ob[i];
    if (!same) diff = "point " + std::to_string(p) + " differs";
  }
  DMDestroy(&ref);
  DMDestroy(&ours);
  return diff;
}

TEST(PlexConvert, OwnInterpolationIsPetscInterpolation) {
  EXPECT_EQ(interpolation_difference(generate_box(3)), "");
  SphereCaseOptions o;
  o.n = 6;
  EXPECT_EQ(interpolation_difference(generate_sphere_in_box(o)), "");  // curved, mixed tet orientations
}

}  // namespace
}  // namespace lamina::plex
