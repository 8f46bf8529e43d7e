// Gmsh MSH I/O: round trips (ASCII, binary), gmsh's own 4.1 / 2.2 output
// (generated at test time from tests/data/msh_*.geo), and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "base/error.hpp"
#include "io/file.hpp"
#include "io/msh.hpp"
#include "mesh/generate.hpp"
#include "mesh/hybrid.hpp"
#include "hex_mesh.hpp"

namespace fs = std::filesystem;
using namespace lamina;

namespace {

std::string tmp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path d = fs::path(LAMINA_BINARY_DIR) / "tests" / "msh_tmp" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::create_directories(d);
  return d.string();
}

// Runs gmsh on tests/data/<geo> into dir; returns the output path.
std::string run_gmsh(const std::string& geo, const std::string& dir, const std::string& format, bool binary) {
  std::string out = dir + "/" + geo + "." + format + (binary ? ".bin" : "") + ".msh";
  std::string cmd = "/usr/bin/gmsh -3 " + std::string(LAMINA_SOURCE_DIR) + "/tests/data/" + geo + " -o " + out +
                    " -format " + format + (binary ? " -bin" : "") + " > " + out + ".log 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

// A box with every element kind: tets, triangles, edges, a prism, a pyramid,
// a quad, non-positive tags, a dead tet, names, and coordinates that need
// all 17 digits.
Mesh sample_mesh() {
  Mesh m = generate_box(2);
  for (Index v = 0; v < m.num_verts(); ++v) {
    Vec3 p = m.point(v);
    m.set_point(v, {p[0] * M_PI, p[1] / 3.0, p[2] + 1e-13 * v});
  }
  Index base = m.num_verts();
  const double z0 = 5;
  Vec3 pts[] = {{0, 0, z0}, {1, 0, z0}, {0, 1, z0}, {0, 0, z0 + 1}, {1, 0, z0 + 1}, {0, 1, z0 + 1}, {1, 1, z0}};
  for (const Vec3& p : pts) m.add_vertex(p);
  Index prism[6] = {base, base + 1, base + 2, base + 3, base + 4, base + 5};
  add_hybrid(m, HybridType::Prism, prism, 7);
  Index pyr[5] = {base + 1, base + 6, base + 2, base, base + 3};
  add_hybrid(m, HybridType::Pyramid, pyr, 0);
  Index quad[4] = {base, base + 2, base + 6, base + 1};
  add_hybrid(m, HybridType::Quad, quad, 9);
  m.add_tet(0, 1, 3, 9, -4);
  m.add_tri(0, 1, 2, 0);
  m.add_edge(0, 1, 31);
  m.add_edge(1, 2, 0);
  m.remove_tet(3);
  m.region_names[7] = "prism region";
  m.curve_names[31] = "a curve";
  return m;
}

Mesh round_trip(const Mesh& m, bool binary) {
  std::string path = tmp_dir() + (binary ? "/rt.bin.msh" : "/rt.msh");
  io::write_msh(m, path, {binary});
  return io::read_msh(path);
}

std::size_t count_type(const Mesh& m, HybridType t) {
  std::size_t n = 0;
  for (const auto& h : m.hybrids) n += h.type == t;
  return n;
}

std::set<Index> tags(const std::vector<Index>& a2tag) { return {a2tag.begin(), a2tag.end()}; }

// same_content after snapping b's coordinates to a's where they differ by
// rounding only (gmsh prints 16 digits in ASCII, so its ASCII and binary
// files differ in the last bit).
bool same_up_to_rounding(const Mesh& a, Mesh b, std::string* why) {
  if (a.num_verts() == b.num_verts()) {
    for (std::size_t i = 0; i < a.vert2coords.size(); ++i) {
      double x = a.vert2coords[i], y = b.vert2coords[i];
      if (std::abs(x - y) <= 1e-15 * std::max(1.0, std::abs(x))) b.vert2coords[i] = x;
    }
  }
  return a.same_content(b, why);
}

void expect_positive_tets(const Mesh& m) {
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (m.tet_alive(t)) {
      EXPECT_GT(tet_volume(m, t), 0) << "tet " << t;
    }
  }
}

}  // namespace

// ------------------------------------------------------------ round trips

TEST(MshRoundTrip, AsciiIsLossless) {
  Mesh m = sample_mesh();
  Mesh r = round_trip(m, false);
  std::string why;
  EXPECT_TRUE(m.same_content(r, &why)) << why;
  EXPECT_EQ(r.num_live_tets(), m.num_live_tets());
  EXPECT_EQ(r.hybrids.size(), 3u);
}

TEST(MshRoundTrip, BinaryIsLossless) {
  Mesh m = sample_mesh();
  Mesh r = round_trip(m, true);
  std::string why;
  EXPECT_TRUE(m.same_content(r, &why)) << why;
  EXPECT_EQ(r.surface_names, m.surface_names);
}

