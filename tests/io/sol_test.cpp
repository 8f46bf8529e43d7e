// medit .sol / .solb: the UGAWG linear metric, round trips of several
// fields, bad input.
#include "io/sol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "io/medit.hpp"

namespace lamina::io {
namespace {

const std::string kCases = std::string(LAMINA_SOURCE_DIR) + "/../shared/cases/ugawg/";
const std::string kOut = std::string(LAMINA_BINARY_DIR) + "/tests/sol_test_";

bool exists(const std::string& p) { return std::ifstream(p).good(); }

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Sylvester: all leading principal minors of the medit-ordered
// (m11 m21 m22 m31 m32 m33) matrix positive.
bool spd(const double* m) {
  double a = m[0], b = m[1], c = m[2], d = m[3], e = m[4], f = m[5];
  double m2 = a * c - b * b;
  double m3 = a * (c * f - e * e) - b * (b * f - e * d) + d * (b * e - c * d);
  return a > 0 && m2 > 0 && m3 > 0;
}

TEST(Sol, ReadsUgawgLinearMetric) {
  const std::string sol = kCases + "cube-linear-00.solb", mesh = kCases + "cube-linear-00.meshb";
  if (!exists(sol) || !exists(mesh)) GTEST_SKIP() << "no UGAWG case files";
  std::vector<SolField> f = read_sol(sol);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].type, SolType::SymMatrix);
  ASSERT_EQ(f[0].num_verts(), 64);
  Mesh m = read_medit(mesh);
  ASSERT_EQ(m.num_verts(), 64);
  // The linear metric: h_x = h_y = 0.1, h_z = h0 + 2 (0.1 - h0) |z - 0.5|.
  for (Index v = 0; v < 64; ++v) {
    const double* a = &f[0].values[6 * v];
    EXPECT_TRUE(spd(a)) << "vertex " << v;
    double hz = 0.001 + 2 * (0.1 - 0.001) * std::fabs(m.point(v)[2] - 0.5);
    EXPECT_NEAR(a[0], 100, 1e-9);
    EXPECT_NEAR(a[2], 100, 1e-9);
    EXPECT_NEAR(a[5], 1 / (hz * hz), 1e-6 / (hz * hz));
    EXPECT_EQ(a[1], 0);
    EXPECT_EQ(a[3], 0);
    EXPECT_EQ(a[4], 0);
  }
}

std::vector<SolField> three_fields() {
  SolField s{SolType::Scalar, {1.5, -2.25, 1e-300}};
  SolField v{SolType::Vector, {1, 2, 3, 4, 5, 6, 0.1, 0.2, 0.3}};
  SolField m{SolType::SymMatrix, {}};
  for (int i = 0; i < 18; ++i) m.values.push_back(1.0 / (i + 3));
  return {s, v, m};
}

TEST(Sol, RoundTripSeveralFieldsAsciiAndBinary) {
  std::vector<SolField> f = three_fields();
  for (const char* ext : {".sol", ".solb"}) {
    SCOPED_TRACE(ext);
    write_sol(f, kOut + "three" + ext);
    std::vector<SolField> r = read_sol(kOut + "three" + ext);
    ASSERT_EQ(r.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(r[i].type, f[i].type);
      EXPECT_EQ(r[i].values, f[i].values);  // exact
      EXPECT_EQ(r[i].num_verts(), 3);
    }
  }
}

TEST(Sol, AsciiSkipsOtherKeywordsAndComments) {
  std::string text =
      "MeshVersionFormatted 2\n# comment\nDimension 3\nTime 1.5\nSolAtVertices\n2\n1 1\n3.5\n4.5\nEnd\n";
  std::vector<SolField> r = parse_sol(text, "t.sol", false);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].values, (std::vector<double>{3.5, 4.5}));
}

TEST(Sol, WriterRejectsInconsistentFields) {
  std::vector<SolField> f = three_fields();
  f[1].values.resize(6);  // 2 vertices while the others have 3
  std::string msg = error_of([&] { write_sol(f, kOut + "bad.solb"); });
  EXPECT_NE(msg.find("field 1 has 2 vertices"), std::string::npos) << msg;
  f = three_fields();
  f[2].values.pop_back();
  EXPECT_THROW(write_sol(f, kOut + "bad.sol"), Error);
  EXPECT_THROW(write_sol({}, kOut + "bad.sol"), Error);
  EXPECT_THROW(write_sol(three_fields(), kOut + "bad.txt"), Error);
  EXPECT_FALSE(exists(kOut + "bad.solb"));
}

void expect_error(const std::string& data, bool binary, const std::string& part1, const std::string& part2) {
  std::string msg = error_of([&] { parse_sol(data, "bad.sol", binary); });
  EXPECT_NE(msg.find("bad.sol"), std::string::npos) << msg;
  EXPECT_NE(msg.find(part1), std::string::npos) << msg;
  EXPECT_NE(msg.find(part2), std::string::npos) << msg;
}

TEST(SolBad, Ascii) {
  const std::string head = "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n";
  expect_error(head + "2\n1 4\n", false, ":5:", "unsupported solution type 4");
  expect_error(head + "-1\n1 1\n", false, ":4:", "negative count");
  expect_error(head + "2\n0\n", false, ":5:", "bad number of solution types");
  expect_error(head + "2\n1 1\n1\n", false, "end of file", "solution value");
  expect_error(head + "2\n1 1\n1\nnan\n", false, ":7:", "non-finite");
  expect_error(head + "99999999999\n1 3\n", false, ":5:", "cannot fit");
  expect_error("MeshVersionFormatted 2\nDimension 2\n", false, ":2:", "only Dimension 3");
  expect_error("MeshVersionFormatted 2\nDimension 3\nEnd\n", false, "no SolAtVertices", "");
  expect_error("MeshVersionFormatted 2\nSolAtVertices 1 1 1 1\n", false, ":2:", "before Dimension");
}

TEST(SolBad, BinaryTruncationsAndCorruption) {
  write_sol(three_fields(), kOut + "good.solb");
  std::ifstream in(kOut + "good.solb", std::ios::binary);
  std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t n = 0; n < good.size(); ++n)
    EXPECT_THROW(parse_sol(good.substr(0, n), "t.solb", true), Error) << "length " << n;
  // Layout: 0 code, 4 version, 8 Dimension(code, pos, 3), 20 SolAtVertices
  // code, 24 next, 28 count, 32 ntypes, 36 types...
  auto patch = [&](std::size_t at, std::int32_t v) {
    std::string s = good;
    std::memcpy(&s[at], &v, 4);
    return s;
  };
  expect_error(patch(28, -5), true, "negative count", "byte ");
  expect_error(patch(28, 1 << 30), true, "remain", "byte ");
  expect_error(patch(32, 5000), true, "bad number of solution types", "byte ");
  expect_error(patch(36, 4), true, "unsupported solution type 4", "byte ");
  expect_error(patch(24, 10), true, "bad next-keyword position 10", "byte 20");
  expect_error(patch(24, 1 << 30), true, "bad next-keyword position", "file size");
  expect_error(patch(16, 2), true, "only Dimension 3", "byte ");
  std::string nan = good;
  double q = std::nan("");
  std::memcpy(&nan[48], &q, 8);  // first value (after 3 type words)
  expect_error(nan, true, "non-finite", "byte 48");
}

}  // namespace
}  // namespace lamina::io
