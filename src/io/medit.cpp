// medit meshes: keyword tables, mesh building and collection shared by the
// ASCII and binary readers/writers (medit_ascii.cpp, medit_binary.cpp).
#include "io/medit.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "mesh/hybrid.hpp"
#include "mesh/vec3.hpp"

namespace lamina::io {
namespace medit_detail {
namespace {

// Vertex order. medit (libMeshb) prisms are bottom triangle 0,1,2 and top
// 3,4,5 with i+3 above i; pyramids are quad base 0,1,2,3 and apex 4;
// hexahedra are bottom quad 0,1,2,3 and top 4,5,6,7 with i+4 above i: the
// same slots as Gmsh, so the index map is the identity. The handedness of
// the base is normalised by geometry to Gmsh's (base normal, by the
// right-hand rule, pointing into the element, like face 0,1,2 of a positive
// tet): elements given with the opposite base orientation are mirrored.
void orient_prism(const Mesh& m, Index* v) {
  Vec3 p[6];
  for (int i = 0; i < 6; ++i) p[i] = m.point(v[i]);
  Vec3 n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
  Vec3 h{};
  for (int k = 0; k < 3; ++k) h[k] = (p[3][k] + p[4][k] + p[5][k] - p[0][k] - p[1][k] - p[2][k]) / 3.0;
  if (dot(n, h) < 0) {
    std::swap(v[1], v[2]);
    std::swap(v[4], v[5]);
  }
}

void orient_pyramid(const Mesh& m, Index* v) {
  Vec3 p[5];
  for (int i = 0; i < 5; ++i) p[i] = m.point(v[i]);
  Vec3 n = cross(sub(p[2], p[0]), sub(p[3], p[1]));
  Vec3 h{};
  for (int k = 0; k < 3; ++k) h[k] = p[4][k] - (p[0][k] + p[1][k] + p[2][k] + p[3][k]) / 4.0;
  if (dot(n, h) < 0) std::swap(v[1], v[3]);
}

// The bottom's normal (from its diagonals) against bottom-to-top centroids;
// mirrored by swapping 1 <-> 3 and 5 <-> 7, so i+4 stays above i.
void orient_hex(const Mesh& m, Index* v) {
  Vec3 p[8];
  for (int i = 0; i < 8; ++i) p[i] = m.point(v[i]);
  Vec3 n = cross(sub(p[2], p[0]), sub(p[3], p[1]));
  Vec3 h{};
  for (int k = 0; k < 3; ++k)
    h[k] = (p[4][k] + p[5][k] + p[6][k] + p[7][k] - p[0][k] - p[1][k] - p[2][k] - p[3][k]) / 4.0;
  if (dot(n, h) < 0) {
    std::swap(v[1], v[3]);
    std::swap(v[5], v[7]);
  }
}

// Per block: its keyword, and for hybrid blocks the record type and the
// reader's orientation fix (nullptr: kept as given).
struct BlockInfo {
  int verts;
  int keyword;
  const char* name;
  const char* element;
  bool hybrid;
  HybridType type;
  void (*orient)(const Mesh&, Index*);
};
constexpr BlockInfo kBlocks[kNumBlocks] = {
    {6, kPrisms, "Prisms", "prism", true, HybridType::Prism, orient_prism},
    {5, kPyramids, "Pyramids", "pyramid", true, HybridType::Pyramid, orient_pyramid},
    {8, kHexahedra, "Hexahedra", "hexahedron", true, HybridType::Hex, orient_hex},
    {4, kTetrahedra, "Tetrahedra", "tetrahedron", false, HybridType::Prism, nullptr},
    {4, kQuadrilaterals, "Quadrilaterals", "quadrilateral", true, HybridType::Quad, nullptr},
    {3, kTriangles, "Triangles", "triangle", false, HybridType::Prism, nullptr},
    {2, kEdges, "Edges", "edge", false, HybridType::Prism, nullptr},
};
constexpr int kMaxBlockVerts = 8;

struct Unsupported {
  int code;
  const char* name;
};
constexpr Unsupported kUnsupported[] = {{kTrianglesP2, "TrianglesP2"},
                                        {kQuadrilateralsQ2, "QuadrilateralsQ2"},
                                        {kTetrahedraP2, "TetrahedraP2"},
                                        {kHexahedraQ2, "HexahedraQ2"}};

std::string location(const MeditData& d, std::int64_t where) {
  std::ostringstream os;
  if (d.binary) os << d.source << ": byte " << where << ": ";
  else os << d.source << ":" << where << ": ";
  return os.str();
}

void add_element(const BlockInfo& info, int b, Index* v, Index tag, Mesh& m) {
  if (info.orient) info.orient(m, v);
  if (info.hybrid) add_hybrid(m, info.type, v, tag);
  else if (b == kTetBlock) m.add_tet(v[0], v[1], v[2], v[3], tag);
  else if (b == kTriBlock) m.add_tri(v[0], v[1], v[2], tag);
  else m.add_edge(v[0], v[1], tag);
}

void add_block(const MeditData& d, int b, Mesh& m) {
  const ElementBlock& e = d.blocks[b];
  const int nv = block_verts(b);
  const std::int64_t nverts = static_cast<std::int64_t>(d.coords.size() / 3);
  const std::size_t n = e.refs.size();
  Index v[kMaxBlockVerts];
  for (std::size_t k = 0; k < n; ++k) {
    for (int i = 0; i < nv; ++i) {
      std::int64_t id = e.verts[nv * k + i];
      if (id < 1 || id > nverts)
        throw_error(location(d, e.where[k]), block_element(b), " ", k + 1, ": vertex index ", id,
                    " out of range 1..", nverts);
      v[i] = static_cast<Index>(id - 1);
    }
    add_element(kBlocks[b], b, v, e.refs[k], m);
  }
}

// The block a hybrid record is written in.
int block_of_hybrid(HybridType type) {
  for (int b = 0; b < kNumBlocks; ++b)
    if (kBlocks[b].hybrid && kBlocks[b].type == type) return b;
  return -1;
}

}  // namespace

int block_verts(int block) { return kBlocks[block].verts; }
int block_keyword(int block) { return kBlocks[block].keyword; }
const char* block_name(int block) { return kBlocks[block].name; }
const char* block_element(int block) { return kBlocks[block].element; }

int block_of_keyword(int code) {
  for (int b = 0; b < kNumBlocks; ++b)
    if (kBlocks[b].keyword == code) return b;
  return -1;
}

int block_of_name(const std::string& name) {
  for (int b = 0; b < kNumBlocks; ++b)
    if (name == kBlocks[b].name) return b;
  return -1;
}

const char* unsupported_keyword(int code) {
  for (const auto& u : kUnsupported)
    if (u.code == code) return u.name;
  return nullptr;
}

bool unsupported_name(const std::string& name) {
  for (const auto& u : kUnsupported)
    if (name == u.name) return true;
  return false;
}

Index to_index(std::int64_t v, const char* what, const std::string& where) {
  if (v < std::numeric_limits<Index>::min() || v > std::numeric_limits<Index>::max())
    throw_error(where, what, " ", v, " does not fit in 32 bits");
  return static_cast<Index>(v);
}

Mesh build_mesh(const MeditData& d) {
  if (d.dim == 0) throw_error(d.source, ": no Dimension keyword");
  if (!d.have_vertices) throw_error(d.source, ": no Vertices keyword");
  Mesh m;
  const Index nv = static_cast<Index>(d.coords.size() / 3);
  m.vert2coords.reserve(d.coords.size());
  for (Index v = 0; v < nv; ++v)
    m.add_vertex({d.coords[3 * v], d.coords[3 * v + 1], d.coords[3 * v + 2]}, d.vert_refs[v]);
  for (int b = 0; b < kNumBlocks; ++b) add_block(d, b, m);
  return m;
}

MeditOut collect(const Mesh& m) {
  MeditOut out;
  const Index nh = static_cast<Index>(m.hybrids.size());
  std::vector<char> intact(nh);
  for (Index h = 0; h < nh; ++h) intact[h] = hybrid_intact(m, h) ? 1 : 0;
  for (Index h = 0; h < nh; ++h) {
    if (!intact[h]) continue;
    const HybridElement& e = m.hybrids[h];
    const int b = block_of_hybrid(e.type);
    out.verts[b].insert(out.verts[b].end(), e.verts.begin(), e.verts.begin() + block_verts(b));
    out.refs[b].push_back(e.tag);
  }
  std::vector<Index> t2h = tet2hybrid(m);
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t) || (t2h[t] != kInvalid && intact[t2h[t]])) continue;
    out.verts[kTetBlock].insert(out.verts[kTetBlock].end(), m.tet(t), m.tet(t) + 4);
    out.refs[kTetBlock].push_back(m.tet2tag[t]);
  }
  std::vector<Index> k2h = tri2hybrid(m);
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (k2h[k] != kInvalid && intact[k2h[k]]) continue;
    out.verts[kTriBlock].insert(out.verts[kTriBlock].end(), m.tri(k), m.tri(k) + 3);
    out.refs[kTriBlock].push_back(m.tri2tag[k]);
  }
  out.verts[kEdgeBlock] = m.edge2verts;
  out.refs[kEdgeBlock] = m.edge2tag;
  return out;
}

