// MSH reader: format header, section dispatch, physical names, and the shared
// plumbing of msh_detail.hpp. Section bodies are in msh_v4.cpp / msh_v2.cpp.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/msh.hpp"
#include "io/msh_detail.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::io {
namespace msh {

// ------------------------------------------------------------------ inputs

void MshInput::check_count(std::int64_t count, std::size_t min_bytes, const char* what, Pos at) {
  if (count < 0) fail_at(at, cat("negative ", what, " count ", count));
  if (static_cast<std::uint64_t>(count) > remaining() / min_bytes)
    fail_at(at, cat(what, " count ", count, " is larger than the remaining ", remaining(), " bytes can hold"));
}

void MshInput::check_not_marker(std::int64_t read, std::int64_t declared, const char* what) {
  if (at_marker()) fail(cat("section ends after ", read, " of ", declared, " declared ", what, "s"));
}

void TextInput::on_line(const char* what) {
  if (record_line_ < 0) return;
  tr_.peek();
  if (tr_.line() != record_line_) {
    int line = record_line_;
    record_line_ = -1;
    fail_at(Pos{line}, cat("line ends before ", what, " (too few values)"));
  }
}

std::int64_t TextInput::size(const char* what) {
  on_line(what);
  std::int64_t v = tr_.integer(what);
  if (v < 0) tr_.fail("negative value ", v, " for ", what);
  return v;
}

std::int64_t TextInput::integer(const char* what) {
  on_line(what);
  return tr_.integer(what);
}

double TextInput::real(const char* what) {
  on_line(what);
  return tr_.real(what);
}

void TextInput::begin_record() {
  tr_.peek();
  record_line_ = tr_.line();
}

void TextInput::end_record(const char* what) {
  int line = record_line_;
  record_line_ = -1;
  std::string_view next = tr_.peek();
  if (!next.empty() && tr_.line() == line) fail_at(Pos{line}, cat("extra values at the end of ", what));
}

Pos TextInput::pos() {
  tr_.peek();
  return Pos{tr_.line()};
}

std::string TextInput::where(Pos p) const { return cat(tr_.source(), ":", p.value, ": "); }

std::int64_t BinaryInput::size(const char* what) {
  if (size_bytes_ == 4) return br_.get<std::uint32_t>(what);
  std::uint64_t v = br_.get<std::uint64_t>(what);
  if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    Pos p{static_cast<std::int64_t>(br_.offset() - 8)};
    fail_at(p, cat("value ", v, " out of range for ", what));
  }
  return static_cast<std::int64_t>(v);
}

std::int64_t BinaryInput::integer(const char* what) { return br_.get<std::int32_t>(what); }

std::string BinaryInput::where(Pos p) const { return cat(source, ": byte ", p.value, ": "); }

// ----------------------------------------------------------------- NodeMap

void NodeMap::reserve_dense(std::int64_t declared) {
  dense_limit_ = std::max<std::int64_t>(1024, 4 * declared + 1024);
}

bool NodeMap::insert(std::int64_t tag, Index vertex) {
  if (tag >= 0 && tag < dense_limit_) {
    if (tag >= static_cast<std::int64_t>(dense_.size())) {
      std::size_t grown = std::max<std::size_t>(static_cast<std::size_t>(tag) + 1, 2 * dense_.size());
      dense_.resize(std::min<std::size_t>(grown, static_cast<std::size_t>(dense_limit_)), kInvalid);
    }
    if (dense_[tag] != kInvalid) return false;
    dense_[tag] = vertex;
    return true;
  }
  return sparse_.emplace(tag, vertex).second;
}

Index NodeMap::find(std::int64_t tag) const {
  if (tag >= 0 && tag < static_cast<std::int64_t>(dense_.size())) return dense_[tag];
  auto it = sparse_.find(tag);
  return it == sparse_.end() ? kInvalid : it->second;
}

// ----------------------------------------------------------------- Builder

