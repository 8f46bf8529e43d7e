// Mesh::compact: drop dead tet slots and unreferenced vertices, renumber.
#include <algorithm>

#include "mesh/mesh.hpp"

namespace lamina {
namespace {

std::vector<Index> referenced_vertices(const Mesh& m) {
  std::vector<Index> old2new(m.num_verts(), kInvalid);
  auto use = [&](Index v) { old2new[v] = 0; };
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t))
      for (int i = 0; i < 4; ++i) use(m.tet2verts[4 * t + i]);
  for (Index v : m.tri2verts) use(v);
  for (Index v : m.edge2verts) use(v);
  Index next = 0;
  for (auto& x : old2new)
    if (x == 0) x = next++;
  return old2new;
}

template <typename T>
void keep_vertices(std::vector<T>& a, const std::vector<Index>& old2new, int stride) {
  std::size_t out = 0;
  for (std::size_t v = 0; v < old2new.size(); ++v) {
    if (old2new[v] == kInvalid) continue;
    for (int d = 0; d < stride; ++d) a[out * stride + d] = a[v * stride + d];
    ++out;
  }
  a.resize(out * stride);
}

}  // namespace

std::vector<Index> Mesh::compact(std::vector<Index>* old2new_verts) {
  const Index nt = num_tet_slots();
  std::vector<Index> old2new(nt, kInvalid);
  Index next = 0;
  for (Index t = 0; t < nt; ++t)
    if (tet_alive(t)) old2new[t] = next++;

  for (Index t = 0; t < nt; ++t) {
    Index n = old2new[t];
    if (n == kInvalid) continue;
    for (int i = 0; i < 4; ++i) {
      tet2verts[4 * n + i] = tet2verts[4 * t + i];
      FaceLink l = tet2tets[4 * t + i];
      if (link_is_tet(l)) l = old2new[link_tet(l)] == kInvalid ? kNoLink : link_tet_face(old2new[link_tet(l)], link_face(l));
      tet2tets[4 * n + i] = l;
    }
    tet2tag[n] = tet2tag[t];
  }
  tet2verts.resize(4 * static_cast<std::size_t>(next));
  tet2tets.resize(4 * static_cast<std::size_t>(next));
  tet2tag.resize(next);
  free_tets_.clear();
  mark_.assign(next, 0);
  generation_ = 0;
  for (auto& f : tri2face)
    if (link_is_tet(f)) f = old2new[link_tet(f)] == kInvalid ? kNoLink : link_tet_face(old2new[link_tet(f)], link_face(f));
  for (auto& h : hybrids)
    if (h.type != HybridType::Quad)
      for (int p = 0; p < hybrid_num_parts(h.type); ++p) h.parts[p] = h.parts[p] == kInvalid ? kInvalid : old2new[h.parts[p]];

  std::vector<Index> v_old2new = referenced_vertices(*this);
  keep_vertices(vert2coords, v_old2new, 3);
  keep_vertices(vert2ref, v_old2new, 1);
  keep_vertices(vert2class, v_old2new, 1);
  for (auto* a : {&tet2verts, &tri2verts, &edge2verts})
    for (auto& v : *a) v = v_old2new[v];
  for (auto& h : hybrids)
    for (int k = 0; k < hybrid_num_verts(h.type); ++k) h.verts[k] = v_old2new[h.verts[k]];
  build_vert2tet();
  if (old2new_verts) *old2new_verts = std::move(v_old2new);
  return old2new;
}

}  // namespace lamina
