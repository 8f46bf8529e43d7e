// MSH 4.1 writer (ASCII and binary), atomic.
//
// One entity per (dimension, tag), whose physical tag is that tag, so Gmsh
// and DMPlexCreateGmshFromFile read the tags back. Entity ids are the tags
// themselves when positive, else fresh ids above them. All nodes go in one
// block on the first entity of the highest dimension. Elements are written
// in mesh order (runs of the same entity and type form one block), with the
// hybrid records as prisms / pyramids / hexahedra / quads in record order,
// so a read of the file rebuilds the same arrays.
#include <algorithm>
#include <map>

#include "io/msh.hpp"
#include "io/msh_detail.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::io {
namespace {

using msh::kGmshLine;
using msh::kGmshTet;
using msh::kGmshTri;

struct Elem {
  int dim;
  Index tag;
  int type;
  const Index* verts;
  int nv;
  Index tet = kInvalid;  // volume elements: the tet (a hybrid: its first part)
};

Elem hybrid_elem(const Mesh& m, Index h) {
  const HybridElement& r = m.hybrids[h];
  const bool quad = r.type == HybridType::Quad;
  return {quad ? 2 : 3, r.tag, msh::gmsh_type_of(r.type), r.verts.data(), hybrid_num_verts(r.type),
          quad ? kInvalid : r.parts[0]};
}

// A simplex or the hybrid record it starts (the record's smallest part).
struct Src {
  bool hybrid;
  Index id;
};

// Per simplex: the intact record covering it, else kInvalid.
std::vector<Index> coverage(std::vector<Index> cover, const std::vector<char>& intact) {
  for (Index& h : cover)
    if (h != kInvalid && !intact[h]) h = kInvalid;
  return cover;
}

std::vector<Src> stream(const Mesh& m, const std::vector<Index>& cover, Index n, bool tets) {
  std::vector<Src> out;
  for (Index i = 0; i < n; ++i) {
    if (tets && !m.tet_alive(i)) continue;
    Index h = i < static_cast<Index>(cover.size()) ? cover[i] : kInvalid;
    if (h == kInvalid) {
      out.push_back({false, i});
      continue;
    }
    const HybridElement& r = m.hybrids[h];
    const Index* p = r.parts.data();
    if (*std::min_element(p, p + hybrid_num_parts(r.type)) == i) out.push_back({true, h});
  }
  return out;
}

// Merges the volume and surface streams, keeping each stream's order and,
// where possible, the order of the hybrid records.
std::vector<Elem> ordered_elems(const Mesh& m) {
  Index nh = static_cast<Index>(m.hybrids.size());
  std::vector<char> intact(nh), emitted(nh, 0);
  for (Index h = 0; h < nh; ++h) intact[h] = hybrid_intact(m, h);
  std::vector<Elem> out;
  for (Index e = 0; e < m.num_edges(); ++e) out.push_back({1, m.edge2tag[e], kGmshLine, &m.edge2verts[2 * e], 2});
  auto vol = stream(m, coverage(tet2hybrid(m), intact), m.num_tet_slots(), true);
  auto surf = stream(m, coverage(tri2hybrid(m), intact), m.num_tris(), false);
  auto emit = [&](const Src& s, bool volume) {
    if (s.hybrid) {
      emitted[s.id] = 1;
      out.push_back(hybrid_elem(m, s.id));
    } else if (volume) {
      out.push_back({3, m.tet2tag[s.id], kGmshTet, m.tet(s.id), 4, s.id});
    } else {
      out.push_back({2, m.tri2tag[s.id], kGmshTri, m.tri(s.id), 3});
    }
  };
  std::size_t iv = 0, is = 0;
  Index next = 0;
  while (iv < vol.size() || is < surf.size()) {
    while (next < nh && (!intact[next] || emitted[next])) ++next;
    auto ready = [&](const Src& s) { return !s.hybrid || s.id == next; };
    if (iv < vol.size() && (ready(vol[iv]) || is == surf.size() || !ready(surf[is]))) emit(vol[iv++], true);
    else emit(surf[is++], false);
  }
  return out;
}

struct Entity {
  Index id = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool empty = true;
};

// Entities by dimension: tag -> entity (id, bounding box).
struct Entities {
  std::map<Index, Entity> by_dim[4];
  int node_dim = 0;
  Index node_entity = 1;
};

Entities make_entities(const Mesh& m, const std::vector<Elem>& elems) {
  Entities es;
  for (const Elem& e : elems) {
    Entity& en = es.by_dim[e.dim][e.tag];
    for (int k = 0; k < e.nv; ++k) {
      Vec3 p = m.point(e.verts[k]);
      for (int c = 0; c < 3; ++c) {
        en.lo[c] = en.empty ? p[c] : std::min(en.lo[c], p[c]);
        en.hi[c] = en.empty ? p[c] : std::max(en.hi[c], p[c]);
      }
      en.empty = false;
    }
  }
  for (auto& dim : es.by_dim) {
    Index next = 1;
    for (auto& [tag, en] : dim) next = std::max(next, tag + 1);
    for (auto& [tag, en] : dim) en.id = tag > 0 ? tag : next++;
  }
  for (int d = 3; d >= 0; --d) {
    if (es.by_dim[d].empty()) continue;
    es.node_dim = d;
    es.node_entity = es.by_dim[d].begin()->second.id;
    return es;
  }
  if (m.num_verts() > 0) es.by_dim[0][0].id = 1;  // a point entity to hold the nodes
  return es;
}

// Buffered ASCII or binary output.
class Out {
 public:
  Out(AtomicFile& f, bool binary) : f_(f), binary_(binary) {}
  ~Out() = default;
  bool binary() const { return binary_; }
  void text(const std::string& s) { add(s.data(), s.size()); }
  void size(std::size_t v) { binary_ ? raw(v) : fmt("%zu ", v); }
  void integer(int v) { binary_ ? raw(v) : fmt("%d ", v); }
  void real(double v) { binary_ ? raw(v) : fmt("%.17g ", v); }
  void eol() {
    if (binary_) return;
    if (!buf_.empty() && buf_.back() == ' ') buf_.back() = '\n';
    else buf_ += '\n';
  }
  void flush() {
    f_.write(buf_.data(), buf_.size());
    buf_.clear();
  }

