#include "mesh/mesh.hpp"

#include <algorithm>
#include <sstream>

#include "base/error.hpp"

namespace lamina {

int hybrid_num_verts(HybridType type) {
  switch (type) {
    case HybridType::Prism: return 6;
    case HybridType::Pyramid: return 5;
    case HybridType::Quad: return 4;
    case HybridType::Hex: return 8;
  }
  return 0;
}

int hybrid_num_parts(HybridType type) {
  return type == HybridType::Hex ? 6 : type == HybridType::Prism ? 3 : 2;
}

void Mesh::set_point(Index v, const Vec3& p) {
  for (int d = 0; d < 3; ++d) vert2coords[3 * v + d] = p[d];
}

void Mesh::reserve(Index verts, Index tet_slots) {
  if (verts > 0) {
    const std::size_t n = static_cast<std::size_t>(verts);
    vert2coords.reserve(3 * n);
    vert2ref.reserve(n);
    vert2class.reserve(n);
    vert2tet.reserve(n);
  }
  if (tet_slots > 0) {
    const std::size_t n = static_cast<std::size_t>(tet_slots);
    tet2verts.reserve(4 * n);
    tet2tets.reserve(4 * n);
    tet2tag.reserve(n);
  }
}

Index Mesh::add_vertex(const Vec3& p, Index ref) {
  vert2coords.insert(vert2coords.end(), p.begin(), p.end());
  vert2ref.push_back(ref);
  vert2class.push_back(VertexClass::Unknown);
  vert2tet.push_back(kInvalid);
  return num_verts() - 1;
}

Index Mesh::add_tri(Index a, Index b, Index c, Index tag) {
  tri2verts.insert(tri2verts.end(), {a, b, c});
  tri2tag.push_back(tag);
  tri2face.push_back(kNoLink);
  return num_tris() - 1;
}

Index Mesh::add_edge(Index a, Index b, Index tag) {
  edge2verts.insert(edge2verts.end(), {a, b});
  edge2tag.push_back(tag);
  return num_edges() - 1;
}

Index Mesh::add_tet(Index a, Index b, Index c, Index d, Index tag) {
  Index t;
  if (!free_tets_.empty()) {
    t = free_tets_.back();
    free_tets_.pop_back();
    Index* tv = &tet2verts[4 * static_cast<std::size_t>(t)];
    tv[0] = a, tv[1] = b, tv[2] = c, tv[3] = d;
    FaceLink* tt = &tet2tets[4 * static_cast<std::size_t>(t)];
    tt[0] = tt[1] = tt[2] = tt[3] = kNoLink;
    tet2tag[t] = tag;
  } else {
    t = num_tet_slots();
    for (Index v : {a, b, c, d}) tet2verts.push_back(v);
    for (int i = 0; i < 4; ++i) tet2tets.push_back(kNoLink);
    tet2tag.push_back(tag);
  }
  const std::size_t nv = vert2coords.size() / 3;
  if (__builtin_expect(vert2tet.size() < nv, 0)) vert2tet.resize(nv, kInvalid);
  Index* v2t = vert2tet.data();
  v2t[a] = v2t[b] = v2t[c] = v2t[d] = t;
  return t;
}

void Mesh::remove_tet(Index t) {
  Index* tv = &tet2verts[4 * static_cast<std::size_t>(t)];
  const Index nv = static_cast<Index>(vert2tet.size());
  Index* v2t = vert2tet.data();
  for (int i = 0; i < 4; ++i) {
    const Index v = tv[i];
    if (static_cast<std::uint32_t>(v) < static_cast<std::uint32_t>(nv) && v2t[v] == t) v2t[v] = kInvalid;
  }
  tv[0] = kInvalid;
  FaceLink* tt = &tet2tets[4 * static_cast<std::size_t>(t)];
  tt[0] = tt[1] = tt[2] = tt[3] = kNoLink;
  free_tets_.push_back(t);
}

void Mesh::remove_tri(Index k) {
  FaceLink f = tri2face[k];
  if (link_is_tet(f) && tet2tets[f] == link_tri(k)) tet2tets[f] = kNoLink;
  Index last = num_tris() - 1;
  if (k != last) {
    for (int i = 0; i < 3; ++i) tri2verts[3 * k + i] = tri2verts[3 * last + i];
    tri2tag[k] = tri2tag[last];
    tri2face[k] = tri2face[last];
    FaceLink g = tri2face[k];
    if (link_is_tet(g) && tet2tets[g] == link_tri(last)) tet2tets[g] = link_tri(k);
    if (track_tri_renames_) tri_renames_.push_back({last, k});
  }
  tri2verts.resize(3 * static_cast<std::size_t>(last));
  tri2tag.resize(last);
  tri2face.resize(last);
}

void Mesh::kill_vertex(Index v) {
  vert2class[v] = VertexClass::Dead;
  vert2tet[v] = kInvalid;
}

void Mesh::build_vert2tet() {
  vert2tet.assign(num_verts(), kInvalid);
  for (Index t = 0; t < num_tet_slots(); ++t) {
    if (!tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i) vert2tet[tet2verts[4 * t + i]] = t;
  }
}

std::uint32_t Mesh::next_generation() const {
  const std::size_t slots = tet2verts.size() / 4;
  if (mark_.size() < slots) mark_.resize(std::max(slots, mark_.size() + mark_.size() / 2), 0);  // amortised growth
  if (++generation_ == 0) {
    std::fill(mark_.begin(), mark_.end(), 0);
    generation_ = 1;
  }
  return generation_;
}

void Mesh::mark(Index t, std::uint32_t gen) const {
  if (t >= static_cast<Index>(mark_.size())) mark_.resize(tet2verts.size() / 4, 0);
  mark_[t] = gen;
}

void Mesh::ball(Index v, std::vector<Index>& out) const {
  out.clear();
  Index t0 = vert2tet[v];
  if (t0 == kInvalid) return;
  const std::uint32_t gen = next_generation();  // mark_ covers every tet slot now
  std::uint32_t* mk = mark_.data();
  const Index* t2v = tet2verts.data();
  const FaceLink* t2t = tet2tets.data();
  mk[t0] = gen;
  out.push_back(t0);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::size_t at = 4 * static_cast<std::size_t>(out[k]);
    const Index* tv = t2v + at;
    const FaceLink* links = t2t + at;
    for (int i = 0; i < 4; ++i) {
      if (tv[i] == v) continue;  // the faces containing v are those not opposite it
      const FaceLink l = links[i];
      if (!link_is_tet(l)) continue;
      const Index n = link_tet(l);
      if (mk[n] == gen) continue;
      mk[n] = gen;
      out.push_back(n);
      // n is walked a few steps later: start loading its arrays now.
      __builtin_prefetch(t2v + 4 * static_cast<std::size_t>(n));
      __builtin_prefetch(t2t + 4 * static_cast<std::size_t>(n));
    }
  }
}

