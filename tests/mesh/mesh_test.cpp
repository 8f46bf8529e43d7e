// Mesh core: building, adjacency, walks, free list, compaction, comparison.
#include "mesh/mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "base/error.hpp"
#include "mesh/generate.hpp"

using namespace lamina;

namespace {

// Every link must point back, between faces with the same vertex set.
void expect_symmetric(const Mesh& m) {
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i) {
      FaceLink l = m.mirror(t, i);
      ASSERT_NE(l, kNoLink) << "tet " << t << " face " << i;
      auto f = m.face_verts(t, i);
      std::set<Index> fs(f.begin(), f.end());
      if (link_is_tet(l)) {
        ASSERT_EQ(m.mirror(link_tet(l), link_face(l)), link_tet_face(t, i));
        auto g = m.face_verts(link_tet(l), link_face(l));
        EXPECT_EQ(fs, std::set<Index>(g.begin(), g.end()));
      } else {
        Index k = link_tri_index(l);
        ASSERT_EQ(m.tri2face[k], link_tet_face(t, i));
        EXPECT_EQ(fs, std::set<Index>(m.tri(k), m.tri(k) + 3));
      }
    }
  }
}

Mesh single_tet() {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0, 0, 1});
  m.add_tet(0, 1, 2, 3, 1);
  for (int i = 0; i < 4; ++i) {
    auto f = m.face_verts(0, i);
    m.add_tri(f[0], f[1], f[2], 10 + i);
  }
  m.build_adjacency();
  return m;
}

}  // namespace

TEST(Mesh, FaceVertsAreOutward) {
  Mesh m = single_tet();
  ASSERT_GT(tet_volume(m, 0), 0);
  // The outward face must see the opposite vertex on its negative side.
  for (int i = 0; i < 4; ++i) {
    auto f = m.face_verts(0, i);
    Mesh probe;
    for (Index v : {f[0], f[1], f[2], m.tet(0)[i]}) probe.add_vertex(m.point(v));
    probe.add_tet(0, 1, 2, 3);
    EXPECT_LT(tet_volume(probe, 0), 0) << "face " << i;
  }
}

TEST(Mesh, SingleTetLinksItsTriangles) {
  Mesh m = single_tet();
  expect_symmetric(m);
  for (Index k = 0; k < 4; ++k) EXPECT_TRUE(link_is_tet(m.tri2face[k]));
  EXPECT_EQ(m.ball(0).size(), 1u);
  EXPECT_EQ(m.shell(0, 1).size(), 1u);
}

