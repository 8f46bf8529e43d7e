// Layer strategies on sharp geometry (issue 5, sections 5 and 6): runs the
// layer inserter on one case in one mode and writes, next to the layer
// report, the feature counts of the wall and the layer measures split by the
// feature class of each column's wall vertex (smooth, convex ridge, concave
// ridge, corner, saddle). Driven by benchmarks/sharp_cases.sh.
//
//   sharp_cases_bench --case NAME --mesh M.msh --wall 1[,..] [--slide 3[,..]]
//       [--layers 20] [--growth 1.2] [--feature-angle 30] --first-height H --out DIR [--mode M]
//
// Modes: mono (merge_normals = false, direction smoothing on: mono-normal
// with normal smoothing), merged (merge_normals = true, the default), multi
// (merge + LayerOptions::multi_normals, when this build's LayerOptions has
// that member; detected at compile time).
//
// Writes DIR/NAME.MODE.features.json, DIR/NAME.MODE.layers.json
// (write_layer_report_json), DIR/NAME.MODE.by_feature.json,
// DIR/NAME.MODE.summary.json (counts, CPU and wall seconds, prisms per CPU
// second), and prints one tab-separated summary line (see print_summary) to
// stdout. Exit status 0 when the run ended (valid or not), 2 on bad
// arguments, 3 when reading, detection or insertion threw, 4 for
// `--mode multi` in a build without LayerOptions::multi_normals.
#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "base/error.hpp"
#include "base/json.hpp"
#include "io/mesh_io.hpp"
#include "layers/features.hpp"
#include "layers/layers.hpp"
#include "layers/normals.hpp"
#include "layers/report.hpp"
#include "layers/skew.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/quality.hpp"
#include "mesh/vec3.hpp"

using namespace lamina;

namespace {

constexpr int kExitNoMulti = 4;

// LayerOptions::multi_normals exists in this build (another branch adds it).
template <class T, class = void>
struct HasMultiNormals : std::false_type {};
template <class T>
struct HasMultiNormals<T, std::void_t<decltype(std::declval<T&>().multi_normals)>> : std::true_type {};

// Sets multi-normals on or off; false when LayerOptions has no such option.
template <class T>
bool set_multi_normals(T& o, bool on) {
  if constexpr (HasMultiNormals<T>::value) {
    o.multi_normals = on;
    return true;
  } else {
    (void)o;
    (void)on;
    return false;
  }
}

// LayerBuilder::face_columns() exists (multi-normal builds: a wall face
// stands on the sub-columns of its sector).
template <class B, class = void>
struct HasFaceColumns : std::false_type {};
template <class B>
struct HasFaceColumns<B, std::void_t<decltype(std::declval<const B&>().face_columns())>> : std::true_type {};

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

struct Args {
  std::string name, mesh, out = ".", mode = "merged";
  std::vector<Index> wall, slide;
  int layers = 20;
  double growth = 1.2, first_height = 0, feature_angle = 30;
};

std::vector<Index> parse_tags(const std::string& s) {
  std::vector<Index> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(static_cast<Index>(std::stol(item)));
  return out;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--case") a.name = v;
    else if (k == "--mesh") a.mesh = v;
    else if (k == "--wall") a.wall = parse_tags(v);
    else if (k == "--slide") a.slide = parse_tags(v);
    else if (k == "--layers") a.layers = std::stoi(v);
    else if (k == "--growth") a.growth = std::stod(v);
    else if (k == "--first-height") a.first_height = std::stod(v);
    else if (k == "--out") a.out = v;
    else if (k == "--mode") a.mode = v;
    else if (k == "--feature-angle") a.feature_angle = std::stod(v);
    else throw_error("sharp_cases_bench: unknown option ", k);
  }
  if (a.name.empty() || a.mesh.empty() || a.wall.empty() || !(a.first_height > 0))
    throw_error("usage: sharp_cases_bench --case NAME --mesh M.msh --wall TAGS [--slide TAGS] [--layers N] "
                "[--growth R] --first-height H --out DIR [--mode mono|merged|multi]");
  if (a.mode != "mono" && a.mode != "merged" && a.mode != "multi")
    throw_error("sharp_cases_bench: --mode is mono, merged or multi, not ", a.mode);
  return a;
}

