// The model a command projects onto: a CAD file (OpenCASCADE) seen through
// the mesh's tags, or a discrete model (a mesh whose boundary triangles are
// the piecewise-linear surfaces).
#pragma once

#include <memory>
#include <string>

#include "cli.hpp"
#include "geometry/geometry.hpp"

namespace lamina::cli {

// --map gmsh|nearest (default gmsh); UsageError for anything else.
std::string map_mode_option(const Args& args);

// `view` is the geometry to use; the others keep what it refers to.
struct Model {
  std::unique_ptr<geom::Geometry> cad;
  std::unique_ptr<geom::Geometry> mapped;
  const geom::Geometry* view = nullptr;
};

// Every rank loads the model (agreed: all load it or all throw); rank 0 maps
// the mesh's tags to CAD faces (map_mode "gmsh" or "nearest") and sends the
// map to the others.
Model load_model(const Context& ctx, const Mesh& m, const std::string& path, const std::string& map_mode,
                 double map_tolerance);

}  // namespace lamina::cli
