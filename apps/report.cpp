// The mesh report: counting, and printing as text or JSON.
#include "report.hpp"

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

#include "base/json.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::cli {
namespace {

std::vector<TagCount> tag_counts(const std::map<Index, std::int64_t>& counts,
                                 const std::map<Index, std::string>& names) {
  std::vector<TagCount> out;
  for (const auto& [tag, count] : counts) {
    auto it = names.find(tag);
    out.push_back(TagCount{tag, it == names.end() ? std::string() : it->second, count});
  }
  return out;
}

void count_elements(const Mesh& m, MeshInfo& info) {
  for (const auto& h : m.hybrids) {
    if (h.type == HybridType::Prism) ++info.prisms;
    if (h.type == HybridType::Pyramid) ++info.pyramids;
    if (h.type == HybridType::Hex) ++info.hexes;
    if (h.type == HybridType::Quad) ++info.quads;
  }
  info.simplex_tets = m.num_live_tets();
  info.simplex_triangles = m.num_tris();
  info.tets = info.simplex_tets - 3 * info.prisms - 2 * info.pyramids - 6 * info.hexes;
  info.triangles = info.simplex_triangles - 2 * info.quads;
  info.edges = m.num_edges();
  info.vertices = m.num_verts();
}

void bounding_box(const Mesh& m, MeshInfo& info) {
  if (m.num_verts() == 0) return;
  info.lower = info.upper = m.point(0);
  for (Index v = 1; v < m.num_verts(); ++v) {
    const Vec3 p = m.point(v);
    for (int d = 0; d < 3; ++d) {
      info.lower[d] = std::min(info.lower[d], p[d]);
      info.upper[d] = std::max(info.upper[d], p[d]);
    }
  }
}

void print_summary_line(std::ostream& os, const char* name, const MeasureSummary& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "    %-18s min %-12.6g mean %-12.6g max %.6g\n", name, s.min, s.mean, s.max);
  os << buf;
}

void print_quality_text(std::ostream& os, const char* title, const QualitySummary& q) {
  os << "  " << title << ": " << q.tets << " tets\n";
  if (q.tets == 0) return;
  print_summary_line(os, "mean ratio", q.mean_ratio);
  print_summary_line(os, "min dihedral (deg)", q.min_dihedral_deg);
  print_summary_line(os, "max dihedral (deg)", q.max_dihedral_deg);
  print_summary_line(os, "aspect ratio", q.aspect_ratio);
}

void json_tags(JsonWriter& j, const char* key, const char* count_name, const std::vector<TagCount>& tags) {
  j.key(key).begin_array();
  for (const auto& t : tags) {
    j.begin_object().key("tag").value(t.tag).key("name").value(t.name).key(count_name).value(t.count);
    j.end_object();
  }
  j.end_array();
}

void json_measure(JsonWriter& j, const char* key, const MeasureSummary& s) {
  j.key(key).begin_object();
  j.key("count").value(static_cast<long long>(s.count)).key("min").value(s.min);
  j.key("mean").value(s.mean).key("max").value(s.max);
  j.key("histogram").begin_object().key("lo").value(s.histogram.lo).key("hi").value(s.histogram.hi);
  j.key("counts").begin_array();
  for (auto c : s.histogram.counts) j.value(static_cast<long long>(c));
  j.end_array().end_object().end_object();
}

void json_quality(JsonWriter& j, const QualitySummary& q) {
  j.begin_object().key("tets").value(static_cast<long long>(q.tets));
  json_measure(j, "mean_ratio", q.mean_ratio);
  json_measure(j, "min_dihedral_deg", q.min_dihedral_deg);
  json_measure(j, "max_dihedral_deg", q.max_dihedral_deg);
  json_measure(j, "aspect_ratio", q.aspect_ratio);
  j.end_object();
}

void json_vec3(JsonWriter& j, const char* key, const Vec3& v) {
  j.key(key).begin_array().value(v[0]).value(v[1]).value(v[2]).end_array();
}

}  // namespace

MeshInfo count_mesh(const Mesh& m) {
  MeshInfo info;
  count_elements(m, info);
  std::map<Index, std::int64_t> by_region, by_surface;
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t)) ++by_region[m.tet2tag[t]];
  for (Index k = 0; k < m.num_tris(); ++k) ++by_surface[m.tri2tag[k]];
  info.regions = tag_counts(by_region, m.region_names);
  info.surfaces = tag_counts(by_surface, m.surface_names);
  bounding_box(m, info);
  return info;
}