enum Class { kSmooth, kConvex, kConcave, kFlat, kCorner, kSaddle, kClasses };
const char* kClassNames[kClasses] = {"smooth", "convex_ridge", "concave_ridge", "flat_ridge", "corner", "saddle"};

Class class_of(const FeatureVertex* f) {
  if (!f) return kSmooth;
  if (f->saddle) return kSaddle;
  if (f->corner) return kCorner;
  if (f->convex) return kConvex;
  if (f->concave) return kConcave;
  if (f->flat) return kFlat;
  return kSmooth;
}


struct ClassStats {
  Index columns = 0, full = 0;
  double layers_sum = 0;
  std::map<std::string, Index> stops;
  std::vector<double> first_ratio, skew;
  // Per column: the least skew any single direction can have on the wall
  // faces it stands on (deg), within its sliding planes (least_skew).
  std::vector<double> skew_bound;
  std::vector<double> skew_first;  // skew of the first layer's prisms only
  // Per lateral edge (layers/skew.hpp): its skew above the least its bases
  // allow, and above the restated target max(T, least + 1) (T: 10 deg
  // smooth, 45 at ridges and corners; <= 0 passes).
  std::vector<double> skew_excess, restated_margin;
};

void append(std::vector<double>& to, const std::vector<double>& from) { to.insert(to.end(), from.begin(), from.end()); }

// Adds the columns of `from` to `to`.
void add_stats(ClassStats& to, const ClassStats& from) {
  to.columns += from.columns;
  to.full += from.full;
  to.layers_sum += from.layers_sum;
  append(to.first_ratio, from.first_ratio);
  append(to.skew, from.skew);
  append(to.skew_bound, from.skew_bound);
  append(to.skew_first, from.skew_first);
  append(to.skew_excess, from.skew_excess);
  append(to.restated_margin, from.restated_margin);
  for (const auto& [why, n] : from.stops) to.stops[why] += n;
}

std::string stop_reason(const LayerBuilder& b, Index c) {
  const ColumnStop s = b.column_stops()[c];
  std::string why = to_string(s);
  if (s == ColumnStop::Insertion) why += std::string(":") + to_string(b.column_status()[c]);
  return why;
}

std::array<Index, 3> sorted3(std::array<Index, 3> t) {
  std::sort(t.begin(), t.end());
  return t;
}

// Per column: the unit normals (into the layer volume) of the wall faces it
// stands on: with face_columns(), the faces that use the column (a
// multi-normal sub-column: its sector); otherwise every face of its wall vertex.
template <class B>
std::vector<std::vector<Vec3>> column_normals(const Mesh& m, const B& b, const InterfaceSurface& s) {
  std::map<std::array<Index, 3>, Vec3> face2normal;
  std::map<Index, std::vector<Vec3>> vert2normals;
  for (const auto& t : s.faces) {
    const Vec3 n = unit(cross(sub(m.point(t[1]), m.point(t[0])), sub(m.point(t[2]), m.point(t[0]))));
    face2normal[sorted3(t)] = n;
    for (Index v : t) vert2normals[v].push_back(n);
  }
  std::vector<std::vector<Vec3>> out(b.wall_verts().size());
  if constexpr (HasFaceColumns<B>::value) {
    const auto& f2c = b.face_columns();
    for (std::size_t i = 0; i < f2c.size() && i < b.wall_tris().size(); ++i) {
      const Index t = b.wall_tris()[i];
      const std::array<Index, 3> v{m.tri2verts[3 * t], m.tri2verts[3 * t + 1], m.tri2verts[3 * t + 2]};
      const auto it = face2normal.find(sorted3(v));
      if (it == face2normal.end()) continue;
      for (Index c : f2c[i]) out[c].push_back(it->second);
    }
  }
  for (std::size_t c = 0; c < out.size(); ++c)
    if (out[c].empty()) out[c] = vert2normals[b.wall_verts()[c]];
  return out;
}

