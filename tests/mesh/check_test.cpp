// Tests of the validity checker: a valid mesh, then one test per defect, each
// asserting that the report lists exactly the offending entity.
#include "mesh/check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mesh/generate.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"

namespace lamina {
namespace {

using Faces = std::vector<FaceLink>;
using Ids = std::vector<Index>;
using Edges = std::vector<std::array<Index, 2>>;

int unit_tag(const Vec3&) { return 1; }

// Adds a boundary triangle on every open face (core helper) after building
// adjacency.
void close(Mesh& m) {
  m.build_adjacency();
  close_boundary(m, unit_tag);
}

// The unit corner tet (positive) with its 4 outward boundary triangles.
Mesh single_tet() {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0, 0, 1});
  m.add_tet(0, 1, 2, 3);
  close(m);
  return m;
}

// The triangle lying on face i of tet t (after build_adjacency).
Index tri_on(const Mesh& m, Index t, int i) {
  FaceLink l = m.tet2tets[4 * t + i];
  return link_is_tri(l) ? link_tri_index(l) : kInvalid;
}

// A live tet of a box all of whose faces are internal.
Index interior_tet(const Mesh& m) {
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    bool inner = true;
    for (int i = 0; i < 4; ++i) inner = inner && link_is_tet(m.tet2tets[4 * t + i]);
    if (inner) return t;
  }
  return kInvalid;
}

// A live tet of the unit box none of whose vertices is on the boundary.
Index deep_tet(const Mesh& m) {
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    bool deep = true;
    for (int j = 0; j < 4; ++j)
      for (double x : m.point(m.tet2verts[4 * t + j])) deep = deep && x > 1e-9 && x < 1 - 1e-9;
    if (deep) return t;
  }
  return kInvalid;
}

bool mentions(const ValidityReport& r, const std::string& text) {
  return r.summary().find(text) != std::string::npos;
}

Edges tri_edges(const Mesh& m, Index k) {
  Edges e;
  for (int j = 0; j < 3; ++j) {
    Index a = m.tri2verts[3 * k + j], b = m.tri2verts[3 * k + (j + 1) % 3];
    e.push_back({std::min(a, b), std::max(a, b)});
  }
  std::sort(e.begin(), e.end());
  return e;
}

TEST(Check, SingleTetIsValid) {
  Mesh m = single_tet();
  ASSERT_EQ(m.num_tris(), 4);
  ValidityReport r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.num_problems(), 0u);
  EXPECT_EQ(r.summary(), "valid");
}

TEST(Check, BoxIsValid) {
  Mesh m = generate_box(10);
  ASSERT_EQ(m.num_live_tets(), 6000);
  ValidityReport r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
  for (const auto& kc : r.counts()) EXPECT_EQ(kc.second, 0u) << kc.first;
}

TEST(Check, InvertedTet) {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0, 0, 1});
  m.add_tet(0, 2, 1, 3);
  close(m);  // triangles follow the tet's (inverted) faces: only the sign is wrong
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.nonpositive_tets, Ids{0});
  EXPECT_EQ(r.num_problems(), 1u) << r.summary();
  EXPECT_TRUE(mentions(r, "tet 0 (v 0 2 1 3)")) << r.summary();
}

TEST(Check, InvertedInteriorTetOfBox) {
  Mesh m = generate_box(3);
  Index t = interior_tet(m);
  ASSERT_NE(t, kInvalid);
  std::swap(m.tet2verts[4 * t], m.tet2verts[4 * t + 1]);
  m.build_adjacency();  // local faces 0 and 1 swapped: relink
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.nonpositive_tets, Ids{t});
  EXPECT_EQ(r.num_problems(), 1u) << r.summary();
  EXPECT_TRUE(mentions(r, "tet " + std::to_string(t))) << r.summary();
}

