// DMPlex <-> HDF5 through PETSc's viewer, plus an XDMF file for ParaView.
//
// The XDMF is written here (not by petsc_gen_xdmf.py, which needs h5py and
// names its output from its input) from the datasets PETSc's default HDF5
// format writes: /viz/topology/cells (cell-vertex connectivity) and
// /geometry/vertices (coordinates). The DM is stored under the name "lamina"
// so that DMLoad (storage version 2) finds it again.
#include <petscviewerhdf5.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "io/file.hpp"
#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

constexpr const char* kDMName = "lamina";

std::string xdmf_path(const std::string& h5) {
  if (h5.size() > 3 && h5.compare(h5.size() - 3, 3, ".h5") == 0) return h5.substr(0, h5.size() - 3) + ".xmf";
  return h5 + ".xmf";
}

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// 0: fine, 1: cannot open, 2: no HDF5 signature (checked at 0, 512, 1024, ...).
int probe_hdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 1;
  static const char sig[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::streamoff off = 0; off <= (1 << 20); off = off ? 2 * off : 512) {
    char buf[8];
    in.seekg(off);
    if (!in.read(buf, 8)) return 2;
    if (std::memcmp(buf, sig, 8) == 0) return 0;
  }
  return 2;
}

void write_xdmf(const std::string& h5, PetscInt ncells, PetscInt nverts) {
  io::AtomicFile out(xdmf_path(h5), false);
  const std::string file = base_name(h5);
  out.printf("<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n");
  out.printf("<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"2.99\">\n  <Domain>\n");
  out.printf("    <Grid Name=\"%s\" GridType=\"Uniform\">\n", kDMName);
  out.printf("      <Topology TopologyType=\"Tetrahedron\" NumberOfElements=\"%d\">\n", (int)ncells);
  out.printf("        <DataItem Format=\"HDF\" NumberType=\"Int\" Precision=\"%d\" Dimensions=\"%d 4\">%s:/viz/topology/cells</DataItem>\n",
             (int)sizeof(PetscInt), (int)ncells, file.c_str());
  out.printf("      </Topology>\n      <Geometry GeometryType=\"XYZ\">\n");
  out.printf("        <DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"%d 3\">%s:/geometry/vertices</DataItem>\n",
             (int)nverts, file.c_str());
  out.printf("      </Geometry>\n    </Grid>\n  </Domain>\n</Xdmf>\n");
  out.commit();
}

PetscErrorCode write_xdmf_checked(const std::string& h5, PetscInt ncells, PetscInt nverts) {
  PetscFunctionBeginUser;
  PetscCallCXX(write_xdmf(h5, ncells, nverts));
  PetscFunctionReturn(0);
}