// Per column: layers reached, why it stopped, the first height over the
// requested one (min over the planes of the wall faces it stands on; none
// for a fan column).
void column_measures(const Mesh& m, const LayerBuilder& b, const InterfaceSurface& s, const FeatureReport& f,
                     double h0, int layers, std::vector<ClassStats>& out) {
  const std::vector<std::vector<Vec3>> col2normals = column_normals(m, b, s);
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    const Index w = b.wall_verts()[c];
    ClassStats& st = out[class_of(f.find(w))];
    ++st.columns;
    st.layers_sum += b.column_layers()[c];
    if (b.column_layers()[c] >= layers) ++st.full;
    if (b.column_stops()[c] != ColumnStop::Active) ++st.stops[stop_reason(b, c)];
    if (b.is_fan_column(c)) continue;  // on no wall face: no first cell, no skew bound of its own
    bool ok = false;
    const double bound = least_skew_deg(col2normals[c], b.column_slide_normals(c), &ok);
    if (ok) st.skew_bound.push_back(bound);
    if (b.column_layers()[c] < 1) continue;
    const Vec3 step = sub(m.point(b.column_vertex(c, 1)), m.point(w));
    double h = INFINITY;
    for (const Vec3& n : col2normals[c]) h = std::min(h, dot(step, n));
    st.first_ratio.push_back(h / h0);
  }
}

// Skew of each prism lateral edge (angle to its base normal), by the class of
// the column the edge belongs to.
void skew_measures(const Mesh& m, const LayerBuilder& b, const FeatureReport& f, std::vector<ClassStats>& out) {
  std::map<Index, Class> vert2class;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    const Class k = class_of(f.find(b.wall_verts()[c]));
    for (int l = 0; l <= b.column_layers()[c]; ++l) vert2class[b.column_vertex(c, l)] = k;
  }
  for (const LayerElement& e : b.elements()) {
    // Gap elements between multi-normal sub-columns (wall_tri kInvalid)
    // have no base face: their skew is not a column's.
    if (e.is_tet || e.type != HybridType::Prism || e.wall_tri == kInvalid) continue;
    const Vec3 n = unit(cross(sub(m.point(e.verts[1]), m.point(e.verts[0])), sub(m.point(e.verts[2]), m.point(e.verts[0]))));
    for (int i = 0; i < 3; ++i) {
      const Vec3 edge = unit(sub(m.point(e.verts[i + 3]), m.point(e.verts[i])));
      const auto it = vert2class.find(e.verts[i]);
      const double deg = std::acos(std::max(-1.0, std::min(1.0, dot(edge, n)))) * 180.0 / M_PI;
      ClassStats& st = out[it == vert2class.end() ? kSmooth : it->second];
      st.skew.push_back(deg);
      if (e.layer == 0) st.skew_first.push_back(deg);
    }
  }
  // The restated targets (sharp_table.py): max(T, b + 1) with b the wall
  // vertex's bound over its multi-normal sectors (layers/skew.hpp).
  const std::vector<double> bounds = wall_skew_bounds(m, b);
  for (const LateralEdgeSkew& e : lateral_edge_skews(m, b)) {
    if (e.column == kInvalid) continue;
    const Class k = class_of(f.find(b.wall_verts()[e.column]));
    const double target = k == kSmooth ? 10.0 : 45.0;
    out[k].skew_excess.push_back(std::max(0.0, e.skew_deg - e.least_deg));
    out[k].restated_margin.push_back(e.skew_deg - std::max(target, bounds[e.column] + 1.0));
  }
}

// Open-ridge gaps in the first layer: the angle at the ridge vertex between
// the first steps of each two consecutive columns of a gap cell's end (the
// wedge a gap element opens there), and the largest dihedral angle of each
// gap tet.
struct GapMeasures {
  std::vector<double> wedge_deg, max_dihedral_deg;
};