TEST(Check, ZeroVolumeTet) {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({1, 1, 0});  // coplanar
  m.add_tet(0, 1, 2, 3);
  close(m);
  ASSERT_EQ(orient3d_sign(m.point(0), m.point(1), m.point(2), m.point(3)), 0);
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.nonpositive_tets, Ids{0});
  EXPECT_EQ(r.num_problems(), 1u) << r.summary();
}

TEST(Check, NearlyFlatTetDecidedExactly) {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0.25, 0.25, 1e-300});  // tiny but positive height
  m.add_tet(0, 1, 2, 3);
  close(m);
  EXPECT_TRUE(check_mesh(m).ok());
  m.vert2coords[11] = -1e-300;
  EXPECT_EQ(check_mesh(m).nonpositive_tets, Ids{0});
}

TEST(Check, AsymmetricLink) {
  Mesh m = generate_box(2);
  Index t = interior_tet(m);
  if (t == kInvalid) t = 0;
  // Find a tet link of t, then redirect it to an unrelated tet half-face.
  int i = 0;
  while (!link_is_tet(m.tet2tets[4 * t + i])) ++i;
  FaceLink old = m.tet2tets[4 * t + i];
  FaceLink other = kNoLink;
  for (FaceLink f = 0; f < static_cast<FaceLink>(m.tet2tets.size()); ++f)
    if (link_tet(f) != t && f != old && link_is_tet(m.tet2tets[f])) other = f;
  ASSERT_NE(other, kNoLink);
  m.tet2tets[4 * t + i] = other;
  ValidityReport r = check_mesh(m);
  Faces want{4 * t + i, old};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(r.asymmetric_faces, want);
  EXPECT_EQ(r.num_problems(), 2u) << r.summary();
  EXPECT_TRUE(mentions(r, "face " + std::to_string(t) + ":" + std::to_string(i))) << r.summary();
}

TEST(Check, SelfLinkIsAsymmetric) {
  Mesh m = single_tet();
  Index k = tri_on(m, 0, 2);
  m.tet2tets[2] = 2;  // face 0:2 claims to be its own neighbour
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.asymmetric_faces, Faces{2});
  EXPECT_EQ(r.bad_tri_links, Ids{k});  // the triangle no longer linked back
}

TEST(Check, ClearedLinkOnInternalFace) {
  Mesh m = generate_box(2);
  Index t = interior_tet(m);
  ASSERT_NE(t, kInvalid);
  FaceLink other = m.tet2tets[4 * t];
  m.tet2tets[4 * t] = kNoLink;
  ValidityReport r = check_mesh(m);
  Faces want{4 * t, other};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(r.asymmetric_faces, want);
  EXPECT_TRUE(r.unmatched_faces.empty());  // recomputed sharing is still right
  EXPECT_EQ(r.num_problems(), 2u) << r.summary();
}

TEST(Check, FaceSharedByThreeTets) {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0, 0, 1});
  m.add_vertex({1, 1, 1});
  m.add_vertex({0.6, 0.6, 0.6});
  m.add_tet(0, 1, 2, 3);
  m.add_tet(1, 2, 3, 4);
  m.add_tet(1, 2, 3, 5);
  for (Index t = 0; t < 3; ++t) {
    int shared = t == 0 ? 0 : 3;  // face {1,2,3}
    for (int i = 0; i < 4; ++i) {
      if (i == shared) continue;
      auto f = m.face_verts(t, i);
      m.add_tri(f[0], f[1], f[2], 1);
    }
  }
  m.build_adjacency();
  ValidityReport r = check_mesh(m);
  using Triples = std::vector<std::array<Index, 3>>;
  EXPECT_EQ(r.overshared_faces, (Triples{{1, 2, 3}}));
  EXPECT_TRUE(r.nonpositive_tets.empty());
  EXPECT_EQ(r.asymmetric_faces, (Faces{0, 7, 11}));  // left unlinked
  EXPECT_EQ(r.nonmanifold_edges, (Edges{{1, 2}, {1, 3}, {2, 3}}));  // 3 triangles each
  EXPECT_TRUE(r.unmatched_faces.empty());
  EXPECT_TRUE(mentions(r, "face (v 1 2 3)")) << r.summary();
}

