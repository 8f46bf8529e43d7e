// medit ASCII .mesh: reading and writing.
//
// Reading: keywords are whitespace-separated tokens; '#' starts a comment
// line where a keyword is expected. A keyword we do not read (Corners,
// Ridges, RequiredVertices, ...) is skipped token by token until the next
// token that is a keyword we read (or End); a number where a keyword is
// expected (e.g. a count larger than the records given) is an error.
#include <cctype>
#include <sstream>

#include "io/medit.hpp"

namespace lamina::io::medit_detail {
namespace {

std::string where(const TextReader& t) {
  std::ostringstream os;
  os << t.source() << ":" << t.line() << ": ";
  return os.str();
}

bool is_read_keyword(std::string_view tok) {
  std::string s(tok);
  return s == "MeshVersionFormatted" || s == "Dimension" || s == "Vertices" || s == "End" ||
         block_of_name(s) >= 0 || unsupported_name(s);
}

void skip_unknown(TextReader& t) {
  while (!t.at_end()) {
    std::string_view tok = t.peek();
    if (tok[0] == '#') {
      t.skip_line();
      continue;
    }
    if (std::isalpha(static_cast<unsigned char>(tok[0])) && is_read_keyword(tok)) return;
    t.token("skipped data");
  }
}

void read_vertices(TextReader& t, MeditData& d) {
  if (d.dim == 0) t.fail("Vertices before Dimension");
  if (d.have_vertices) t.fail("duplicate Vertices keyword");
  d.have_vertices = true;
  std::int64_t n = read_text_count(t, 4, "vertex count");
  d.coords.reserve(3 * n);
  d.vert_refs.reserve(n);
  for (std::int64_t v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) d.coords.push_back(t.real("vertex coordinate"));
    d.vert_refs.push_back(to_index(t.integer("vertex reference"), "vertex reference", where(t)));
  }
}

void read_elements(TextReader& t, MeditData& d, int b) {
  ElementBlock& e = d.blocks[b];
  if (e.seen) t.fail("duplicate ", block_name(b), " keyword");
  e.seen = true;
  const int nv = block_verts(b);
  std::int64_t n = read_text_count(t, nv + 1, block_name(b));
  e.verts.reserve(nv * n);
  e.refs.reserve(n);
  e.where.reserve(n);
  for (std::int64_t k = 0; k < n; ++k) {
    t.peek();
    e.where.push_back(t.line());
    for (int i = 0; i < nv; ++i) e.verts.push_back(t.integer(block_element(b)));
    e.refs.push_back(to_index(t.integer("element reference"), "element reference", where(t)));
  }
}

// Returns false at End.
bool read_keyword(TextReader& t, MeditData& d) {
  std::string tok(t.token("keyword"));
  if (tok == "End") return false;
  if (tok == "MeshVersionFormatted") {
    std::int64_t v = t.integer("MeshVersionFormatted");
    if (v < 1 || v > 4) t.fail("unsupported MeshVersionFormatted ", v, " (expected 1 to 4)");
  } else if (tok == "Dimension") {
    std::int64_t dim = t.integer("Dimension");
    if (dim != 3) t.fail("only Dimension 3 is supported, found ", dim);
    d.dim = 3;
  } else if (tok == "Vertices") {
    read_vertices(t, d);
  } else if (int b = block_of_name(tok); b >= 0) {
    read_elements(t, d, b);
  } else if (unsupported_name(tok)) {
    t.fail("unsupported element keyword ", tok);
  } else if (std::isalpha(static_cast<unsigned char>(tok[0]))) {
    skip_unknown(t);
  } else {
    t.fail("expected a keyword, found '", tok.substr(0, 40), "'");
  }
  return true;
}

void print_block(AtomicFile& f, const MeditOut& out, int b) {
  const std::vector<Index>& v = out.verts[b];
  const std::vector<Index>& r = out.refs[b];
  if (r.empty()) return;
  const int nv = block_verts(b);
  f.printf("\n%s\n%zu\n", block_name(b), r.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    for (int i = 0; i < nv; ++i) f.printf("%d ", v[nv * k + i] + 1);
    f.printf("%d\n", r[k]);
  }
}

}  // namespace

MeditData parse_ascii(const std::string& contents, const std::string& source) {
  MeditData d;
  d.source = source;
  d.binary = false;
  TextReader t(source, contents);
  while (!t.at_end()) {
    if (t.peek()[0] == '#') {
      t.skip_line();
      continue;
    }
    if (!read_keyword(t, d)) break;
  }
  return d;
}

void write_ascii(const Mesh& m, const MeditOut& out, const std::string& path) {
  AtomicFile f(path, false);
  f.printf("MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n%d\n", m.num_verts());
  for (Index v = 0; v < m.num_verts(); ++v) {
    Index ref = v < static_cast<Index>(m.vert2ref.size()) ? m.vert2ref[v] : 0;
    f.printf("%.17g %.17g %.17g %d\n", m.vert2coords[3 * v], m.vert2coords[3 * v + 1], m.vert2coords[3 * v + 2],
             ref);
  }
  for (int b : kWriteOrder) print_block(f, out, b);
  f.printf("\nEnd\n");
  f.commit();
}

}  // namespace lamina::io::medit_detail
