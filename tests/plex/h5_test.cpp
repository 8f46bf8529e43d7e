// HDF5 (+ XDMF) round trip through PETSc's DMPlex viewer, on one rank.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "base/error.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

namespace fs = std::filesystem;

std::string scratch_dir() {
  const fs::path dir = fs::path(LAMINA_BINARY_DIR) / "tests" / ("plex_h5_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(PlexH5, MeshRoundTripKeepsMeshAndLabels) {
  const std::string dir = scratch_dir();
  const std::string path = dir + "/box.h5";
  Mesh box = test::decorated_box(4);
  for (Index t = 0; t < box.num_tet_slots(); ++t) box.tet2tag[t] = 1 + (t % 2);
  write_mesh_h5(box, path);
  ASSERT_TRUE(fs::exists(path));
  // Nothing but the .h5 and its .xmf is left in the directory.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "box.h5" || name == "box.xmf") << name;
  }
  EXPECT_EQ(files, 2);
  const Mesh back = read_mesh_h5(path);
  EXPECT_EQ(test::canonical_difference(back, box), "");
  EXPECT_EQ(back.vert2coords, box.vert2coords);
  EXPECT_EQ(back.vert2ref, box.vert2ref);
  EXPECT_EQ(back.num_edges(), box.num_edges());
  EXPECT_EQ(test::tri_tag_counts(back), test::tri_tag_counts(box));
  const ValidityReport report = check_mesh(back);
  EXPECT_TRUE(report.ok()) << report.summary();
  fs::remove_all(dir);
}

TEST(PlexH5, LayerIndexRoundTrips) {
  const Mesh box = generate_box(2);
  std::vector<int> layers(box.num_tet_slots());
  for (Index t = 0; t < box.num_tet_slots(); ++t) layers[t] = t % 3 - 1;
  const std::string path = std::string(LAMINA_BINARY_DIR) + "/tests/plex_h5_layers.h5";
  write_mesh_h5(box, path, &layers);
  std::vector<int> back;
  const Mesh m = read_mesh_h5(path, &back);
  EXPECT_EQ(back, layers);
  EXPECT_EQ(m.num_live_tets(), box.num_live_tets());
  std::remove(path.c_str());
  std::remove((path.substr(0, path.size() - 3) + ".xmf").c_str());
}

TEST(PlexH5, XdmfDescribesTheDatasets) {
  const std::string dir = scratch_dir();
  const std::string path = dir + "/cube.h5";
  const Mesh box = generate_box(3);
  write_mesh_h5(box, path);
  const std::string xmf = slurp(dir + "/cube.xmf");
  ASSERT_FALSE(xmf.empty());
  EXPECT_NE(xmf.find("cube.h5:/viz/topology/cells"), std::string::npos);
  EXPECT_NE(xmf.find("cube.h5:/geometry/vertices"), std::string::npos);
  EXPECT_NE(xmf.find("NumberOfElements=\"" + std::to_string(box.num_live_tets()) + "\""), std::string::npos);
  EXPECT_NE(xmf.find("\"" + std::to_string(box.num_verts()) + " 3\""), std::string::npos);
  fs::remove_all(dir);
}

TEST(PlexH5, DMRoundTripKeepsLabelStrata) {
  const std::string dir = scratch_dir();
  const std::string path = dir + "/dm.h5";
  DM dm = nullptr, loaded = nullptr;
  ASSERT_EQ(mesh_to_dmplex(PETSC_COMM_SELF, generate_box(3), &dm), 0);
  ASSERT_EQ(write_dmplex_h5(dm, path), 0);
  ASSERT_EQ(read_dmplex_h5(PETSC_COMM_SELF, path, &loaded), 0);
  EXPECT_EQ(test::check_dm(loaded), 0);
  EXPECT_EQ(test::global_stratum_sizes(loaded, "Face Sets"), test::global_stratum_sizes(dm, "Face Sets"));
  EXPECT_EQ(test::global_stratum_sizes(loaded, "Cell Sets"), test::global_stratum_sizes(dm, "Cell Sets"));
  DMDestroy(&dm);
  DMDestroy(&loaded);
  fs::remove_all(dir);
}

void expect_error_naming(const std::string& path, const std::string& problem) {
  try {
    read_mesh_h5(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
  }
}

TEST(PlexH5, BadFilesAreErrors) {
  const std::string dir = scratch_dir();
  expect_error_naming(dir + "/missing.h5", "cannot open");
  const std::string text = dir + "/text.h5";
  std::ofstream(text) << "this is not HDF5\n";
  expect_error_naming(text, "not an HDF5 file");
  // A truncated real file: the signature is there, the content is not.
  const std::string good = dir + "/good.h5";
  write_mesh_h5(generate_box(2), good);
  const std::string data = slurp(good);
  const std::string cut = dir + "/cut.h5";
  std::ofstream(cut, std::ios::binary) << data.substr(0, data.size() / 3);
  expect_error_naming(cut, "");
  fs::remove_all(dir);
}

TEST(PlexH5, WriteToMissingDirectoryIsAnError) {
  EXPECT_THROW(write_mesh_h5(generate_box(1), "/nonexistent-dir-lamina/x.h5"), Error);
}

}  // namespace
}  // namespace lamina::plex
