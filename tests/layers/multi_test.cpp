// Multi-normals at open ridges and convex corners (paper Fig. 8, Fig. 11):
// sub-columns along each sector's own normal, edge- and point-based gap
// elements recovered into K, validity after every layer, hybrid read-back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <set>

#include "io/mesh_io.hpp"
#include "io/msh.hpp"
#include "layer_test_util.hpp"
#include "layers/features.hpp"
#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"
#include "base/error.hpp"

using namespace lamina;
using test::gmsh_case;

namespace {

constexpr Index kWall = 7;

using test::expect_valid;

// The unit box (n cells a side) minus the block of cells whose centroid
// satisfies `removed`; faces of the removed block's boundary inside the box
// get the wall tag 7, the box faces keep generate_box's tags 1..6.
template <typename Removed>
Mesh box_minus(int n, Removed removed) {
  Mesh box = generate_box(n);
  Mesh m;
  std::vector<Index> old2new(box.num_verts(), kInvalid);
  auto vert = [&](Index v) {
    if (old2new[v] == kInvalid) {
      old2new[v] = m.num_verts();
      const Vec3 p = box.point(v);
      m.vert2coords.insert(m.vert2coords.end(), p.begin(), p.end());
      m.vert2ref.push_back(0);
      m.vert2class.push_back(VertexClass::Unknown);
      m.vert2tet.push_back(kInvalid);
    }
    return old2new[v];
  };
  for (Index t = 0; t < box.num_tet_slots(); ++t) {
    if (!box.tet_alive(t)) continue;
    const Index* tv = box.tet(t);
    Vec3 c{0, 0, 0};
    for (int i = 0; i < 4; ++i) c = add(c, scale(box.point(tv[i]), 0.25));
    if (!removed(c)) m.add_tet(vert(tv[0]), vert(tv[1]), vert(tv[2]), vert(tv[3]), 1);
  }
  m.build_adjacency();
  close_boundary(m, [](const Vec3& c) {
    for (int d = 0; d < 3; ++d) {
      if (std::abs(c[d]) < 1e-9) return static_cast<Index>(2 * d + 1);
      if (std::abs(c[d] - 1) < 1e-9) return static_cast<Index>(2 * d + 2);
    }
    return kWall;
  });
  return m;
}

// Open ridge: the block x, z < 0.5 removed; the ridge is x = z = 0.5 along y.
Mesh ridge_case(int n) {
  return box_minus(n, [](const Vec3& c) { return c[0] < 0.5 && c[2] < 0.5; });
}
// Convex corner: the block x, y, z < 0.5 removed; corner (0.5, 0.5, 0.5).
Mesh corner_case(int n) {
  return box_minus(n, [](const Vec3& c) { return c[0] < 0.5 && c[1] < 0.5 && c[2] < 0.5; });
}

LayerOptions options(int layers, bool multi, std::vector<Index> slides) {
  LayerOptions o;
  o.layers = layers;
  o.first_height = 0.01;
  o.growth = 1.2;
  o.wall_tags = {kWall};
  o.slide_tags = std::move(slides);
  o.multi_normals = multi;
  return o;
}

// Options for a gmsh case of tests/data (wall tag 1): first height the wall
// size / 500, growth 1.2, as in benchmarks/sharp_cases.sh.
LayerOptions case_options(int layers, double wall_size, bool multi) {
  LayerOptions o;
  o.layers = layers;
  o.first_height = wall_size / 500;
  o.growth = 1.2;
  o.wall_tags = {1};
  o.multi_normals = multi;
  return o;
}

Vec3 inward(const Mesh& m, Index tri) {
  const Vec3 a = m.point(m.tri(tri)[0]), b = m.point(m.tri(tri)[1]), c = m.point(m.tri(tri)[2]);
  return unit(cross(sub(c, a), sub(b, a)));
}

// Largest angle (deg) between a face prism's lateral edges and its wall
// face's normal, over the prisms standing on faces that touch `near`.
template <typename Near>
double max_skew_near(const Mesh& m, const LayerBuilder& b, Near near, Index* prisms = nullptr) {
  double worst = 0;
  Index count = 0;
  for (const LayerElement& e : b.elements()) {
    if (e.base != ElementBase::Face || e.is_tet || e.type != HybridType::Prism) continue;
    bool touches = false;
    for (int i = 0; i < 3; ++i) touches = touches || near(m.point(m.tri(e.wall_tri)[i]));
    if (!touches) continue;
    ++count;
    const Vec3 n = inward(m, e.wall_tri);
    for (int i = 0; i < 3; ++i) {
      const Vec3 edge = unit(sub(m.point(e.verts[i + 3]), m.point(e.verts[i])));
      worst = std::max(worst, std::acos(std::min(1.0, dot(edge, n))) * 180.0 / M_PI);
    }
  }
  if (prisms) *prisms = count;
  return worst;
}

bool on_ridge(const Vec3& p) { return std::abs(p[0] - 0.5) < 1e-9 && std::abs(p[2] - 0.5) < 1e-9; }
bool at_corner(const Vec3& p) { return dist(p, Vec3{0.5, 0.5, 0.5}) < 1e-9; }

// Mixed corner: the L-shaped slab z < 0.5, x < 0.5 or y < 0.5 removed. At
// (0.5, 0.5, 0.5) the top meets the two vertical faces over open ridges,
// and the vertical faces meet over a closed one (the L's inner edge).
Mesh mixed_corner_case(int n) {
  return box_minus(n, [](const Vec3& c) { return c[2] < 0.5 && (c[0] < 0.5 || c[1] < 0.5); });
}

// First height of column c over h0: its first step, the lowest over the
// planes of the wall faces it stands on.
double first_height_ratio(const Mesh& m, const LayerBuilder& b, Index c, double h0) {
  const Vec3 step = sub(m.point(b.column_vertex(c, 1)), m.point(b.column_vertex(c, 0)));
  double h = INFINITY;
  for (Index f = 0; f < static_cast<Index>(b.wall_tris().size()); ++f)
    for (Index u : b.face_columns()[f])
      if (u == c) h = std::min(h, dot(step, inward(m, b.wall_tris()[f])));
  return h / h0;
}

// A block standing on a floor: the slab z < 0.25 and the block x, y < 0.5,
// z < 0.625 removed. The block's vertical (open) edge x = y = 0.5 ends on
// the floor at (0.5, 0.5, 0.25) between two closed ridges (the block's foot).
Mesh block_on_floor_case(int n) {
  return box_minus(n, [](const Vec3& c) { return c[2] < 0.25 || (c[0] < 0.5 && c[1] < 0.5 && c[2] < 0.625); });
}
bool at_foot(const Vec3& p) { return dist(p, Vec3{0.5, 0.5, 0.25}) < 1e-9; }

// On the bl_cube body (|x|, |y|, |z| <= 0.5): an edge point, a corner.
bool cube_edge(const Vec3& p) {
  int on = 0;
  for (int d = 0; d < 3; ++d) on += std::abs(std::abs(p[d]) - 0.5) < 1e-9;
  return on >= 2;
}
bool cube_corner(const Vec3& p) {
  int on = 0;
  for (int d = 0; d < 3; ++d) on += std::abs(std::abs(p[d]) - 0.5) < 1e-9;
  return on == 3;
}

// Columns standing on the wall vertex where at(p) holds.
template <class At>
Index columns_at(const Mesh& m, const LayerBuilder& b, At at) {
  Index n = 0;
  for (Index w : b.wall_verts()) n += at(m.point(w));
  return n;
}

// Every layer of b, the mesh valid after each (fatal otherwise) and, when
// all_inserted, every attempted point inserted.
void run_valid_layers(Mesh& m, LayerBuilder& b, int layers, bool all_inserted = true) {
  for (int k = 0; k < layers; ++k) {
    b.next_layer();
    const ValidityReport v = check_mesh(m);
    ASSERT_TRUE(v.ok()) << "layer " << k << ": " << v.summary();
    if (all_inserted) {
      EXPECT_EQ(b.stats().back().inserted, b.stats().back().attempted) << "layer " << k;
    }
  }
}

}  // namespace

