// medit .sol / .solb: SolAtVertices fields (scalar, vector, symmetric
// matrix) in ASCII or libMeshb binary. Layout as in medit_binary.cpp; the
// SolAtVertices header is count, int32 number of types, int32 types, then
// per vertex the components of every field in turn. Other keywords are
// skipped (ASCII: to the next keyword we read; binary: by next position).
#include "io/sol.hpp"

#include <cctype>
#include <limits>
#include <sstream>

#include "io/file.hpp"
#include "io/medit.hpp"

namespace lamina::io {

int SolField::components() const {
  switch (type) {
    case SolType::Scalar: return 1;
    case SolType::Vector: return 3;
    case SolType::SymMatrix: return 6;
  }
  return 1;
}

namespace {
using namespace medit_detail;

constexpr int kMaxTypes = 1000;  // libMeshb's GmfMaxTyp

struct SolData {
  int dim = 0;
  bool seen = false;
  std::vector<SolField> fields;
};

SolType to_type(std::int64_t t, const TextReader* tr, const BinaryReader* br) {
  if (t >= 1 && t <= 3) return static_cast<SolType>(t);
  if (tr) tr->fail("unsupported solution type ", t, " (1 scalar, 2 vector, 3 symmetric matrix)");
  br->fail("unsupported solution type ", t, " (1 scalar, 2 vector, 3 symmetric matrix)");
}

int total_components(const std::vector<SolField>& f) {
  int c = 0;
  for (const auto& x : f) c += x.components();
  return c;
}

// ------------------------------------------------------------------- ASCII

void read_ascii_sol(TextReader& t, SolData& d) {
  if (d.dim == 0) t.fail("SolAtVertices before Dimension");
  if (d.seen) t.fail("duplicate SolAtVertices keyword");
  d.seen = true;
  std::int64_t n = t.integer("SolAtVertices count");
  if (n < 0) t.fail("negative count ", n, " of SolAtVertices");
  std::int64_t ntypes = t.integer("number of solution types");
  if (ntypes < 1 || ntypes > kMaxTypes) t.fail("bad number of solution types ", ntypes);
  for (std::int64_t i = 0; i < ntypes; ++i) {
    SolField f;
    f.type = to_type(t.integer("solution type"), &t, nullptr);
    d.fields.push_back(f);
  }
  const int nc = total_components(d.fields);
  std::size_t left = t.text().size() - t.offset();
  if (static_cast<std::uint64_t>(n) > left / (2 * static_cast<std::size_t>(nc)) + 1)
    t.fail("count ", n, " of SolAtVertices cannot fit in the remaining ", left, " bytes");
  for (auto& f : d.fields) f.values.reserve(n * f.components());
  for (std::int64_t v = 0; v < n; ++v)
    for (auto& f : d.fields)
      for (int c = 0; c < f.components(); ++c) f.values.push_back(t.real("solution value"));
}

bool is_sol_keyword(std::string_view s) {
  return s == "MeshVersionFormatted" || s == "Dimension" || s == "SolAtVertices" || s == "End";
}

SolData parse_sol_ascii(const std::string& contents, const std::string& source) {
  SolData d;
  TextReader t(source, contents);
  while (!t.at_end()) {
    if (t.peek()[0] == '#') {
      t.skip_line();
      continue;
    }
    std::string tok(t.token("keyword"));
    if (tok == "End") break;
    if (tok == "MeshVersionFormatted") {
      std::int64_t v = t.integer("MeshVersionFormatted");
      if (v < 1 || v > 4) t.fail("unsupported MeshVersionFormatted ", v);
    } else if (tok == "Dimension") {
      std::int64_t dim = t.integer("Dimension");
      if (dim != 3) t.fail("only Dimension 3 is supported, found ", dim);
      d.dim = 3;
    } else if (tok == "SolAtVertices") {
      read_ascii_sol(t, d);
    } else if (std::isalpha(static_cast<unsigned char>(tok[0]))) {
      while (!t.at_end() && !is_sol_keyword(t.peek())) t.token("skipped data");
    } else {
      t.fail("expected a keyword, found '", tok.substr(0, 40), "'");
    }
  }
  return d;
}

// ------------------------------------------------------------------ binary

void read_binary_sol(BinaryReader& r, int version, SolData& d) {
  if (d.dim == 0) r.fail("SolAtVertices before Dimension");
  if (d.seen) r.fail("duplicate SolAtVertices keyword");
  d.seen = true;
  std::int64_t n = read_bin_int(r, version, "SolAtVertices count");
  if (n < 0) r.fail("negative count ", n, " of SolAtVertices");
  std::int32_t ntypes = r.get<std::int32_t>("number of solution types");
  if (ntypes < 1 || ntypes > kMaxTypes) r.fail("bad number of solution types ", ntypes);
  for (std::int32_t i = 0; i < ntypes; ++i) {
    SolField f;
    f.type = to_type(r.get<std::int32_t>("solution type"), nullptr, &r);
    d.fields.push_back(f);
  }
  const std::size_t rec = static_cast<std::size_t>(total_components(d.fields)) * (version >= 2 ? 8 : 4);
  if (static_cast<std::uint64_t>(n) > r.remaining() / rec)
    r.fail("count ", n, " of SolAtVertices needs more bytes than the ", r.remaining(), " that remain");
  for (auto& f : d.fields) f.values.reserve(n * f.components());
  for (std::int64_t v = 0; v < n; ++v)
    for (auto& f : d.fields)
      for (int c = 0; c < f.components(); ++c) f.values.push_back(read_bin_real(r, version, "solution value"));
}

SolData parse_sol_binary(const std::string& contents, const std::string& source) {
  SolData d;
  BinaryReader r(source, contents);
  BinHeader h = read_bin_header(r);
  for (;;) {
    std::size_t at = r.offset();
    if (r.remaining() == 0) r.fail("missing End keyword (file truncated?)");
    std::int32_t code = r.get<std::int32_t>("keyword code");
    std::int64_t next = read_bin_pos(r, h.version, "next-keyword position");
    if (code == kEnd) break;
    if (next != 0 && (next <= static_cast<std::int64_t>(r.offset()) || next > static_cast<std::int64_t>(contents.size())))
      throw_error(source, ": byte ", at, ": keyword ", code, ": bad next-keyword position ", next,
                  " (must lie after byte ", r.offset(), " and within the file size ", contents.size(), ")");
    bool known = true;
    if (code == kDimension) {
      std::int32_t dim = r.get<std::int32_t>("Dimension");
      if (dim != 3) r.fail("only Dimension 3 is supported, found ", dim);
      d.dim = 3;
    } else if (code == kSolAtVertices) {
      read_binary_sol(r, h.version, d);
    } else {
      known = false;
    }
    if (next == 0) break;
    if (known && r.offset() > static_cast<std::size_t>(next))
      throw_error(source, ": byte ", at, ": keyword ", code, ": data runs past its next-keyword position ", next);
    r.skip(static_cast<std::size_t>(next) - r.offset(), "keyword data");
  }
  return d;
}

// ----------------------------------------------------------------- writing

Index check_fields(const std::vector<SolField>& fields, const std::string& path) {
  if (fields.empty()) throw_error(path, ": no solution fields to write");
  Index n = fields[0].num_verts();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const SolField& f = fields[i];
    if (f.values.size() % f.components() != 0)
      throw_error(path, ": field ", i, " has ", f.values.size(), " values, not a multiple of ", f.components());
    if (f.num_verts() != n)
      throw_error(path, ": field ", i, " has ", f.num_verts(), " vertices but field 0 has ", n);
  }
  return n;
}

void write_sol_ascii(const std::vector<SolField>& fields, Index n, const std::string& path) {
  AtomicFile f(path, false);
  f.printf("MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n%d\n%zu", n, fields.size());
  for (const auto& x : fields) f.printf(" %d", static_cast<int>(x.type));
  f.printf("\n");
  for (Index v = 0; v < n; ++v) {
    const char* sep = "";
    for (const auto& x : fields)
      for (int c = 0; c < x.components(); ++c) {
        f.printf("%s%.17g", sep, x.values[static_cast<std::size_t>(v) * x.components() + c]);
        sep = " ";
      }
    f.printf("\n");
  }
  f.printf("\nEnd\n");
  f.commit();
}

void write_sol_binary(const std::vector<SolField>& fields, Index n, const std::string& path) {
  const int nc = total_components(fields);
  const std::uint64_t data = static_cast<std::uint64_t>(n) * nc * 8;
  const int version = 8 + 12 + 12 + 4 * (fields.size() + 1) + data + 8 > 0x7fffffffu ? 3 : 2;
  const std::size_t hdr = version >= 3 ? 12 : 8;
  std::string buf;
  auto i32 = [&](std::int32_t v) { buf.append(reinterpret_cast<const char*>(&v), 4); };
  auto pos = [&](std::uint64_t p) {
    if (version >= 3) {
      std::int64_t q = static_cast<std::int64_t>(p);
      buf.append(reinterpret_cast<const char*>(&q), 8);
    } else {
      i32(static_cast<std::int32_t>(p));
    }
  };
  AtomicFile f(path, true);
  i32(1);
  i32(version);
  std::uint64_t at = 8 + hdr + 4;
  i32(kDimension);
  pos(at);
  i32(3);
  std::uint64_t next = at + hdr + 4 + 4 * (fields.size() + 1) + data;
  i32(kSolAtVertices);
  pos(next);
  i32(n);
  i32(static_cast<std::int32_t>(fields.size()));
  for (const auto& x : fields) i32(static_cast<int>(x.type));
  for (Index v = 0; v < n; ++v) {
    for (const auto& x : fields)
      buf.append(reinterpret_cast<const char*>(&x.values[static_cast<std::size_t>(v) * x.components()]),
                 8 * x.components());
    if (buf.size() > (1u << 20)) {
      f.write(buf.data(), buf.size());
      buf.clear();
    }
  }
  i32(kEnd);
  pos(0);
  f.write(buf.data(), buf.size());
  f.commit();
}

}  // namespace

std::vector<SolField> parse_sol(const std::string& contents, const std::string& source, bool binary) {
  SolData d = binary ? parse_sol_binary(contents, source) : parse_sol_ascii(contents, source);
  if (d.dim == 0) throw_error(source, medit_detail::end_of_file(contents, binary), ": no Dimension keyword in the file");
  if (!d.seen) throw_error(source, medit_detail::end_of_file(contents, binary), ": no SolAtVertices keyword in the file");
  return d.fields;
}

std::vector<SolField> read_sol(const std::string& path) {
  std::string ext = extension(path);
  if (ext != ".sol" && ext != ".solb") throw_error(path, ": not a medit solution file (expected .sol or .solb)");
  return parse_sol(read_file(path), path, ext == ".solb");
}

void write_sol(const std::vector<SolField>& fields, const std::string& path) {
  std::string ext = extension(path);
  if (ext != ".sol" && ext != ".solb") throw_error(path, ": not a medit solution file name (expected .sol or .solb)");
  Index n = check_fields(fields, path);
  if (ext == ".solb") write_sol_binary(fields, n, path);
  else write_sol_ascii(fields, n, path);
}

}  // namespace lamina::io
