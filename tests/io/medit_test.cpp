// medit .mesh / .meshb: real UGAWG inputs, all binary versions and both
// endiannesses (encoded by a small writer here), round trips, bad input.
#include "io/medit.hpp"
#include "io/sol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "hex_mesh.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::io {
namespace {

const std::string kCases = std::string(LAMINA_SOURCE_DIR) + "/../shared/cases/ugawg/";
const std::string kOut = std::string(LAMINA_BINARY_DIR) + "/tests/medit_test_";

bool exists(const std::string& p) { return std::ifstream(p).good(); }

// A prism (with a pyramid on its y=0 side and a tet on its top), a quad face
// on its x+y=1 side, a triangle, an edge, vertex refs. Canonical order.
Mesh hybrid_mesh() {
  Mesh m;
  const Vec3 p[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {0.5, -1, 0.5}, {0.3, 0.3, 2}};
  for (int i = 0; i < 8; ++i) m.add_vertex(p[i], 10 + i);
  const Index prism[6] = {0, 1, 2, 3, 4, 5};
  add_hybrid(m, HybridType::Prism, prism, 1);
  const Index pyr[5] = {0, 1, 4, 3, 6};
  add_hybrid(m, HybridType::Pyramid, pyr, 2);
  m.add_tet(3, 4, 5, 7, 3);
  const Index quad[4] = {1, 2, 5, 4};
  add_hybrid(m, HybridType::Quad, quad, 7);
  m.add_tri(0, 2, 1, 5);
  m.add_edge(0, 1, 9);
  return m;
}

// ---------------------------------------------- hand encoder of .meshb data
struct Meshb {
  int ver;
  bool swap;
  std::string buf;
  std::size_t pending = std::string::npos;  // where the open keyword's next position goes

  void raw(const void* p, std::size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (swap) std::reverse(b.begin(), b.end());
    buf += b;
  }
  void i32(std::int32_t v) { raw(&v, 4); }
  void i64(std::int64_t v) { raw(&v, 8); }
  void integer(std::int64_t v) { ver >= 4 ? i64(v) : i32(static_cast<std::int32_t>(v)); }
  void real(double v) {
    if (ver == 1) {
      float f = static_cast<float>(v);
      raw(&f, 4);
    } else {
      raw(&v, 8);
    }
  }
  void pos(std::int64_t p) { ver >= 3 ? i64(p) : i32(static_cast<std::int32_t>(p)); }
  Meshb(int v, bool s) : ver(v), swap(s) {
    i32(1);
    i32(ver);
  }
  void close_pending() {
    if (pending == std::string::npos) return;
    std::string tail = buf.substr(pending + (ver >= 3 ? 8 : 4));
    buf.resize(pending);
    pos(static_cast<std::int64_t>(pending + (ver >= 3 ? 8 : 4) + tail.size()));
    buf += tail;
    pending = std::string::npos;
  }
  void keyword(int code) {
    close_pending();
    i32(code);
    pending = buf.size();
    pos(0);
  }
  std::string end() {
    close_pending();
    i32(54);
    pos(0);
    return buf;
  }
};

// A tet with one boundary triangle, an unknown keyword (Corners) in between.
std::string small_meshb(int ver, bool swap, double x0 = 0.5, std::int64_t tet_v0 = 1) {
  Meshb b(ver, swap);
  b.keyword(3);
  b.i32(3);
  b.keyword(4);
  b.integer(4);
  const double p[4][3] = {{x0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.25}};
  for (int v = 0; v < 4; ++v) {
    for (double c : p[v]) b.real(c);
    b.integer(20 + v);
  }
  b.keyword(13);  // Corners: skipped
  b.integer(2);
  b.integer(1);
  b.integer(2);
  b.keyword(8);
  b.integer(1);
  for (std::int64_t v : {tet_v0, std::int64_t(2), std::int64_t(3), std::int64_t(4)}) b.integer(v);
  b.integer(42);
  b.keyword(6);
  b.integer(1);
  for (int v : {1, 3, 2, 5}) b.integer(v);
  return b.end();
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// ------------------------------------------------------------------- tests

TEST(Medit, ReadsUgawgCubeWithPositiveTets) {
  const std::string path = kCases + "cube-linear-00.meshb";
  if (!exists(path)) GTEST_SKIP() << "no " << path;
  Mesh m = read_medit(path);
  EXPECT_EQ(m.num_verts(), 64);
  EXPECT_EQ(m.num_live_tets(), 162);
  EXPECT_GT(m.num_tris(), 0);
  double total = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    ASSERT_GT(tet_volume(m, t), 0) << "tet " << t;
    total += tet_volume(m, t);
  }
  EXPECT_NEAR(total, 1.0, 1e-12);  // unit cube
}

TEST(Medit, ReadsUgawgCubeCylinderWithPositiveTets) {
  const std::string path = kCases + "cube-cylinder.meshb";
  if (!exists(path)) GTEST_SKIP() << "no " << path;
  Mesh m = read_medit(path);
  ASSERT_GT(m.num_live_tets(), 0);
  EXPECT_GT(m.num_tris(), 0);
  double total = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    ASSERT_GT(tet_volume(m, t), 0) << "tet " << t;
    total += tet_volume(m, t);
  }
  // Unit cube minus a quarter cylinder of radius 0.5 (polygonal, so close).
  EXPECT_NEAR(total, 1.0 - M_PI * 0.25 / 4, 0.02);
  // Written and read back: same content.
  write_medit(m, kOut + "cube-cylinder.meshb");
  std::string why;
  EXPECT_TRUE(read_medit(kOut + "cube-cylinder.meshb").same_content(m, &why)) << why;
}

