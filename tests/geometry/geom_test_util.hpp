// Helpers for the geometry tests: meshes made by gmsh at test time.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "base/error.hpp"
#include "io/mesh_io.hpp"

namespace lamina::geom::test {

inline const std::string kCases = std::string(LAMINA_SOURCE_DIR) + "/../shared/cases/";
inline const std::string kM6 = kCases + "onera-m6-sharp-te.stp";

// Runs gmsh -2 on tests/data/<geo> with `args` (e.g. "-setnumber h 0.1")
// into the build dir and reads the result. The file name carries the process
// id: ctest -j runs test cases of one executable in parallel.
inline Mesh gmsh_surface(const std::string& geo, const std::string& args, const std::string& out_name) {
  const std::string out =
      std::string(LAMINA_BINARY_DIR) + "/tests/" + std::to_string(::getpid()) + "_" + out_name;
  const std::string cmd = "gmsh " + args + " -2 " + std::string(LAMINA_SOURCE_DIR) + "/tests/data/" + geo + " -o " +
                          out + " -format msh41 > " + out + ".log 2>&1";
  if (std::system(cmd.c_str()) != 0) throw_error("gmsh failed: ", cmd);
  Mesh m = io::read_mesh(out);
  std::remove(out.c_str());
  std::remove((out + ".log").c_str());
  return m;
}

inline Mesh m6_surface(double h, const std::string& out_name) {
  return gmsh_surface("geom_m6.geo", "-setstring cad " + kM6 + " -setnumber h " + std::to_string(h), out_name);
}

}  // namespace lamina::geom::test
