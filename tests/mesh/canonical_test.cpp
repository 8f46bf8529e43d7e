// Canonical order: a mesh and a reshuffled copy (vertices permuted, tets,
// triangles and edges in another order, tets' and triangles' vertices
// rotated without changing orientation) come out identical and valid.
#include "mesh/canonical.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "mesh/check.hpp"
#include "mesh/generate.hpp"

namespace lamina {
namespace {

Mesh reshuffled(const Mesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Index> perm(m.num_verts());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);  // new vertex i is old perm[i]
  std::vector<Index> old2new(m.num_verts());
  Mesh s;
  for (Index i = 0; i < m.num_verts(); ++i) {
    old2new[perm[i]] = i;
    s.add_vertex(m.point(perm[i]), m.vert2ref[perm[i]]);
  }
  for (Index t = m.num_tet_slots() - 1; t >= 0; --t) {
    const Index* v = m.tet(t);
    // An even permutation: keep the orientation.
    s.add_tet(old2new[v[1]], old2new[v[2]], old2new[v[0]], old2new[v[3]], m.tet2tag[t]);
  }
  for (Index k = m.num_tris() - 1; k >= 0; --k) {
    const Index* v = m.tri(k);
    s.add_tri(old2new[v[2]], old2new[v[0]], old2new[v[1]], m.tri2tag[k]);
  }
  for (Index k = m.num_edges() - 1; k >= 0; --k)
    s.add_edge(old2new[m.edge2verts[2 * k + 1]], old2new[m.edge2verts[2 * k]], m.edge2tag[k]);
  s.region_names = m.region_names;
  s.surface_names = m.surface_names;
  s.curve_names = m.curve_names;
  s.build_adjacency();
  return s;
}

TEST(Canonical, AReshuffledMeshComesOutIdentical) {
  Mesh m = generate_box(3);
  m.add_edge(0, 1, 5);  // a feature edge (tagged, any two vertices do for the order)
  const Mesh s = reshuffled(m, 7);
  ASSERT_FALSE(s.same_content(m));  // the vertices moved
  ASSERT_TRUE(check_mesh(s).ok());
  const CanonicalOrder a = canonical_order(m), b = canonical_order(s);
  std::string why;
  EXPECT_TRUE(a.mesh.same_content(b.mesh, &why)) << why;
  EXPECT_EQ(a.mesh.vert2coords, b.mesh.vert2coords);
  EXPECT_EQ(a.mesh.tet2verts, b.mesh.tet2verts);
  EXPECT_EQ(a.mesh.tet2tag, b.mesh.tet2tag);
  EXPECT_EQ(a.mesh.tri2verts, b.mesh.tri2verts);
  EXPECT_EQ(a.mesh.tri2tag, b.mesh.tri2tag);
  EXPECT_EQ(a.mesh.edge2verts, b.mesh.edge2verts);
  EXPECT_EQ(a.mesh.vert2ref, b.mesh.vert2ref);
  const ValidityReport v = check_mesh(a.mesh);
  EXPECT_TRUE(v.ok()) << v.summary();
  // The maps say where everything went.
  for (Index w = 0; w < m.num_verts(); ++w) EXPECT_EQ(a.mesh.point(a.old2new_verts[w]), m.point(w));
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    std::array<Index, 4> x, y;
    for (int i = 0; i < 4; ++i) {
      x[i] = a.old2new_verts[m.tet(t)[i]];
      y[i] = a.mesh.tet(a.old2new_tets[t])[i];
    }
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    EXPECT_EQ(x, y) << "tet " << t;
  }
  // Sorted by coordinates.
  for (Index w = 1; w < a.mesh.num_verts(); ++w) EXPECT_LT(a.mesh.point(w - 1), a.mesh.point(w));
}

}  // namespace
}  // namespace lamina
