#include "io/mesh_io.hpp"

#include "io/file.hpp"
#include "io/medit.hpp"
#include "io/msh.hpp"
#include "io/vtu.hpp"
#include "base/log.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::io {

Index orient_boundary_outward(Mesh& m) {
  Index flipped = 0;
  std::vector<char> flip(m.num_tris(), 0);
  for (Index k = 0; k < m.num_tris(); ++k) {
    const FaceLink f = m.tri2face[k];
    if (!link_is_tet(f)) continue;
    const auto v = m.face_verts(link_tet(f), link_face(f));
    const Index* t = m.tri(k);
    const bool same = (t[0] == v[0] && t[1] == v[1]) || (t[0] == v[1] && t[1] == v[2]) || (t[0] == v[2] && t[1] == v[0]);
    if (same) continue;
    std::swap(m.tri2verts[3 * k + 1], m.tri2verts[3 * k + 2]);
    flip[k] = 1;
    ++flipped;
  }
  for (auto& h : m.hybrids)
    if (h.type == HybridType::Quad && h.parts[0] >= 0 && h.parts[0] < m.num_tris() && flip[h.parts[0]])
      std::swap(h.verts[1], h.verts[3]);
  return flipped;
}

bool can_read(const std::string& path) {
  std::string e = extension(path);
  return e == ".msh" || e == ".mesh" || e == ".meshb";
}

bool can_write(const std::string& path) { return can_read(path) || extension(path) == ".vtu"; }

Mesh read_mesh(const std::string& path, std::vector<int>* tet2layer) {
  std::string e = extension(path);
  Mesh m;
  if (tet2layer) tet2layer->clear();
  if (e == ".msh")
    m = read_msh(path, tet2layer);
  else if (e == ".mesh" || e == ".meshb")
    m = read_medit(path);
  else
    throw_error(path, ": cannot read files of type '", e, "' (known: .msh, .mesh, .meshb, .h5)");
  try {
    m.build_adjacency();
  } catch (const Error& err) {
    throw_error(path, ": ", err.what());
  }
  const Index flipped = orient_boundary_outward(m);
  if (flipped > 0)
    log::info(path, ": oriented ", flipped, " boundary triangles out of the domain (the file gave them inward)");
  return m;
}

void write_mesh(const Mesh& m, const std::string& path, const WriteOptions& options) {
  std::string e = extension(path);
  if (e == ".msh") {
    MshWriteOptions o;
    o.binary = options.msh_binary;
    o.tet2layer = options.tet2layer;
    write_msh(m, path, o);
  } else if (e == ".mesh" || e == ".meshb") {
    write_medit(m, path);
  } else if (e == ".vtu") {
    write_vtu(m, path);
  } else {
    throw_error(path, ": cannot write files of type '", e, "' (known: .msh, .mesh, .meshb, .vtu, .h5)");
  }
}

}  // namespace lamina::io
