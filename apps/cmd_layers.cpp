// lamina layers MESH --wall TAGS ... -o OUT: boundary layers by constrained
// point insertion inside the given mesh.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "base/error.hpp"
#include "base/log.hpp"
#include "cli.hpp"
#include "report.hpp"
#include "io/file.hpp"
#include "layers/remove.hpp"
#include "layers/run.hpp"
#include "mesh/check.hpp"
#include "mesh/vec3.hpp"

namespace lamina::cli {
namespace {

const char* kLayersUsage =
    "usage: lamina layers MESH --wall TAGS --layers N (--first-height H | --yplus Y --reynolds RE --ref-length L)\n"
    "                     [--growth R] [--slide TAGS] [--thickness T] [--gap-fraction F] [--normals KIND]\n"
    "                     [--feature-angle DEG] [--fan-angle DEG] [--volume-quality Q] [--hybrid]\n"
    "                     [--replace-layers] -o OUT [--report R.json]\n"
    "\n"
    "Inserts N boundary layers on the wall surfaces inside the existing mesh,\n"
    "layer by layer, with the constrained point inserter (no remeshing of the\n"
    "rest of the volume; cavities reach it only where the layers need room).\n"
    "\n"
    "options:\n"
    "  --wall TAGS         wall surfaces: comma-separated tags or physical names\n"
    "  --layers N          number of layers (1..10000)\n"
    "  --first-height H    height of the first layer (mesh units)\n"
    "  --growth R          ratio between consecutive layer heights (default 1.2)\n"
    "  --yplus Y           instead of --first-height: y+ of the first cell, with\n"
    "  --reynolds RE       the Reynolds number and\n"
    "  --ref-length L      the reference length (flat-plate skin friction\n"
    "                      cf = 0.026 Re^(-1/7), h0 = Y L / (RE sqrt(cf/2)))\n"
    "  --slide TAGS        symmetry planes: layer points on them stay in them\n"
    "  --thickness T       cap on the total layer thickness\n"
    "  --gap-fraction F    where walls face each other closer than their two\n"
    "                      layer stacks, each side fills at most F of the gap\n"
    "                      (2 F of the distance to another facing boundary):\n"
    "                      the growth is lowered there so all N layers fit\n"
    "                      (default 0.3, at most 0.5; 0: off, the stacks meet)\n"
    "  --normals KIND      multi (default): merged normals where normals would\n"
    "                      cross, several normals at open ridges and corners;\n"
    "                      merged: no multi-normals; mono: one smoothed normal\n"
    "                      per vertex, no merging\n"
    "  --feature-angle DEG turn above which an open edge splits normals (default 30)\n"
    "  --fan-angle DEG     widest wedge between the normals of a split vertex:\n"
    "                      wider ones (trailing edges) get fan columns between\n"
    "                      them, as many along the whole ridge (default 90,\n"
    "                      at least 10; 180: no fans)\n"
    "  --volume-quality Q  after the layers, improve the tets outside them whose\n"
    "                      mean ratio is below Q by swaps and vertex moves\n"
    "                      (default 0.2; 0: off; layer elements are never touched)\n"
    "  --hybrid            write prisms, pyramids and hexahedra (default: tets only)\n"
    "  --replace-layers    remove the layers MESH already has on the wall first\n"
    "                      (found from the layer index of a .msh or .h5 written\n"
    "                      by Lamina, else from prisms standing on the wall),\n"
    "                      then insert the new ones; a wall with layers is\n"
    "                      refused without it\n"
    "  -o, --output OUT    output mesh (.msh .mesh .meshb .vtu .h5)\n"
    "  --report R.json     write the layer report as JSON\n"
    "  -h, --help          this help\n";

// "3,wing,7" -> tags, names looked up in the mesh's surface names.
std::vector<Index> parse_tags(const std::string& text, const Mesh& m, const std::string& option) {
  std::vector<Index> tags;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw UsageError(option + ": empty entry in '" + text + "'");
    bool numeric = item.find_first_not_of("-0123456789") == std::string::npos;
    if (numeric) {
      tags.push_back(parse_int(item, option, -(1 << 30), 1 << 30));
      continue;
    }
    bool found = false;
    for (const auto& [tag, name] : m.surface_names)
      if (name == item) {
        tags.push_back(tag);
        found = true;
      }
    if (!found) throw UsageError(option + ": no surface named '" + item + "' in the mesh");
  }
  return tags;
}

// What a stop reason means for the user and what to change, or nullptr.
const char* stop_hint(const std::string& why) {
  if (why == to_string(ColumnStop::FacingLayers))
    return "    (walls that face each other are closer there than their two layer stacks; --gap-fraction\n"
           "    fits the stacks into the gap, a --thickness below half the gap stops them before they meet)\n";
  if (why == to_string(ColumnStop::NoNormal))
    return "    (no single direction sees all the wall faces around these vertices, as at a saddle point:\n"
           "    their faces get fewer layers; --normals multi splits a saddle whose open ridges allow it)\n";
  if (why == std::string(to_string(ColumnStop::Insertion)) + ":" + to_string(Status::Frozen))
    return "    (a layer element beside the column is in the way, usually at concave ridges and corners\n"
           "    where the layers grow thicker than the wall cells next to them: fewer or thinner layers\n"
           "    (--growth, --thickness) or a finer wall mesh there let the columns through)\n";
  return nullptr;
}

// Which surfaces stopped touches-non-sliding-surface columns, by name when
// the mesh has one, and what to do about it.
void print_non_sliding(const LayerReport& r, const std::map<Index, std::string>& names) {
  for (const auto& [tag, n] : r.non_sliding_tags) {
    if (tag == kInvalid) {
      std::cout << "    " << n << " at three or more sliding planes (a column slides along at most two)\n";
      continue;
    }
    const auto name = names.find(tag);
    std::cout << "    " << n << " on surface " << tag << (name == names.end() ? "" : " (" + name->second + ")")
              << ": add it to --slide if the layers may slide along it (a symmetry or outflow plane)\n";
  }
}

// Column skew, how much of it its faces force, and how much the wall would
// force once multi-normals split its vertices into sectors. To 0.01 deg:
// below that it is the rounding of acos near 1.
void print_skew(const LayerReport& r, bool multi) {
  auto centi = [](double deg) { return std::round(deg * 100) / 100; };
  const Distribution &d = r.column_skew_deg, &e = r.column_skew_excess_deg, &g = r.column_skew_above_wall_bound_deg;
  if (d.quantiles.size() != 7) return;
  std::cout << "  column skew (deg, lateral edge to base normal): median " << centi(d.quantiles[3]) << ", 95% "
            << centi(d.quantiles[5]) << ", max " << centi(d.max) << "\n";
  if (e.quantiles.size() == 7)
    std::cout << "    above the least possible for its faces: 95% " << centi(e.quantiles[5]) << ", max "
              << centi(e.max) << " (the least possible: max " << centi(r.column_skew_least_deg.max) << ")\n";
  if (g.quantiles.size() == 7)
    std::cout << "    above the least the wall allows with multi-normal sectors: 95% " << centi(g.quantiles[5])
              << ", max " << centi(g.max) << " (that least: max " << centi(r.column_skew_wall_bound_deg.max) << ")\n";
  if (!multi && g.max > 1.0)
    std::cout << "    (--normals multi gives the vertices of open ridges and corners one column per sector)\n";
}

// What --hybrid wrote: elements whole, complete ones as tets, and the
// scaled Jacobian (min / 5 % / median) per element type.
void print_hybrid_output(const HybridOutput& h) {
  std::cout << "  hybrid output: " << h.prisms << " prisms, " << h.pyramids << " pyramids, " << h.hexes
            << " hexahedra written whole; " << h.elements_as_tets
            << " complete layer elements written as their tets (a neighbour's cut or an inverted corner)\n";
  const std::vector<HybridJacobian> jac = hybrid_jacobians(h);
  if (!jac.empty()) std::cout << "    scaled Jacobian (min / 5% / median): " << hybrid_jacobian_text(jac) << "\n";
}

void print_summary(const LayerReport& r, const std::map<Index, std::string>& names, bool multi) {
  std::cout << "layers: " << r.per_layer.size() << " of " << r.layers_requested << " inserted in " << r.seconds
            << " s, mesh " << (r.valid ? "valid" : "INVALID") << "\n";
  for (const auto& [tag, c] : r.coverage)
    std::cout << "  wall " << tag << ": " << c.faces << " faces, full layers on " << 100.0 * c.full_fraction
              << "%, mean layers " << c.mean_layers << "\n";
  std::cout << "  first height reached / requested: min " << r.first_height_ratio.min << ", mean "
            << r.first_height_ratio.mean << ", max " << r.first_height_ratio.max << "\n";
  print_skew(r, multi);
  if (r.min_dihedral_deg.count > 0)
    std::cout << "  layer tets: min dihedral " << r.min_dihedral_deg.min << " deg, max aspect ratio "
              << r.aspect_ratio.max << "\n";
  for (const auto& [why, n] : r.column_stops) {
    std::cout << "  columns stopped (" << why << "): " << n << "\n";
    if (why == to_string(ColumnStop::NonSlidingSurface)) print_non_sliding(r, names);
    const char* hint = stop_hint(why);
    if (hint) std::cout << hint;
  }
  if (r.fan_columns > 0)
    std::cout << "  fans: " << r.fan_columns << " fan columns at " << r.fan_vertices
              << " ridge vertices whose sub-columns lean more than --fan-angle apart\n";
  if (r.gap_columns > 0)
    std::cout << "  gaps to facing walls: " << r.gap_columns << " columns fitted (growth down to " << r.gap_min_growth
              << ", thickness down to " << r.gap_min_thickness_ratio << " of requested)\n";
  const ImproveStats& vi = r.volume_improvement;
  std::cout << "  volume outside the layers: " << r.volume_mean_ratio.count << " tets, min dihedral "
            << r.volume_min_dihedral_deg.min << " deg, min mean ratio " << r.volume_mean_ratio.min << " (before "
            << "improvement " << vi.worst_before << "; " << vi.edge_removals << " edge removals, " << vi.face_swaps
            << " face swaps, " << vi.moves << " vertex moves, " << vi.insertions << " new vertices)\n";
}

// Median over the wall triangles of the height of the tet on each (over
// the triangle's size): near 1 on a plain mesh, h0 / size with layers.
double median_wall_cell_ratio(const Mesh& m, const std::vector<Index>& wall_tags) {
  std::vector<double> ratio;
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (std::find(wall_tags.begin(), wall_tags.end(), m.tri2tag[k]) == wall_tags.end()) continue;
    const FaceLink f = m.tri2face[k];
    if (!link_is_tet(f)) continue;
    const Index* t = m.tet(link_tet(f));
    const Vec3 a = m.point(m.tri(k)[0]), b = m.point(m.tri(k)[1]), c = m.point(m.tri(k)[2]);
    const Vec3 n = cross(sub(b, a), sub(c, a));
    const double area2 = norm(n);
    if (!(area2 > 0)) continue;
    const double height = std::fabs(dot(sub(m.point(t[link_face(f)]), a), n)) / area2;
    ratio.push_back(height / std::sqrt(area2 / 2));
  }
  if (ratio.empty()) return 1;
  std::nth_element(ratio.begin(), ratio.begin() + static_cast<std::ptrdiff_t>(ratio.size() / 2), ratio.end());
  return ratio[ratio.size() / 2];
}