// Paper Fig. 11: each sector of the ridge is extruded along its own normal;
// every ridge-adjacent face gets its N prisms, the gaps get edge elements.
TEST(MultiNormals, OpenRidgeGivesStructuredLayers) {
  const int n = 8, layers = 3;
  Mesh m = ridge_case(n);
  expect_valid(m);
  LayerOptions o = options(layers, true, {1, 3, 4, 5});
  LayerBuilder b(m, o);
  EXPECT_EQ(b.num_split_columns(), n + 1);  // one extra column per ridge vertex
  EXPECT_EQ(static_cast<Index>(b.gaps().size()), n);  // one gap per ridge edge
  for (int k = 0; k < layers; ++k) {
    b.next_layer();
    expect_valid(m);
  }
  ASSERT_EQ(static_cast<int>(b.stats().size()), layers);
  for (const auto& s : b.stats()) {
    EXPECT_EQ(s.inserted, s.attempted);
    EXPECT_EQ(s.edge_elements, n) << "layer " << s.layer;
  }
  EXPECT_EQ(b.stats()[0].multi, 2 * (n + 1));
  // First layer: the gaps are complete wedges [A, A1, A2, B, B1, B2].
  Index wedges = 0;
  for (const auto& e : b.elements())
    wedges += e.base == ElementBase::Edge && e.layer == 0 && !e.is_tet && e.type == HybridType::Prism && e.complete;
  EXPECT_EQ(wedges, n);
  // Their tets fill them exactly (lateral quads are planar here: any cut
  // gives the same volume).
  auto vol = [&](Index a, Index b2, Index c, Index d) {
    return orient3d_value(m.point(a), m.point(b2), m.point(c), m.point(d)) / 6;
  };
  for (const auto& e : b.elements()) {
    if (e.base != ElementBase::Edge || e.layer != 0) continue;
    const auto& v = e.verts;
    const double expected = vol(v[0], v[1], v[2], v[3]) + vol(v[1], v[2], v[3], v[4]) + vol(v[2], v[3], v[4], v[5]);
    double sum = 0;
    for (Index t : e.gap_tets) sum += vol(m.tet(t)[0], m.tet(t)[1], m.tet(t)[2], m.tet(t)[3]);
    EXPECT_GT(expected, 0);
    EXPECT_NEAR(sum, expected, 1e-12);
  }
  // Every ridge-adjacent face: all N layers as complete prisms, lateral
  // edges along the face's own normal.
  std::map<Index, int> full;
  for (const auto& e : b.elements())
    if (e.base == ElementBase::Face && !e.is_tet && e.type == HybridType::Prism && e.complete) ++full[e.wall_tri];
  Index ridge_faces = 0;
  for (Index tri : b.wall_tris()) {
    bool touches = false;
    for (int i = 0; i < 3; ++i) touches = touches || on_ridge(m.point(m.tri(tri)[i]));
    if (!touches) continue;
    ++ridge_faces;
    EXPECT_EQ(full[tri], layers) << "wall triangle " << tri;
  }
  EXPECT_GT(ridge_faces, 2 * n);
  Index prisms = 0;
  EXPECT_LE(max_skew_near(m, b, on_ridge, &prisms), 5.0);
  EXPECT_EQ(prisms, ridge_faces * layers);
  // K holds the gap tets too; the report sees exact first heights.
  const LayerReport r = make_layer_report(m, b, o);
  EXPECT_TRUE(r.valid);
  EXPECT_GE(r.first_height_ratio.min, 0.95);
  EXPECT_LE(r.first_height_ratio.max, 1.05);
  EXPECT_GE(r.first_height_ratio_ridges.count, n + 1);
  for (const auto& e : b.elements())
    for (Index t : e.gap_tets) EXPECT_TRUE(b.frozen().contains(t));
}