std::vector<Index> Mesh::ball(Index v) const {
  std::vector<Index> out;
  ball(v, out);
  return out;
}

void Mesh::shell(Index a, Index b, std::vector<Index>& out) const {
  out.clear();
  std::vector<Index> around;
  ball(a, around);
  Index start = kInvalid;
  for (Index t : around)
    if (local_vertex(t, b) >= 0) {
      start = t;
      break;
    }
  if (start == kInvalid) return;
  std::uint32_t gen = next_generation();
  mark(start, gen);
  out.push_back(start);
  for (std::size_t k = 0; k < out.size(); ++k) {
    Index t = out[k];
    int la = local_vertex(t, a), lb = local_vertex(t, b);
    for (int i = 0; i < 4; ++i) {
      if (i == la || i == lb) continue;  // the two faces containing edge ab
      FaceLink l = tet2tets[4 * t + i];
      if (!link_is_tet(l)) continue;
      Index n = link_tet(l);
      if (marked(n, gen)) continue;
      mark(n, gen);
      out.push_back(n);
    }
  }
}

std::vector<Index> Mesh::shell(Index a, Index b) const {
  std::vector<Index> out;
  shell(a, b, out);
  return out;
}

double tet_volume(const Mesh& m, Index t) {
  const Index* v = m.tet(t);
  Vec3 a = m.point(v[0]), b = m.point(v[1]), c = m.point(v[2]), d = m.point(v[3]);
  double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double z[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (w[1] * z[2] - w[2] * z[1]) - u[1] * (w[0] * z[2] - w[2] * z[0]) +
          u[2] * (w[0] * z[1] - w[1] * z[0])) / 6.0;
}

}  // namespace lamina