TEST(Medit, ReadsAllBinaryVersionsAndEndiannesses) {
  for (int ver = 1; ver <= 4; ++ver)
    for (bool swap : {false, true}) {
      SCOPED_TRACE("version " + std::to_string(ver) + (swap ? " swapped" : ""));
      Mesh m = parse_medit(small_meshb(ver, swap), "t.meshb", true);
      ASSERT_EQ(m.num_verts(), 4);
      EXPECT_EQ(m.point(0)[0], 0.5);
      EXPECT_EQ(m.point(3)[2], 1.25);
      EXPECT_EQ(m.vert2ref[3], 23);
      ASSERT_EQ(m.num_live_tets(), 1);
      EXPECT_EQ(m.tet2tag[0], 42);
      EXPECT_EQ(m.tet(0)[3], 3);
      ASSERT_EQ(m.num_tris(), 1);
      EXPECT_EQ(m.tri(0)[1], 2);
      EXPECT_EQ(m.tri2tag[0], 5);
    }
}

TEST(Medit, AsciiReadsCommentsAndSkipsUnknownKeywords) {
  const std::string text =
      "# a comment\nMeshVersionFormatted 2\nDimension\n3\nVertices\n4\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n"
      "Corners\n2\n1 2\nRequiredVertices 1 3\n# another\nTetrahedra\n1\n1 2 3 4 7\nEdges 1 1 2 8\nEnd\n";
  Mesh m = parse_medit(text, "t.mesh", false);
  EXPECT_EQ(m.num_verts(), 4);
  EXPECT_EQ(m.vert2ref[2], 3);
  ASSERT_EQ(m.num_live_tets(), 1);
  EXPECT_EQ(m.tet2tag[0], 7);
  ASSERT_EQ(m.num_edges(), 1);
  EXPECT_EQ(m.edge2tag[0], 8);
}

TEST(Medit, RoundTripHybridAsciiAndBinary) {
  Mesh m = hybrid_mesh();
  for (const char* ext : {".mesh", ".meshb"}) {
    SCOPED_TRACE(ext);
    const std::string path = kOut + "hybrid" + ext;
    write_medit(m, path);
    Mesh r = read_medit(path);
    std::string why;
    EXPECT_TRUE(r.same_content(m, &why)) << why;
    ASSERT_EQ(r.hybrids.size(), 3u);
    EXPECT_EQ(r.num_live_tets(), 6);  // 3 + 2 + 1
    EXPECT_EQ(r.num_tris(), 3);       // quad (2) + triangle
    for (Index t = 0; t < r.num_tet_slots(); ++t) EXPECT_GT(tet_volume(r, t), 0);
  }
}