namespace {

// The supported Gmsh types: nodes, dimension, and the hybrid record they
// become (hybrid false: a point, line, triangle or tet).
struct GmshType {
  int type, nodes, dim;
  bool hybrid;
  HybridType hybrid_type;
};
constexpr GmshType kGmshTypes[] = {
    {kGmshPoint, 1, 0, false, HybridType::Prism},  {kGmshLine, 2, 1, false, HybridType::Prism},
    {kGmshTri, 3, 2, false, HybridType::Prism},    {kGmshQuad, 4, 2, true, HybridType::Quad},
    {kGmshTet, 4, 3, false, HybridType::Prism},    {kGmshHex, 8, 3, true, HybridType::Hex},
    {kGmshPrism, 6, 3, true, HybridType::Prism},   {kGmshPyramid, 5, 3, true, HybridType::Pyramid},
};

constexpr bool nodes_fit() {
  for (const GmshType& t : kGmshTypes)
    if (t.nodes > kGmshMaxNodes) return false;
  return true;
}
static_assert(nodes_fit(), "kGmshMaxNodes must hold every supported element");

const GmshType* find_type(int type) {
  for (const GmshType& t : kGmshTypes)
    if (t.type == type) return &t;
  return nullptr;
}

}  // namespace

int gmsh_num_nodes(int type) {
  const GmshType* t = find_type(type);
  return t ? t->nodes : 0;
}

int gmsh_dim(int type) {
  const GmshType* t = find_type(type);
  return t ? t->dim : 3;
}

bool gmsh_hybrid_type(int type, HybridType* out) {
  const GmshType* t = find_type(type);
  if (!t || !t->hybrid) return false;
  *out = t->hybrid_type;
  return true;
}

int gmsh_type_of(HybridType type) {
  for (const GmshType& t : kGmshTypes)
    if (t.hybrid && t.hybrid_type == type) return t.type;
  return 0;
}

Index checked_tag(MshInput& in, std::int64_t value, const char* what) {
  if (value < std::numeric_limits<Index>::min() || value > std::numeric_limits<Index>::max())
    in.fail(cat(what, " ", value, " out of range"));
  return static_cast<Index>(value);
}

Index Builder::tag_of(int dim, Index entity) const {
  auto it = entity2phys.find({dim, entity});
  return it == entity2phys.end() ? entity : it->second;
}

void Builder::add_element(MshInput& in, Pos p, int type, const std::int64_t* node_tags, Index tag,
                          std::int64_t element_tag) {
  Index v[kGmshMaxNodes];
  int n = gmsh_num_nodes(type);
  if (n == 0) in.fail_at(p, cat("unsupported element type ", type));
  for (int i = 0; i < n; ++i) {
    v[i] = nodes.find(node_tags[i]);
    if (v[i] == kInvalid)
      in.fail_at(p, cat("element of type ", type, " uses undefined node tag ", node_tags[i]));
  }
  HybridType hybrid;
  if (gmsh_hybrid_type(type, &hybrid)) {
    const Index h = add_hybrid(mesh, hybrid, v, tag);
    if (hybrid != HybridType::Quad) volume_ids.push_back(-(h + 2));
  } else if (type == kGmshLine) {
    mesh.add_edge(v[0], v[1], tag);
  } else if (type == kGmshTri) {
    mesh.add_tri(v[0], v[1], v[2], tag);
  } else if (type == kGmshTet) {
    volume_ids.push_back(mesh.add_tet(v[0], v[1], v[2], v[3], tag));
  }  // a point: nothing
  if (gmsh_dim(type) == 3) volume_tags.push_back(element_tag);
}

// Binary data starts right after the newline that ends the header token.
std::size_t binary_start(TextReader& tr) {
  std::size_t pos = tr.offset();
  const std::string& s = tr.text();
  if (pos < s.size() && s[pos] == '\r') ++pos;
  if (pos < s.size() && s[pos] == '\n') ++pos;
  return pos;
}

void expect_end(TextReader& tr, const std::string& name) {
  std::string end = "$End" + name;
  if (tr.at_end()) tr.fail("unexpected end of file: missing ", end);
  std::string_view t = tr.peek();
  if (t != end) tr.fail("expected ", end, ", found '", std::string(t.substr(0, 40)), "' (wrong count in $", name,
                        " or missing ", end, ")");
  tr.token(end.c_str());
}

}  // namespace msh

