// Mesh::same_content: order-insensitive comparison of elements, exact
// comparison of vertices (formats keep vertex order).
#include <algorithm>
#include <sstream>
#include <tuple>

#include "mesh/mesh.hpp"

namespace lamina {
namespace {

template <std::size_t N>
std::vector<std::array<Index, N + 1>> tagged(const std::vector<Index>& a2v, const std::vector<Index>& a2tag,
                                             const Mesh* alive) {
  std::vector<std::array<Index, N + 1>> out;
  std::size_t n = a2tag.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (alive && !alive->tet_alive(static_cast<Index>(k))) continue;
    std::array<Index, N + 1> e;
    for (std::size_t i = 0; i < N; ++i) e[i] = a2v[N * k + i];
    e[N] = a2tag[k];
    out.push_back(e);
  }
  std::sort(out.begin(), out.end());
  return out;
}

using HybridKey = std::tuple<int, std::array<Index, kMaxHybridVerts>, Index, Index>;
std::vector<HybridKey> hybrid_keys(const Mesh& m) {
  std::vector<HybridKey> out;
  for (const auto& h : m.hybrids) out.emplace_back(static_cast<int>(h.type), h.verts, h.tag, h.layer);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

bool Mesh::same_content(const Mesh& o, std::string* why) const {
  auto fail = [&](const std::string& what) {
    if (why) *why = what;
    return false;
  };
  if (num_verts() != o.num_verts()) return fail("vertex counts differ");
  for (std::size_t i = 0; i < vert2coords.size(); ++i)
    if (vert2coords[i] != o.vert2coords[i]) {
      std::ostringstream os;
      os << "coordinate " << i % 3 << " of vertex " << i / 3 << " differs: " << vert2coords[i] << " vs "
         << o.vert2coords[i];
      return fail(os.str());
    }
  if (vert2ref != o.vert2ref) return fail("vertex references differ");
  if (tagged<4>(tet2verts, tet2tag, this) != tagged<4>(o.tet2verts, o.tet2tag, &o)) return fail("tets differ");
  if (tagged<3>(tri2verts, tri2tag, nullptr) != tagged<3>(o.tri2verts, o.tri2tag, nullptr))
    return fail("triangles differ");
  if (tagged<2>(edge2verts, edge2tag, nullptr) != tagged<2>(o.edge2verts, o.edge2tag, nullptr))
    return fail("edges differ");
  if (hybrid_keys(*this) != hybrid_keys(o)) return fail("hybrid elements differ");
  if (region_names != o.region_names) return fail("region names differ");
  if (surface_names != o.surface_names) return fail("surface names differ");
  if (curve_names != o.curve_names) return fail("curve names differ");
  return true;
}

}  // namespace lamina
