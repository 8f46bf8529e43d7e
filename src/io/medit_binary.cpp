// medit binary .meshb (libMeshb): reading versions 1-4, writing version 2
// (version 3 when positions exceed 32 bits).
//
// Layout: int32 code 1 (endianness: read byte-swapped as 0x01000000 means
// the file is of the other endianness), int32 version, then keywords:
// int32 code, next-keyword position (int32, int64 from version 3), then the
// keyword's data. Counts and element integers are int32 (int64 in version
// 4); reals are float (version 1) or double. Dimension's value is always
// int32. A keyword we do not read is skipped by jumping to its next-keyword
// position, which must move forward and stay inside the file; a position 0
// ends the file (as libMeshb does), as does End.
#include <cstring>
#include <sstream>

#include "io/medit.hpp"

namespace lamina::io::medit_detail {
namespace {

std::string byte_where(const std::string& source, std::size_t at) {
  std::ostringstream os;
  os << source << ": byte " << at << ": ";
  return os.str();
}

std::size_t int_bytes(int version) { return version >= 4 ? 8 : 4; }
std::size_t real_bytes(int version) { return version >= 2 ? 8 : 4; }

void read_vertices(BinaryReader& r, int version, MeditData& d) {
  if (d.dim == 0) r.fail("Vertices before Dimension");
  if (d.have_vertices) r.fail("duplicate Vertices keyword");
  d.have_vertices = true;
  std::size_t rec = 3 * real_bytes(version) + int_bytes(version);
  std::int64_t n = read_bin_count(r, version, rec, "vertices");
  d.coords.reserve(3 * n);
  d.vert_refs.reserve(n);
  for (std::int64_t v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) d.coords.push_back(read_bin_real(r, version, "vertex coordinate"));
    std::size_t at = r.offset();
    d.vert_refs.push_back(
        to_index(read_bin_int(r, version, "vertex reference"), "vertex reference", byte_where(d.source, at)));
  }
}

void read_elements(BinaryReader& r, int version, MeditData& d, int b) {
  ElementBlock& e = d.blocks[b];
  if (e.seen) r.fail("duplicate ", block_name(b), " keyword");
  e.seen = true;
  const int nv = block_verts(b);
  std::int64_t n = read_bin_count(r, version, (nv + 1) * int_bytes(version), block_name(b));
  e.verts.reserve(nv * n);
  e.refs.reserve(n);
  e.where.reserve(n);
  for (std::int64_t k = 0; k < n; ++k) {
    e.where.push_back(static_cast<std::int64_t>(r.offset()));
    for (int i = 0; i < nv; ++i) e.verts.push_back(read_bin_int(r, version, block_element(b)));
    std::size_t at = r.offset();
    e.refs.push_back(
        to_index(read_bin_int(r, version, "element reference"), "element reference", byte_where(d.source, at)));
  }
}

// Reads the data of keyword `code` at the reader's position; returns false
// for keywords it does not know (the caller skips them).
bool read_data(BinaryReader& r, int version, int code, MeditData& d) {
  if (code == kDimension) {
    std::int32_t dim = r.get<std::int32_t>("Dimension");
    if (dim != 3) r.fail("only Dimension 3 is supported, found ", dim);
    d.dim = 3;
    return true;
  }
  if (code == kVertices) {
    read_vertices(r, version, d);
    return true;
  }
  if (int b = block_of_keyword(code); b >= 0) {
    read_elements(r, version, d, b);
    return true;
  }
  if (const char* name = unsupported_keyword(code)) r.fail("unsupported element keyword ", name, " (", code, ")");
  return false;
}

// ----------------------------------------------------------------- writing

struct BinWriter {
  int version = 2;
  std::string buf;
  void i32(std::int32_t v) { buf.append(reinterpret_cast<const char*>(&v), 4); }
  void i64(std::int64_t v) { buf.append(reinterpret_cast<const char*>(&v), 8); }
  void f64(double v) { buf.append(reinterpret_cast<const char*>(&v), 8); }
  void pos(std::int64_t p) {
    if (version >= 3) i64(p);
    else i32(static_cast<std::int32_t>(p));
  }
};

std::size_t header_bytes(int version) { return 4 + (version >= 3 ? 8 : 4); }

std::uint64_t total_bytes(const Mesh& m, const MeditOut& out, int version) {
  std::uint64_t s = 8 + header_bytes(version) + 4;  // code, version, Dimension
  s += header_bytes(version) + 4 + static_cast<std::uint64_t>(m.num_verts()) * (3 * 8 + 4);
  for (int b = 0; b < kNumBlocks; ++b)
    if (!out.refs[b].empty()) s += header_bytes(version) + 4 + out.refs[b].size() * 4 * (block_verts(b) + 1);
  return s + header_bytes(version);
}

void flush(AtomicFile& f, BinWriter& w) {
  f.write(w.buf.data(), w.buf.size());
  w.buf.clear();
}

void write_block(AtomicFile& f, BinWriter& w, std::uint64_t& at, const MeditOut& out, int b) {
  const std::vector<Index>& v = out.verts[b];
  const std::vector<Index>& r = out.refs[b];
  if (r.empty()) return;
  const int nv = block_verts(b);
  std::uint64_t next = at + header_bytes(w.version) + 4 + r.size() * 4 * (nv + 1);
  w.i32(block_keyword(b));
  w.pos(static_cast<std::int64_t>(next));
  w.i32(static_cast<std::int32_t>(r.size()));
  for (std::size_t k = 0; k < r.size(); ++k) {
    for (int i = 0; i < nv; ++i) w.i32(v[nv * k + i] + 1);
    w.i32(r[k]);
    if (w.buf.size() > (1u << 20)) flush(f, w);
  }
  flush(f, w);
  at = next;
}

}  // namespace