TEST(Check, InternalFaceMissingItsNeighbour) {
  Mesh m = generate_box(3);
  Index t = deep_tet(m);  // so the hole touches the boundary nowhere
  ASSERT_NE(t, kInvalid);
  Faces hole;
  for (int i = 0; i < 4; ++i) hole.push_back(m.tet2tets[4 * t + i]);
  std::sort(hole.begin(), hole.end());
  m.remove_tet(t);
  m.build_vert2tet();
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.unmatched_faces, hole);
  EXPECT_EQ(r.asymmetric_faces, hole);  // still linked to the dead tet
  EXPECT_EQ(r.num_problems(), 8u) << r.summary();
  // The same faces are fine when allowed open (partition interface) and unlinked.
  CheckOptions options;
  options.open_face_ok.assign(m.tet2tets.size(), 0);
  for (FaceLink f : hole) {
    options.open_face_ok[f] = 1;
    m.tet2tets[f] = kNoLink;
  }
  r = check_mesh(m, options);
  EXPECT_TRUE(r.ok()) << r.summary();
  options.open_face_ok[hole[0]] = 0;
  EXPECT_EQ(check_mesh(m, options).unmatched_faces, Faces{hole[0]});
}

TEST(Check, TriangleOnInternalFace) {
  Mesh m = generate_box(2);
  Index t = interior_tet(m);
  if (t == kInvalid) t = 0;
  int i = 0;
  while (!link_is_tet(m.tet2tets[4 * t + i])) ++i;
  auto f = m.face_verts(t, i);
  Index k = m.add_tri(f[0], f[1], f[2], 9);
  m.build_adjacency();
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.multiply_matched_tris, Ids{k});
  EXPECT_TRUE(r.unmatched_tris.empty());
  EXPECT_TRUE(r.asymmetric_faces.empty());
  EXPECT_TRUE(r.bad_tri_links.empty());
  EXPECT_TRUE(mentions(r, "tri " + std::to_string(k))) << r.summary();
}

TEST(Check, InwardTriangle) {
  Mesh m = single_tet();
  Index k = tri_on(m, 0, 1);
  std::swap(m.tri2verts[3 * k + 1], m.tri2verts[3 * k + 2]);
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.inward_tris, Ids{k});
  EXPECT_EQ(r.misoriented_edges, tri_edges(m, k));  // its neighbours run the same way
  EXPECT_TRUE(r.nonmanifold_edges.empty());
  EXPECT_EQ(r.num_problems(), 4u) << r.summary();
  EXPECT_TRUE(mentions(r, "tri " + std::to_string(k))) << r.summary();
}

TEST(Check, MissingTriangleOpensTheBoundary) {
  Mesh m = single_tet();
  Index last = m.num_tris() - 1;
  FaceLink f = m.tri2face[last];
  Edges edges = tri_edges(m, last);
  m.tri2verts.resize(3 * last);
  m.tri2tag.resize(last);
  m.tri2face.resize(last);
  m.build_adjacency();
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.unmatched_faces, Faces{f});
  EXPECT_EQ(r.nonmanifold_edges, edges);
  EXPECT_EQ(r.num_problems(), 4u) << r.summary();
  EXPECT_TRUE(mentions(r, "face 0:" + std::to_string(link_face(f)))) << r.summary();
}

TEST(Check, DuplicatedTriangle) {
  Mesh m = single_tet();
  Index k = m.add_tri(m.tri2verts[0], m.tri2verts[1], m.tri2verts[2], 1);
  m.build_adjacency();
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.multiply_matched_tris, Ids{k});
  EXPECT_EQ(r.nonmanifold_edges, tri_edges(m, 0));  // 3 triangles per edge
  EXPECT_EQ(r.num_problems(), 4u) << r.summary();
}

