#include "layers/report.hpp"

#include <algorithm>
#include <cmath>

#include "base/json.hpp"
#include "layers/gap_geometry.hpp"
#include "layers/skew.hpp"
#include "mesh/check.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/quality.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

// Per wall vertex: the lowest first height over its columns (several with
// multi-normals), each column measured over its own faces; a ridge vertex
// has faces 30 deg apart or more.
void first_heights(const Mesh& m, const LayerBuilder& b, double h0, LayerReport& r) {
  const Index nc = static_cast<Index>(b.wall_verts().size());
  std::vector<std::vector<Vec3>> col_normals(nc), vert_normals(nc);
  std::vector<Index> vert2first(m.num_verts(), kInvalid);  // wall vertex -> its first column
  for (Index c = 0; c < nc; ++c)
    if (vert2first[b.wall_verts()[c]] == kInvalid) vert2first[b.wall_verts()[c]] = c;
  for (Index f = 0; f < static_cast<Index>(b.wall_tris().size()); ++f) {
    const Vec3 n = detail::inward_normal(m, b.wall_tris()[f]);
    for (Index c : b.face_columns()[f]) {
      col_normals[c].push_back(n);
      vert_normals[vert2first[b.wall_verts()[c]]].push_back(n);
    }
  }
  std::vector<double> vert_h(nc, INFINITY);  // by first column
  for (Index c = 0; c < nc; ++c) {
    if (b.column_layers()[c] < 1) continue;
    const Vec3 step = sub(m.point(b.column_vertex(c, 1)), m.point(b.column_vertex(c, 0)));
    double h = INFINITY;
    for (const Vec3& n : col_normals[c]) h = std::min(h, dot(step, n));
    double& vh = vert_h[vert2first[b.wall_verts()[c]]];
    vh = std::min(vh, h);
  }
  std::vector<double> all, ridges;
  for (Index c = 0; c < nc; ++c) {
    if (!std::isfinite(vert_h[c])) continue;
    double min_cos = 1;
    for (const Vec3& n : vert_normals[c])
      for (const Vec3& n2 : vert_normals[c]) min_cos = std::min(min_cos, dot(n, n2));
    all.push_back(vert_h[c] / h0);
    if (min_cos < std::cos(30.0 * M_PI / 180.0)) ridges.push_back(vert_h[c] / h0);
  }
  r.first_height_ratio = Distribution::of(all);
  r.first_height_ratio_ridges = Distribution::of(ridges);
}

void coverage(const Mesh& m, const LayerBuilder& b, int layers, LayerReport& r) {
  std::map<Index, int> prisms_by_face;  // wall tri -> complete prisms standing on it
  for (Index k : b.wall_tris()) prisms_by_face[k] = 0;
  for (const LayerElement& e : b.elements())
    if (e.base == ElementBase::Face && !e.is_tet && e.type == HybridType::Prism && e.complete) ++prisms_by_face[e.wall_tri];
  for (const auto& [k, count] : prisms_by_face) {
    TagCoverage& t = r.coverage[m.tri2tag[k]];
    ++t.faces;
    t.full_fraction += count >= layers;  // counts first, fractions below
    t.mean_layers += count;
  }
  for (auto& [tag, t] : r.coverage) {
    t.full_fraction /= t.faces;
    t.mean_layers /= t.faces;
  }
}

void element_quality(const Mesh& m, const LayerBuilder& b, LayerReport& r) {
  std::vector<double> dihedral, aspect, skew, volume_dihedral, volume_ratio;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const TetQuality q = tet_quality(m, t);
    if (!b.frozen().contains(t)) {
      volume_dihedral.push_back(q.min_dihedral_deg);
      volume_ratio.push_back(q.mean_ratio);
      continue;
    }
    dihedral.push_back(q.min_dihedral_deg);
    aspect.push_back(q.aspect_ratio);
  }
  for (const LayerElement& e : b.elements()) {
    if (e.base != ElementBase::Face || e.is_tet || e.type != HybridType::Prism) continue;
    const Vec3 n = unit(cross(sub(m.point(e.verts[1]), m.point(e.verts[0])), sub(m.point(e.verts[2]), m.point(e.verts[0]))));
    for (int i = 0; i < 3; ++i) {
      const Vec3 edge = unit(sub(m.point(e.verts[i + 3]), m.point(e.verts[i])));
      skew.push_back(std::acos(std::clamp(dot(edge, n), -1.0, 1.0)) * 180.0 / M_PI);
    }
  }
  r.min_dihedral_deg = Distribution::of(dihedral);
  r.aspect_ratio = Distribution::of(aspect);
  r.column_skew_deg = Distribution::of(skew);
  r.volume_min_dihedral_deg = Distribution::of(volume_dihedral);
  r.volume_mean_ratio = Distribution::of(volume_ratio);
  r.volume_improvement = b.volume_stats();
}