TEST(MultiNormals, OpenRidgeHybridOutputReadsBack) {
  Mesh m = ridge_case(6);
  LayerBuilder b(m, options(3, true, {1, 3, 4, 5}));
  b.run();
  b.record_hybrids();
  expect_valid(m);
  ASSERT_FALSE(m.hybrids.empty());
  test::expect_hybrid_roundtrip(m, "layers_multi_roundtrip");
}

// Without multi-normals the ridge columns follow the bisector: 45 deg skew.
TEST(MultiNormals, WithoutOptionRidgeColumnsAreSkewed) {
  Mesh m = ridge_case(8);
  LayerBuilder b(m, options(3, false, {1, 3, 4, 5}));
  b.run();
  expect_valid(m);
  EXPECT_EQ(b.num_split_columns(), 0);
  EXPECT_TRUE(b.gaps().empty());
  for (const auto& s : b.stats()) EXPECT_EQ(s.edge_elements + s.point_elements, 0);
  EXPECT_GT(max_skew_near(m, b, on_ridge), 40.0);
}

// A convex trihedral corner: three sub-columns and a point-based element.
TEST(MultiNormals, ConvexCornerGetsThreeNormals) {
  const int layers = 3;
  Mesh m = corner_case(8);
  expect_valid(m);
  LayerOptions o = options(layers, true, {1, 3, 5});
  LayerBuilder b(m, o);
  Index corner_cols = 0;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c)
    corner_cols += at_corner(m.point(b.wall_verts()[c]));
  EXPECT_EQ(corner_cols, 3);
  Index point_gaps = 0;
  for (const auto& g : b.gaps()) point_gaps += g.base == ElementBase::Point;
  EXPECT_EQ(point_gaps, 1);
  for (int k = 0; k < layers; ++k) {
    b.next_layer();
    expect_valid(m);
  }
  Index point_elements = 0, edge_elements = 0;
  for (const auto& s : b.stats()) {
    point_elements += s.point_elements;
    edge_elements += s.edge_elements;
  }
  EXPECT_GE(point_elements, 1);
  EXPECT_GT(edge_elements, 0);
  // The first-layer point element is the tet [A, A1, A2, A3].
  bool corner_tet = false;
  for (const auto& e : b.elements())
    if (e.base == ElementBase::Point && e.layer == 0) corner_tet = e.gap_tets.size() == 1;
  EXPECT_TRUE(corner_tet);
  Index prisms = 0;
  EXPECT_LE(max_skew_near(m, b, at_corner, &prisms), 5.0);  // issue target: 45
  EXPECT_GT(prisms, 0);
  const LayerReport r = make_layer_report(m, b, o);
  EXPECT_TRUE(r.valid);
  EXPECT_GE(r.first_height_ratio.min, 0.95);
}
// The bl_cube body (gmsh, unstructured): 12 open ridges, 8 convex corners.
// With multi-normals every ridge vertex gets 2 columns and every corner 3,
// each along its own faces' normal; without, the columns follow the
// bisectors (45 deg at ridges, 54.7 deg at corners).
TEST(MultiNormals, CubeBodyRidgesAndCornersAreStructured) {
  for (bool multi : {true, false}) {
    SCOPED_TRACE(multi ? "multi-normals" : "mono-normals");
    Mesh m = gmsh_case("bl_cube");
    const LayerOptions o = case_options(3, 0.25, multi);
    LayerBuilder b(m, o);
    std::map<Index, int> vert_cols;
    for (Index w : b.wall_verts()) ++vert_cols[w];
    Index corners = 0, edges = 0;
    for (const auto& [w, k] : vert_cols) {
      const Vec3 p = m.point(w);
      if (cube_corner(p)) {
        ++corners;
        EXPECT_EQ(k, multi ? 3 : 1);
      } else if (cube_edge(p)) {
        ++edges;
        EXPECT_EQ(k, multi ? 2 : 1);
      } else {
        EXPECT_EQ(k, 1);
      }
    }
    EXPECT_EQ(corners, 8);
    EXPECT_GT(edges, 12);
    Index edge_gaps = 0;
    for (const auto& g : b.gaps()) edge_gaps += g.base == ElementBase::Edge;
    for (int k = 0; k < o.layers; ++k) {
      b.next_layer();
      expect_valid(m);
      const LayerStats& st = b.stats().back();
      EXPECT_EQ(st.inserted, st.attempted);
      EXPECT_EQ(st.edge_elements, edge_gaps);
      EXPECT_EQ(st.point_elements, multi ? 8 : 0);
    }
    const double ridge = max_skew_near(m, b, cube_edge), corner = max_skew_near(m, b, cube_corner);
    if (multi) {
      EXPECT_GT(edge_gaps, 12);
      EXPECT_LE(ridge, 5.0);
      EXPECT_LE(corner, 5.0);
    } else {
      EXPECT_GT(ridge, 40.0);
      EXPECT_GT(corner, 50.0);
    }
    const LayerReport r = make_layer_report(m, b, o);
    EXPECT_TRUE(r.valid);
    EXPECT_GE(r.first_height_ratio.min, 0.95);
    EXPECT_LE(r.first_height_ratio.max, 1.05);
    ASSERT_EQ(r.coverage.count(1), 1u);
    EXPECT_EQ(r.coverage.at(1).full_fraction, 1.0);
  }
}