TEST(Check, UnreferencedVertex) {
  Mesh m = single_tet();
  Index v = m.add_vertex({5, 5, 5});
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.unreferenced_verts, Ids{v});
  EXPECT_EQ(r.num_problems(), 1u) << r.summary();
  EXPECT_TRUE(mentions(r, "vertex " + std::to_string(v))) << r.summary();
  CheckOptions options;
  options.allow_unreferenced_vertices = true;
  EXPECT_TRUE(check_mesh(m, options).ok());
}

TEST(Check, DuplicateTet) {
  Mesh m = single_tet();
  Index t = m.add_tet(1, 2, 0, 3);  // same vertex set, other (even) order
  m.build_adjacency();
  ValidityReport r = check_mesh(m);
  using Pairs = std::vector<std::array<Index, 2>>;
  EXPECT_EQ(r.duplicate_tets, (Pairs{{0, t}}));
  EXPECT_EQ(r.multiply_matched_tris, (Ids{0, 1, 2, 3}));  // now on internal faces
  EXPECT_TRUE(r.nonpositive_tets.empty());
  EXPECT_TRUE(mentions(r, "tet " + std::to_string(t) + " (v 1 2 0 3)")) << r.summary();
}

TEST(Check, OutOfRangeVertexIds) {
  Mesh m = single_tet();
  m.tet2verts[3] = 99;
  m.tri2verts[4] = -7;
  ValidityReport r;
  ASSERT_NO_THROW(r = check_mesh(m));
  EXPECT_EQ(r.bad_vertex_ids, Ids{0});
  EXPECT_EQ(r.bad_tri_vertex_ids, Ids{1});
  EXPECT_TRUE(mentions(r, "tet 0 (v 0 1 2 99)")) << r.summary();
}

TEST(Check, WrongVert2tet) {
  Mesh m = generate_box(2);
  Index v = m.tet2verts[0];
  Index t = 0;
  while (m.local_vertex(t, v) >= 0) ++t;
  m.vert2tet[v] = t;
  Index w = v == 0 ? 1 : 0;
  m.vert2tet[w] = 1 << 30;  // out of range: reported, not read
  ValidityReport r = check_mesh(m);
  Ids want{v, w};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(r.bad_vert2tet, want);
  EXPECT_EQ(r.num_problems(), 2u) << r.summary();
  EXPECT_TRUE(mentions(r, "vertex " + std::to_string(v))) << r.summary();
}

TEST(Check, DeadSlotsSkippedButLinksToThemReported) {
  Mesh m = single_tet();
  Index dead = m.add_tet(0, 1, 2, 3);
  m.remove_tet(dead);
  m.build_vert2tet();
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  FaceLink f = m.tet2tets[1];
  Index k = link_tri_index(f);
  m.tet2tets[1] = link_tet_face(dead, 1);
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.asymmetric_faces, Faces{1});
  EXPECT_EQ(r.bad_tri_links, Ids{k});
}

TEST(Check, InconsistentArraySizesDoNotCrash) {
  Mesh m = single_tet();
  m.tet2tets.resize(2);
  m.tri2face.resize(1);
  m.vert2tet.resize(3);
  ValidityReport r;
  ASSERT_NO_THROW(r = check_mesh(m));
  // 0:2 and 0:3 have no slot; 0:1 is on triangle 1, which has no tri2face slot.
  EXPECT_EQ(r.asymmetric_faces, (Faces{1, 2, 3}));
  EXPECT_EQ(r.bad_vert2tet, Ids{3});
  EXPECT_EQ(r.size_mismatches.size(), 3u);
  EXPECT_TRUE(mentions(r, "tet2tets has 2 entries, expected 4")) << r.summary();
  for (Index k = 1; k < 4; ++k)
    EXPECT_TRUE(std::binary_search(r.bad_tri_links.begin(), r.bad_tri_links.end(), k));
}

