// The validity checker. Face sharing is recomputed from tet2verts and
// tri2verts by bucketing faces on their smallest vertex (counting sort) and
// sorting each small bucket on a packed 64-bit key of the other two vertices;
// stored links (tet2tets, tri2face, vert2tet) are then checked against it.
// Nothing read from the mesh is trusted: every index is range-checked.
#include "mesh/check.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>

#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"

namespace lamina {
namespace {

using Triple = std::array<Index, 3>;

Triple sorted3(Index a, Index b, Index c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return {a, b, c};
}

// True when the cycle (x,y,z) of distinct values is a rotation of its sorted
// order.
bool even_cycle(Index x, Index y, Index z) {
  return (x < y) + (y < z) + (z < x) == 2;
}

// One face of a live tet (id = 4t+i >= 0) or one boundary triangle
// (id = link_tri(k) < 0), bucketed by its smallest vertex.
struct FaceEntry {
  std::uint64_t bc;  // (b << 32) | c of the sorted triple (a, b, c)
  Index id;
};

std::uint64_t pack2(Index b, Index c) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(b)) << 32) |
         static_cast<std::uint32_t>(c);
}

struct Checker {
  const Mesh& m;
  const CheckOptions& opt;
  ValidityReport& r;
  Index nv = 0, nslots = 0, ntri = 0;
  std::vector<char> tet_ok;         // live, all vertex ids in range
  std::vector<char> tri_ok;         // all vertex ids in range
  std::vector<char> face_partnered; // per 4t+i: another tet or a triangle is on it
  std::vector<FaceLink> tri_match;  // per triangle: the tet face it is the match of
  std::vector<Index> open_faces;    // cycles (stride 3) of allowed open faces

  Checker(const Mesh& mesh, const CheckOptions& options, ValidityReport& report)
      : m(mesh), opt(options), r(report) {}

  bool alive(Index t) const { return t >= 0 && t < nslots && m.tet2verts[4 * t] != kInvalid; }
  bool vert_ok(Index v) const { return v >= 0 && v < nv; }
  bool open_ok(FaceLink f) const {
    return f < static_cast<FaceLink>(opt.open_face_ok.size()) && opt.open_face_ok[f] != 0;
  }
  Triple face_cycle(FaceLink f) const {
    const Index* v = &m.tet2verts[4 * link_tet(f)];
    const int* lv = kFaceVerts[link_face(f)];
    return {v[lv[0]], v[lv[1]], v[lv[2]]};
  }
  Triple face_key(FaceLink f) const {
    Triple c = face_cycle(f);
    return sorted3(c[0], c[1], c[2]);
  }
  Triple tri_key(Index k) const {
    const Index* v = &m.tri2verts[3 * k];
    return sorted3(v[0], v[1], v[2]);
  }

  void size_mismatch(const char* name, std::size_t have, std::size_t want) {
    if (have == want) return;
    std::ostringstream os;
    os << name << " has " << have << " entries, expected " << want;
    r.size_mismatches.push_back(os.str());
  }

  void check_sizes();
  void check_vertex_ids();
  void check_orientation();
  void check_faces();
  void process_run(Index a, const FaceEntry* run, std::size_t n);
  void check_tet_links();
  bool link_ok(FaceLink f, FaceLink l) const;
  void check_tri_links();
  void check_boundary_edges();
  void check_vertices();
  void finish();
};

void Checker::check_sizes() {
  nv = m.num_verts();
  nslots = m.num_tet_slots();
  ntri = m.num_tris();
  if (m.vert2coords.size() % 3 != 0)
    size_mismatch("vert2coords", m.vert2coords.size(), 3 * static_cast<std::size_t>(nv));
  if (m.tet2verts.size() % 4 != 0)
    size_mismatch("tet2verts", m.tet2verts.size(), 4 * static_cast<std::size_t>(nslots));
  if (m.tri2verts.size() % 3 != 0)
    size_mismatch("tri2verts", m.tri2verts.size(), 3 * static_cast<std::size_t>(ntri));
  size_mismatch("vert2tet", m.vert2tet.size(), static_cast<std::size_t>(nv));
  if (opt.check_adjacency) {
    size_mismatch("tet2tets", m.tet2tets.size(), 4 * static_cast<std::size_t>(nslots));
    size_mismatch("tri2face", m.tri2face.size(), static_cast<std::size_t>(ntri));
  }
}