namespace {
const char* const kHybridNames[] = {"prisms", "pyramids", "hexahedra"};
}  // namespace

std::vector<HybridJacobian> hybrid_jacobians(const Mesh& m) {
  const HybridType types[] = {HybridType::Prism, HybridType::Pyramid, HybridType::Hex};
  std::vector<HybridJacobian> out;
  for (int k = 0; k < 3; ++k) {
    Distribution d = Distribution::of(hybrid_scaled_jacobians(m, types[k]));
    if (d.count > 0) out.push_back({kHybridNames[k], std::move(d)});
  }
  return out;
}

std::vector<HybridJacobian> hybrid_jacobians(const HybridOutput& h) {
  const Distribution* d[] = {&h.prism_jacobian, &h.pyramid_jacobian, &h.hex_jacobian};
  std::vector<HybridJacobian> out;
  for (int k = 0; k < 3; ++k)
    if (d[k]->count > 0) out.push_back({kHybridNames[k], *d[k]});
  return out;
}

std::string hybrid_jacobian_text(const std::vector<HybridJacobian>& h) {
  std::ostringstream os;
  os << std::setprecision(3);
  for (std::size_t k = 0; k < h.size(); ++k) {
    const Distribution& d = h[k].values;
    os << (k ? ", " : "") << h[k].type << ' ' << d.min << " / " << d.quantiles[1] << " / " << d.quantiles[3] << " ("
       << d.count << ")";
  }
  return os.str();
}

MeshInfo mesh_info(const Mesh& m, const std::string& path) {
  MeshInfo info = count_mesh(m);
  info.path = path;
  const ValidityReport report = check_mesh(m);
  info.valid = report.ok();
  info.problems = static_cast<std::int64_t>(report.num_problems());
  info.validity_summary = report.summary();
  info.quality = quality_report(m);
  info.hybrid_jacobian = hybrid_jacobians(m);
  return info;
}

std::int64_t count_nonmanifold_boundary_edges(const Mesh& m) {
  std::unordered_map<std::uint64_t, int> edge_uses;
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int e = 0; e < 3; ++e) {
      Index a = m.tri2verts[3 * k + e], b = m.tri2verts[3 * k + (e + 1) % 3];
      if (a > b) std::swap(a, b);
      ++edge_uses[(std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b)];
    }
  std::int64_t bad = 0;
  for (const auto& [key, uses] : edge_uses) bad += uses != 2;
  return bad;
}

std::vector<Index> inward_boundary_triangles(const Mesh& m) {
  auto sorted_key = [](Index a, Index b, Index c) {
    Index v[3] = {a, b, c};
    std::sort(v, v + 3);
    return (std::uint64_t(std::uint32_t(v[0])) << 42) ^ (std::uint64_t(std::uint32_t(v[1])) << 21) ^
           std::uint64_t(std::uint32_t(v[2]));
  };
  std::unordered_multimap<std::uint64_t, Index> key2tri;
  for (Index k = 0; k < m.num_tris(); ++k) key2tri.emplace(sorted_key(m.tri(k)[0], m.tri(k)[1], m.tri(k)[2]), k);
  std::vector<Index> inward;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i) {
      const auto f = m.face_verts(t, i);
      auto range = key2tri.equal_range(sorted_key(f[0], f[1], f[2]));
      for (auto it = range.first; it != range.second; ++it) {
        const Index* v = m.tri(it->second);
        // Same cyclic order as the outward tet face, or inward.
        const bool same = (v[0] == f[0] && v[1] == f[1]) || (v[0] == f[1] && v[1] == f[2]) ||
                          (v[0] == f[2] && v[1] == f[0]);
        const bool is_face = std::is_permutation(v, v + 3, f.begin());
        if (is_face && !same) inward.push_back(it->second);
      }
    }
  }
  std::sort(inward.begin(), inward.end());
  return inward;
}