GapMeasures gap_measures(const Mesh& m, const LayerBuilder& b) {
  GapMeasures g;
  auto wedge = [&](Index u, Index w) {
    if (u == w || b.wall_verts()[u] != b.wall_verts()[w] || b.column_layers()[u] < 1 || b.column_layers()[w] < 1) return;
    const Vec3 p = m.point(b.wall_verts()[u]);
    const Vec3 du = unit(sub(m.point(b.column_vertex(u, 1)), p)), dw = unit(sub(m.point(b.column_vertex(w, 1)), p));
    g.wedge_deg.push_back(std::acos(std::max(-1.0, std::min(1.0, dot(du, dw)))) * 180.0 / M_PI);
  };
  for (const auto& cell : b.gaps()) {
    if (cell.base != ElementBase::Edge) continue;
    const auto& cols = cell.cols;
    for (std::size_t i = 0; i + 1 < cols.size(); ++i) wedge(cols[i], cols[i + 1]);
  }
  for (const LayerElement& e : b.elements()) {
    if (e.base != ElementBase::Edge || e.layer != 0) continue;
    for (Index t : e.gap_tets) g.max_dihedral_deg.push_back(tet_quality(m, t).max_dihedral_deg);
  }
  return g;
}

void write_dist(JsonWriter& j, const char* key, const std::vector<double>& v) {
  const Distribution d = Distribution::of(v);
  j.key(key).begin_object().key("count").value(static_cast<long long>(d.count));
  j.key("min").value(d.min).key("mean").value(d.mean).key("max").value(d.max);
  j.key("quantiles_0_5_25_50_75_95_100").begin_array();
  for (double q : d.quantiles) j.value(q);
  j.end_array().end_object();
}