bool at_origin(const Vec3& p) { return std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]) < 1e-12; }

// Columns standing at the saddle vertex of bl_saddle (the origin).
std::vector<Index> saddle_columns(const Mesh& m, const LayerBuilder& b) {
  std::vector<Index> out;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c)
    if (at_origin(m.point(b.wall_verts()[c]))) out.push_back(c);
  return out;
}

// The saddle body (tests/data/bl_saddle.geo): its vertex at the origin has
// faces whose normals surround it, so no direction sees them all (the
// paper's F117 corners). Cut at all three of its open ridges, its sectors'
// directions would wind the wrong way round (an inverted point cell); cut at
// two of them (split_open_subset), each sector is seen by its own direction. With
// multi-normals the vertex gets those two columns and both reach every
// layer; with merged normals alone its one column has no visible normal and
// stops. Valid after every layer either way.
TEST(MultiNormals, SaddleCornerEndsValid) {
  for (bool multi : {true, false}) {
    SCOPED_TRACE(multi ? "multi-normals" : "merged normals");
    Mesh m = gmsh_case("bl_saddle");
    const LayerOptions o = case_options(6, 0.3, multi);
    LayerBuilder b(m, o);
    const std::vector<Index> saddle = saddle_columns(m, b);
    ASSERT_EQ(saddle.size(), multi ? 2u : 1u);
    while (b.next_layer()) {
      const ValidityReport v = check_mesh(m);
      ASSERT_TRUE(v.ok()) << v.summary();
    }
    const LayerReport r = make_layer_report(m, b, o);
    EXPECT_TRUE(r.valid);
    if (!multi) {
      EXPECT_EQ(b.column_stops()[saddle[0]], ColumnStop::NoNormal);
      EXPECT_EQ(b.column_layers()[saddle[0]], 0);
      EXPECT_GT(r.coverage.at(1).full_fraction, 0.85);
      continue;
    }
    EXPECT_GT(b.num_split_columns(), 0);
    for (Index c : saddle) {
      EXPECT_FALSE(b.is_fan_column(c));
      EXPECT_EQ(b.column_stops()[c], ColumnStop::Active) << "column " << c;
      EXPECT_EQ(b.column_layers()[c], o.layers) << "column " << c;
    }
    // Two sectors: ridge gaps at the two cut ridges, no point cell.
    Index saddle_edge_gaps = 0;
    for (const LayerBuilder::GapCell& g : b.gaps()) {
      const bool here = std::find(g.cols.begin(), g.cols.end(), saddle[0]) != g.cols.end() &&
                        std::find(g.cols.begin(), g.cols.end(), saddle[1]) != g.cols.end();
      EXPECT_FALSE(here && g.base == ElementBase::Point);
      saddle_edge_gaps += here && g.base == ElementBase::Edge;
    }
    EXPECT_EQ(saddle_edge_gaps, 2);
    EXPECT_EQ(r.coverage.at(1).full_fraction, 1.0);
    EXPECT_EQ(r.column_stops.count("no-visible-normal"), 0u);
    // Each sector's prisms lean less than 45 deg (the least its faces
    // allow is 39.5 in the first layer).
    Index prisms = 0;
    EXPECT_LE(max_skew_near(m, b, at_origin, &prisms), 45.0);
    EXPECT_EQ(prisms, 10 * o.layers);  // every face at the saddle, every layer
    // The mixed corner at (0.288, 0.799, -0.529) (four open ridges and one
    // closed, its fan barely visible as a whole: one column would need a
    // step 30 times the height, capped at 3) is split into sectors each
    // visible on its own: every column has its first height, its prisms
    // stand within 45 deg of their faces.
    EXPECT_GE(r.first_height_ratio.min, 0.95);
    auto mixed = [](const Vec3& p) { return dist(p, Vec3{0.288, 0.799, -0.529}) < 1e-9; };
    const double skew = max_skew_near(m, b, mixed, &prisms);
    EXPECT_GT(prisms, 0);
    EXPECT_LE(skew, 45.0);
  }
}

