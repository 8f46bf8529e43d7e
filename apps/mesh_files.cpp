// Reading and writing meshes by extension for the CLI (.h5 through plex).
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <algorithm>

#include "base/error.hpp"
#include "base/log.hpp"
#include "cli.hpp"
#include "io/file.hpp"
#include "io/mesh_io.hpp"
#include "io/vtu.hpp"
#include "mesh/quality.hpp"
#include "plex/plex.hpp"

namespace lamina::cli {
namespace {

// Quality per volume cell as written to .vtu: a hybrid cell gets the worst
// value over its tets.
std::vector<io::CellArray> quality_arrays(const Mesh& m) {
  io::CellArray ratio{"mean_ratio", {}}, dmin{"min_dihedral_deg", {}}, dmax{"max_dihedral_deg", {}},
      aspect{"aspect_ratio", {}};
  for (const auto& cell : io::volume_cells(m)) {
    std::vector<Index> tets;
    if (cell.is_tet) {
      tets.push_back(cell.id);
    } else {
      const auto& h = m.hybrids[cell.id];
      for (Index p : h.parts)
        if (p != kInvalid) tets.push_back(p);
    }
    TetQuality worst;
    for (std::size_t i = 0; i < tets.size(); ++i) {
      const TetQuality q = tet_quality(m, tets[i]);
      if (i == 0) {
        worst = q;
        continue;
      }
      worst.mean_ratio = std::min(worst.mean_ratio, q.mean_ratio);
      worst.min_dihedral_deg = std::min(worst.min_dihedral_deg, q.min_dihedral_deg);
      worst.max_dihedral_deg = std::max(worst.max_dihedral_deg, q.max_dihedral_deg);
      worst.aspect_ratio = std::max(worst.aspect_ratio, q.aspect_ratio);
    }
    ratio.values.push_back(worst.mean_ratio);
    dmin.values.push_back(worst.min_dihedral_deg);
    dmax.values.push_back(worst.max_dihedral_deg);
    aspect.values.push_back(worst.aspect_ratio);
  }
  return {ratio, dmin, dmax, aspect};
}

}  // namespace

void make_directory(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0777) == 0 || errno == EEXIST) {
    struct stat st {};
    if (::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return;
    throw_error(dir, ": exists and is not a directory");
  }
  throw_error(dir, ": cannot create directory: ", std::strerror(errno));
}

Mesh read_any(const std::string& path, std::vector<int>* tet2layer) {
  log::debug("reading ", path);
  if (tet2layer) tet2layer->clear();
  if (io::extension(path) == ".h5") return plex::read_mesh_h5(path, tet2layer);
  return io::read_mesh(path, tet2layer);
}

void write_any(const Mesh& m, const std::string& path, bool msh_binary,
               const std::vector<io::CellArray>& extra_vtu_data, const std::vector<int>* tet2layer) {
  log::debug("writing ", path);
  const std::string ext = io::extension(path);
  if (ext == ".h5") {
    // DMPlex cells are tets here: say so rather than drop hybrids silently.
    Index volume_hybrids = 0;
    for (const HybridElement& h : m.hybrids) volume_hybrids += h.type != HybridType::Quad;
    if (volume_hybrids > 0)
      log::warning(path, ": DMPlex cells are tets: its ", volume_hybrids,
                   " prisms, pyramids and hexahedra are written as their tets (the layer index is kept)");
    plex::write_mesh_h5(m, path, tet2layer);
  } else if (ext == ".vtu") {
    std::vector<io::CellArray> arrays = quality_arrays(m);
    arrays.insert(arrays.end(), extra_vtu_data.begin(), extra_vtu_data.end());
    io::write_vtu(m, path, arrays);
  } else {
    if (!io::can_write(path))
      throw_error(path, ": cannot write this format (extension '", ext,
                  "'; known: .msh, .mesh, .meshb, .vtu, .h5)");
    io::WriteOptions options;
    options.msh_binary = msh_binary;
    options.tet2layer = tet2layer;
    io::write_mesh(m, path, options);
  }
  log::info("wrote ", path);
}

}  // namespace lamina::cli