// ------------------------------------------------------------ binary helpers

BinHeader read_bin_header(BinaryReader& r) {
  BinHeader h;
  std::uint32_t code = r.get<std::uint32_t>("endianness code");
  if (code == 0x01000000u) {
    h.swap = true;
    r.set_swap(true);
  } else if (code != 1u) {
    r.fail("not a libMeshb binary file: leading code is ", code, " (expected 1)");
  }
  std::int32_t ver = r.get<std::int32_t>("version");
  if (ver < 1 || ver > 4) r.fail("unsupported libMeshb version ", ver, " (expected 1 to 4)");
  h.version = ver;
  return h;
}

std::int64_t read_bin_int(BinaryReader& r, int version, const char* what) {
  if (version >= 4) return r.get<std::int64_t>(what);
  return r.get<std::int32_t>(what);
}

std::int64_t read_bin_pos(BinaryReader& r, int version, const char* what) {
  if (version >= 3) return r.get<std::int64_t>(what);
  return r.get<std::int32_t>(what);
}

double read_bin_real(BinaryReader& r, int version, const char* what) {
  if (version >= 2) return r.real(what);
  float f = r.get<float>(what);
  if (!std::isfinite(f)) r.fail("non-finite value for ", what);
  return f;
}

std::int64_t read_bin_count(BinaryReader& r, int version, std::size_t record_bytes, const char* what) {
  std::int64_t n = read_bin_int(r, version, what);
  if (n < 0) r.fail("negative count ", n, " of ", what);
  if (n > std::numeric_limits<Index>::max()) r.fail("count ", n, " of ", what, " exceeds the 32-bit index range");
  if (record_bytes > 0 && static_cast<std::uint64_t>(n) > r.remaining() / record_bytes)
    r.fail("count ", n, " of ", what, " needs ", static_cast<std::uint64_t>(n) * record_bytes, " bytes but only ",
           r.remaining(), " remain");
  return n;
}