// Global numbers of cells and (owned) vertices.
PetscErrorCode global_sizes(DM dm, PetscInt* ncells, PetscInt* nverts) {
  PetscInt cStart, cEnd;
  IS numbering;
  const PetscInt* g;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
  PetscCall(DMPlexGetVertexNumbering(dm, &numbering));
  PetscInt n, owned = 0, cells = cEnd - cStart;
  PetscCall(ISGetLocalSize(numbering, &n));
  PetscCall(ISGetIndices(numbering, &g));
  for (PetscInt i = 0; i < n; ++i) owned += g[i] >= 0 ? 1 : 0;
  PetscCall(ISRestoreIndices(numbering, &g));
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscCallMPI(MPI_Allreduce(&cells, ncells, 1, MPIU_INT, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(&owned, nverts, 1, MPIU_INT, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

PetscErrorCode view_named(DM dm, const std::string& file) {
  PetscViewer viewer;
  const char* old = nullptr;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetName((PetscObject)dm, &old));
  const std::string saved = old ? old : "";
  PetscCall(PetscObjectSetName((PetscObject)dm, kDMName));
  PetscCall(PetscViewerHDF5Open(PetscObjectComm((PetscObject)dm), file.c_str(), FILE_MODE_WRITE, &viewer));
  const PetscErrorCode ierr = DMView(dm, viewer);
  PetscCall(PetscViewerDestroy(&viewer));
  PetscCall(PetscObjectSetName((PetscObject)dm, saved.c_str()));
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode write_dmplex_h5(DM dm, const std::string& path) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  long pid = rank == 0 ? static_cast<long>(getpid()) : 0;
  PetscCallMPI(MPI_Bcast(&pid, 1, MPI_LONG, 0, comm));
  const std::string temp = path + ".tmp-" + std::to_string(pid);
  PetscInt ncells, nverts;
  PetscCall(global_sizes(dm, &ncells, &nverts));
  PetscErrorCode ierr = view_named(dm, temp);
  int ok = ierr == 0;
  if (rank == 0) {
    if (ok && std::rename(temp.c_str(), path.c_str()) != 0) ok = 0;
    if (!ok) std::remove(temp.c_str());
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCall(ierr);
  PetscCheck(ok, comm, PETSC_ERR_FILE_WRITE, "%s: cannot rename the temporary %s onto it", path.c_str(), temp.c_str());
  PetscCall(detail::agree(comm, rank == 0 ? write_xdmf_checked(path, ncells, nverts) : 0));
  PetscFunctionReturn(0);
}

PetscErrorCode read_dmplex_h5(MPI_Comm comm, const std::string& path, DM* dm) {
  PetscMPIInt rank;
  PetscViewer viewer;
  PetscFunctionBeginUser;
  *dm = nullptr;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  int probe = rank == 0 ? probe_hdf5(path) : 0;
  PetscCallMPI(MPI_Bcast(&probe, 1, MPI_INT, 0, comm));
  PetscCheck(probe != 1, comm, PETSC_ERR_FILE_OPEN, "%s: cannot open file", path.c_str());
  PetscCheck(probe != 2, comm, PETSC_ERR_FILE_UNEXPECTED, "%s: not an HDF5 file (no HDF5 signature)", path.c_str());
  PetscCall(PetscViewerHDF5Open(comm, path.c_str(), FILE_MODE_READ, &viewer));
  PetscBool has = PETSC_FALSE;
  PetscErrorCode ierr = PetscViewerHDF5HasGroup(viewer, "/topologies/lamina", &has);
  PetscBool legacy = PETSC_FALSE;
  if (!ierr && !has) ierr = PetscViewerHDF5HasGroup(viewer, "/topology", &legacy);
  if (!ierr && !has && !legacy) {
    PetscCall(PetscViewerDestroy(&viewer));
    SETERRQ(comm, PETSC_ERR_FILE_UNEXPECTED, "%s: no DMPlex topology (/topology or /topologies/lamina) in the file", path.c_str());
  }
  if (!ierr) ierr = DMCreate(comm, dm);
  if (!ierr) ierr = DMSetType(*dm, DMPLEX);
  if (!ierr) ierr = PetscObjectSetName((PetscObject)*dm, kDMName);
  if (!ierr) ierr = DMLoad(*dm, viewer);
  PetscCall(PetscViewerDestroy(&viewer));
  if (ierr) PetscCall(DMDestroy(dm));
  PetscCheck(!ierr, comm, PETSC_ERR_FILE_READ, "%s: cannot load a DMPlex from the file", path.c_str());
  DMPlexInterpolatedFlag interpolated;
  PetscCall(DMPlexIsInterpolatedCollective(*dm, &interpolated));
  if (interpolated != DMPLEX_INTERPOLATED_FULL) {
    DM full;
    PetscCall(DMPlexInterpolate(*dm, &full));
    PetscCall(DMPlexCopyCoordinates(*dm, full));
    PetscCall(DMCopyLabels(*dm, full, PETSC_OWN_POINTER, PETSC_TRUE, DM_COPY_LABELS_FAIL));
    PetscCall(DMDestroy(dm));
    *dm = full;
  }
  PetscFunctionReturn(0);
}

void write_mesh_h5(const Mesh& m, const std::string& path, const std::vector<int>* tet2layer) {
  detail::ErrorCapture capture;
  DM dm = nullptr;
  PetscErrorCode ierr = mesh_to_dmplex(PETSC_COMM_SELF, m, &dm, tet2layer);
  if (!ierr) ierr = write_dmplex_h5(dm, path);
  DMDestroy(&dm);
  detail::throw_on_petsc_error(ierr, capture, path);
}

Mesh read_mesh_h5(const std::string& path, std::vector<int>* tet2layer) {
  Mesh m;
  {
    detail::ErrorCapture capture;
    DM dm = nullptr;
    PetscErrorCode ierr = read_dmplex_h5(PETSC_COMM_SELF, path, &dm);
    if (!ierr) ierr = dmplex_to_mesh(dm, &m, tet2layer);
    DMDestroy(&dm);
    detail::throw_on_petsc_error(ierr, capture, path);
  }
  return m;
}

}  // namespace lamina::plex