// The saddle body with the 20 layers and merged normals (no
// multi-normals: the saddle vertex's column never grows). The faces around
// it end every layer in pyramids and tets whose tops tilt more and more;
// its neighbours' steps ignore those faces (they still have others), so the
// prisms on faces with no ridge, corner or saddle vertex lean 12.4 deg at
// most. With those faces steering, 14.4 deg. (With multi-normals the saddle
// vertex grows: see SaddleCornerEndsValid and LayerReportSkew.)
TEST(MultiNormals, SaddleNeighboursIgnoreTheStoppedColumnsFaces) {
  Mesh m = gmsh_case("bl_saddle");
  const LayerOptions o = case_options(20, 0.3, false);
  const FeatureReport f = detect_features(m, wall_interface(m, o.wall_tags));
  LayerBuilder b(m, o);
  ASSERT_NO_FATAL_FAILURE(run_valid_layers(m, b, o.layers, false));
  const std::vector<Index> saddle = saddle_columns(m, b);
  ASSERT_EQ(saddle.size(), 1u);
  EXPECT_EQ(b.column_stops()[saddle[0]], ColumnStop::NoNormal);
  auto smooth = [&](Index v) {
    const FeatureVertex* fv = f.find(v);
    return !fv || !(fv->ridge || fv->corner || fv->saddle);
  };
  double worst = 0;
  Index prisms = 0;
  for (const LayerElement& e : b.elements()) {
    if (e.base != ElementBase::Face || e.is_tet || e.type != HybridType::Prism) continue;
    const Index* t = m.tri(e.wall_tri);
    if (!smooth(t[0]) || !smooth(t[1]) || !smooth(t[2])) continue;
    ++prisms;
    const Vec3 n = inward(m, e.wall_tri);
    for (int i = 0; i < 3; ++i) {
      const Vec3 edge = unit(sub(m.point(e.verts[i + 3]), m.point(e.verts[i])));
      worst = std::max(worst, std::acos(std::max(-1.0, std::min(1.0, dot(edge, n)))) * 180.0 / M_PI);
    }
  }
  EXPECT_GE(prisms, 300);
  EXPECT_LE(worst, 13.0);
}