// Each prism lateral edge's skew against the least its bases allow, and
// against its wall vertex's bound over its multi-normal sectors (skew.hpp).
void skew_bounds(const Mesh& m, const LayerBuilder& b, LayerReport& r) {
  const std::vector<double> wall_bound = wall_skew_bounds(m, b);
  std::vector<double> least, excess, geo, above_geo;
  for (const LateralEdgeSkew& e : lateral_edge_skews(m, b)) {
    least.push_back(e.least_deg);
    excess.push_back(std::max(0.0, e.skew_deg - e.least_deg));
    if (e.column == kInvalid) continue;
    geo.push_back(wall_bound[e.column]);
    above_geo.push_back(std::max(0.0, e.skew_deg - wall_bound[e.column]));
  }
  r.column_skew_least_deg = Distribution::of(least);
  r.column_skew_excess_deg = Distribution::of(excess);
  r.column_skew_wall_bound_deg = Distribution::of(geo);
  r.column_skew_above_wall_bound_deg = Distribution::of(above_geo);
}

void write_distribution(JsonWriter& j, const char* name, const Distribution& d) {
  j.key(name).begin_object();
  j.key("count").value(static_cast<double>(d.count));
  j.key("min").value(d.min).key("mean").value(d.mean).key("max").value(d.max);
  j.key("quantiles_0_5_25_50_75_95_100").begin_array();
  for (double q : d.quantiles) j.value(q);
  j.end_array().end_object();
}

// The columns fitted into gaps (see LayerReport::gap_columns).
void gap_fit(const LayerBuilder& b, const LayerOptions& o, LayerReport& r) {
  const double full = b.requested_thickness();
  r.gap_min_growth = o.growth;
  r.gap_min_thickness_ratio = 1;
  for (std::size_t c = 0; c < b.column_gap_thickness().size(); ++c) {
    const double t = b.column_gap_thickness()[c];
    if (!std::isfinite(t)) continue;
    ++r.gap_columns;
    r.gap_min_growth = std::min(r.gap_min_growth, b.column_growth()[c]);
    r.gap_min_thickness_ratio = std::min(r.gap_min_thickness_ratio, t / full);
  }
}

// Column counts (see LayerReport::columns).
void column_counts(const LayerBuilder& b, LayerReport& r) {
  r.columns = static_cast<Index>(b.wall_verts().size());
  r.split_columns = b.num_split_columns();
  r.fan_columns = b.num_fan_columns();
  std::vector<Index> at;
  for (Index c = 0; c < r.columns; ++c)
    if (b.is_fan_column(c)) at.push_back(b.wall_verts()[c]);
  std::sort(at.begin(), at.end());
  r.fan_vertices = static_cast<Index>(std::unique(at.begin(), at.end()) - at.begin());
}

}  // namespace

HybridOutput hybrid_output(const Mesh& m, const LayerBuilder& b) {
  HybridOutput h;
  h.written = true;
  const std::vector<Index> covered = tet2hybrid(m);
  for (const LayerElement& e : b.elements())
    if (!e.is_tet && e.complete && !e.merged && (e.tets[0] == kInvalid || covered[e.tets[0]] == kInvalid))
      ++h.elements_as_tets;
  h.prism_jacobian = Distribution::of(hybrid_scaled_jacobians(m, HybridType::Prism));
  h.pyramid_jacobian = Distribution::of(hybrid_scaled_jacobians(m, HybridType::Pyramid));
  h.hex_jacobian = Distribution::of(hybrid_scaled_jacobians(m, HybridType::Hex));
  h.prisms = h.prism_jacobian.count;
  h.pyramids = h.pyramid_jacobian.count;
  h.hexes = h.hex_jacobian.count;
  return h;
}

Distribution Distribution::of(std::vector<double> v) {
  Distribution d;
  d.count = static_cast<std::int64_t>(v.size());
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  d.min = v.front();
  d.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  d.mean = sum / v.size();
  for (double q : {0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0}) d.quantiles.push_back(v[static_cast<std::size_t>(q * (v.size() - 1))]);
  return d;
}

LayerReport make_layer_report(const Mesh& m, const LayerBuilder& b, const LayerOptions& o) {
  LayerReport r;
  r.layers_requested = o.layers;
  r.first_height = o.first_height;
  r.per_layer = b.stats();
  for (const auto& s : r.per_layer) r.seconds += s.seconds;
  coverage(m, b, o.layers, r);
  first_heights(m, b, o.first_height, r);
  element_quality(m, b, r);
  skew_bounds(m, b, r);
  for (Index c = 0; c < static_cast<Index>(b.column_stops().size()); ++c) {
    const ColumnStop s = b.column_stops()[c];
    if (s == ColumnStop::Active) continue;
    std::string why = to_string(s);
    if (s == ColumnStop::Insertion) why += std::string(":") + to_string(b.column_status()[c]);
    ++r.column_stops[why];
    if (s == ColumnStop::NonSlidingSurface) ++r.non_sliding_tags[b.column_blocking_tag()[c]];
  }
  gap_fit(b, o, r);
  column_counts(b, r);
  const ValidityReport v = check_mesh(m);
  r.valid = v.ok();
  r.problems = v.num_problems();
  return r;
}