void print_info_text(const MeshInfo& info, std::ostream& os) {
  os << "mesh: " << info.path << "\n";
  if (info.ranks > 1) {
    os << "ranks: " << info.ranks << " (tets per rank:";
    for (auto n : info.tets_per_rank) os << ' ' << n;
    os << ")\n";
  }
  os << "vertices: " << info.vertices << "\n";
  os << "elements: tets " << info.tets << ", prisms " << info.prisms << ", pyramids " << info.pyramids
     << ", hexahedra " << info.hexes << ", triangles " << info.triangles << ", quads " << info.quads << ", edges " << info.edges << "\n";
  os << "simplices: " << info.simplex_tets << " tets, " << info.simplex_triangles << " triangles\n";
  os << "regions (tag name: tets):\n";
  for (const auto& t : info.regions) os << "  " << t.tag << ' ' << (t.name.empty() ? "-" : t.name) << ": " << t.count << "\n";
  os << "surfaces (tag name: triangles):\n";
  for (const auto& t : info.surfaces) os << "  " << t.tag << ' ' << (t.name.empty() ? "-" : t.name) << ": " << t.count << "\n";
  os << "bounding box: [" << info.lower[0] << ", " << info.upper[0] << "] x [" << info.lower[1] << ", "
     << info.upper[1] << "] x [" << info.lower[2] << ", " << info.upper[2] << "]\n";
  os << "validity: " << (info.valid ? "valid" : "INVALID") << " (" << info.problems << " problems)\n";
  if (!info.valid) os << info.validity_summary << "\n";
  os << "quality:\n";
  print_quality_text(os, "all", info.quality.all);
  for (const auto& [tag, q] : info.quality.by_region) {
    const std::string title = "region " + std::to_string(tag);
    print_quality_text(os, title.c_str(), q);
  }
  if (!info.hybrid_jacobian.empty())
    os << "  hybrid elements, scaled Jacobian (min / 5% / median): " << hybrid_jacobian_text(info.hybrid_jacobian)
       << "\n";
}

void print_info_json(const MeshInfo& info, std::ostream& os) {
  JsonWriter j(os);
  j.begin_object();
  j.key("file").value(info.path).key("ranks").value(info.ranks);
  j.key("counts").begin_object();
  j.key("vertices").value(static_cast<long long>(info.vertices));
  j.key("tets").value(static_cast<long long>(info.tets)).key("prisms").value(static_cast<long long>(info.prisms));
  j.key("pyramids").value(static_cast<long long>(info.pyramids)).key("hexahedra").value(static_cast<long long>(info.hexes));
  j.key("triangles").value(static_cast<long long>(info.triangles)).key("quads").value(static_cast<long long>(info.quads));
  j.key("edges").value(static_cast<long long>(info.edges));
  j.key("simplex_tets").value(static_cast<long long>(info.simplex_tets));
  j.key("simplex_triangles").value(static_cast<long long>(info.simplex_triangles));
  j.end_object();
  json_tags(j, "regions", "tets", info.regions);
  json_tags(j, "surfaces", "triangles", info.surfaces);
  j.key("bounding_box").begin_object();
  json_vec3(j, "min", info.lower);
  json_vec3(j, "max", info.upper);
  j.end_object();
  j.key("validity").begin_object().key("valid").value(info.valid);
  j.key("problems").value(static_cast<long long>(info.problems)).key("summary").value(info.validity_summary);
  j.end_object();
  j.key("quality").begin_object().key("all");
  json_quality(j, info.quality.all);
  j.key("regions").begin_array();
  for (const auto& [tag, q] : info.quality.by_region) {
    j.begin_object().key("tag").value(tag).key("summary");
    json_quality(j, q);
    j.end_object();
  }
  j.end_array();
  j.key("hybrid_scaled_jacobian").begin_array();
  for (const HybridJacobian& h : info.hybrid_jacobian) {
    const Distribution& d = h.values;
    j.begin_object().key("type").value(h.type).key("count").value(static_cast<long long>(d.count));
    j.key("min").value(d.min).key("p5").value(d.quantiles[1]).key("median").value(d.quantiles[3]).end_object();
  }
  j.end_array().end_object();
  if (info.ranks > 1) {
    j.key("tets_per_rank").begin_array();
    for (auto n : info.tets_per_rank) j.value(static_cast<long long>(n));
    j.end_array();
  }
  j.end_object();
}

}  // namespace lamina::cli
