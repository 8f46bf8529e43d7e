#include "io/mesh_io.hpp"

#include "io/file.hpp"
#include "io/medit.hpp"
#include "io/msh.hpp"
#include "io/vtu.hpp"

namespace lamina::io {

bool can_read(const std::string& path) {
  std::string e = extension(path);
  return e == ".msh" || e == ".mesh" || e == ".meshb";
}

bool can_write(const std::string& path) { return can_read(path) || extension(path) == ".vtu"; }

Mesh read_mesh(const std::string& path) {
  std::string e = extension(path);
  Mesh m;
  if (e == ".msh")
    m = read_msh(path);
  else if (e == ".mesh" || e == ".meshb")
    m = read_medit(path);
  else
    throw_error(path, ": cannot read files of type '", e, "' (known: .msh, .mesh, .meshb, .h5)");
  try {
    m.build_adjacency();
  } catch (const Error& err) {
    throw_error(path, ": ", err.what());
  }
  return m;
}

void write_mesh(const Mesh& m, const std::string& path, const WriteOptions& options) {
  std::string e = extension(path);
  if (e == ".msh") {
    MshWriteOptions o;
    o.binary = options.msh_binary;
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