// A mixed corner (two open ridges, one closed) whose sectors are each
// visible: split into two sub-columns, the top sector along its own normal,
// the two vertical faces (across the closed ridge) along their bisector,
// instead of one column along (1, 1, 1) (54.7 deg on every face). Valid
// after every layer, every column reaches every layer with its height.
TEST(MultiNormals, MixedCornerSplitsIntoVisibleSectors) {
  const int n = 8, layers = 4;
  for (bool multi : {true, false}) {
    SCOPED_TRACE(multi ? "multi-normals" : "mono-normals");
    Mesh m = mixed_corner_case(n);
    expect_valid(m);
    LayerOptions o = options(layers, multi, {1, 2, 3, 4, 5});
    LayerBuilder b(m, o);
    const Index corner_cols = columns_at(m, b, at_corner);
    EXPECT_EQ(corner_cols, multi ? 2 : 1);
    ASSERT_NO_FATAL_FAILURE(run_valid_layers(m, b, layers));
    // Skew of the prisms at the corner, top faces (normal +z) and the others.
    double top = 0, side = 0;
    Index prisms = 0;
    for (const LayerElement& e : b.elements()) {
      if (e.base != ElementBase::Face || e.is_tet || e.type != HybridType::Prism) continue;
      for (int i = 0; i < 3; ++i) {
        if (!at_corner(m.point(e.verts[i]))) continue;
        ++prisms;
        const Vec3 nrm = inward(m, e.wall_tri);
        const Vec3 edge = unit(sub(m.point(e.verts[i + 3]), m.point(e.verts[i])));
        const double deg = std::acos(std::min(1.0, dot(edge, nrm))) * 180.0 / M_PI;
        (nrm[2] > 0.99 ? top : side) = std::max(nrm[2] > 0.99 ? top : side, deg);
      }
    }
    EXPECT_GT(prisms, 0);
    if (multi) {
      EXPECT_LE(top, 5.0);
      EXPECT_LE(side, 45.5);  // the closed ridge's bisector
    } else {
      EXPECT_GT(top, 50.0);
      EXPECT_GT(side, 50.0);
    }
    const LayerReport r = make_layer_report(m, b, o);
    EXPECT_TRUE(r.valid);
    EXPECT_GE(r.first_height_ratio.min, 0.95);
    for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c)
      EXPECT_EQ(b.column_layers()[c], layers) << "column " << c;
  }
}

// The wing-tip configuration (tests/data/bl_tip.geo): a swept blade with a
// sharp trailing edge ending at a flat tip. The tip's trailing-edge vertex
// gets one sub-column per sector (trailing edge, two tip edges: three),
// every column reaches every layer, valid after each; off the symmetry
// plane every column has its first height and the tip corner's prisms
// stand square on their faces.
TEST(MultiNormals, SweptBladeTipCornerIsStructured) {
  Mesh m = gmsh_case("bl_tip");
  LayerOptions o;
  o.layers = 6;
  o.first_height = 0.08 / 500;
  o.growth = 1.2;
  o.wall_tags = {1};
  o.slide_tags = {3};
  LayerBuilder b(m, o);
  auto tip_te = [](const Vec3& p) { return dist(p, Vec3{1.4, 0.6, 0}) < 1e-9; };
  const Index tip_cols = columns_at(m, b, tip_te);
  EXPECT_EQ(tip_cols, 3);
  ASSERT_NO_FATAL_FAILURE(run_valid_layers(m, b, o.layers));
  Index off_plane = 0;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    EXPECT_EQ(b.column_layers()[c], o.layers) << "column " << c;
    if (b.column_layers()[c] < 1 || m.point(b.wall_verts()[c])[1] < 1e-9) continue;
    ++off_plane;
    EXPECT_GE(first_height_ratio(m, b, c, o.first_height), 0.95) << "column " << c;
  }
  EXPECT_GT(off_plane, 100);
  Index prisms = 0;
  EXPECT_LE(max_skew_near(m, b, tip_te, &prisms), 5.0);
  EXPECT_GT(prisms, 0);
  EXPECT_TRUE(make_layer_report(m, b, o).valid);
}