void Checker::check_vertex_ids() {
  tet_ok.assign(nslots, 0);
  for (Index t = 0; t < nslots; ++t) {
    const Index* v = &m.tet2verts[4 * t];
    if (v[0] == kInvalid) continue;  // dead slot
    bool ok = vert_ok(v[0]) && vert_ok(v[1]) && vert_ok(v[2]) && vert_ok(v[3]);
    if (ok) tet_ok[t] = 1;
    else r.bad_vertex_ids.push_back(t);
  }
  tri_ok.assign(ntri, 0);
  for (Index k = 0; k < ntri; ++k) {
    const Index* v = &m.tri2verts[3 * k];
    if (vert_ok(v[0]) && vert_ok(v[1]) && vert_ok(v[2])) tri_ok[k] = 1;
    else r.bad_tri_vertex_ids.push_back(k);
  }
}

void Checker::check_orientation() {
  if (!opt.check_orientation) return;
  for (Index t = 0; t < nslots; ++t) {
    if (!tet_ok[t]) continue;
    const Index* v = &m.tet2verts[4 * t];
    if (orient3d_sign(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])) <= 0)
      r.nonpositive_tets.push_back(t);
  }
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) {
    const HybridElement& e = m.hybrids[h];
    if (e.type == HybridType::Quad) continue;
    bool in_range = true;
    for (int i = 0; i < hybrid_num_verts(e.type); ++i) in_range = in_range && e.verts[i] >= 0 && e.verts[i] < nv;
    if (in_range && !hybrid_corners_consistent(m, e.type, e.verts.data())) r.inverted_hybrid_corners.push_back(h);
  }
}

// Buckets every face of a usable tet and every usable triangle on its
// smallest vertex, then resolves each group of equal vertex triples.
void Checker::check_faces() {
  face_partnered.assign(4 * static_cast<std::size_t>(nslots), 0);
  tri_match.assign(ntri, kNoLink);
  std::vector<std::size_t> offset(static_cast<std::size_t>(nv) + 1, 0);
  for (Index t = 0; t < nslots; ++t)
    if (tet_ok[t])
      for (int i = 0; i < 4; ++i) ++offset[face_key(link_tet_face(t, i))[0]];
  for (Index k = 0; k < ntri; ++k)
    if (tri_ok[k]) ++offset[tri_key(k)[0]];
  std::size_t sum = 0;
  for (std::size_t& o : offset) {
    std::size_t c = o;
    o = sum;
    sum += c;
  }
  std::vector<FaceEntry> entries(sum);
  std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
  for (Index t = 0; t < nslots; ++t) {
    if (!tet_ok[t]) continue;
    for (int i = 0; i < 4; ++i) {
      Triple s = face_key(link_tet_face(t, i));
      entries[fill[s[0]]++] = {pack2(s[1], s[2]), link_tet_face(t, i)};
    }
  }
  for (Index k = 0; k < ntri; ++k) {
    if (!tri_ok[k]) continue;
    Triple s = tri_key(k);
    entries[fill[s[0]]++] = {pack2(s[1], s[2]), link_tri(k)};
  }
  auto less = [](const FaceEntry& x, const FaceEntry& y) {
    return x.bc != y.bc ? x.bc < y.bc : x.id > y.id;  // tets first, then tris by index
  };
  for (Index a = 0; a < nv; ++a) {
    FaceEntry* begin = entries.data() + offset[a];
    FaceEntry* end = entries.data() + offset[a + 1];
    std::sort(begin, end, less);
    for (FaceEntry* s = begin; s != end;) {
      FaceEntry* e = s + 1;
      while (e != end && e->bc == s->bc) ++e;
      process_run(a, s, static_cast<std::size_t>(e - s));
      s = e;
    }
  }
}

