#include "operators/cavity.hpp"

#include <algorithm>
#include <array>

#include "mesh/vec3.hpp"

namespace lamina {

void Cavity::reset(const Mesh& m) {
  tets_.clear();
  const std::size_t slots = static_cast<std::size_t>(m.num_tet_slots());
  if (mark_.size() < slots) mark_.resize(std::max(slots, mark_.size() + mark_.size() / 2), 0);  // amortised
  gen_ += 2;  // even: gen_ + 1 is connected()'s "reached" mark
  if (gen_ == 0) {
    std::fill(mark_.begin(), mark_.end(), 0);
    gen_ = 2;
  }
}

void Cavity::external_faces(const Mesh& m, std::vector<FaceLink>& internal, std::vector<FaceLink>& boundary) const {
  internal.clear();
  boundary.clear();
  for (Index t : tets_)
    for (int i = 0; i < 4; ++i) {
      FaceLink l = m.mirror(t, i);
      if (link_is_tri(l))
        boundary.push_back(link_tet_face(t, i));
      else if (!link_is_tet(l) || !contains(link_tet(l)))
        internal.push_back(link_tet_face(t, i));
    }
}

bool Cavity::connected(const Mesh& m) const {
  if (tets_.empty()) return true;
  // Breadth-first over faces inside the cavity (stack_ is the queue); a
  // reached tet's mark is gen_ + 1 (one test per face), restored after.
  std::uint32_t* mark = mark_.data();
  const std::uint32_t in = gen_, reached = gen_ + 1;
  const Index limit = static_cast<Index>(mark_.size());
  const FaceLink* tet2tets = m.tet2tets.data();
  stack_.clear();
  stack_.push_back(tets_[0]);
  mark[tets_[0]] = reached;
  for (std::size_t k = 0; k < stack_.size(); ++k) {
    const FaceLink* links = tet2tets + 4 * static_cast<std::size_t>(stack_[k]);
    for (int i = 0; i < 4; ++i) {
      const FaceLink l = links[i];
      if (!link_is_tet(l)) continue;
      const Index n = link_tet(l);
      if (n >= limit || mark[n] != in) continue;
      mark[n] = reached;
      stack_.push_back(n);
    }
  }
  for (Index t : stack_) mark[t] = in;
  return stack_.size() == tets_.size();
}

namespace {

struct EdgeUse {
  Index a, b;  // a < b
  int face;    // index into the boundary list
  bool operator<(const EdgeUse& o) const { return a != o.a ? a < o.a : (b != o.b ? b < o.b : face < o.face); }
};

}  // namespace

Vec3 boundary_face_normal(const Mesh& m, FaceLink f) {
  const auto v = m.face_verts(link_tet(f), link_face(f));
  const Vec3 a = m.point(v[0]);
  return unit(cross(sub(m.point(v[1]), a), sub(m.point(v[2]), a)));
}

std::vector<SurfaceComponent> surface_components(const Mesh& m, const std::vector<FaceLink>& boundary, Index p,
                                                 double split_cos, std::array<Index, 2> split_tags) {
  const int n = static_cast<int>(boundary.size());
  std::vector<Index> tag(n);
  std::vector<Vec3> normal;
  if (split_cos > -1)
    for (FaceLink f : boundary) normal.push_back(boundary_face_normal(m, f));
  auto same_plane = [&](int f, int g) {
    const bool split = !normal.empty() && (tag[f] == split_tags[0] || tag[f] == split_tags[1]);
    return !split || dot(normal[f], normal[g]) >= split_cos;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * n);
  for (int f = 0; f < n; ++f) {
    auto v = m.face_verts(link_tet(boundary[f]), link_face(boundary[f]));
    tag[f] = m.tri2tag[link_tri_index(m.mirror(link_tet(boundary[f]), link_face(boundary[f])))];
    for (int e = 0; e < 3; ++e) {
      Index a = v[e], b = v[(e + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), f});
    }
  }
  std::sort(uses.begin(), uses.end());
  // Union-find over faces sharing an edge with the same tag.
  std::vector<int> parent(n);
  for (int f = 0; f < n; ++f) parent[f] = f;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t k = 0; k + 1 < uses.size(); ++k) {
    const EdgeUse &u = uses[k], &w = uses[k + 1];
    if (u.a == w.a && u.b == w.b && tag[u.face] == tag[w.face] && same_plane(u.face, w.face))
      parent[find(u.face)] = find(w.face);
  }
  std::vector<int> root2comp(n, -1);
  std::vector<SurfaceComponent> out;
  for (int f = 0; f < n; ++f) {
    int r = find(f);
    if (root2comp[r] < 0) {
      root2comp[r] = static_cast<int>(out.size());
      out.emplace_back();
      out.back().tag = tag[f];
    }
    SurfaceComponent& c = out[root2comp[r]];
    c.faces.push_back(boundary[f]);
    if (p != kInvalid) {
      auto v = m.face_verts(link_tet(boundary[f]), link_face(boundary[f]));
      if (v[0] == p || v[1] == p || v[2] == p) c.contains_vertex = true;
    }
  }
  return out;
}

std::vector<Index> component_boundary_edges(const Mesh& m, const SurfaceComponent& c) {
  std::vector<std::array<Index, 5>> edges;  // min, max, a, b (oriented), c
  for (FaceLink f : c.faces) {
    auto v = m.face_verts(link_tet(f), link_face(f));
    for (int e = 0; e < 3; ++e) {
      Index a = v[e], b = v[(e + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), a, b, v[(e + 2) % 3]});
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<Index> out;
  for (std::size_t k = 0; k < edges.size();) {
    std::size_t e = k + 1;
    while (e < edges.size() && edges[e][0] == edges[k][0] && edges[e][1] == edges[k][1]) ++e;
    if (e - k == 1) out.insert(out.end(), {edges[k][2], edges[k][3], edges[k][4]});
    k = e;
  }
  return out;
}

}  // namespace lamina