TEST(MshRoundTrip, SecondTripKeepsHybridOrder) {
  Mesh r1 = round_trip(sample_mesh(), false);
  Mesh r2 = round_trip(r1, true);
  ASSERT_EQ(r1.hybrids.size(), r2.hybrids.size());
  for (std::size_t h = 0; h < r1.hybrids.size(); ++h) {
    EXPECT_EQ(r1.hybrids[h].verts, r2.hybrids[h].verts);
    EXPECT_EQ(r1.hybrids[h].parts, r2.hybrids[h].parts);
  }
  EXPECT_EQ(r1.tet2verts, r2.tet2verts);
  EXPECT_EQ(r1.tri2verts, r2.tri2verts);
}

TEST(MshRoundTrip, EmptyAndVertexOnlyMeshes) {
  Mesh empty;
  EXPECT_EQ(round_trip(empty, false).num_verts(), 0);
  Mesh pts;
  pts.add_vertex({1.0 / 3, 2, 3});
  pts.add_vertex({4, 5, 6});
  Mesh r = round_trip(pts, true);
  std::string why;
  EXPECT_TRUE(pts.same_content(r, &why)) << why;
}

TEST(MshRoundTrip, WriteFailureLeavesNoFile) {
  std::string path = tmp_dir() + "/no/such/dir/x.msh";
  EXPECT_THROW(io::write_msh(sample_mesh(), path), Error);
  EXPECT_FALSE(fs::exists(path));
}

// ---------------------------------------------------------- gmsh's output

TEST(MshGmsh, BoxReadsInAllFormats) {
  std::string dir = tmp_dir();
  std::vector<Mesh> meshes;
  for (auto fmt : {"msh41", "msh22"})
    for (bool bin : {false, true}) meshes.push_back(io::read_msh(run_gmsh("msh_box.geo", dir, fmt, bin)));
  const Mesh& m = meshes[0];
  EXPECT_GT(m.num_live_tets(), 10);
  EXPECT_GT(m.num_tris(), 10);
  EXPECT_GT(m.num_edges(), 0);
  EXPECT_EQ(tags(m.tet2tag), (std::set<Index>{21}));
  EXPECT_EQ(tags(m.tri2tag), (std::set<Index>{11, 12, 13}));
  EXPECT_EQ(tags(m.edge2tag), (std::set<Index>{31}));
  EXPECT_EQ(m.region_names.at(21), "solid");
  EXPECT_EQ(m.surface_names.at(11), "bottom");
  EXPECT_EQ(m.surface_names.at(12), "top");
  EXPECT_EQ(m.surface_names.count(13), 0u);
  EXPECT_EQ(m.curve_names.at(31), "edge");
  expect_positive_tets(m);
  std::string why;
  EXPECT_TRUE(meshes[0].same_content(meshes[2], &why)) << "4.1 vs 2.2 ASCII: " << why;
  EXPECT_TRUE(meshes[1].same_content(meshes[3], &why)) << "4.1 vs 2.2 binary: " << why;
  EXPECT_TRUE(same_up_to_rounding(meshes[0], meshes[1], &why)) << "ASCII vs binary: " << why;
  EXPECT_TRUE(m.same_content(round_trip(m, true), &why)) << why;
}

TEST(MshGmsh, HybridPrismsPyramidsQuads) {
  std::string dir = tmp_dir();
  Mesh m = io::read_msh(run_gmsh("msh_hybrid.geo", dir, "msh41", false));
  EXPECT_GT(count_type(m, HybridType::Prism), 0u);
  EXPECT_GT(count_type(m, HybridType::Pyramid), 0u);
  EXPECT_GT(count_type(m, HybridType::Quad), 0u);
  EXPECT_EQ(tags(m.tet2tag), (std::set<Index>{10, 20}));
  EXPECT_EQ(tags(m.tri2tag), (std::set<Index>{1, 2, 3}));
  EXPECT_EQ(m.region_names.at(10), "layer");
  EXPECT_EQ(m.surface_names.at(1), "wall");
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) EXPECT_TRUE(hybrid_intact(m, h));
  expect_positive_tets(m);  // gmsh's tets and the parts split from its prisms / pyramids
  std::string why;
  EXPECT_TRUE(m.same_content(io::read_msh(run_gmsh("msh_hybrid.geo", dir, "msh22", false)), &why)) << why;
  Mesh bin41 = io::read_msh(run_gmsh("msh_hybrid.geo", dir, "msh41", true));
  EXPECT_TRUE(bin41.same_content(io::read_msh(run_gmsh("msh_hybrid.geo", dir, "msh22", true)), &why)) << why;
  EXPECT_TRUE(same_up_to_rounding(m, bin41, &why)) << why;
  for (bool bin : {false, true}) EXPECT_TRUE(m.same_content(round_trip(m, bin), &why)) << why;
  EXPECT_TRUE(bin41.same_content(round_trip(bin41, false), &why)) << why;
}

TEST(MshGmsh, GmshReadsOurOutput) {
  std::string dir = tmp_dir();
  Mesh m = io::read_msh(run_gmsh("msh_hybrid.geo", dir, "msh41", false));
  for (bool bin : {false, true}) {
    std::string ours = dir + (bin ? "/ours.bin.msh" : "/ours.msh");
    std::string back = dir + "/back.msh";
    io::write_msh(m, ours, {bin});
    std::string cmd = "/usr/bin/gmsh -0 " + ours + " -o " + back + " -format msh22 > " + back + ".log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    Mesh r = io::read_msh(back);
    std::string why;
    EXPECT_TRUE(m.same_content(r, &why)) << why;
  }
}