TEST(Medit, MirroredPrismAndPyramidAreNormalised) {
  // The same elements with their bases given the other way round.
  const std::string text =
      "MeshVersionFormatted 2\nDimension 3\nVertices\n7\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 0 1 0\n0 1 1 0\n"
      "0.5 -1 0.5 0\nPrisms\n1\n1 3 2 4 6 5 1\nPyramids\n1\n1 4 5 2 7 2\nEnd\n";
  Mesh m = parse_medit(text, "t.mesh", false);
  ASSERT_EQ(m.hybrids.size(), 2u);
  const Index prism[6] = {0, 1, 2, 3, 4, 5}, pyr[5] = {0, 1, 4, 3, 6};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m.hybrids[0].verts[i], prism[i]);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(m.hybrids[1].verts[i], pyr[i]);
  for (Index t = 0; t < m.num_tet_slots(); ++t) EXPECT_GT(tet_volume(m, t), 0);
}

TEST(Medit, RoundTripHexahedraAsciiAndBinary) {
  const Mesh m = test::hex_mesh();
  for (const char* ext : {".mesh", ".meshb"}) {
    SCOPED_TRACE(ext);
    const std::string path = kOut + "hex" + ext;
    write_medit(m, path);
    const Mesh r = read_medit(path);
    EXPECT_EQ(r.vert2coords, m.vert2coords);
    EXPECT_EQ(r.vert2ref, m.vert2ref);
    EXPECT_TRUE(test::sorted_records(r) == test::sorted_records(m));  // read back by block: prism first
    EXPECT_EQ(test::count_records(r, HybridType::Hex), 2);
    EXPECT_EQ(test::tet_sets(r), test::tet_sets(m));
    EXPECT_EQ(r.num_live_tets(), 15);
    EXPECT_EQ(r.num_tris(), 7);  // 3 quads + the cap
    for (Index t = 0; t < r.num_tet_slots(); ++t) EXPECT_GT(tet_volume(r, t), 0);
  }
  std::ifstream in(kOut + "hex.mesh");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // hex_mesh's first hex (vertex ids 9 4 13 1 3 10 11 7, 1-based in the file), region 1.
  EXPECT_NE(text.find("\nHexahedra\n2\n10 5 14 2 4 11 12 8 1\n"), std::string::npos) << text;
}

TEST(Medit, MirroredHexahedronIsNormalised) {
  // The unit cube with its bottom given clockwise seen from above (1 4 3 2):
  // read back as 1 2 3 4 / 5 6 7 8.
  std::string text = "MeshVersionFormatted 2\nDimension 3\nVertices\n8\n";
  for (const char* p : {"0 0 0", "1 0 0", "1 1 0", "0 1 0", "0 0 1", "1 0 1", "1 1 1", "0 1 1"})
    text += std::string(p) + " 0\n";
  text += "Hexahedra\n1\n1 4 3 2 5 8 7 6 3\nEnd\n";
  const Mesh m = parse_medit(text, "t.mesh", false);
  ASSERT_EQ(m.hybrids.size(), 1u);
  EXPECT_EQ(m.hybrids[0].type, HybridType::Hex);
  EXPECT_EQ(m.hybrids[0].tag, 3);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(m.hybrids[0].verts[i], i);
  ASSERT_EQ(m.num_live_tets(), 6);
  double volume = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    EXPECT_GT(tet_volume(m, t), 0);
    volume += tet_volume(m, t);
  }
  EXPECT_NEAR(volume, 1.0, 1e-14);
}

TEST(Medit, WriterIsAtomic) {
  Mesh m = hybrid_mesh();
  EXPECT_THROW(write_medit(m, kOut + "no/such/dir/x.meshb"), Error);
  EXPECT_THROW(write_medit(m, kOut + "x.vtk"), Error);
}

// --------------------------------------------------------------- bad input

void expect_error(const std::string& data, bool binary, const std::string& part1, const std::string& part2) {
  std::string msg = error_of([&] { parse_medit(data, "bad.input", binary); });
  EXPECT_NE(msg.find("bad.input"), std::string::npos) << msg;
  EXPECT_NE(msg.find(part1), std::string::npos) << msg;
  EXPECT_NE(msg.find(part2), std::string::npos) << msg;
}

TEST(MeditBad, BinaryIndicesAndValues) {
  expect_error(small_meshb(2, false, 0.5, 0), true, "vertex index 0 out of range 1..4", "byte ");
  expect_error(small_meshb(2, false, 0.5, 5), true, "vertex index 5 out of range", "tetrahedron 1");
  expect_error(small_meshb(3, true, std::nan("")), true, "non-finite", "byte ");
  expect_error(small_meshb(1, false, std::numeric_limits<double>::infinity()), true, "non-finite", "byte ");
}