TEST(Mesh, BoxCountsAndAdjacency) {
  const int n = 4;
  Mesh m = generate_box(n);
  EXPECT_EQ(m.num_verts(), (n + 1) * (n + 1) * (n + 1));
  EXPECT_EQ(m.num_live_tets(), 6 * n * n * n);
  EXPECT_EQ(m.num_tris(), 6 * 2 * n * n);
  for (Index t = 0; t < m.num_tet_slots(); ++t) EXPECT_GT(tet_volume(m, t), 0);
  expect_symmetric(m);
  double vol = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) vol += tet_volume(m, t);
  EXPECT_NEAR(vol, 1.0, 1e-12);
  std::set<Index> tags(m.tri2tag.begin(), m.tri2tag.end());
  EXPECT_EQ(tags, (std::set<Index>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(m.surface_names.at(1), "xmin");
}

TEST(Mesh, BallAndShellMatchBruteForce) {
  Mesh m = generate_box(3);
  for (Index v = 0; v < m.num_verts(); ++v) {
    auto b = m.ball(v);
    std::set<Index> expect;
    for (Index t = 0; t < m.num_tet_slots(); ++t)
      if (m.local_vertex(t, v) >= 0) expect.insert(t);
    EXPECT_EQ(std::set<Index>(b.begin(), b.end()), expect) << "vertex " << v;
    EXPECT_EQ(b.size(), expect.size()) << "ball has duplicates";
  }
  // Interior lattice vertex of a Kuhn mesh: 24 tets.
  Index centre = 1 + 4 * (1 + 4 * 1);
  EXPECT_EQ(m.ball(centre).size(), 24u);
  for (Index t = 0; t < m.num_tet_slots(); t += 7)
    for (auto& e : kEdgeVerts) {
      Index a = m.tet(t)[e[0]], b = m.tet(t)[e[1]];
      auto s = m.shell(a, b);
      std::set<Index> expect;
      for (Index u = 0; u < m.num_tet_slots(); ++u)
        if (m.local_vertex(u, a) >= 0 && m.local_vertex(u, b) >= 0) expect.insert(u);
      EXPECT_EQ(std::set<Index>(s.begin(), s.end()), expect);
    }
  EXPECT_TRUE(m.shell(0, m.num_verts() - 1).empty());
}

TEST(Mesh, FreeListReuseAndCompaction) {
  Mesh m = generate_box(2);
  const Index nt = m.num_live_tets();
  Index dead = 5;
  std::array<Index, 4> verts;
  std::copy_n(m.tet(dead), 4, verts.begin());
  m.remove_tet(dead);
  EXPECT_FALSE(m.tet_alive(dead));
  EXPECT_EQ(m.num_live_tets(), nt - 1);
  Index again = m.add_tet(verts[0], verts[1], verts[2], verts[3], 1);
  EXPECT_EQ(again, dead) << "free slot must be reused";
  EXPECT_EQ(m.num_tet_slots(), nt);
  m.build_adjacency();
  expect_symmetric(m);

  m.remove_tet(0);
  m.remove_tet(3);
  m.build_adjacency();
  Mesh before = m;
  std::vector<Index> v_old2new;
  auto old2new = m.compact(&v_old2new);
  EXPECT_EQ(m.num_tet_slots(), nt - 2);
  EXPECT_EQ(old2new[0], kInvalid);
  EXPECT_EQ(old2new[1], 0);
  EXPECT_EQ(old2new[4], 2);
  for (Index t = 0; t < before.num_tet_slots(); ++t) {
    if (!before.tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(m.tet(old2new[t])[i], v_old2new[before.tet(t)[i]]);
      FaceLink l = before.mirror(t, i), n = m.mirror(old2new[t], i);
      if (link_is_tet(l)) {
        EXPECT_EQ(n, link_tet_face(old2new[link_tet(l)], link_face(l)));
      }
    }
  }
  for (Index v = 0; v < m.num_verts(); ++v) EXPECT_GE(m.local_vertex(m.vert2tet[v], v), 0);
}

TEST(Mesh, BuildAdjacencyRejectsOutOfRangeIds) {
  Mesh m = single_tet();
  m.tet2verts[2] = 99;
  EXPECT_THROW(m.build_adjacency(), Error);
}

TEST(Mesh, BuildAdjacencyLeavesOversharedFacesUnlinked) {
  Mesh m = single_tet();
  m.add_vertex({0.3, 0.3, -1});
  m.add_vertex({0.3, 0.3, -2});
  // Two more tets on face (0,1,2): three tets share it.
  m.add_tet(0, 2, 1, 4);
  m.add_tet(0, 2, 1, 5);
  m.build_adjacency();
  EXPECT_EQ(m.mirror(1, 3), kNoLink);
  EXPECT_EQ(m.mirror(2, 3), kNoLink);
}

TEST(Mesh, SameContentIsOrderInsensitiveForElements) {
  Mesh a = generate_box(2), b = a;
  std::reverse(b.tri2verts.begin(), b.tri2verts.end());  // reverses vertex order too: different
  std::string why;
  EXPECT_FALSE(a.same_content(b, &why));
  EXPECT_FALSE(why.empty());
  Mesh c = a;
  // Swap two whole tets: same content.
  for (int i = 0; i < 4; ++i) std::swap(c.tet2verts[i], c.tet2verts[4 + i]);
  EXPECT_TRUE(a.same_content(c, &why)) << why;
  c.vert2coords[7] += 1e-16;
  EXPECT_FALSE(a.same_content(c));
}

TEST(Mesh, GenerationsDoNotLeakBetweenWalks) {
  Mesh m = generate_box(2);
  auto g1 = m.next_generation();
  m.mark(3, g1);
  auto g2 = m.next_generation();
  EXPECT_NE(g1, g2);
  EXPECT_FALSE(m.marked(3, g2));
  EXPECT_TRUE(m.marked(3, g1));
}

// remove_tri moves the last triangle into the freed slot; with tracking on
// it says so, in order, and take_tri_renames empties the record.
TEST(Mesh, RemoveTriRecordsRenamesWhenTracking) {
  Mesh m;
  for (int i = 0; i < 5; ++i) m.add_vertex({static_cast<double>(i), 0, 0});
  m.add_tri(0, 1, 2, 1);
  m.add_tri(1, 2, 3, 2);
  m.add_tri(2, 3, 4, 3);
  m.remove_tri(0);  // not tracking: nothing recorded
  EXPECT_TRUE(m.take_tri_renames().empty());
  EXPECT_EQ(m.tri2tag[0], 3);  // the last triangle moved to slot 0
  m.add_tri(0, 1, 4, 4);
  m.track_tri_renames(true);
  m.remove_tri(0);  // tri 2 (tag 4) -> 0
  m.remove_tri(1);  // the last one: no rename
  const auto renames = m.take_tri_renames();
  ASSERT_EQ(renames.size(), 1u);
  EXPECT_EQ(renames[0][0], 2);
  EXPECT_EQ(renames[0][1], 0);
  EXPECT_EQ(m.num_tris(), 1);
  EXPECT_EQ(m.tri2tag[0], 4);
  EXPECT_TRUE(m.take_tri_renames().empty());
}


// tet_edges and tet_vertex_graph against the edges of every live tet.
TEST(MeshEdges, TheEdgeListAndTheGraphHoldEveryTetEdgeOnce) {
  Mesh m = generate_box(3);
  m.remove_tet(0);  // a dead slot is skipped
  std::set<std::array<Index, 2>> expected;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const Index a = m.tet(t)[i], b = m.tet(t)[j];
        expected.insert({std::min(a, b), std::max(a, b)});
      }
  }
  const auto edges = tet_edges(m);
  const std::vector<std::array<Index, 2>> all(expected.begin(), expected.end());
  EXPECT_EQ(all, edges);
  const VertexGraph g = tet_vertex_graph(m);
  ASSERT_EQ(g.vert2first.size(), static_cast<std::size_t>(m.num_verts()) + 1);
  EXPECT_EQ(g.vert2nbr.size(), 2 * edges.size());
  for (Index v = 0; v < m.num_verts(); ++v)
    for (Index k = g.vert2first[v]; k < g.vert2first[v + 1]; ++k) {
      const Index w = g.vert2nbr[k];
      EXPECT_TRUE(expected.count({std::min(v, w), std::max(v, w)})) << v << " - " << w;
      if (k > g.vert2first[v]) {
        EXPECT_LT(g.vert2nbr[k - 1], w) << "vertex " << v << " not ascending";
      }
    }
}

TEST(MeshEdges, RenumberedSlotsFollowTheMapAndDropTheDead) {
  const std::vector<double> values{1, 2, 3, 4, 5, 6};      // 3 slots of 2
  const std::vector<Index> old2new{2, kInvalid, 0};       // slot 1 dropped
  const std::vector<double> out = renumbered_slots(values, 2, old2new, 3);
  EXPECT_EQ(out, (std::vector<double>{5, 6, 0, 0, 1, 2}));
  EXPECT_TRUE(renumbered_slots({}, 3, {}, 0).empty());
}
