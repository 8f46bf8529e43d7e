// io::read_mesh / write_mesh: dispatch by extension, adjacency, boundary orientation.
#include "io/mesh_io.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "base/error.hpp"
#include "hex_mesh.hpp"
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

TEST(MeshIo, HexahedraRoundTripEveryReadableFormat) {
  const Mesh m = test::hex_mesh();
  for (const char* ext : {".msh", ".mesh", ".meshb"}) {
    SCOPED_TRACE(ext);
    const std::string path = temp("hex") + ext;
    io::write_mesh(m, path);
    Mesh back = io::read_mesh(path);
    std::remove(path.c_str());
    EXPECT_EQ(back.vert2coords, m.vert2coords);
    EXPECT_TRUE(test::sorted_records(back) == test::sorted_records(m));
    EXPECT_EQ(test::tet_sets(back), test::tet_sets(m));
    EXPECT_EQ(io::orient_boundary_outward(back), 0) << "the quads and the cap stay outward";
    // Adjacency is built: the hexes' shared face x = 1 and the hex-prism
    // face x = 2 join tets (4 half-faces each).
    int across = 0;
    for (Index t = 0; t < back.num_tet_slots(); ++t)
      for (int i = 0; i < 4; ++i) across += link_is_tet(back.mirror(t, i));
    EXPECT_EQ(across, 2 * (6 + 6 + 2) + 4 * 2);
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