void write_layer_report_json(const LayerReport& r, std::ostream& os) {
  JsonWriter j(os);
  j.begin_object();
  j.key("layers_requested").value(r.layers_requested);
  j.key("first_height").value(r.first_height);
  j.key("seconds").value(r.seconds);
  j.key("valid").value(r.valid);
  j.key("problems").value(static_cast<double>(r.problems));
  j.key("per_layer").begin_array();
  for (const auto& s : r.per_layer) {
    j.begin_object();
    j.key("layer").value(s.layer + 1).key("height").value(s.height).key("height_min").value(s.height_min);
    j.key("attempted").value(s.attempted).key("inserted").value(s.inserted);
    j.key("prisms").value(s.prisms).key("pyramids").value(s.pyramids).key("tets").value(s.tets);
    j.key("edge_elements").value(s.edge_elements).key("point_elements").value(s.point_elements);
    j.key("multi").value(s.multi).key("merged").value(s.merged).key("cleared").value(s.cleared);
    j.key("sweeps").value(s.sweeps).key("smoothed").value(s.smoothed).key("levelled").value(s.levelled);
    j.key("swaps").value(s.swaps);
    j.key("seconds").value(s.seconds);
    j.key("prisms_per_second").value(s.seconds > 0 ? s.prisms / s.seconds : 0.0);
    j.end_object();
  }
  j.end_array();
  j.key("coverage").begin_object();
  for (const auto& [tag, c] : r.coverage) {
    j.key(std::to_string(tag)).begin_object();
    j.key("faces").value(c.faces).key("full_fraction").value(c.full_fraction).key("mean_layers").value(c.mean_layers);
    j.end_object();
  }
  j.end_object();
  write_distribution(j, "first_height_reached_over_requested", r.first_height_ratio);
  write_distribution(j, "first_height_reached_over_requested_at_ridges", r.first_height_ratio_ridges);
  write_distribution(j, "layer_tet_min_dihedral_deg", r.min_dihedral_deg);
  write_distribution(j, "layer_tet_aspect_ratio", r.aspect_ratio);
  write_distribution(j, "prism_column_skew_deg", r.column_skew_deg);
  write_distribution(j, "prism_column_skew_least_possible_deg", r.column_skew_least_deg);
  write_distribution(j, "prism_column_skew_excess_deg", r.column_skew_excess_deg);
  write_distribution(j, "prism_column_skew_wall_bound_deg", r.column_skew_wall_bound_deg);
  write_distribution(j, "prism_column_skew_above_wall_bound_deg", r.column_skew_above_wall_bound_deg);
  write_distribution(j, "volume_tet_min_dihedral_deg", r.volume_min_dihedral_deg);
  write_distribution(j, "volume_tet_mean_ratio", r.volume_mean_ratio);
  const ImproveStats& vi = r.volume_improvement;
  j.key("volume_improvement").begin_object();
  j.key("below_before").value(vi.below_before).key("below_after").value(vi.below_after);
  j.key("worst_mean_ratio_before").value(vi.worst_before).key("worst_mean_ratio_after").value(vi.worst_after);
  j.key("edge_removals").value(vi.edge_removals).key("face_swaps").value(vi.face_swaps).key("moves").value(vi.moves);
  j.key("insertions").value(vi.insertions);
  j.key("passes").value(vi.passes);
  j.end_object();
  j.key("column_stops").begin_object();
  for (const auto& [why, n] : r.column_stops) j.key(why).value(n);
  j.end_object();
  j.key("non_sliding_surfaces").begin_object();
  for (const auto& [tag, n] : r.non_sliding_tags)
    j.key(tag == kInvalid ? std::string("more-than-two-planes") : std::to_string(tag)).value(n);
  j.end_object();
  j.key("columns").begin_object();
  j.key("all").value(r.columns).key("split").value(r.split_columns);
  j.key("fan").value(r.fan_columns).key("fan_vertices").value(r.fan_vertices);
  j.end_object();
  j.key("gap_fit").begin_object();
  j.key("columns").value(r.gap_columns).key("min_growth").value(r.gap_min_growth);
  j.key("min_thickness_over_requested").value(r.gap_min_thickness_ratio);
  j.end_object();
  if (r.hybrid.written) {
    const HybridOutput& h = r.hybrid;
    j.key("hybrid_output").begin_object();
    j.key("prisms").value(h.prisms).key("pyramids").value(h.pyramids).key("hexahedra").value(h.hexes);
    j.key("complete_elements_as_tets").value(h.elements_as_tets);
    write_distribution(j, "prism_scaled_jacobian", h.prism_jacobian);
    write_distribution(j, "pyramid_scaled_jacobian", h.pyramid_jacobian);
    write_distribution(j, "hexahedron_scaled_jacobian", h.hex_jacobian);
    j.end_object();
  }
  j.end_object();
  os << "\n";
}

}  // namespace lamina