// A group of n entries with the same vertex triple: tets first (ids >= 0,
// descending), then triangles by increasing index.
void Checker::process_run(Index a, const FaceEntry* run, std::size_t n) {
  std::size_t nt = 0;
  while (nt < n && run[nt].id >= 0) ++nt;
  const FaceEntry* tris = run + nt;
  std::size_t nk = n - nt;
  if (nt == 0) {
    for (std::size_t j = 0; j < nk; ++j) r.unmatched_tris.push_back(link_tri_index(tris[j].id));
    return;
  }
  if (nt == 1) {
    FaceLink f = run[0].id;
    if (nk == 0) {
      if (!open_ok(f)) {
        r.unmatched_faces.push_back(f);
      } else {
        Triple c = face_cycle(f);
        open_faces.insert(open_faces.end(), c.begin(), c.end());
      }
      return;
    }
    Index k = link_tri_index(tris[0].id);
    face_partnered[f] = 1;
    tri_match[k] = f;
    Triple fc = face_cycle(f);
    const Index* tv = &m.tri2verts[3 * k];
    if (even_cycle(fc[0], fc[1], fc[2]) != even_cycle(tv[0], tv[1], tv[2]))
      r.inward_tris.push_back(k);
    for (std::size_t j = 1; j < nk; ++j) r.multiply_matched_tris.push_back(link_tri_index(tris[j].id));
    return;
  }
  // Two or more tets: an internal face, so no triangle may lie on it.
  for (std::size_t j = 0; j < nk; ++j) r.multiply_matched_tris.push_back(link_tri_index(tris[j].id));
  for (std::size_t j = 0; j < nt; ++j) face_partnered[run[j].id] = 1;
  Index c = static_cast<Index>(run[0].bc & 0xffffffffu);
  if (nt >= 3) r.overshared_faces.push_back({a, static_cast<Index>(run[0].bc >> 32), c});
  // Duplicates: same opposite vertex; count a pair once, on the face made of
  // its three smallest vertices.
  for (std::size_t x = 0; x < nt; ++x) {
    Index tx = link_tet(run[x].id);
    Index ox = m.tet2verts[run[x].id];
    if (ox < c) continue;
    for (std::size_t y = x + 1; y < nt; ++y) {
      Index ty = link_tet(run[y].id);
      if (ty != tx && m.tet2verts[run[y].id] == ox)
        r.duplicate_tets.push_back({std::min(tx, ty), std::max(tx, ty)});
    }
  }
}

// Is the stored link l of half-face f (of a live tet) consistent?
bool Checker::link_ok(FaceLink f, FaceLink l) const {
  if (l == kNoLink) return !face_partnered[f];
  if (link_is_tet(l)) {
    Index t = link_tet(l);
    if (!alive(t) || t == link_tet(f)) return false;
    if (static_cast<std::size_t>(l) >= m.tet2tets.size() || m.tet2tets[l] != f) return false;
    return face_key(l) == face_key(f);
  }
  if (!link_is_tri(l)) return false;
  const std::int64_t k64 = -static_cast<std::int64_t>(l) - 2;  // no overflow for INT_MIN
  if (k64 >= ntri) return false;
  const Index k = static_cast<Index>(k64);
  if (static_cast<std::size_t>(k) >= m.tri2face.size() || m.tri2face[k] != f) return false;
  return tri_key(k) == face_key(f);
}

void Checker::check_tet_links() {
  const std::size_t nlinks = m.tet2tets.size();
  for (Index t = 0; t < nslots; ++t) {
    if (m.tet2verts[4 * t] == kInvalid) continue;
    for (int i = 0; i < 4; ++i) {
      FaceLink f = link_tet_face(t, i);
      bool ok = static_cast<std::size_t>(f) < nlinks && link_ok(f, m.tet2tets[f]);
      if (!ok) r.asymmetric_faces.push_back(f);
    }
  }
}

