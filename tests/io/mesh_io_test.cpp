// io::read_mesh / write_mesh: dispatch by extension, adjacency, boundary orientation.
#include "io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "base/error.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"

using namespace lamina;

namespace {
std::string temp(const char* name) { return std::string(LAMINA_BINARY_DIR) + "/mesh_io_" + name; }
}  // namespace

TEST(MeshIo, RoundTripsEveryWritableFormatWithAdjacency) {
  const Mesh box = generate_box(2);
  for (const char* ext : {".msh", ".mesh", ".meshb"}) {
    const std::string path = temp("rt") + ext;
    io::write_mesh(box, path);
    Mesh back = io::read_mesh(path);
    std::remove(path.c_str());
    // medit files have no names for tags: compare names only for .msh.
    Mesh expect = box;
    if (std::string(ext) != ".msh") {
      back.region_names = expect.region_names;
      back.surface_names = expect.surface_names;
    }
    std::string why;
    EXPECT_TRUE(back.same_content(expect, &why)) << ext << ": " << why;
    EXPECT_TRUE(check_mesh(back).ok()) << ext;
  }
}

TEST(MeshIo, InwardTrianglesFromAFileAreTurnedOutward) {
  Mesh box = generate_box(2);
  for (Index k = 0; k < box.num_tris(); k += 3) std::swap(box.tri2verts[3 * k + 1], box.tri2verts[3 * k + 2]);
  EXPECT_FALSE(check_mesh(box).ok());
  const std::string path = temp("inward.msh");
  io::write_mesh(box, path);
  Mesh back = io::read_mesh(path);
  std::remove(path.c_str());
  const ValidityReport r = check_mesh(back);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(io::orient_boundary_outward(back), 0) << "already outward";
}

TEST(MeshIo, UnknownExtensionsAreErrors) {
  EXPECT_THROW(io::read_mesh(temp("x.stl")), Error);
  EXPECT_THROW(io::write_mesh(generate_box(1), temp("x.off")), Error);
  EXPECT_FALSE(io::can_read("a.vtu"));
  EXPECT_TRUE(io::can_write("a.vtu"));
  try {
    io::read_mesh("/nonexistent/dir/m.msh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/m.msh"), std::string::npos);
  }
}