// -------------------------------------------------------------- bad input

namespace {

// The written ASCII / binary form of a small mesh, to corrupt.
std::string good_file(bool binary) {
  Mesh m = generate_box(1);
  m.add_edge(0, 1, 5);
  std::string path = tmp_dir() + (binary ? "/good.bin.msh" : "/good.msh");
  io::write_msh(m, path, {binary});
  return io::read_file(path);
}

int line_at(const std::string& s, std::size_t pos) {
  return 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

// Position of the start of the n-th line (0-based) after the line holding `marker`.
std::size_t line_after(const std::string& s, const std::string& marker, int n) {
  std::size_t p = s.find(marker);
  EXPECT_NE(p, std::string::npos) << marker;
  for (int k = 0; k <= n; ++k) p = s.find('\n', p) + 1;
  return p;
}

void replace_line(std::string& s, std::size_t start, const std::string& text) {
  s.replace(start, s.find('\n', start) - start, text);
}

std::string error_of(const std::string& text) {
  try {
    io::parse_msh(text, "bad.msh");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

// Expects an error naming bad.msh at `line` and containing `what`.
void expect_line_error(const std::string& text, int line, const std::string& what) {
  std::string msg = error_of(text);
  EXPECT_NE(msg.find("bad.msh:" + std::to_string(line) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find(what), std::string::npos) << msg;
}

void expect_byte_error(const std::string& data, std::size_t byte, const std::string& what) {
  std::string msg = error_of(data);
  EXPECT_NE(msg.find("bad.msh: byte " + std::to_string(byte) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find(what), std::string::npos) << msg;
}

template <typename T>
void poke(std::string& s, std::size_t at, T v) {
  std::memcpy(&s[at], &v, sizeof v);
}

}  // namespace

TEST(MshBadAscii, GoodFileParses) {
  Mesh m = io::parse_msh(good_file(false), "good.msh");
  EXPECT_EQ(m.num_live_tets(), 6);
  EXPECT_EQ(m.num_edges(), 1);
}

TEST(MshBadAscii, Truncated) {
  std::string s = good_file(false);
  for (const char* at : {"$Elements", "$Nodes", "$Entities"}) {
    std::string t = s.substr(0, s.find(at) + 30);
    std::string msg = error_of(t);
    // Either the count that cannot fit (at its line) or the end of file.
    bool count = msg.find("larger than the remaining") != std::string::npos;
    bool eof = msg.find("bad.msh:" + std::to_string(line_at(t, t.size())) + ": unexpected end") != std::string::npos;
    EXPECT_TRUE(count || eof) << msg;
    EXPECT_EQ(msg.rfind("bad.msh:", 0), 0u) << msg;
  }
  std::string t = s.substr(0, s.find("$EndElements"));
  expect_line_error(t, line_at(t, t.size()), "missing $EndElements");
}

TEST(MshBadAscii, NodeBlockCountInconsistent) {
  std::string s = good_file(false);
  std::size_t header = line_after(s, "$Nodes", 1);  // "dim tag 0 8"
  std::string more = s;
  replace_line(more, header, "3 1 0 9");
  expect_line_error(more, line_at(s, header), "more than the 8 nodes");
  std::string fewer = s;
  replace_line(fewer, header, "3 1 0 7");
  expect_line_error(fewer, line_at(s, header) + 8, "too few values");
  std::string total = s;
  replace_line(total, line_after(s, "$Nodes", 0), "1 9 1 9");
  expect_line_error(total, line_at(s, header), "hold 8 nodes but $Nodes declares 9");
}

TEST(MshBadAscii, ElementCountsInconsistent) {
  std::string s = good_file(false);
  std::size_t totals = line_after(s, "$Elements", 0);
  std::string line(s, totals, s.find('\n', totals) - totals);
  std::size_t n = std::stoul(line.substr(line.find(' ') + 1));
  std::string more = s;
  std::string blocks = line.substr(0, line.find(' '));
  replace_line(more, totals, blocks + " " + std::to_string(n + 1) + " 1 " + std::to_string(n + 1));
  expect_line_error(more, line_at(s, totals) + 1, "declares " + std::to_string(n + 1));
  // An extra element line after the last block.
  std::string extra = s;
  std::size_t end = extra.find("$EndElements");
  extra.insert(end, "99 1 2 3 4\n");
  expect_line_error(extra, line_at(extra, end), "expected $EndElements");
  // A section that ends before the declared elements.
  std::string early = s;
  std::size_t last = early.rfind('\n', end - 2) + 1;
  early.erase(last, end - last);
  expect_line_error(early, line_at(early, last), "section ends after");
}

TEST(MshBadAscii, UndefinedNodeAndUnknownType) {
  std::string s = good_file(false);
  std::size_t hdr = s.find("\n3 1 4 6\n") + 1;  // the tet block of region 1
  ASSERT_NE(hdr, 0u);
  std::size_t tet = s.find('\n', hdr) + 1;
  std::string undef = s;
  replace_line(undef, tet, "1000 1 2 3 999");
  expect_line_error(undef, line_at(s, tet), "undefined node tag 999");
  for (const char* type : {"12", "11", "-2"}) {  // 12: a second-order hexahedron
    std::string unk = s;
    replace_line(unk, hdr, std::string("3 1 ") + type + " 6");
    expect_line_error(unk, line_at(s, hdr), std::string("unsupported element type ") + type);
  }
}

TEST(MshBadAscii, NonFiniteCoordinates) {
  std::string s = good_file(false);
  std::size_t coord = line_after(s, "$Nodes", 10);  // after header, block header, 8 tags
  for (const char* bad : {"nan 0 0", "0 inf 0", "0 0 -Infinity"}) {
    std::string t = s;
    replace_line(t, coord, bad);
    expect_line_error(t, line_at(s, coord), "non-finite");
  }
}

TEST(MshBadAscii, MissingSectionsAndMarkers) {
  std::string s = good_file(false);
  auto cut = [&](const std::string& from, const std::string& to) {
    std::string t = s;
    std::size_t a = t.find(from), b = t.find(to) + to.size() + 1;
    t.erase(a, b - a);
    return t;
  };
  std::string no_nodes = cut("$Nodes", "$EndNodes");
  expect_line_error(no_nodes, line_at(no_nodes, no_nodes.find("$Elements")) , "$Elements before $Nodes");
  std::string no_elems = cut("$Elements", "$EndElements");
  expect_line_error(no_elems, line_at(no_elems, no_elems.size()), "missing $Elements");
  std::string no_end = s;
  std::size_t e = no_end.find("$EndNodes");
  no_end.erase(e, 10);
  expect_line_error(no_end, line_at(no_end, e), "expected $EndNodes");
  std::string no_end_fmt = s;
  no_end_fmt.erase(no_end_fmt.find("$EndMeshFormat"), 15);
  expect_line_error(no_end_fmt, 3, "expected $EndMeshFormat");
  std::string unknown = s;
  unknown.insert(unknown.find("$Nodes"), "$Periodic\n1 2 3 $x\n$EndPeriodic\n");
  std::string why;
  EXPECT_TRUE(io::parse_msh(s, "a").same_content(io::parse_msh(unknown, "b"), &why)) << why;
  std::string open = s;
  open.insert(open.find("$Nodes"), "$Periodic\n1 2 3\n");
  expect_line_error(open, line_at(open, open.find("$Periodic")), "missing $EndPeriodic");
  expect_line_error("hello", 1, "not a Gmsh MSH file");
  expect_line_error("", 1, "not a Gmsh MSH file");
}

TEST(MshBadAscii, UnsupportedVersion) {
  std::string s = good_file(false);
  for (const char* v : {"4.0", "3.0", "1", "x"}) {
    std::string t = s;
    t.replace(t.find("4.1"), 3, v);
    expect_line_error(t, 2, "unsupported MSH version");
  }
}

TEST(MshBadAscii, DuplicateNodeTag) {
  std::string s = good_file(false);
  std::size_t second = line_after(s, "$Nodes", 3);
  replace_line(s, second, "1");
  expect_line_error(s, line_at(s, second), "duplicate node tag 1");
}

TEST(MshBadAscii, NegativeAndAbsurdCounts) {
  std::string s = good_file(false);
  std::size_t totals = line_after(s, "$Nodes", 0);
  std::string neg = s;
  replace_line(neg, totals, "1 -8 1 8");
  expect_line_error(neg, line_at(s, totals), "negative");
  std::string huge = s;
  replace_line(huge, totals, "1 800000000000000 1 8");
  expect_line_error(huge, line_at(s, totals), "larger than the remaining");
  std::string huge_block = s;
  replace_line(huge_block, line_after(s, "$Nodes", 1), "3 1 0 4000000000000000000");
  expect_line_error(huge_block, line_at(s, totals) + 1, "larger than the remaining");
  std::string names = s;
  names.insert(names.find("$Entities"), "$PhysicalNames\n900000000000\n$EndPhysicalNames\n");
  expect_line_error(names, line_at(names, names.find("900000")), "larger than the remaining");
}

TEST(MshBadAscii, Msh22FromGmsh) {
  std::string s = io::read_file(run_gmsh("msh_box.geo", tmp_dir(), "msh22", false));
  EXPECT_GT(io::parse_msh(s, "ok").num_live_tets(), 0);
  std::size_t elems = line_after(s, "$Elements", 0);
  std::string line(s, elems, s.find('\n', elems) - elems);
  std::string more = s;
  replace_line(more, elems, std::to_string(std::stol(line) + 1));
  std::size_t end = more.find("$EndElements");
  expect_line_error(more, line_at(more, end), "section ends after");
  std::size_t first = line_after(s, "$Elements", 1);
  std::string unk = s;
  replace_line(unk, first, "1 29 2 0 1 1");
  expect_line_error(unk, line_at(s, first), "unsupported element type 29");
  std::string undef = s;
  replace_line(undef, first, "1 15 2 0 1 123456");
  expect_line_error(undef, line_at(s, first), "undefined node tag 123456");
  std::string dup = s;
  std::size_t node2 = line_after(s, "$Nodes", 2);
  replace_line(dup, node2, "1 0 0 0");
  expect_line_error(dup, line_at(s, node2), "duplicate node tag 1");
}

TEST(MshBadBinary, CorruptedData) {
  std::string s = good_file(true);
  EXPECT_EQ(io::parse_msh(s, "ok").num_live_tets(), 6);
  std::size_t nodes = s.find("$Nodes\n") + 7;
  std::size_t elems = s.find("$Elements\n") + 10;
  std::string huge = s;
  poke<std::uint64_t>(huge, nodes + 8, 1ull << 40);
  expect_byte_error(huge, nodes, "larger than the remaining");
  std::string dup = s;
  std::size_t tags = nodes + 32 + 12 + 8;
  poke<std::uint64_t>(dup, tags + 8, 1);
  expect_byte_error(dup, tags + 8, "duplicate node tag 1");
  std::string nan = s;
  std::size_t coords = tags + 8 * 8;
  poke<double>(nan, coords + 8, std::nan(""));
  expect_byte_error(nan, coords + 8, "non-finite");
  std::string type = s;
  std::size_t block = elems + 32;
  poke<std::int32_t>(type, block + 8, 99);
  expect_byte_error(type, block, "unsupported element type 99");
  std::string undef = s;
  poke<std::uint64_t>(undef, block + 20 + 8, 77);
  expect_byte_error(undef, block + 20, "undefined node tag 77");
  std::string more = s;
  poke<std::uint64_t>(more, elems + 8, 1000);
  EXPECT_NE(error_of(more).find("bad.msh: byte "), std::string::npos) << error_of(more);
  for (std::size_t cut : {nodes + 20, elems + 50, s.size() - 20}) {
    std::string msg = error_of(s.substr(0, cut));
    EXPECT_NE(msg.find("bad.msh"), std::string::npos) << msg;
    EXPECT_TRUE(msg.find("byte") != std::string::npos || msg.find("end of file") != std::string::npos) << msg;
  }
  std::string endian = s;
  poke<std::int32_t>(endian, s.find("4.1 1 8\n") + 8, 7);
  EXPECT_NE(error_of(endian).find("endianness"), std::string::npos);
}

TEST(MshBadBinary, Msh22Binary) {
  std::string s = io::read_file(run_gmsh("msh_box.geo", tmp_dir(), "msh22", true));
  EXPECT_GT(io::parse_msh(s, "ok").num_live_tets(), 0);
  std::size_t elems = s.find("$Elements\n") + 10;
  std::size_t data = s.find('\n', elems) + 1;
  std::string type = s;
  poke<std::int32_t>(type, data, 42);
  expect_byte_error(type, data, "unsupported element type 42");
  std::string count = s;
  poke<std::int32_t>(count, data + 4, 1 << 30);
  expect_byte_error(count, data, "inconsistent");
  std::string msg = error_of(s.substr(0, data + 30));
  EXPECT_NE(msg.find("bad.msh: byte "), std::string::npos) << msg;
}

// ------------------------------------------------- node tags, robustness

namespace {

// MSH 2.2 ASCII text of m's vertices and tets/triangles, with node tags
// tag_of(v) written in reverse vertex order.
template <typename TagOf>
std::string msh22_text(const Mesh& m, TagOf tag_of) {
  std::ostringstream os;
  os.precision(17);
  os << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << m.num_verts() << "\n";
  for (Index v = 0; v < m.num_verts(); ++v) {
    Vec3 p = m.point(v);
    os << tag_of(v) << " " << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  os << "$EndNodes\n$Elements\n" << m.num_live_tets() + m.num_tris() << "\n";
  std::int64_t k = 1;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    const Index* v = m.tet(t);
    os << k++ << " 4 2 " << m.tet2tag[t] << " 1 " << tag_of(v[0]) << " " << tag_of(v[1]) << " " << tag_of(v[2])
       << " " << tag_of(v[3]) << "\n";
  }
  for (Index f = 0; f < m.num_tris(); ++f) {
    const Index* v = m.tri(f);
    os << k++ << " 2 2 " << m.tri2tag[f] << " 1 " << tag_of(v[0]) << " " << tag_of(v[1]) << " " << tag_of(v[2]) << "\n";
  }
  os << "$EndElements\n";
  return os.str();
}

}  // namespace

TEST(MshNodeTags, SparseAndUnorderedTags) {
  Mesh m = generate_box(2);
  m.region_names.clear();
  m.surface_names.clear();
  const std::int64_t n = m.num_verts();
  auto dense = [n](Index v) { return n - v; };
  auto sparse = [n](Index v) { return (n - v) * std::int64_t{1000003} + 5; };
  for (const std::string& text : {msh22_text(m, dense), msh22_text(m, sparse)}) {
    Mesh r = io::parse_msh(text, "tags.msh");
    std::string why;
    EXPECT_TRUE(m.same_content(r, &why)) << why;
  }
}

TEST(MshRobustness, EveryTruncationAndByteFlipIsAnError) {
  for (bool binary : {false, true}) {
    std::string s = good_file(binary);
    std::size_t errors = 0, cases = 0;
    auto attempt = [&](const std::string& data) {
      ++cases;
      try {
        io::parse_msh(data, "fuzz.msh");
      } catch (const Error& e) {
        ++errors;
        EXPECT_EQ(std::string(e.what()).rfind("fuzz.msh", 0), 0u) << e.what();
      }  // any other exception fails the test
    };
    for (std::size_t cut = 0; cut + 1 < s.size(); cut += 3) attempt(s.substr(0, cut));
    EXPECT_EQ(errors, cases) << "a truncated file was accepted";
    for (std::size_t at = 0; at < s.size(); at += 5)
      for (char c : {'\xff', '9', '$', '\0'}) {
        std::string t = s;
        t[at] = c;
        attempt(t);
      }
  }
}

// ------------------------------------------------------------ layer index

namespace {

// Live tets by their vertices -> layer (tet2layer per slot).
std::map<std::array<Index, 4>, int> layer_by_tet(const Mesh& m, const std::vector<int>& tet2layer) {
  std::map<std::array<Index, 4>, int> out;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    std::array<Index, 4> v;
    std::copy_n(m.tet(t), 4, v.begin());
    std::sort(v.begin(), v.end());
    out[v] = t < static_cast<Index>(tet2layer.size()) ? tet2layer[t] : -1;
  }
  return out;
}

// sample_mesh with a layer index: tets t % 4 - 1 (so some have none), the
// parts of each hybrid 2.
std::vector<int> sample_layers(const Mesh& m) {
  std::vector<int> layer(m.num_tet_slots());
  for (Index t = 0; t < m.num_tet_slots(); ++t) layer[t] = t % 4 - 1;
  for (const HybridElement& h : m.hybrids)
    for (int p = 0; p < hybrid_num_parts(h.type) && h.type != HybridType::Quad; ++p) layer[h.parts[p]] = 2;
  return layer;
}

// The text of m written as MSH 4.1 with the layer index, in tmp_dir()/name.
std::string msh_text_with_layers(const Mesh& m, const std::vector<int>& layer, bool binary, const std::string& name) {
  io::MshWriteOptions o;
  o.binary = binary;
  o.tet2layer = &layer;
  const std::string path = tmp_dir() + "/" + name;
  io::write_msh(m, path, o);
  return io::read_file(path);
}

std::string sample_with_layers() {
  const Mesh m = sample_mesh();
  return msh_text_with_layers(m, sample_layers(m), false, "layers.msh");
}

}  // namespace

TEST(MshLayers, LayerIndexRoundTripsInAsciiAndBinary) {
  const Mesh m = sample_mesh();
  const std::vector<int> layer = sample_layers(m);
  for (bool binary : {false, true}) {
    io::MshWriteOptions o;
    o.binary = binary;
    o.tet2layer = &layer;
    const std::string path = tmp_dir() + (binary ? "/l.bin.msh" : "/l.msh");
    io::write_msh(m, path, o);
    std::vector<int> back;
    const Mesh r = io::read_msh(path, &back);
    ASSERT_EQ(back.size(), static_cast<std::size_t>(r.num_tet_slots()));
    EXPECT_EQ(layer_by_tet(r, back), layer_by_tet(m, layer)) << (binary ? "binary" : "ascii");
    for (const HybridElement& h : r.hybrids) {
      if (h.type != HybridType::Quad) {
        EXPECT_EQ(h.layer, 2);
      }
    }
  }
  // Without an index nothing is written, and nothing is read.
  const std::string path = tmp_dir() + "/none.msh";
  io::write_msh(m, path);
  std::vector<int> back{1, 2, 3};
  io::read_msh(path, &back);
  EXPECT_TRUE(back.empty());
  EXPECT_EQ(io::read_file(path).find("$ElementData"), std::string::npos);
}

TEST(MshLayers, OtherViewsAreSkipped) {
  std::string s = sample_with_layers();
  s.replace(s.find("\"lamina_layer\""), 14, "\"pressure\"");
  std::vector<int> back;
  const Mesh r = io::parse_msh(s, "other.msh", &back);
  EXPECT_TRUE(back.empty());
  EXPECT_GT(r.num_live_tets(), 0);
}

TEST(MshLayers, BadLayerDataIsAnErrorAtItsLine) {
  const std::string good = sample_with_layers();
  const std::size_t first = line_after(good, "$ElementData", 8);  // the first entry
  const int line = line_at(good, first);
  {
    std::string s = good;
    replace_line(s, first, "99999 1");
    expect_line_error(s, line, "element 99999 is not a volume element");
  }
  {
    std::string s = good;
    const std::string tag = s.substr(first, s.find(' ', first) - first);
    replace_line(s, first, tag + " 1.5");
    expect_line_error(s, line, "must be a whole number");
    replace_line(s, first, tag + " nan");
    expect_line_error(s, line, "");
  }
  {
    std::string s = good;
    replace_line(s, line_after(good, "$ElementData", 6), "2");  // components
    expect_line_error(s, line - 1, "expected 1 component");  // found once the integer tags are read
  }
  {
    std::string s = good;
    const std::size_t count_at = line_after(good, "$ElementData", 7);
    const int n = std::stoi(s.substr(count_at, s.find('\n', count_at) - count_at));
    replace_line(s, count_at, std::to_string(n + 1));
    expect_line_error(s, line_at(s, s.find("$EndElementData")), "section ends after");
  }
  {
    // Before $Elements: the tags would refer to nothing yet.
    std::string s = good;
    const std::size_t a = s.find("$ElementData"), b = s.find("$EndElementData") + 16;
    const std::string section = s.substr(a, b - a);
    s.erase(a, b - a);
    s.insert(s.find("$Elements"), section);
    expect_line_error(s, line_at(s, s.find("$ElementData")) + 2, "before $Elements");
  }
  {
    std::string s = good;
    const std::size_t a = s.find("$ElementData"), b = s.find("$EndElementData") + 16;
    s.insert(b, s.substr(a, b - a));
    expect_line_error(s, line_at(s, s.find("$ElementData", a + 1)) + 2, "second $ElementData");
  }
}

// ------------------------------------------------------------ hexahedra

namespace {

using test::hex_mesh;
using test::record_layers;
using test::records;
using test::tet_sets;

// Gmsh element type per HybridType (Prism, Pyramid, Quad, Hex).
constexpr int kGmshOfHybrid[] = {6, 7, 3, 5};

template <typename T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// MSH 2.2 (ASCII or binary, one element per binary block) of m's vertices
// (node tags 1000 + 7v), hybrid records, then the triangles and tets no
// record covers; element numbers from 100, both tags the element's tag.
std::string msh22_hybrid(const Mesh& m, bool binary) {
  auto tag_of = [](Index v) { return 1000 + 7 * v; };
  std::string s = binary ? "$MeshFormat\n2.2 1 8\n" : "$MeshFormat\n2.2 0 8\n";
  if (binary) {
    put<int>(s, 1);
    s += "\n";
  }
  s += "$EndMeshFormat\n$Nodes\n" + std::to_string(m.num_verts()) + "\n";
  std::ostringstream os;
  os.precision(17);
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Vec3 p = m.point(v);
    if (binary) {
      put<int>(s, tag_of(v));
      for (double x : p) put<double>(s, x);
    } else {
      os.str("");
      os << tag_of(v) << " " << p[0] << " " << p[1] << " " << p[2] << "\n";
      s += os.str();
    }
  }
  struct El {
    int type;
    Index tag;
    std::vector<Index> verts;
  };
  std::vector<El> els;
  for (const HybridElement& h : m.hybrids)
    els.push_back({kGmshOfHybrid[static_cast<int>(h.type)], h.tag,
                   {h.verts.begin(), h.verts.begin() + hybrid_num_verts(h.type)}});
  const std::vector<Index> k2h = tri2hybrid(m), t2h = tet2hybrid(m);
  for (Index k = 0; k < m.num_tris(); ++k)
    if (k2h[k] == kInvalid) els.push_back({2, m.tri2tag[k], {m.tri(k), m.tri(k) + 3}});
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && t2h[t] == kInvalid) els.push_back({4, m.tet2tag[t], {m.tet(t), m.tet(t) + 4}});
  s += std::string(binary ? "\n" : "") + "$EndNodes\n$Elements\n" + std::to_string(els.size()) + "\n";
  for (std::size_t e = 0; e < els.size(); ++e) {
    const int number = static_cast<int>(100 + e);
    if (binary) {
      for (int x : {els[e].type, 1, 2, number, int(els[e].tag), int(els[e].tag)}) put<int>(s, x);
      for (Index v : els[e].verts) put<int>(s, tag_of(v));
      continue;
    }
    s += std::to_string(number) + " " + std::to_string(els[e].type) + " 2 " + std::to_string(els[e].tag) + " " +
         std::to_string(els[e].tag);
    for (Index v : els[e].verts) s += " " + std::to_string(tag_of(v));
    s += "\n";
  }
  return s + (binary ? "\n$EndElements\n" : "$EndElements\n");
}

// What a reader must give back of hex_mesh: the vertices, the records (type,
// vertex lists, tags) in order and the tets as vertex sets with their tags.
void expect_same_hex_mesh(const Mesh& m, const Mesh& r) {
  EXPECT_EQ(r.vert2coords, m.vert2coords);
  EXPECT_TRUE(records(r) == records(m));
  EXPECT_EQ(test::count_records(r, HybridType::Hex), 2);
  EXPECT_EQ(tet_sets(r), tet_sets(m));
  ASSERT_EQ(r.num_live_tets(), 15);  // 6 + 6 + 3
  for (Index t = 0; t < r.num_tet_slots(); ++t) EXPECT_GT(tet_volume(r, t), 0) << "tet " << t;
  for (Index h = 0; h < static_cast<Index>(r.hybrids.size()); ++h) EXPECT_TRUE(hybrid_intact(r, h)) << h;
}

std::string hex_file(bool binary) {
  const Mesh m = hex_mesh();
  return msh_text_with_layers(m, record_layers(m), binary, binary ? "hex.bin.msh" : "hex.msh");
}

}  // namespace

TEST(MshHex, Msh41AsciiAndBinaryKeepHexesAndTheirLayers) {
  const Mesh m = hex_mesh();
  const std::vector<int> layer = record_layers(m);
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const std::string text = hex_file(binary);
    std::vector<int> back;
    const Mesh r = io::parse_msh(text, "hex.msh", &back);
    expect_same_hex_mesh(m, r);
    for (std::size_t h = 0; h < r.hybrids.size(); ++h) EXPECT_EQ(r.hybrids[h].layer, m.hybrids[h].layer) << h;
    ASSERT_EQ(back.size(), static_cast<std::size_t>(r.num_tet_slots()));
    EXPECT_EQ(tet_sets(r, back), tet_sets(m, layer));  // all 6 parts of each hex
    EXPECT_EQ(std::count(back.begin(), back.end(), 1), 6);
  }
  // One block of two type-5 elements on entity 1; the layer view lists
  // elements 1, 2 (the hexes) and 3 (the prism).
  const std::string ascii = hex_file(false);
  EXPECT_NE(ascii.find("\n3 1 5 2\n"), std::string::npos);
  EXPECT_NE(ascii.find("\n1 0\n2 1\n3 2\n$EndElementData"), std::string::npos);
}

TEST(MshHex, Msh22AsciiAndBinaryReadHexes) {
  const Mesh m = hex_mesh();
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    expect_same_hex_mesh(m, io::parse_msh(msh22_hybrid(m, binary), "hex22.msh"));
  }
}