void Checker::check_tri_links() {
  for (Index k = 0; k < ntri; ++k) {
    bool ok = false;
    if (static_cast<std::size_t>(k) < m.tri2face.size()) {
      FaceLink f = m.tri2face[k];
      if (f == kNoLink) {
        // Unlinked is right unless this triangle is the match of a face;
        // a duplicate may have taken that face (reported as multiply matched).
        FaceLink g = tri_match[k];
        ok = g == kNoLink || (static_cast<std::size_t>(g) < m.tet2tets.size() &&
                              link_is_tri(m.tet2tets[g]) && m.tet2tets[g] != link_tri(k));
      } else if (link_is_tet(f) && alive(link_tet(f)) &&
                 static_cast<std::size_t>(f) < m.tet2tets.size()) {
        ok = m.tet2tets[f] == link_tri(k) && tri_key(k) == face_key(f);
      }
    }
    if (!ok) r.bad_tri_links.push_back(k);
  }
}

// Every edge of the boundary (triangles plus allowed open faces) must be used
// by exactly two of them, in opposite directions. Key: (min << 33) |
// (max << 1) | direction, ids being in [0, 2^31).
void Checker::check_boundary_edges() {
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * static_cast<std::size_t>(ntri) + open_faces.size());
  auto add_cycle = [&keys](const Index* v) {
    for (int j = 0; j < 3; ++j) {
      Index a = v[j], b = v[(j + 1) % 3];
      std::uint64_t lo = static_cast<std::uint64_t>(std::min(a, b));
      std::uint64_t hi = static_cast<std::uint64_t>(std::max(a, b));
      keys.push_back((lo << 33) | (hi << 1) | (a < b ? 1u : 0u));
    }
  };
  for (Index k = 0; k < ntri; ++k)
    if (tri_ok[k]) add_cycle(&m.tri2verts[3 * k]);
  for (std::size_t j = 0; j < open_faces.size(); j += 3) add_cycle(&open_faces[j]);
  std::sort(keys.begin(), keys.end());
  for (std::size_t s = 0; s < keys.size();) {
    std::size_t e = s + 1;
    while (e < keys.size() && (keys[e] >> 1) == (keys[s] >> 1)) ++e;
    std::array<Index, 2> edge{static_cast<Index>(keys[s] >> 33),
                              static_cast<Index>((keys[s] >> 1) & 0xffffffffu)};
    if (e - s != 2) r.nonmanifold_edges.push_back(edge);
    else if ((keys[s] & 1) == (keys[s + 1] & 1)) r.misoriented_edges.push_back(edge);
    s = e;
  }
}

void Checker::check_vertices() {
  std::vector<char> referenced(nv, 0);
  for (Index t = 0; t < nslots; ++t)
    if (tet_ok[t])
      for (int j = 0; j < 4; ++j) referenced[m.tet2verts[4 * t + j]] = 1;
  for (Index v = 0; v < nv; ++v) {
    // Dead vertices (removed by an operator, awaiting compact()) are not
    // unreferenced: they are expected to have no tet.
    const bool dead = static_cast<std::size_t>(v) < m.vert2class.size() && m.vert2class[v] == VertexClass::Dead;
    if (dead && referenced[v]) r.bad_vert2tet.push_back(v);
    if (!referenced[v] && !dead && !opt.allow_unreferenced_vertices) r.unreferenced_verts.push_back(v);
    if (static_cast<std::size_t>(v) >= m.vert2tet.size()) {
      r.bad_vert2tet.push_back(v);
      continue;
    }
    Index t = m.vert2tet[v];
    bool ok;
    if (!referenced[v]) {
      ok = t == kInvalid;
    } else {
      const Index* tv = alive(t) ? &m.tet2verts[4 * t] : nullptr;
      ok = tv && (tv[0] == v || tv[1] == v || tv[2] == v || tv[3] == v);
    }
    if (!ok) r.bad_vert2tet.push_back(v);
  }
}