std::int64_t read_text_count(TextReader& t, int fields, const char* what) {
  std::int64_t n = t.integer(what);
  if (n < 0) t.fail("negative count ", n, " of ", what);
  std::size_t left = t.text().size() - t.offset();
  // Each number takes at least one character and one separator.
  if (static_cast<std::uint64_t>(n) > left / (2 * static_cast<std::size_t>(fields)) + 1)
    t.fail("count ", n, " of ", what, " cannot fit in the remaining ", left, " bytes");
  if (n > std::numeric_limits<Index>::max()) t.fail("count ", n, " of ", what, " exceeds the 32-bit index range");
  return n;
}

}  // namespace medit_detail

// ------------------------------------------------------------------- public

// Where a missing section is noticed: the end of the file.
std::string medit_detail::end_of_file(const std::string& contents, bool binary) {
  if (binary) return ": byte " + std::to_string(contents.size()) + " (end of file)";
  const auto lines = std::count(contents.begin(), contents.end(), '\n');
  return ":" + std::to_string(lines + 1) + " (end of file)";
}

Mesh parse_medit(const std::string& contents, const std::string& source, bool binary) {
  medit_detail::MeditData d =
      binary ? medit_detail::parse_binary(contents, source) : medit_detail::parse_ascii(contents, source);
  if (d.dim == 0) throw_error(source, medit_detail::end_of_file(contents, binary), ": no Dimension keyword in the file");
  if (!d.have_vertices) throw_error(source, medit_detail::end_of_file(contents, binary), ": no Vertices keyword in the file");
  return medit_detail::build_mesh(d);
}

Mesh read_medit(const std::string& path) {
  std::string ext = extension(path);
  if (ext != ".mesh" && ext != ".meshb") throw_error(path, ": not a medit file (expected .mesh or .meshb)");
  return parse_medit(read_file(path), path, ext == ".meshb");
}

void write_medit(const Mesh& m, const std::string& path) {
  std::string ext = extension(path);
  if (ext != ".mesh" && ext != ".meshb") throw_error(path, ": not a medit file name (expected .mesh or .meshb)");
  medit_detail::MeditOut out = medit_detail::collect(m);
  if (ext == ".meshb") medit_detail::write_binary(m, out, path);
  else medit_detail::write_ascii(m, out, path);
}

}  // namespace lamina::io