// Columns sliding in the symmetry plane (the blade's root): the step is
// projected into the plane, then lengthened so that every incident face
// plane still moves by the layer height (projected only, the root leading
// edge got 0.69 h0).
TEST(MultiNormals, SymmetryPlaneColumnsKeepTheirHeight) {
  Mesh m = gmsh_case("bl_tip");
  LayerOptions o;
  o.layers = 3;
  o.first_height = 0.08 / 500;
  o.growth = 1.2;
  o.wall_tags = {1};
  o.slide_tags = {3};
  LayerBuilder b(m, o);
  ASSERT_NO_FATAL_FAILURE(run_valid_layers(m, b, o.layers, false));
  Index root = 0;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    const Vec3 p = m.point(b.wall_verts()[c]);
    if (std::abs(p[1]) > 1e-9) continue;
    ++root;
    ASSERT_GE(b.column_layers()[c], 1) << "column " << c;
    EXPECT_NEAR(m.point(b.column_vertex(c, 1))[1], 0.0, 1e-12) << "column " << c << " left the plane";
    EXPECT_GE(first_height_ratio(m, b, c, o.first_height), 0.95) << "column " << c;
  }
  EXPECT_GT(root, 10);
}

// An open ridge ending between two closed ones (the block's vertical edge at
// its foot): one sector, whose column would lean 54.7 deg. It is split
// along a floor edge into two sectors leaning 45 deg each (the block's
// sides with their half of the floor), the floor edge getting a gap element
// like an open ridge. Valid after every layer, every column reaches every
// layer with its height.
TEST(MultiNormals, RidgeEndingAtClosedRidgesSplitsAlongTheFloor) {
  const int n = 8, layers = 4;
  for (bool multi : {true, false}) {
    SCOPED_TRACE(multi ? "multi-normals" : "mono-normals");
    Mesh m = block_on_floor_case(n);
    expect_valid(m);
    LayerOptions o = options(layers, multi, {1, 2, 3, 4});
    LayerBuilder b(m, o);
    const Index foot_cols = columns_at(m, b, at_foot);
    EXPECT_EQ(foot_cols, multi ? 2 : 1);
    ASSERT_NO_FATAL_FAILURE(run_valid_layers(m, b, layers));
    Index prisms = 0;
    const double skew = max_skew_near(m, b, at_foot, &prisms);
    EXPECT_GT(prisms, 0);
    if (multi)
      EXPECT_LE(skew, 45.5);
    else
      EXPECT_GT(skew, 50.0);
    const LayerReport r = make_layer_report(m, b, o);
    EXPECT_TRUE(r.valid);
    EXPECT_GE(r.first_height_ratio.min, 0.95);
    for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c)
      EXPECT_EQ(b.column_layers()[c], layers) << "column " << c;
  }
}