TEST(MeditBad, BinaryEveryTruncationFails) {
  for (int ver : {2, 4}) {
    const std::string good = small_meshb(ver, false);
    for (std::size_t n = 0; n < good.size(); ++n)
      EXPECT_THROW(parse_medit(good.substr(0, n), "t.meshb", true), Error) << "version " << ver << " length " << n;
  }
}

TEST(MeditBad, BinaryHeaderAndKeywords) {
  std::string s = small_meshb(2, false);
  std::string bad = s;
  bad[0] = 7;
  expect_error(bad, true, "leading code", "byte ");
  bad = s;
  bad[4] = 5;
  expect_error(bad, true, "version 5", "byte ");
  // Next-keyword position of Dimension (at byte 12): backwards, past the end.
  bad = s;
  std::int32_t back = 4;
  std::memcpy(&bad[12], &back, 4);
  expect_error(bad, true, "bad next-keyword position 4", "byte 8");
  std::int32_t far = 1 << 30;
  std::memcpy(&bad[12], &far, 4);
  expect_error(bad, true, "bad next-keyword position", "file size");
  // Dimension 2.
  bad = s;
  std::int32_t two = 2;
  std::memcpy(&bad[16], &two, 4);
  expect_error(bad, true, "only Dimension 3", "byte ");
}

TEST(MeditBad, BinaryCounts) {
  for (std::int64_t count : {std::int64_t(-1), std::int64_t(1) << 30}) {
    Meshb b(2, false);
    b.keyword(3);
    b.i32(3);
    b.keyword(4);
    b.integer(count);
    std::string msg = error_of([&] { parse_medit(b.end(), "c.meshb", true); });
    EXPECT_NE(msg.find("c.meshb: byte "), std::string::npos) << msg;
    EXPECT_NE(msg.find(count < 0 ? "negative count" : "remain"), std::string::npos) << msg;
  }
  Meshb b(4, false);  // 64-bit count beyond the index range
  b.keyword(3);
  b.i32(3);
  b.keyword(8);
  b.integer(std::int64_t(1) << 40);
  expect_error(b.end(), true, "exceeds the 32-bit index range", "byte ");
}

TEST(MeditBad, BinaryMissingKeywordsAndHighOrder) {
  Meshb nodim(2, false);
  nodim.keyword(13);
  nodim.integer(0);
  expect_error(nodim.end(), true, "no Dimension", "");
  Meshb noverts(2, false);
  noverts.keyword(3);
  noverts.i32(3);
  expect_error(noverts.end(), true, "no Vertices", "");
  Meshb q2(2, false);
  q2.keyword(3);
  q2.i32(3);
  q2.keyword(33);
  q2.integer(0);
  expect_error(q2.end(), true, "unsupported element keyword HexahedraQ2 (33)", "byte ");
}

const std::string kHead = "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";

TEST(MeditBad, AsciiErrorsNameFileAndLine) {
  expect_error(kHead + "Tetrahedra\n1\n0 2 3 4 1\n", false, "bad.input:11: tetrahedron 1: vertex index 0", "");
  expect_error(kHead + "Tetrahedra\n1\n1 2 3 5 1\n", false, "vertex index 5 out of range 1..4", ":11:");
  expect_error(kHead + "Tetrahedra\n2\n1 2 3 4 1\nHexahedra\n", false, ":12:", "expected an integer");
  expect_error(kHead + "Tetrahedra\n1\n1 2 3 4 1\n1 2 3 4 1\n", false, ":12:", "expected a keyword");
  expect_error(kHead + "Tetrahedra\n2\n1 2 3 4 1\n", false, "end of file", "tetrahedron");
  expect_error(kHead + "Tetrahedra\n-3\n", false, ":10:", "negative count");
  expect_error(kHead + "Tetrahedra\n99999999999\n", false, ":10:", "cannot fit");
  expect_error(kHead + "HexahedraQ2\n0\n", false, ":9:", "unsupported element keyword HexahedraQ2");
  expect_error("MeshVersionFormatted 2\nDimension 3\nVertices\n1\nnan 0 0 0\n", false, ":5:", "non-finite");
  expect_error("MeshVersionFormatted 2\nDimension 2\n", false, ":2:", "only Dimension 3");
  expect_error("MeshVersionFormatted 2\nVertices\n0\n", false, ":2:", "Vertices before Dimension");
  expect_error("MeshVersionFormatted 2\nDimension 3\nTetrahedra 0\n", false, "no Vertices", "");
  expect_error("MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 0 99999999999\n", false, "32 bits", ":5:");
}

