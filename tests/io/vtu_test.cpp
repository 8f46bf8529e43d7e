// .vtu writer: a prism (add_hybrid) + tet + quad + triangle, parsed back.
#include "io/vtu.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <cstdio>
#include <sstream>

#include "base/error.hpp"
#include "hex_mesh.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::io {
namespace {

const std::string kOut = std::string(LAMINA_BINARY_DIR) + "/tests/vtu_test_";

Mesh small_hybrid() {
  Mesh m;
  const Vec3 p[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {9, 9, 9}, {0.3, 0.3, 2}};
  for (const Vec3& q : p) m.add_vertex(q);
  const Index prism[6] = {0, 1, 2, 3, 4, 5};
  add_hybrid(m, HybridType::Prism, prism, 4);
  m.add_tet(3, 4, 5, 7, 6);
  const Index quad[4] = {1, 2, 5, 4};
  add_hybrid(m, HybridType::Quad, quad, 8);
  m.add_tri(0, 2, 1, 9);
  return m;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string attribute(const std::string& xml, const std::string& name) {
  std::size_t a = xml.find(name + "=\"");
  if (a == std::string::npos) return "";
  a += name.size() + 2;
  return xml.substr(a, xml.find('"', a) - a);
}

// The numbers of the DataArray whose opening tag starts at or after `from`
// and contains `key` (e.g. Name="types").
std::vector<double> array(const std::string& xml, const std::string& key) {
  std::size_t a = xml.find(key);
  EXPECT_NE(a, std::string::npos) << key;
  if (a == std::string::npos) return {};
  std::size_t open = xml.rfind("<DataArray", a), start = xml.find('>', a) + 1;
  EXPECT_NE(open, std::string::npos);
  std::size_t end = xml.find("</DataArray>", start);
  std::istringstream in(xml.substr(start, end - start));
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

TEST(Vtu, VolumeCellsOrder) {
  Mesh m = small_hybrid();
  std::vector<VolumeCell> c = volume_cells(m);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FALSE(c[0].is_tet);
  EXPECT_EQ(c[0].type, HybridType::Prism);
  EXPECT_EQ(c[0].id, 0);
  EXPECT_TRUE(c[1].is_tet);
  EXPECT_EQ(c[1].id, 3);  // slots 0..2 are the prism's tets
}

TEST(Vtu, WritesHybridMeshThatParsesBack) {
  Mesh m = small_hybrid();
  const std::string path = kOut + "hybrid.vtu";
  write_vtu(m, path, {{"quality", {0.5, 0.25}}});
  std::string xml = slurp(path);
  EXPECT_EQ(xml.rfind("<?xml", 0), 0u);
  EXPECT_NE(xml.find("</VTKFile>"), std::string::npos);
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), "8");
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "4");
  std::vector<double> pts = array(xml, "NumberOfComponents=\"3\"");
  ASSERT_EQ(pts.size(), 24u);
  EXPECT_EQ(pts[3 * 7 + 2], 2.0);
  EXPECT_EQ(array(xml, "Name=\"types\""), (std::vector<double>{13, 10, 9, 5}));
  EXPECT_EQ(array(xml, "Name=\"offsets\""), (std::vector<double>{6, 10, 14, 17}));
  std::vector<double> conn = array(xml, "Name=\"connectivity\"");
  ASSERT_EQ(conn.size(), 17u);
  EXPECT_EQ(std::vector<double>(conn.begin(), conn.begin() + 6), (std::vector<double>{0, 2, 1, 3, 5, 4}));
  // VTK wedge rule: the right-hand normal of 0,1,2 points away from 3,4,5.
  auto P = [&](int i, int k) { return pts[3 * static_cast<int>(conn[i]) + k]; };
  double u[3], w[3], h[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = P(1, k) - P(0, k);
    w[k] = P(2, k) - P(0, k);
    h[k] = (P(3, k) + P(4, k) + P(5, k) - P(0, k) - P(1, k) - P(2, k)) / 3;
  }
  double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  EXPECT_LT(n[0] * h[0] + n[1] * h[1] + n[2] * h[2], 0);
  EXPECT_EQ(std::vector<double>(conn.begin() + 6, conn.begin() + 10), (std::vector<double>{3, 4, 5, 7}));
  EXPECT_EQ(array(xml, "Name=\"tag\""), (std::vector<double>{4, 6, 8, 9}));
  EXPECT_EQ(array(xml, "Name=\"dim\""), (std::vector<double>{3, 3, 2, 2}));
  EXPECT_EQ(array(xml, "Name=\"quality\""), (std::vector<double>{0.5, 0.25, 0, 0}));
  EXPECT_NE(xml.find("Name=\"tag\" format"), std::string::npos);
  EXPECT_NE(xml.find("type=\"Int32\" Name=\"dim\""), std::string::npos);
}

