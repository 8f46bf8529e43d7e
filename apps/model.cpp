#include "model.hpp"

#include <exception>
#include <iostream>

#include "base/log.hpp"
#include "distributed.hpp"
#include "geometry/discrete.hpp"
#include "geometry/mapping.hpp"
#include "geometry/occ.hpp"
#include "io/file.hpp"

namespace lamina::cli {
namespace {

bool is_mesh_file(const std::string& path) {
  const std::string ext = io::extension(path);
  return ext == ".msh" || ext == ".mesh" || ext == ".meshb";
}

// Rank 0's tag-to-face map on every rank (the others cannot map: they have
// no mesh).
void bcast_tag2face(geom::TagMapping& mapping) {
  std::vector<Index> pairs;
  for (const auto& kv : mapping.tag2face) pairs.insert(pairs.end(), {kv.first, kv.second});
  bcast_indices(pairs);
  mapping.tag2face.clear();
  for (std::size_t k = 0; k + 1 < pairs.size(); k += 2) mapping.tag2face[pairs[k]] = pairs[k + 1];
}

}  // namespace

Model load_model(const Context& ctx, const Mesh& m, const std::string& path, const std::string& map_mode,
                 double map_tolerance) {
  Model model;
  std::unique_ptr<geom::OccGeometry> occ;
  std::string message;
  try {
    if (is_mesh_file(path)) {
      log::info("reading the discrete model ", path);
      model.cad = std::make_unique<geom::DiscreteGeometry>(read_any(path));
      model.view = model.cad.get();
    } else {
      log::info("reading the CAD model ", path);
      occ = std::make_unique<geom::OccGeometry>(path);
      log::info("model: ", occ->num_faces(), " faces, ", occ->num_edges(), " edges, size ", occ->size());
    }
  } catch (const Error& e) {
    message = e.what();
  } catch (const std::exception& e) {  // every rank must reach agree_or_throw
    message = std::string("internal error loading the model: ") + e.what();
  }
  agree_or_throw(message);
  if (!occ) return model;
  const geom::MapMode mode = map_mode == "gmsh" ? geom::MapMode::GmshEntityTags : geom::MapMode::NearestFace;
  geom::MapOptions map_options;
  map_options.tolerance = map_tolerance;
  geom::TagMapping mapping;
  mapping.mode = mode;  // the curve map of MappedGeometry follows it
  on_root(ctx, [&] {
    mapping = geom::map_tags_to_faces(m, *occ, mode, map_options);
    std::cout << mapping.report();
    if (!mapping.complete()) log::warning("some tags are not mapped to a face: their vertices are left");
  });
  if (ctx.size > 1) bcast_tag2face(mapping);
  model.mapped = std::make_unique<geom::MappedGeometry>(*occ, std::move(mapping));
  model.cad = std::move(occ);
  model.view = model.mapped.get();
  return model;
}

std::string map_mode_option(const Args& args) {
  const std::string mode = args.has("--map") ? args.get("--map") : "gmsh";
  if (mode != "gmsh" && mode != "nearest") throw UsageError("--map must be gmsh or nearest");
  return mode;
}

}  // namespace lamina::cli