TEST(MeditBad, HexahedronErrorsNameFileAndLineOrByte) {
  std::string head = "MeshVersionFormatted 2\nDimension 3\nVertices\n8\n";
  for (int v = 0; v < 8; ++v) head += std::to_string(v & 1) + " " + std::to_string((v >> 1) & 1) + " " +
                                      std::to_string(v >> 2) + " 0\n";
  // Lines: 13 Hexahedra, 14 the count, 15 the first hex.
  expect_error(head + "Hexahedra\n1\n1 2 4 3 5 6 8 9 1\n", false, "bad.input:15: hexahedron 1: vertex index 9",
               "out of range 1..8");
  expect_error(head + "Hexahedra\n2\n1 2 4 3 5 6 8 7 1\n1 2 4 3 5 6 8 0 1\n", false,
               "bad.input:16: hexahedron 2: vertex index 0", "");
  // A hex line one vertex short: its reference is taken from the next line.
  expect_error(head + "Hexahedra\n1\n1 2 4 3 5 6 8 7\nEnd\n", false, "bad.input:16:", "expected an integer");
  expect_error(head + "Hexahedra\n1\n1 2 4 3 5 6 8\n", false, "end of file", "hexahedron");
  Meshb b(2, false);
  b.keyword(3);
  b.i32(3);
  b.keyword(4);
  b.integer(8);
  for (int v = 0; v < 8; ++v) {
    for (int k : {v & 1, (v >> 1) & 1, v >> 2}) b.real(k);
    b.integer(0);
  }
  b.keyword(10);
  b.integer(1);
  const std::size_t hex_at = b.buf.size();
  for (int v : {1, 2, 4, 3, 5, 6, 8, 12}) b.integer(v);
  b.integer(1);
  expect_error(b.end(), true, "bad.input: byte " + std::to_string(hex_at) + ": hexahedron 1: vertex index 12",
               "out of range 1..8");
}

TEST(MeditBad, AsciiEveryTruncationInsideABlockFails) {
  Mesh m = hybrid_mesh();
  write_medit(m, kOut + "trunc.mesh");
  std::ifstream in(kOut + "trunc.mesh");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Cut every record line before its last field (inside a record).
  std::size_t failures = 0, cuts = 0;
  for (std::size_t i = text.find("Vertices"); i < text.size(); ++i) {
    if (text[i] != '\n' || i < 2 || !std::isdigit(static_cast<unsigned char>(text[i - 1]))) continue;
    if (text.rfind(' ', i) < text.rfind('\n', i - 1)) continue;  // a count line: cutting leaves a number
    ++cuts;
    try {
      parse_medit(text.substr(0, text.rfind(' ', i) + 1), "t.mesh", false);
    } catch (const Error&) {
      ++failures;
    }
  }
  EXPECT_GT(cuts, 10u);
  EXPECT_EQ(failures, cuts);
}

}  // namespace
}  // namespace lamina::io

TEST(MeditBad, MissingSectionsNameTheEndOfTheFile) {
  auto message = [](auto&& parse) {
    try {
      parse();
    } catch (const lamina::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string no_dim = message([] { lamina::io::parse_medit("MeshVersionFormatted 2\n\nEnd\n", "a.mesh", false); });
  EXPECT_NE(no_dim.find("a.mesh:4 (end of file): no Dimension"), std::string::npos) << no_dim;
  const std::string no_verts =
      message([] { lamina::io::parse_medit("MeshVersionFormatted 2\nDimension 3\nEnd\n", "b.mesh", false); });
  EXPECT_NE(no_verts.find("b.mesh:4 (end of file): no Vertices"), std::string::npos) << no_verts;
  const std::string no_sol =
      message([] { lamina::io::parse_sol("MeshVersionFormatted 2\nDimension 3\nEnd\n", "c.sol", false); });
  EXPECT_NE(no_sol.find("c.sol:4 (end of file): no SolAtVertices"), std::string::npos) << no_sol;
}