TEST(Vtu, HexahedraAreVtkType12InGmshOrder) {
  const Mesh m = test::hex_mesh();
  const std::vector<VolumeCell> vol = volume_cells(m);
  ASSERT_EQ(vol.size(), 3u);  // the two hexes and the prism; no tet is left uncovered
  EXPECT_EQ(vol[0].type, HybridType::Hex);
  EXPECT_EQ(vol[1].type, HybridType::Hex);
  EXPECT_EQ(vol[2].type, HybridType::Prism);
  const std::string path = kOut + "hex.vtu";
  write_vtu(m, path, {{"layer", {0, 1, 2}}});
  const std::string xml = slurp(path);
  EXPECT_EQ(attribute(xml, "NumberOfCells"), "7");
  EXPECT_EQ(array(xml, "Name=\"types\""), (std::vector<double>{12, 12, 13, 9, 9, 9, 5}));
  EXPECT_EQ(array(xml, "Name=\"offsets\""), (std::vector<double>{8, 16, 22, 26, 30, 34, 37}));
  EXPECT_EQ(array(xml, "Name=\"tag\""), (std::vector<double>{1, 1, 2, 11, 12, 13, 14}));
  EXPECT_EQ(array(xml, "Name=\"layer\""), (std::vector<double>{0, 1, 2, 0, 0, 0, 0}));
  const std::vector<double> conn = array(xml, "Name=\"connectivity\"");
  const std::vector<double> pts = array(xml, "NumberOfComponents=\"3\"");
  ASSERT_EQ(conn.size(), 37u);
  for (int c = 0; c < 2; ++c) {
    const HybridElement& h = m.hybrids[c];
    EXPECT_EQ(std::vector<double>(conn.begin() + 8 * c, conn.begin() + 8 * c + 8),
              std::vector<double>(h.verts.begin(), h.verts.end()));
    // VTK's rule: the right-hand normal of 0,1,2,3 points towards 4,5,6,7.
    auto P = [&](int i, int k) { return pts[3 * static_cast<int>(conn[8 * c + i]) + k]; };
    double u[3], w[3], up[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = P(1, k) - P(0, k);
      w[k] = P(3, k) - P(0, k);
      up[k] = P(4, k) - P(0, k);
    }
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    EXPECT_GT(n[0] * up[0] + n[1] * up[1] + n[2] * up[2], 0) << "hex " << c;
  }
}

TEST(Vtu, WrongLengthCellArrayThrowsAndWritesNothing) {
  Mesh m = small_hybrid();
  const std::string path = kOut + "wrong.vtu";
  std::remove(path.c_str());
  try {
    write_vtu(m, path, {{"quality", {1, 2, 3}}});
    FAIL() << "no error";
  } catch (const Error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("quality"), std::string::npos) << msg;
    EXPECT_NE(msg.find("3 values"), std::string::npos) << msg;
    EXPECT_NE(msg.find("2 volume cells"), std::string::npos) << msg;
  }
  EXPECT_FALSE(std::ifstream(path).good());
}

TEST(Vtu, NamesAreEscapedAndBadPathThrows) {
  Mesh m = small_hybrid();
  write_vtu(m, kOut + "escape.vtu", {{"a<b&\"c\"", {1, 2}}});
  EXPECT_NE(slurp(kOut + "escape.vtu").find("Name=\"a&lt;b&amp;&quot;c&quot;\""), std::string::npos);
  EXPECT_THROW(write_vtu(m, kOut + "no/such/dir/x.vtu"), Error);
}

}  // namespace
}  // namespace lamina::io