// The blade's trailing edge (bl_tip) turns by about 160 deg: with the
// default fan angle (90 deg) each of its vertices gets a fan column between
// its two sub-columns; without fans (180) the ridge gap is one slab per
// layer. Fan columns stand on no wall face, step between their bounds and
// reach every layer; the mesh is valid after every layer; between two fans
// the ridge gaps are ladders of hexahedra, next to the tip corner (no fans)
// one transition cell whose tets are split into hexahedra and prisms. The
// hexahedra are far squarer than the slabs (scaled Jacobian, 5 % quantile).
TEST(Fans, TrailingEdgeGetsFanColumns) {
  constexpr int kLayers = 6;
  double q5[2] = {0, 0};
  for (bool fans : {true, false}) {
    SCOPED_TRACE(fans ? "fans" : "no fans");
    Mesh m = gmsh_case("bl_tip");
    LayerOptions o;
    o.layers = kLayers;
    o.first_height = 0.08 / 500;
    o.growth = 1.2;
    o.wall_tags = {1};
    o.slide_tags = {3};
    o.fan_angle_deg = fans ? 90 : 180;
    LayerBuilder b(m, o);
    const Index nc = static_cast<Index>(b.wall_verts().size());
    Index fan_cols = 0;
    std::set<Index> on_faces;
    for (const auto& f : b.face_columns()) on_faces.insert(f.begin(), f.end());
    for (Index c = 0; c < nc; ++c) {
      if (!b.is_fan_column(c)) continue;
      ++fan_cols;
      const LayerBuilder::FanColumn f = b.fan_column(c);
      EXPECT_EQ(on_faces.count(c), 0u) << "fan column " << c << " has a wall face";
      EXPECT_EQ(b.wall_verts()[f.lo], b.wall_verts()[c]);
      EXPECT_EQ(b.wall_verts()[f.hi], b.wall_verts()[c]);
      EXPECT_NEAR(f.t, 0.5, 1e-12);  // one fan column: the wedge halved
    }
    EXPECT_EQ(fan_cols, b.num_fan_columns());
    if (fans) {
      EXPECT_GT(fan_cols, 20);
    } else {
      EXPECT_EQ(fan_cols, 0);
    }
    ASSERT_NO_FATAL_FAILURE(run_valid_layers(m, b, kLayers));
    for (Index c = 0; c < nc; ++c) EXPECT_EQ(b.column_layers()[c], kLayers) << "column " << c;
    // Each fan column's first step lies in its wedge, between its bounds.
    auto first_step = [&](Index c) { return unit(sub(m.point(b.column_vertex(c, 1)), m.point(b.column_vertex(c, 0)))); };
    auto angle = [](const Vec3& x, const Vec3& y) { return std::acos(std::clamp(dot(x, y), -1.0, 1.0)) * 180 / M_PI; };
    for (Index c = 0; c < nc; ++c) {
      if (!b.is_fan_column(c)) continue;
      const LayerBuilder::FanColumn f = b.fan_column(c);
      const Vec3 d = first_step(c), lo = first_step(f.lo), hi = first_step(f.hi);
      EXPECT_GT(angle(lo, hi), 90.0) << "fan column " << c;
      EXPECT_LE(angle(d, lo) + angle(d, hi), angle(lo, hi) + 1.0) << "fan column " << c;
      EXPECT_GT(std::min(angle(d, lo), angle(d, hi)), 0.3 * angle(lo, hi)) << "fan column " << c;
    }
    const LayerReport r = make_layer_report(m, b, o);
    EXPECT_TRUE(r.valid);
    ASSERT_EQ(r.coverage.count(1), 1u);
    EXPECT_EQ(r.coverage.at(1).full_fraction, 1.0);
    EXPECT_EQ(r.fan_columns, fan_cols);
    EXPECT_EQ(r.fan_vertices, fan_cols);  // one fan column per vertex at 90 deg
    EXPECT_EQ(r.columns, nc);
    b.record_hybrids();
    expect_valid(m);
    std::vector<double> sj;
    Index transition_cells = 0, transition_elements = 0;
    for (const auto& g : b.gaps()) transition_cells += g.ends > 0;
    for (const LayerElement& e : b.elements()) {
      if (e.base != ElementBase::Edge || e.is_tet) continue;
      transition_elements += b.gaps()[e.gap].ends > 0;
      if (e.type == HybridType::Hex) sj.push_back(hybrid_scaled_jacobian(m, HybridType::Hex, e.verts.data()));
    }
    if (fans) {
      EXPECT_GT(transition_cells, 0);
      EXPECT_GT(transition_elements, 0);
    } else {
      EXPECT_EQ(transition_cells, 0);
    }
    ASSERT_GT(sj.size(), 100u);
    std::sort(sj.begin(), sj.end());
    EXPECT_GT(sj.front(), 0);
    q5[fans ? 0 : 1] = sj[sj.size() / 20];
    if (fans) test::expect_hybrid_roundtrip(m, "layers_fans_roundtrip");
  }
  EXPECT_GT(q5[0], 0.5);
  EXPECT_LT(q5[1], 0.2);
}

// A flatter saddle body (bl_saddle.geo at zs 0.5): a ridge line there has
// fans at one end of a gap and none at the other (a transition cell). In
// the first layer the fan-less end's columns go first; when the fan end
// went first, its cone made tets across the cell to the other end's wall
// vertex, whose column could not see past them and stopped with no layer
// (and 3 more stopped by layer 4). Now every column reaches all 6 layers,
// valid after each.
TEST(Fans, TransitionCellEndsWithoutFansGoFirst) {
  Mesh m = gmsh_case("bl_saddle", "-setnumber zs 0.5");
  const LayerOptions o = case_options(6, 0.3, true);
  LayerBuilder b(m, o);
  EXPECT_GT(b.num_fan_columns(), 0);
  Index transitions = 0;
  for (const LayerBuilder::GapCell& g : b.gaps()) transitions += g.ends > 0;
  EXPECT_GT(transitions, 0);
  ASSERT_NO_FATAL_FAILURE(run_valid_layers(m, b, o.layers));
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    EXPECT_EQ(b.column_stops()[c], ColumnStop::Active) << "column " << c;
    EXPECT_EQ(b.column_layers()[c], o.layers) << "column " << c;
  }
  EXPECT_EQ(make_layer_report(m, b, o).coverage.at(1).full_fraction, 1.0);
}
