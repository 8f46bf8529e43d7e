// Mesh::build_adjacency: face matching in linear time.
//
// Every live tet face and every boundary triangle becomes an entry keyed by
// its sorted vertex triple (a < b < c). Entries are bucketed by a (counting
// sort), each small bucket is sorted by (b, c), and equal keys are paired.
#include <algorithm>

#include "base/error.hpp"
#include "mesh/mesh.hpp"

namespace lamina {
namespace {

struct FaceEntry {
  Index b, c;
  FaceLink code;  // 4*t+i for a tet face, link_tri(k) for a triangle
};

void sort3(Index& a, Index& b, Index& c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
}

void check_ids(const Mesh& m) {
  const Index nv = m.num_verts();
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i) {
      Index v = m.tet2verts[4 * t + i];
      if (v < 0 || v >= nv) throw_error("tet ", t, " references vertex ", v, " out of range [0, ", nv, ")");
    }
  }
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int i = 0; i < 3; ++i) {
      Index v = m.tri2verts[3 * k + i];
      if (v < 0 || v >= nv) throw_error("triangle ", k, " references vertex ", v, " out of range [0, ", nv, ")");
    }
}

// Links one group of entries that share a key.
void link_group(Mesh& m, const FaceEntry* first, const FaceEntry* last) {
  const FaceEntry* tets[2] = {nullptr, nullptr};
  const FaceEntry* tri = nullptr;
  int ntets = 0, ntris = 0;
  for (const FaceEntry* e = first; e != last; ++e) {
    if (link_is_tet(e->code)) {
      if (ntets < 2) tets[ntets] = e;
      ++ntets;
    } else {
      if (!tri) tri = e;
      ++ntris;
    }
  }
  if (ntets == 2) {
    m.set_adjacency(link_tet(tets[0]->code), link_face(tets[0]->code), link_tet(tets[1]->code),
                    link_face(tets[1]->code));
  } else if (ntets == 1 && ntris >= 1) {
    m.link_boundary(link_tet(tets[0]->code), link_face(tets[0]->code), link_tri_index(tri->code));
  }
  // Other counts stay unlinked: the checker reports them.
}

}  // namespace

void Mesh::build_adjacency() {
  check_ids(*this);
  const Index nv = num_verts();
  const Index nt = num_tet_slots();
  tet2tets.assign(4 * static_cast<std::size_t>(nt), kNoLink);
  tri2face.assign(num_tris(), kNoLink);

  std::vector<Index> start(static_cast<std::size_t>(nv) + 1, 0);
  auto min3 = [](Index a, Index b, Index c) { return std::min(a, std::min(b, c)); };
  for (Index t = 0; t < nt; ++t) {
    if (!tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i) {
      auto f = face_verts(t, i);
      ++start[min3(f[0], f[1], f[2]) + 1];
    }
  }
  for (Index k = 0; k < num_tris(); ++k) ++start[min3(tri2verts[3 * k], tri2verts[3 * k + 1], tri2verts[3 * k + 2]) + 1];
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];

  std::vector<FaceEntry> entries(start[nv]);
  std::vector<Index> fill(start.begin(), start.end() - 1);
  auto put = [&](Index a, Index b, Index c, FaceLink code) {
    sort3(a, b, c);
    entries[fill[a]++] = FaceEntry{b, c, code};
  };
  for (Index t = 0; t < nt; ++t) {
    if (!tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i) {
      auto f = face_verts(t, i);
      put(f[0], f[1], f[2], link_tet_face(t, i));
    }
  }
  for (Index k = 0; k < num_tris(); ++k) put(tri2verts[3 * k], tri2verts[3 * k + 1], tri2verts[3 * k + 2], link_tri(k));

  auto less = [](const FaceEntry& x, const FaceEntry& y) {
    return x.b != y.b ? x.b < y.b : (x.c != y.c ? x.c < y.c : x.code > y.code);
  };
  for (Index v = 0; v < nv; ++v) {
    FaceEntry* first = entries.data() + start[v];
    FaceEntry* last = entries.data() + start[v + 1];
    std::sort(first, last, less);
    for (FaceEntry* g = first; g != last;) {
      FaceEntry* e = g + 1;
      while (e != last && e->b == g->b && e->c == g->c) ++e;
      link_group(*this, g, e);
      g = e;
    }
  }
  build_vert2tet();
}

std::vector<std::array<Index, 2>> tet_edges(const Mesh& m) {
  std::vector<Index> offset(static_cast<std::size_t>(m.num_verts()) + 1, 0);
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const Index* v = m.tet(t);
    for (const auto& e : kEdgeVerts) ++offset[std::min(v[e[0]], v[e[1]]) + 1];
  }
  for (std::size_t i = 1; i < offset.size(); ++i) offset[i] += offset[i - 1];
  std::vector<Index> other(offset.back()), next(offset.begin(), offset.end() - 1);
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const Index* v = m.tet(t);
    for (const auto& e : kEdgeVerts) other[next[std::min(v[e[0]], v[e[1]])]++] = std::max(v[e[0]], v[e[1]]);
  }
  std::vector<std::array<Index, 2>> edges;
  edges.reserve(other.size() / 4);
  for (Index a = 0; a + 1 < static_cast<Index>(offset.size()); ++a) {
    const auto first = other.begin() + offset[a], last = other.begin() + offset[a + 1];
    std::sort(first, last);
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1)) edges.push_back({a, *it});
  }
  return edges;
}

VertexGraph tet_vertex_graph(const Mesh& m) {
  const std::vector<std::array<Index, 2>> edges = tet_edges(m);
  VertexGraph g;
  g.vert2first.assign(static_cast<std::size_t>(m.num_verts()) + 1, 0);
  for (const auto& e : edges) ++g.vert2first[e[0] + 1], ++g.vert2first[e[1] + 1];
  for (std::size_t i = 1; i < g.vert2first.size(); ++i) g.vert2first[i] += g.vert2first[i - 1];
  g.vert2nbr.resize(g.vert2first.back());
  // The edges come sorted by (a, b): each vertex gets its smaller
  // neighbours first, in order, then its larger ones, in order.
  std::vector<Index> next(g.vert2first.begin(), g.vert2first.end() - 1);
  for (const auto& e : edges) g.vert2nbr[next[e[0]]++] = e[1], g.vert2nbr[next[e[1]]++] = e[0];
  return g;
}

std::vector<double> renumbered_slots(const std::vector<double>& values, int stride, const std::vector<Index>& old2new,
                                     Index count) {
  const std::size_t k = static_cast<std::size_t>(stride);
  std::vector<double> out(k * static_cast<std::size_t>(count), 0.0);
  for (std::size_t v = 0; v < old2new.size() && k * (v + 1) <= values.size(); ++v)
    if (old2new[v] != kInvalid) std::copy_n(values.begin() + k * v, k, out.begin() + k * static_cast<std::size_t>(old2new[v]));
  return out;
}

}  // namespace lamina