MeditData parse_binary(const std::string& contents, const std::string& source) {
  MeditData d;
  d.source = source;
  d.binary = true;
  BinaryReader r(source, contents);
  BinHeader h = read_bin_header(r);
  const std::size_t size = contents.size();
  for (;;) {
    std::size_t at = r.offset();
    if (r.remaining() == 0) r.fail("missing End keyword (file truncated?)");
    std::int32_t code = r.get<std::int32_t>("keyword code");
    std::int64_t next = read_bin_pos(r, h.version, "next-keyword position");
    if (code == kEnd) break;
    if (next != 0 && (next <= static_cast<std::int64_t>(r.offset()) || next > static_cast<std::int64_t>(size)))
      throw_error(byte_where(source, at), "keyword ", code, ": bad next-keyword position ", next,
                  " (must lie after byte ", r.offset(), " and within the file size ", size, ")");
    bool known = read_data(r, h.version, code, d);
    if (next == 0) break;
    if (known && r.offset() > static_cast<std::size_t>(next))
      throw_error(byte_where(source, at), "keyword ", code, ": data runs past its next-keyword position ", next);
    r.skip(static_cast<std::size_t>(next) - r.offset(), "keyword data");
  }
  return d;
}

void write_binary(const Mesh& m, const MeditOut& out, const std::string& path) {
  BinWriter w;
  if (total_bytes(m, out, 2) > 0x7fffffffu) w.version = 3;
  AtomicFile f(path, true);
  w.i32(1);
  w.i32(w.version);
  std::uint64_t at = 8;
  std::uint64_t next = at + header_bytes(w.version) + 4;
  w.i32(kDimension);
  w.pos(static_cast<std::int64_t>(next));
  w.i32(3);
  at = next;
  next = at + header_bytes(w.version) + 4 + static_cast<std::uint64_t>(m.num_verts()) * 28;
  w.i32(kVertices);
  w.pos(static_cast<std::int64_t>(next));
  w.i32(m.num_verts());
  for (Index v = 0; v < m.num_verts(); ++v) {
    for (int k = 0; k < 3; ++k) w.f64(m.vert2coords[3 * v + k]);
    w.i32(v < static_cast<Index>(m.vert2ref.size()) ? m.vert2ref[v] : 0);
    if (w.buf.size() > (1u << 20)) flush(f, w);
  }
  at = next;
  for (int b : kWriteOrder) write_block(f, w, at, out, b);
  w.i32(kEnd);
  w.pos(0);
  flush(f, w);
  f.commit();
}

}  // namespace lamina::io::medit_detail
