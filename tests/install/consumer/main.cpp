// Links against an installed Lamina: generate a box, check it, write and
// read it back, and hand it to DMPlex. Exit 0 only when all of that works.
#include <petscdmplex.h>

#include <cstdio>
#include <string>

#include "io/mesh_io.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "plex/plex.hpp"

namespace {

int fail(const std::string& what) {
  std::printf("consumer FAILED: %s\n", what.c_str());
  return 1;
}

// The box through DMPlex: as many cells as tets.
bool plex_round(const lamina::Mesh& m) {
  DM dm = nullptr;
  if (lamina::plex::mesh_to_dmplex(PETSC_COMM_SELF, m, &dm) != 0) return false;
  PetscInt cStart = 0, cEnd = 0;
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  DMDestroy(&dm);
  return cEnd - cStart == m.num_live_tets();
}

}  // namespace

int main(int argc, char** argv) {
  const lamina::Mesh m = lamina::generate_box(2);
  const lamina::ValidityReport report = lamina::check_mesh(m);
  if (!report.ok()) return fail("invalid box: " + report.summary());
  if (m.num_live_tets() != 6 * 8) return fail("unexpected tet count " + std::to_string(m.num_live_tets()));
  const std::string path = argc > 1 ? argv[1] : "consumer_box.msh";
  lamina::io::write_mesh(m, path);
  std::string why;
  if (!lamina::io::read_mesh(path).same_content(m, &why)) return fail("read back differs: " + why);
  if (PetscInitializeNoArguments() != 0) return fail("PetscInitialize");
  const bool plex_ok = plex_round(m);
  PetscFinalize();
  if (!plex_ok) return fail("mesh_to_dmplex");
  std::printf("consumer ok: %d tets\n", static_cast<int>(m.num_live_tets()));
  return 0;
}