TEST(MshHex, SecondOrderHexIsUnsupported) {
  const std::string s = hex_file(false);
  const std::size_t hdr = s.find("\n3 1 5 2\n") + 1;
  std::string t = s;
  replace_line(t, hdr, "3 1 12 2");
  expect_line_error(t, line_at(s, hdr), "unsupported element type 12");
  const std::string s22 = msh22_hybrid(hex_mesh(), false);
  const std::size_t first = s22.find("\n100 5 2 ") + 1;
  t = s22;
  t.replace(first, 5, "100 12");
  expect_line_error(t, line_at(s22, first), "unsupported element type 12");
  std::string b = hex_file(true);
  const std::size_t block = b.find("$Elements\n") + 10 + 32;
  poke<std::int32_t>(b, block + 8, 12);
  expect_byte_error(b, block, "unsupported element type 12");
}

TEST(MshHex, BadHexLinesNameFileAndLine) {
  const std::string s = hex_file(false);
  const std::size_t hex = line_after(s, "\n3 1 5 2\n", 1);  // the first hex
  const std::string line = s.substr(hex, s.find('\n', hex) - hex);
  ASSERT_EQ(std::count(line.begin(), line.end(), ' '), 8) << line;  // tag + 8 nodes
  const int at = line_at(s, hex);
  std::string t = s;
  replace_line(t, hex, line.substr(0, line.rfind(' ')));
  expect_line_error(t, at, "too few values");
  t = s;
  replace_line(t, hex, line + " 3");
  expect_line_error(t, at, "extra values");
  for (const char* bad : {"15", "0"}) {
    t = s;
    replace_line(t, hex, line.substr(0, line.rfind(' ') + 1) + bad);
    expect_line_error(t, at, std::string("element of type 5 uses undefined node tag ") + bad);
  }
  const std::string s22 = msh22_hybrid(hex_mesh(), false);
  const std::size_t first = s22.find("\n100 5 2 ") + 1;
  const std::string line22 = s22.substr(first, s22.find('\n', first) - first);
  t = s22;
  replace_line(t, first, line22.substr(0, line22.rfind(' ')));
  expect_line_error(t, line_at(s22, first), "too few values");
  t = s22;
  replace_line(t, first, line22.substr(0, line22.rfind(' ') + 1) + "999");
  expect_line_error(t, line_at(s22, first), "undefined node tag 999");
}

TEST(MshHex, BadHexInBinaryNamesTheByte) {
  const std::string s = hex_file(true);
  const std::size_t element = s.find("$Elements\n") + 10 + 32 + 20;  // totals, block header
  std::string t = s;
  poke<std::uint64_t>(t, element + 8 * 8, 77);  // the hex's last node
  expect_byte_error(t, element, "element of type 5 uses undefined node tag 77");
  const std::string cut = s.substr(0, element + 8 * 5);
  const std::string msg = error_of(cut);
  EXPECT_NE(msg.find("bad.msh: byte "), std::string::npos) << msg;
  const std::string s22 = msh22_hybrid(hex_mesh(), true);
  const std::size_t data = s22.find('\n', s22.find("$Elements\n") + 10) + 1;  // first block: hex A
  t = s22;
  poke<std::int32_t>(t, data + 4 * 6, 5);  // its first node tag
  expect_byte_error(t, data + 12, "undefined node tag 5");
}