template <typename T>
void sort_unique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

void Checker::finish() {
  sort_unique(r.nonpositive_tets);
  sort_unique(r.asymmetric_faces);
  sort_unique(r.unmatched_faces);
  sort_unique(r.overshared_faces);
  sort_unique(r.unmatched_tris);
  sort_unique(r.multiply_matched_tris);
  sort_unique(r.inward_tris);
  sort_unique(r.nonmanifold_edges);
  sort_unique(r.misoriented_edges);
  sort_unique(r.duplicate_tets);
  sort_unique(r.bad_tri_links);
  std::vector<Index> listed = r.nonpositive_tets;
  listed.insert(listed.end(), r.bad_vertex_ids.begin(), r.bad_vertex_ids.end());
  for (const auto& d : r.duplicate_tets) listed.insert(listed.end(), d.begin(), d.end());
  for (FaceLink f : r.asymmetric_faces) listed.push_back(link_tet(f));
  for (FaceLink f : r.unmatched_faces) listed.push_back(link_tet(f));
  sort_unique(listed);
  r.tet_vertices.clear();
  for (Index t : listed) {
    const Index* v = &m.tet2verts[4 * t];
    r.tet_vertices.push_back({t, v[0], v[1], v[2], v[3]});
  }
}

}  // namespace

ValidityReport check_mesh(const Mesh& m, const CheckOptions& options) {
  ValidityReport report;
  Checker c(m, options, report);
  c.check_sizes();
  c.check_vertex_ids();
  c.check_orientation();
  c.check_faces();
  if (options.check_adjacency) {
    c.check_tet_links();
    c.check_tri_links();
  }
  if (options.check_boundary) c.check_boundary_edges();
  c.check_vertices();
  c.finish();
  return report;
}

// --- ValidityReport ---

namespace {

const std::array<Index, 5>* find_tet(const ValidityReport& r, Index t) {
  auto it = std::lower_bound(r.tet_vertices.begin(), r.tet_vertices.end(), t,
                             [](const std::array<Index, 5>& e, Index x) { return e[0] < x; });
  return it != r.tet_vertices.end() && (*it)[0] == t ? &*it : nullptr;
}

void print_tet(std::ostream& os, const ValidityReport& r, Index t) {
  os << "tet " << t;
  if (const auto* e = find_tet(r, t)) os << " (v " << (*e)[1] << ' ' << (*e)[2] << ' ' << (*e)[3] << ' ' << (*e)[4] << ')';
}

void print_face(std::ostream& os, const ValidityReport& r, FaceLink f) {
  os << "face " << link_tet(f) << ':' << link_face(f);
  if (const auto* e = find_tet(r, link_tet(f))) {
    const int* lv = kFaceVerts[link_face(f)];
    os << " (v " << (*e)[1 + lv[0]] << ' ' << (*e)[1 + lv[1]] << ' ' << (*e)[1 + lv[2]] << ')';
  }
}

template <typename T, typename Print>
void print_kind(std::ostream& os, const char* name, const std::vector<T>& items, std::size_t max_list,
                Print print) {
  if (items.empty()) return;
  os << '\n' << name << ": " << items.size();
  std::size_t n = std::min(max_list, items.size());
  for (std::size_t j = 0; j < n; ++j) {
    os << "\n  ";
    print(items[j]);
  }
  if (n < items.size()) os << "\n  ... and " << items.size() - n << " more";
}

}  // namespace