namespace {

using namespace msh;

struct Format {
  int major = 4;
  bool binary = false;
  bool swap = false;
  int size_bytes = 8;
};

Format read_format(TextReader& tr) {
  if (tr.at_end() || tr.peek() != "$MeshFormat") tr.fail("not a Gmsh MSH file: expected $MeshFormat");
  tr.token("$MeshFormat");
  std::string version(tr.token("version"));
  Format f;
  if (version == "4.1") f.major = 4;
  else if (version == "2.2" || version == "2.1" || version == "2.0" || version == "2") f.major = 2;
  else tr.fail("unsupported MSH version ", version.substr(0, 20), " (4.1 and 2.2 are read)");
  std::int64_t type = tr.integer("file-type");
  if (type != 0 && type != 1) tr.fail("file-type must be 0 (ASCII) or 1 (binary), found ", type);
  std::int64_t size = tr.integer("data-size");
  if (size != 8) tr.fail("unsupported data-size ", size, " (8 is read)");
  f.binary = type == 1;
  f.size_bytes = static_cast<int>(size);
  if (f.binary) {
    tr.skip_line();
    BinaryReader br(tr.source(), tr.text(), tr.offset());
    auto one = br.get<std::int32_t>("endianness marker");
    if (one != 1) {
      BinaryReader::swap_bytes(&one, sizeof one);
      if (one != 1) br.fail("bad endianness marker (expected the int 1)");
      f.swap = true;
    }
    tr.set_offset(br.offset());
  }
  expect_end(tr, "MeshFormat");
  return f;
}

void read_physical_names(TextReader& tr, Mesh& m) {
  TextInput in(tr);
  std::int64_t n = tr.integer("number of physical names");
  in.check_count(n, 8, "physical name");
  for (std::int64_t i = 0; i < n; ++i) {
    if (tr.peek().substr(0, 1) == "$") tr.fail("section ends after ", i, " of ", n, " declared physical names");
    std::int64_t dim = tr.integer("physical dimension");
    Index tag = checked_tag(in, tr.integer("physical tag"), "physical tag");
    std::string name(tr.rest_of_line());
    if (name.size() < 2 || name.front() != '"' || name.back() != '"')
      tr.fail("physical name must be quoted, found '", name.substr(0, 40), "'");
    name = name.substr(1, name.size() - 2);
    if (dim == 3) m.region_names[tag] = name;
    else if (dim == 2) m.surface_names[tag] = name;
    else if (dim == 1) m.curve_names[tag] = name;
    else if (dim != 0) tr.fail("physical dimension must be 0..3, found ", dim);
  }
}

void skip_section(TextReader& tr, const std::string& name) {
  std::string end = "$End" + name;
  std::size_t at = tr.text().find(end, tr.offset());
  if (at == std::string::npos) tr.fail("missing ", end, " for section $", name);
  tr.set_offset(at + end.size());
}

// Runs a 4.1 section body through the text or binary input.
template <typename F>
void run4(TextReader& tr, const Format& f, Builder& b, F body) {
  if (!f.binary) {
    TextInput in(tr);
    body(in, b);
    return;
  }
  BinaryReader br(tr.source(), tr.text(), binary_start(tr), f.swap);
  BinaryInput in(br, f.size_bytes);
  in.source = tr.source();
  body(in, b);
  tr.set_offset(br.offset());
}

// The entries of a "lamina_layer" $ElementData: element tag, layer index.
void read_layer_entries(MshInput& in, Builder& b, std::int64_t count) {
  in.check_count(count, in.binary() ? 12 : 4, "element data entry");
  // Element tag -> position among the volume elements (sorted once).
  std::vector<std::pair<std::int64_t, std::size_t>> by_tag(b.volume_tags.size());
  for (std::size_t i = 0; i < by_tag.size(); ++i) by_tag[i] = {b.volume_tags[i], i};
  std::sort(by_tag.begin(), by_tag.end());
  b.tet2layer.assign(b.mesh.num_tet_slots(), -1);
  for (std::int64_t i = 0; i < count; ++i) {
    in.check_not_marker(i, count, "element data entry");
    const Pos p = in.pos();
    in.begin_record();
    const std::int64_t tag = in.integer("element tag");
    const double value = in.real("layer index");
    in.end_record("element data line");
    auto it = std::lower_bound(by_tag.begin(), by_tag.end(), std::make_pair(tag, std::size_t{0}));
    if (it == by_tag.end() || it->first != tag)
      in.fail_at(p, cat("$ElementData \"", kLayerView, "\": element ", tag, " is not a volume element of $Elements"));
    if (std::next(it) != by_tag.end() && std::next(it)->first == tag)
      in.fail_at(p, cat("$ElementData \"", kLayerView, "\": element tag ", tag, " is used by more than one element"));
    if (!(value >= 0 && value <= 1e6 && value == std::floor(value)))
      in.fail_at(p, cat("$ElementData \"", kLayerView, "\": the layer index of element ", tag,
                        " must be a whole number in [0, 1e6], found ", value));
    const Index id = b.volume_ids[it->second];
    const int layer = static_cast<int>(value);
    if (id >= 0) {
      b.tet2layer[id] = layer;
      continue;
    }
    HybridElement& h = b.mesh.hybrids[-id - 2];
    h.layer = layer;
    for (int k = 0; k < hybrid_num_parts(h.type); ++k) b.tet2layer[h.parts[k]] = layer;
  }
}

// $ElementData: the "lamina_layer" view is read (true), any other view
// skipped with its end marker (false). Header (always text): string tags
// (the view name first), real tags, integer tags (time step, components,
// entries[, partition]).
bool read_element_data(TextReader& tr, const Format& f, Builder& b) {
  const std::size_t start = tr.offset();
  const std::int64_t nstrings = tr.integer("number of string tags");
  std::string name;
  if (nstrings >= 1) name = std::string(tr.token("view name"));
  if (nstrings < 1 || name != cat('"', kLayerView, '"') || f.major != 4) {
    tr.set_offset(start);
    skip_section(tr, "ElementData");
    return false;
  }
  if (!b.have_elements) tr.fail("$ElementData \"", kLayerView, "\" before $Elements");
  if (b.have_layers) tr.fail("second $ElementData \"", kLayerView, "\"");
  b.have_layers = true;
  if (nstrings > 16) tr.fail("$ElementData: bad number of string tags ", nstrings);
  for (std::int64_t i = 1; i < nstrings; ++i) tr.token("string tag");
  const std::int64_t nreals = tr.integer("number of real tags");
  if (nreals < 0 || nreals > 16) tr.fail("$ElementData: bad number of real tags ", nreals);
  for (std::int64_t i = 0; i < nreals; ++i) tr.real("real tag");
  const std::int64_t nints = tr.integer("number of integer tags");
  if (nints < 3 || nints > 16) tr.fail("$ElementData: expected 3 or more integer tags, found ", nints);
  std::int64_t ints[3];
  for (std::int64_t i = 0; i < nints; ++i) {
    const std::int64_t v = tr.integer("integer tag");
    if (i < 3) ints[i] = v;
  }
  if (ints[1] != 1) tr.fail("$ElementData \"", kLayerView, "\": expected 1 component, found ", ints[1]);
  const std::int64_t count = ints[2];
  run4(tr, f, b, [count](MshInput& in, Builder& bb) { read_layer_entries(in, bb, count); });
  return true;
}

void read_section(TextReader& tr, const Format& f, const std::string& name, Builder& b) {
  bool v4 = f.major == 4;
  if (name == "PhysicalNames") {
    read_physical_names(tr, b.mesh);
  } else if (name == "Entities" && v4) {
    run4(tr, f, b, [](MshInput& in, Builder& bb) { read_entities4(in, bb); });
  } else if (name == "Nodes") {
    if (b.have_nodes) tr.fail("second $Nodes section");
    if (v4) run4(tr, f, b, [](MshInput& in, Builder& bb) { read_nodes4(in, bb); });
    else read_nodes2(tr, f.binary, f.swap, b);
    b.have_nodes = true;
  } else if (name == "Elements") {
    if (!b.have_nodes) tr.fail("$Elements before $Nodes");
    if (b.have_elements) tr.fail("second $Elements section");
    if (v4) run4(tr, f, b, [](MshInput& in, Builder& bb) { read_elements4(in, bb); });
    else read_elements2(tr, f.binary, f.swap, b);
    b.have_elements = true;
  } else if (name == "ElementData") {
    if (!read_element_data(tr, f, b)) return;  // another view, skipped
  } else {
    skip_section(tr, name);  // $PartitionedEntities, $Periodic, $NodeData, ...
    return;
  }
  expect_end(tr, name);
}

}  // namespace

Mesh parse_msh(const std::string& contents, const std::string& source, std::vector<int>* tet2layer) {
  TextReader tr(source, contents);
  Format f = read_format(tr);
  Builder b;
  while (!tr.at_end()) {
    std::string_view t = tr.token("section header");
    if (t.size() < 2 || t[0] != '$' || t.substr(0, 4) == "$End")
      tr.fail("expected a section header ($Name), found '", std::string(t.substr(0, 40)), "'");
    read_section(tr, f, std::string(t.substr(1)), b);
  }
  if (!b.have_nodes) tr.fail("missing $Nodes section");
  if (!b.have_elements) tr.fail("missing $Elements section");
  if (tet2layer) *tet2layer = std::move(b.tet2layer);
  return std::move(b.mesh);
}

Mesh read_msh(const std::string& path, std::vector<int>* tet2layer) {
  return parse_msh(read_file(path), path, tet2layer);
}

}  // namespace lamina::io