// Layers already on the wall: removed with --replace-layers, else refused
// (new columns would start under the old points and leave them in the
// volume as slivers).
void replace_old_layers(Mesh& m, const std::vector<int>& tet2layer, const LayerOptions& o, const std::string& path,
                        bool replace) {
  const std::vector<int> depth = layer_depths(m, o.wall_tags, o.slide_tags, &tet2layer);
  const Index old_points = static_cast<Index>(std::count_if(depth.begin(), depth.end(), [](int d) { return d > 0; }));
  if (!replace) {
    if (old_points > 0)
      throw_error(path, ": the wall already has boundary layers (", old_points,
                  " layer points above it): give --replace-layers to remove them first");
    // Without a layer index or prisms they cannot be found; thin cells on
    // the wall are the sign of them.
    const double ratio = median_wall_cell_ratio(m, o.wall_tags);
    if (ratio < 0.05)
      log::warning(path, ": the cells on the wall are thin (median height ", ratio,
                   " of their width): if these are old boundary layers, new ones would start under them; "
                   "Lamina finds old layers only from the layer index of its .msh output or from prisms");
    return;
  }
  if (old_points == 0)
    throw_error(path, ": --replace-layers: no old layers were found on the wall (Lamina finds them from the layer "
                "index of its .msh output, or from prisms standing on the wall)");
  const LayerRemoval r = remove_layers(m, o.wall_tags, o.slide_tags, &tet2layer);
  m.compact();
  std::cout << "old layers: " << r.removed << " of " << r.points << " points removed (" << r.depth << " layers";
  if (r.prisms + r.pyramids + r.hexes > 0)
    std::cout << ", " << r.prisms << " prisms, " << r.pyramids << " pyramids, " << r.hexes << " hexahedra";
  std::cout << ")";
  if (r.sideways > 0) std::cout << "; " << r.sideways << " of them into a neighbour not lower down";
  if (r.kept.total() > 0) std::cout << "; left in the volume: " << r.kept.total() << " (" << r.kept.summary() << ")";
  std::cout << "\n";
}

}  // namespace