 private:
  template <typename T>
  void raw(T v) { add(&v, sizeof v); }
  template <typename T>
  void fmt(const char* f, T v) {
    char s[40];
    int n = std::snprintf(s, sizeof s, f, v);
    add(s, static_cast<std::size_t>(n));
  }
  void add(const void* p, std::size_t n) {
    buf_.append(static_cast<const char*>(p), n);
    if (buf_.size() > (1u << 20)) flush();
  }
  AtomicFile& f_;
  bool binary_;
  std::string buf_;
};

void write_header(Out& o, const Mesh& m) {
  o.text(o.binary() ? "$MeshFormat\n4.1 1 8\n" : "$MeshFormat\n4.1 0 8\n");
  if (o.binary()) {
    o.integer(1);
    o.text("\n");
  }
  o.text("$EndMeshFormat\n");
  std::size_t n = m.region_names.size() + m.surface_names.size() + m.curve_names.size();
  if (n == 0) return;
  o.text("$PhysicalNames\n" + std::to_string(n) + "\n");
  const std::map<Index, std::string>* names[3] = {&m.curve_names, &m.surface_names, &m.region_names};
  for (int d = 0; d < 3; ++d)
    for (const auto& [tag, name] : *names[d])
      o.text(std::to_string(d + 1) + " " + std::to_string(tag) + " \"" + name + "\"\n");
  o.text("$EndPhysicalNames\n");
}

void write_entities(Out& o, const Entities& es) {
  o.text("$Entities\n");
  for (const auto& dim : es.by_dim) o.size(dim.size());
  o.eol();
  for (int d = 0; d < 4; ++d) {
    for (const auto& [tag, en] : es.by_dim[d]) {
      o.integer(en.id);
      for (int k = 0; k < (d == 0 ? 1 : 2); ++k)
        for (int c = 0; c < 3; ++c) o.real(k == 0 ? en.lo[c] : en.hi[c]);
      bool physical = d > 0;  // a point entity only holds the nodes
      o.size(physical ? 1 : 0);
      if (physical) o.integer(tag);
      if (d > 0) o.size(0);
      o.eol();
    }
  }
  o.text(o.binary() ? "\n$EndEntities\n" : "$EndEntities\n");
}

void write_nodes(Out& o, const Mesh& m, const Entities& es) {
  std::size_t n = static_cast<std::size_t>(m.num_verts());
  o.text("$Nodes\n");
  o.size(n ? 1 : 0), o.size(n), o.size(n ? 1 : 0), o.size(n);
  o.eol();
  if (n) {
    o.integer(es.node_dim), o.integer(es.node_entity), o.integer(0), o.size(n);
    o.eol();
    for (std::size_t i = 1; i <= n; ++i) o.size(i), o.eol();
    for (std::size_t i = 0; i < 3 * n; i += 3)
      o.real(m.vert2coords[i]), o.real(m.vert2coords[i + 1]), o.real(m.vert2coords[i + 2]), o.eol();
  }
  o.text(o.binary() ? "\n$EndNodes\n" : "$EndNodes\n");
}

void write_elements(Out& o, const std::vector<Elem>& elems, const Entities& es) {
  auto same = [](const Elem& a, const Elem& b) { return a.dim == b.dim && a.tag == b.tag && a.type == b.type; };
  std::size_t blocks = 0;
  for (std::size_t i = 0; i < elems.size(); ++i) blocks += i == 0 || !same(elems[i], elems[i - 1]);
  o.text("$Elements\n");
  o.size(blocks), o.size(elems.size()), o.size(elems.empty() ? 0 : 1), o.size(elems.size());
  o.eol();
  std::size_t tag = 1;
  for (std::size_t i = 0; i < elems.size();) {
    std::size_t j = i + 1;
    while (j < elems.size() && same(elems[j], elems[i])) ++j;
    const Elem& e = elems[i];
    o.integer(e.dim), o.integer(es.by_dim[e.dim].at(e.tag).id), o.integer(e.type), o.size(j - i);
    o.eol();
    for (; i < j; ++i) {
      o.size(tag++);
      for (int k = 0; k < elems[i].nv; ++k) o.size(static_cast<std::size_t>(elems[i].verts[k]) + 1);
      o.eol();
    }
  }
  o.text(o.binary() ? "\n$EndElements\n" : "$EndElements\n");
}

// The layer index of the volume elements that have one (element tags are
// 1.. in the order of elems, as write_elements numbers them).
void write_layers(Out& o, const std::vector<Elem>& elems, const std::vector<int>& tet2layer) {
  std::size_t n = 0;
  auto layer = [&](const Elem& e) {
    return e.tet >= 0 && e.tet < static_cast<Index>(tet2layer.size()) ? tet2layer[e.tet] : -1;
  };
  for (const Elem& e : elems) n += layer(e) >= 0;
  o.text(std::string("$ElementData\n1\n\"") + msh::kLayerView + "\"\n1\n0\n3\n0\n1\n" + std::to_string(n) + "\n");
  for (std::size_t i = 0; i < elems.size(); ++i)
    if (layer(elems[i]) >= 0) {
      o.integer(static_cast<int>(i + 1));
      o.real(layer(elems[i]));
      o.eol();
    }
  o.text(o.binary() ? "\n$EndElementData\n" : "$EndElementData\n");
}

}  // namespace

void write_msh(const Mesh& m, const std::string& path, const MshWriteOptions& options) {
  std::vector<Elem> elems = ordered_elems(m);
  Entities es = make_entities(m, elems);
  AtomicFile file(path, true);
  Out o(file, options.binary);
  write_header(o, m);
  write_entities(o, es);
  write_nodes(o, m, es);
  write_elements(o, elems, es);
  if (options.tet2layer) write_layers(o, elems, *options.tet2layer);
  o.flush();
  file.commit();
}

}  // namespace lamina::io