std::string fmt(double x, const char* f = "%.3g") {
  char buf[32];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

// Ridge classes merged: every column that is not smooth.
ClassStats feature_columns(const std::vector<ClassStats>& cs) {
  ClassStats r;
  for (int k = kConvex; k < kClasses; ++k) add_stats(r, cs[k]);
  return r;
}

void write_class(JsonWriter& j, const char* name, const ClassStats& s, int layers) {
  j.key(name).begin_object();
  j.key("columns").value(static_cast<long>(s.columns));
  j.key("full_fraction").value(s.columns ? double(s.full) / s.columns : 0.0);
  j.key("mean_layers").value(s.columns ? s.layers_sum / s.columns : 0.0);
  j.key("layers_requested").value(layers);
  write_dist(j, "first_height_over_requested", s.first_ratio);
  write_dist(j, "column_skew_deg", s.skew);
  write_dist(j, "column_skew_bound_deg", s.skew_bound);
  write_dist(j, "column_skew_first_layer_deg", s.skew_first);
  write_dist(j, "column_skew_excess_deg", s.skew_excess);
  write_dist(j, "restated_skew_margin_deg", s.restated_margin);
  j.key("stops").begin_object();
  for (const auto& [why, n] : s.stops) j.key(why).value(static_cast<long>(n));
  j.end_object().end_object();
}

// Each class, then "features" (every class but smooth) and "all".
void write_by_feature(const std::vector<ClassStats>& cs, int layers, std::ostream& os) {
  JsonWriter j(os);
  j.begin_object();
  for (int k = 0; k < kClasses; ++k) write_class(j, kClassNames[k], cs[k], layers);
  const ClassStats fc = feature_columns(cs);
  write_class(j, "features", fc, layers);
  ClassStats all = fc;
  add_stats(all, cs[kSmooth]);
  write_class(j, "all", all, layers);
  j.end_object();
  os << "\n";
}

// One tab-separated line: case, mode, wall faces, coverage (full %, mean layers)
// per tag, first height ratio at feature columns (min / median), skew of
// smooth and feature columns (95 % / max), min dihedral, columns stopped
// (reasons), valid, features (convex / concave lines / corners / saddles),
// seconds.
void print_summary(const Args& a, Index wall_faces, const LayerReport& r, const FeatureReport& f,
                   const std::vector<ClassStats>& cs, std::size_t columns, double seconds) {
  std::string cov;
  for (const auto& [tag, c] : r.coverage)
    cov += (cov.empty() ? "" : " ") + std::to_string(tag) + ":" + fmt(100 * c.full_fraction, "%.1f") + "%/" +
           fmt(c.mean_layers, "%.1f");
  const ClassStats fc = feature_columns(cs);
  const Distribution fr = Distribution::of(fc.first_ratio);
  const Distribution sk_s = Distribution::of(cs[kSmooth].skew), sk_f = Distribution::of(fc.skew);
  Index stopped = 0;
  std::string why;
  for (const auto& [w, n] : r.column_stops) {
    stopped += n;
    why += (why.empty() ? "" : ", ") + w + " " + std::to_string(n);
  }
  std::cout << a.name << '\t' << a.mode << '\t' << wall_faces << '\t' << cov << '\t'
            << (fr.count ? fmt(fr.min) + " / " + fmt(fr.quantiles[3]) : "-") << '\t'
            << (sk_s.count ? fmt(sk_s.quantiles[5], "%.1f") + " / " + fmt(sk_s.max, "%.1f") : "-") << '\t'
            << (sk_f.count ? fmt(sk_f.quantiles[5], "%.1f") + " / " + fmt(sk_f.max, "%.1f") : "-") << '\t'
            << fmt(r.min_dihedral_deg.min, "%.2f") << '\t' << stopped << " of " << columns
            << (why.empty() ? "" : " (" + why + ")") << '\t'
            << (r.valid ? "yes" : "NO (" + std::to_string(r.problems) + ")") << '\t'
            << f.count_lines(RidgeKind::Convex) << "/" << f.count_lines(RidgeKind::Concave) << "/" << f.count_corners()
            << "/" << f.count_saddles() << '\t' << fmt(seconds, "%.2f") << "\n";
}

// LayerBuilder::num_split_columns() exists (multi-normal builds).
template <class B, class = void>
struct HasSplitCount : std::false_type {};
template <class B>
struct HasSplitCount<B, std::void_t<decltype(std::declval<const B&>().num_split_columns())>> : std::true_type {};

// Columns created by multi-normal splits; -1 when the build cannot tell.
template <class B>
long split_columns(const B& b) {
  if constexpr (HasSplitCount<B>::value) return static_cast<long>(b.num_split_columns());
  else return (void)b, -1L;
}

struct Counts {
  Index prisms = 0, pyramids = 0, hexes = 0, tets = 0, merged = 0;
  Index inverted_corners = 0;  // complete elements with a corner of the wrong sign (written as tets)
  long split_columns = -1;
};

Counts count_elements(const Mesh& m, const LayerBuilder& b) {
  Counts c;
  for (const LayerElement& e : b.elements()) {
    if (e.is_tet) ++c.tets;
    else if (e.type == HybridType::Prism) ++c.prisms;
    else if (e.type == HybridType::Hex) ++c.hexes;
    else ++c.pyramids;
    if (e.merged) ++c.merged;
    if (!e.is_tet && e.complete && !hybrid_corners_consistent(m, e.type, e.verts.data())) ++c.inverted_corners;
  }
  c.split_columns = split_columns(b);
  return c;
}

// The figures the tables of sharp_cases.sh need beside the layer report.
void write_summary(const Args& a, Index wall_faces, const LayerReport& r, const FeatureReport& f, const Counts& n,
                   const GapMeasures& gm, std::size_t columns, double seconds, double cpu, std::ostream& os) {
  JsonWriter j(os);
  j.begin_object().key("case").value(a.name).key("mode").value(a.mode);
  j.key("layers_requested").value(a.layers).key("first_height").value(a.first_height);
  j.key("wall_faces").value(static_cast<long>(wall_faces)).key("columns").value(static_cast<long>(columns));
  j.key("coverage").begin_object();
  for (const auto& [tag, c] : r.coverage)
    j.key(std::to_string(tag)).begin_object().key("faces").value(static_cast<long>(c.faces))
        .key("full_fraction").value(c.full_fraction).key("mean_layers").value(c.mean_layers).end_object();
  j.end_object();
  j.key("first_height_all_min").value(r.first_height_ratio.min).key("first_height_all_max").value(r.first_height_ratio.max);
  j.key("min_dihedral_deg").value(r.min_dihedral_deg.min);
  j.key("min_dihedral_q5").value(r.min_dihedral_deg.quantiles.empty() ? 0.0 : r.min_dihedral_deg.quantiles[1]);
  j.key("stops").begin_object();
  for (const auto& [why, k] : r.column_stops) j.key(why).value(static_cast<long>(k));
  j.end_object();
  j.key("valid").value(r.valid).key("problems").value(static_cast<long>(r.problems));
  j.key("prisms").value(static_cast<long>(n.prisms)).key("pyramids").value(static_cast<long>(n.pyramids));
  j.key("hexahedra").value(static_cast<long>(n.hexes));
  j.key("tets").value(static_cast<long>(n.tets)).key("merged_elements").value(static_cast<long>(n.merged));
  j.key("split_columns").value(n.split_columns);
  j.key("inverted_corner_elements").value(static_cast<long>(n.inverted_corners));
  const ImproveStats& vi = r.volume_improvement;
  j.key("volume_tets").value(static_cast<long>(r.volume_mean_ratio.count));
  j.key("volume_mean_ratio_before").value(vi.worst_before).key("volume_mean_ratio_min").value(r.volume_mean_ratio.min);
  j.key("volume_min_dihedral_deg").value(r.volume_min_dihedral_deg.min);
  j.key("volume_below_before").value(static_cast<long>(vi.below_before));
  j.key("volume_below_after").value(static_cast<long>(vi.below_after));
  write_dist(j, "gap_wedge_deg", gm.wedge_deg);
  write_dist(j, "gap_tet_max_dihedral_deg", gm.max_dihedral_deg);
  j.key("seconds").value(seconds).key("cpu_seconds").value(cpu);
  j.key("prisms_per_cpu_second").value(cpu > 0 ? n.prisms / cpu : 0.0);
  j.key("features").begin_object().key("convex_lines").value(static_cast<long>(f.count_lines(RidgeKind::Convex)));
  j.key("concave_lines").value(static_cast<long>(f.count_lines(RidgeKind::Concave)));
  j.key("corners").value(static_cast<long>(f.count_corners())).key("saddles").value(static_cast<long>(f.count_saddles()));
  j.end_object().end_object();
  os << "\n";
}

bool set_mode(const Args& a, LayerOptions& o) {
  if (a.mode == "mono") {
    o.merge_normals = false;
    if (o.smoothing_passes < 1) o.smoothing_passes = 2;
  } else {
    o.merge_normals = true;
  }
  const bool has_multi = set_multi_normals(o, a.mode == "multi");
  o.feature_angle_deg = a.feature_angle;
  return a.mode != "multi" || has_multi;
}

int run(const Args& a) {
  LayerOptions o;
  o.layers = a.layers;
  o.growth = a.growth;
  o.first_height = a.first_height;
  o.wall_tags = a.wall;
  o.slide_tags = a.slide;
  if (!set_mode(a, o)) {
    std::cout << a.name << '\t' << a.mode << "\tmulti: not available in this build\n";
    return kExitNoMulti;
  }
  const std::string base = a.out + "/" + a.name + "." + a.mode;
  Mesh m = io::read_mesh(a.mesh);
  const InterfaceSurface s = wall_interface(m, a.wall);
  const FeatureReport f = detect_features(m, s);
  {
    std::ofstream os(base + ".features.json");
    write_features_json(m, f, os);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  LayerBuilder b(m, o);
  b.run();
  const double cpu = cpu_seconds() - c0;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const LayerReport r = make_layer_report(m, b, o);
  {
    std::ofstream os(base + ".layers.json");
    write_layer_report_json(r, os);
  }
  std::vector<ClassStats> cs(kClasses);
  column_measures(m, b, s, f, a.first_height, a.layers, cs);
  skew_measures(m, b, f, cs);
  {
    std::ofstream os(base + ".by_feature.json");
    write_by_feature(cs, a.layers, os);
  }
  {
    std::ofstream os(base + ".summary.json");
    write_summary(a, static_cast<Index>(s.faces.size()), r, f, count_elements(m, b), gap_measures(m, b),
                  b.wall_verts().size(), seconds, cpu, os);
  }
  print_summary(a, static_cast<Index>(s.faces.size()), r, f, cs, b.wall_verts().size(), seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  try {
    return run(a);
  } catch (const std::exception& e) {
    std::cout << a.name << "\tTHREW: " << e.what() << "\n";
    return 3;
  }
}