int cmd_layers(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--wall", true, ""}, {"--layers", true, ""}, {"--first-height", true, ""},
                                      {"--growth", true, ""}, {"--yplus", true, ""}, {"--reynolds", true, ""},
                                      {"--ref-length", true, ""}, {"--slide", true, ""}, {"--thickness", true, ""},
                                      {"--hybrid", false, ""}, {"--output", true, "-o"}, {"--report", true, ""},
                                      {"--normals", true, ""}, {"--feature-angle", true, ""}, {"--fan-angle", true, ""},
                                      {"--volume-quality", true, ""}, {"--gap-fraction", true, ""},
                                      {"--replace-layers", false, ""}});
  if (args.help) {
    std::cout << kLayersUsage;
    return kExitOk;
  }
  expect_positional(args, 1, "MESH");
  for (const char* required : {"--wall", "--layers", "--output"})
    if (!args.has(required)) throw UsageError(std::string("missing ") + required);
  const bool yplus = args.has("--yplus") || args.has("--reynolds") || args.has("--ref-length");
  if (yplus == args.has("--first-height"))
    throw UsageError("give either --first-height or all of --yplus, --reynolds and --ref-length");
  if (yplus && !(args.has("--yplus") && args.has("--reynolds") && args.has("--ref-length")))
    throw UsageError("--yplus needs --reynolds and --ref-length");
  const std::string out = args.get("--output");
  if (!io::can_write(out) && io::extension(out) != ".h5") throw UsageError("cannot write '" + out + "': unknown extension");
  // A run can take minutes: refuse an output that could not be written now.
  io::check_writable(out);
  if (args.has("--report")) io::check_writable(args.get("--report"));

  std::vector<int> old_tet2layer;
  Mesh m = read_any(args.positional[0], &old_tet2layer);
  // Layers need a valid mesh to start from: say what is wrong instead of
  // inserting into it.
  if (const ValidityReport v = check_mesh(m); !v.ok()) {
    std::cerr << "lamina layers: error: " << args.positional[0] << ": the mesh is invalid, no layers inserted\n"
              << v.summary() << "\n";
    if (!v.multiply_matched_tris.empty())
      std::cerr << "(triangles on internal faces: tagged surfaces must bound the domain; a wall inside the volume\n"
                   "(a baffle) or a tagged interface between regions is not supported)\n";
    return kExitInvalid;
  }
  LayerOptions o;
  o.wall_tags = parse_tags(args.get("--wall"), m, "--wall");
  if (args.has("--slide")) o.slide_tags = parse_tags(args.get("--slide"), m, "--slide");
  o.layers = parse_int(args.get("--layers"), "--layers", 1, 10000);
  if (args.has("--growth")) o.growth = parse_double(args.get("--growth"), "--growth");
  if (args.has("--thickness")) o.max_thickness = parse_double(args.get("--thickness"), "--thickness");
  if (args.has("--normals")) {
    const std::string kind = args.get("--normals");
    if (kind != "multi" && kind != "merged" && kind != "mono")
      throw UsageError("--normals: expected multi, merged or mono, got '" + kind + "'");
    o.multi_normals = kind == "multi";
    o.merge_normals = kind != "mono";
  }
  if (args.has("--feature-angle")) {
    o.feature_angle_deg = parse_double(args.get("--feature-angle"), "--feature-angle");
    if (!(o.feature_angle_deg > 0 && o.feature_angle_deg < 180))
      throw UsageError("--feature-angle: expected a value in (0, 180) degrees, got " + args.get("--feature-angle"));
  }
  if (args.has("--fan-angle")) {
    o.fan_angle_deg = parse_double(args.get("--fan-angle"), "--fan-angle");
    if (!(o.fan_angle_deg >= 10 && o.fan_angle_deg <= 180))
      throw UsageError("--fan-angle: expected a value in [10, 180] degrees, got " + args.get("--fan-angle"));
  }
  if (args.has("--gap-fraction")) {
    o.gap_fraction = parse_double(args.get("--gap-fraction"), "--gap-fraction");
    if (!(o.gap_fraction >= 0 && o.gap_fraction <= 0.5))
      throw UsageError("--gap-fraction: expected a fraction in [0, 0.5], got " + args.get("--gap-fraction"));
  }
  if (args.has("--volume-quality")) {
    o.volume_target_mean_ratio = parse_double(args.get("--volume-quality"), "--volume-quality");
    if (!(o.volume_target_mean_ratio >= 0 && o.volume_target_mean_ratio <= 1))
      throw UsageError("--volume-quality: expected a mean ratio in [0, 1], got " + args.get("--volume-quality"));
  }
  if (yplus)
    o.first_height = first_height_from_yplus(parse_double(args.get("--yplus"), "--yplus"),
                                             parse_double(args.get("--reynolds"), "--reynolds"),
                                             parse_double(args.get("--ref-length"), "--ref-length"));
  else
    o.first_height = parse_double(args.get("--first-height"), "--first-height");
  replace_old_layers(m, old_tet2layer, o, args.positional[0], args.has("--replace-layers"));
  log::info("layers on ", o.wall_tags.size(), " wall surface(s): ", o.layers, " layers, first height ",
            o.first_height, ", growth ", o.growth);
  const LayerRun run = build_layers(m, o, args.has("--hybrid"));
  print_summary(run.report, m.surface_names, o.multi_normals);
  if (run.report.hybrid.written) print_hybrid_output(run.report.hybrid);
  write_any(m, out, false, {{"layer", layer_cell_data(m, run.tet2layer)}}, &run.tet2layer);
  if (args.has("--report")) {
    const std::string path = args.get("--report");
    std::ostringstream json;
    write_layer_report_json(run.report, json);
    io::write_text_file(path, json.str());
    log::info("wrote ", path);
  }
  (void)ctx;
  return run.report.valid ? kExitOk : kExitInvalid;
}

namespace {
const CommandRegistration kLayers{"layers", "MESH --wall TAGS --layers N --first-height H ...  boundary layers",
                                  cmd_layers};
}  // namespace

}  // namespace lamina::cli