TEST(Check, TriangleOnNoFace) {
  Mesh m = single_tet();
  Index v = m.add_vertex({3, 3, 3});
  Index k = m.add_tri(0, 1, v, 2);
  m.build_adjacency();
  CheckOptions options;
  options.check_boundary = false;
  options.allow_unreferenced_vertices = true;
  ValidityReport r = check_mesh(m, options);
  EXPECT_EQ(r.unmatched_tris, Ids{k});
  EXPECT_EQ(r.num_problems(), 1u) << r.summary();
}

TEST(Check, GarbageLinksAndIdsDoNotCrash) {
  Mesh m = generate_box(2);
  std::uint32_t state = 12345;
  auto next = [&state]() {
    state = state * 1664525u + 1013904223u;
    return state;
  };
  const Index extremes[] = {std::numeric_limits<Index>::min(), std::numeric_limits<Index>::max(), -2, -1, 0};
  auto garbage = [&]() {
    std::uint32_t x = next();
    return x % 4 == 0 ? extremes[(x >> 8) % 5] : static_cast<Index>(x);
  };
  for (FaceLink& l : m.tet2tets) l = garbage();
  for (FaceLink& l : m.tri2face) l = garbage();
  for (Index& t : m.vert2tet) t = garbage();
  for (std::size_t j = 1; j < m.tet2verts.size(); j += 7) m.tet2verts[j] = garbage();
  ValidityReport r;
  ASSERT_NO_THROW(r = check_mesh(m));
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.asymmetric_faces.empty());
  EXPECT_FALSE(r.bad_vertex_ids.empty());
  EXPECT_NE(r.summary().find("invalid mesh"), std::string::npos);
}

TEST(Check, SummaryListsAtMostMaxList) {
  Mesh m = generate_box(2);
  for (Index t = 0; t < m.num_tet_slots(); ++t) std::swap(m.tet2verts[4 * t], m.tet2verts[4 * t + 1]);
  m.build_adjacency();
  ValidityReport r = check_mesh(m);
  EXPECT_EQ(r.nonpositive_tets.size(), static_cast<std::size_t>(m.num_tet_slots()));
  std::string s = r.summary(3);
  EXPECT_NE(s.find("nonpositive_tets: 48"), std::string::npos) << s;
  EXPECT_NE(s.find("... and 45 more"), std::string::npos) << s;
  EXPECT_EQ(s.find("tet 3 "), std::string::npos) << s;
}

// A prism recorded over three positive tets, its top vertex over vertex 0
// moved to (0, 0.9, 0.5): the tets are fine, one corner of the prism is
// inverted. The checker names the record; the same prism unsheared passes.
TEST(Check, HybridPrismWithAnInvertedCorner) {
  for (bool sheared : {false, true}) {
    Mesh m;
    for (double z : {0.0, 1.0}) {
      m.add_vertex({0, 0, z});
      m.add_vertex({1, 0, z});
      m.add_vertex({0, 1, z});
    }
    if (sheared) m.set_point(3, {0, 0.9, 0.5});
    const Index parts[3][4] = {{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}};
    Index ids[3];
    for (int k = 0; k < 3; ++k) {
      ASSERT_GT(orient3d_sign(m.point(parts[k][0]), m.point(parts[k][1]), m.point(parts[k][2]), m.point(parts[k][3])), 0);
      ids[k] = m.add_tet(parts[k][0], parts[k][1], parts[k][2], parts[k][3], 1);
    }
    m.build_adjacency();
    close_boundary(m, [](const Vec3&) { return Index{1}; });
    const Index verts[6] = {0, 1, 2, 3, 4, 5};
    record_hybrid(m, HybridType::Prism, verts, ids, 1);
    const ValidityReport r = check_mesh(m);
    if (!sheared) {
      EXPECT_TRUE(r.ok()) << r.summary();
      continue;
    }
    EXPECT_EQ(r.inverted_hybrid_corners, std::vector<Index>{0});
    EXPECT_EQ(r.num_problems(), 1u) << r.summary();
    EXPECT_NE(r.summary().find("inverted_hybrid_corners"), std::string::npos) << r.summary();
  }
}

}  // namespace
}  // namespace lamina