std::vector<std::pair<std::string, std::size_t>> ValidityReport::counts() const {
  return {{"nonpositive_tets", nonpositive_tets.size()},
          {"asymmetric_faces", asymmetric_faces.size()},
          {"unmatched_faces", unmatched_faces.size()},
          {"overshared_faces", overshared_faces.size()},
          {"unmatched_tris", unmatched_tris.size()},
          {"multiply_matched_tris", multiply_matched_tris.size()},
          {"inward_tris", inward_tris.size()},
          {"nonmanifold_edges", nonmanifold_edges.size()},
          {"misoriented_edges", misoriented_edges.size()},
          {"unreferenced_verts", unreferenced_verts.size()},
          {"duplicate_tets", duplicate_tets.size()},
          {"bad_vert2tet", bad_vert2tet.size()},
          {"bad_vertex_ids", bad_vertex_ids.size()},
          {"bad_tri_vertex_ids", bad_tri_vertex_ids.size()},
          {"bad_tri_links", bad_tri_links.size()},
          {"size_mismatches", size_mismatches.size()},
          {"inverted_hybrid_corners", inverted_hybrid_corners.size()}};
}

std::size_t ValidityReport::num_problems() const {
  std::size_t n = 0;
  for (const auto& kc : counts()) n += kc.second;
  return n;
}

bool ValidityReport::ok() const { return num_problems() == 0; }

std::string ValidityReport::summary(std::size_t max_list) const {
  if (ok()) return "valid";
  std::ostringstream os;
  os << "invalid mesh: " << num_problems() << " problem(s)";
  const ValidityReport& r = *this;
  auto tet = [&](Index t) { print_tet(os, r, t); };
  auto face = [&](FaceLink f) { print_face(os, r, f); };
  auto tri = [&](Index k) { os << "tri " << k; };
  auto vert = [&](Index v) { os << "vertex " << v; };
  print_kind(os, "size_mismatches", size_mismatches, max_list, [&](const std::string& s) { os << s; });
  print_kind(os, "bad_vertex_ids (tets with out-of-range vertices)", bad_vertex_ids, max_list, tet);
  print_kind(os, "bad_tri_vertex_ids (triangles with out-of-range vertices)", bad_tri_vertex_ids, max_list, tri);
  print_kind(os, "nonpositive_tets", nonpositive_tets, max_list, tet);
  print_kind(os, "inverted_hybrid_corners (prisms, pyramids)", inverted_hybrid_corners, max_list,
             [&](Index h) { os << "hybrid element " << h; });
  print_kind(os, "duplicate_tets", duplicate_tets, max_list, [&](const std::array<Index, 2>& d) {
    print_tet(os, r, d[0]);
    os << " = ";
    print_tet(os, r, d[1]);
  });
  print_kind(os, "overshared_faces (in 3+ tets)", overshared_faces, max_list, [&](const std::array<Index, 3>& f) {
    os << "face (v " << f[0] << ' ' << f[1] << ' ' << f[2] << ')';
  });
  print_kind(os, "unmatched_faces (one tet, no triangle)", unmatched_faces, max_list, face);
  print_kind(os, "asymmetric_faces (stored link wrong)", asymmetric_faces, max_list, face);
  print_kind(os, "unmatched_tris (on no tet face)", unmatched_tris, max_list, tri);
  print_kind(os, "multiply_matched_tris (duplicate or on an internal face)", multiply_matched_tris, max_list, tri);
  print_kind(os, "inward_tris", inward_tris, max_list, tri);
  print_kind(os, "bad_tri_links (tri2face wrong)", bad_tri_links, max_list, tri);
  print_kind(os, "nonmanifold_edges (not in exactly 2 boundary triangles)", nonmanifold_edges, max_list,
             [&](const std::array<Index, 2>& e) { os << "edge (" << e[0] << ", " << e[1] << ')'; });
  print_kind(os, "misoriented_edges (2 boundary triangles, same direction)", misoriented_edges, max_list,
             [&](const std::array<Index, 2>& e) { os << "edge (" << e[0] << ", " << e[1] << ')'; });
  print_kind(os, "unreferenced_verts", unreferenced_verts, max_list, vert);
  print_kind(os, "bad_vert2tet", bad_vert2tet, max_list, vert);
  return os.str();
}

}  // namespace lamina
