// The DMPlex bridge: the only place that converts between Mesh and PETSc.
//
// PETSc conventions at this seam: every function returns PetscErrorCode,
// wraps PETSc calls in PetscCall and C++ that may throw in PetscCallCXX, and
// says whether it is collective. Orientation: DMPlex wants tets with
// det[v1-v0, v2-v0, v3-v0] < 0, the opposite of Mesh; conversion swaps two
// vertices each way. Labels: "Face Sets" (boundary triangle tags), "Cell
// Sets" (region tags), "Edge Sets" (feature edge tags, on DM edges) and
// "Vertex Sets" (non-zero vertex references), as the Gmsh reader and PETSc
// adaptors use; "lamina_layer" (boundary-layer index of a cell) when given. Not carried by a DM: tag names, vertex classes, hybrid
// records; feature edges come back lower vertex number first.
//
// Errors: a PETSc error code; a failure on one rank is agreed on (the other
// ranks return an error too) before any further collective call.
#pragma once

#include <petscdmplex.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::plex {

// Collective agreement on a local status: returns ierr on the ranks where it
// failed and an error on the others when any rank failed, so no rank goes on
// to a collective call alone.
PetscErrorCode agree(MPI_Comm comm, PetscErrorCode ierr);

// Collective. Builds an interpolated serial DMPlex on comm from m, which is
// read on rank 0 only (other ranks may pass an empty mesh); distribute after.
// Hybrid records are not carried (the DM holds tets). With a non-empty
// tet2layer on rank 0 (per tet slot: boundary-layer index or -1), the cells
// of the layers get it in the label "lamina_layer" (it migrates with
// DMPlexDistribute and round-trips through HDF5).
PetscErrorCode mesh_to_dmplex(MPI_Comm comm, const Mesh& m, DM* dm, const std::vector<int>* tet2layer = nullptr);

// Collective. Gathers dm (serial or distributed) onto rank 0 as a Mesh with
// the same vertices, tets, boundary triangles and tags; other ranks get an
// empty mesh. Adjacency is built. Vertex order: by global vertex number.
// With tet2layer: rank 0 gets the "lamina_layer" value of each tet (-1 where
// none), or an empty vector when no cell has one.
PetscErrorCode dmplex_to_mesh(DM dm, Mesh* m, std::vector<int>* tet2layer = nullptr);

// A rank's share of a distributed mesh, handed to the local operators.
struct PartitionInterior {
  Mesh mesh;                       // the rank's cells (overlap 0), adjacency built
  std::vector<char> tet2frozen;    // 1: touches the partition interface, operators must not touch it
  std::vector<PetscInt> vert2global; // global vertex number of each local vertex
  std::vector<int> vert2owner;     // owner rank of each local vertex
  std::vector<char> face2interface;  // per 4*t+i: 1 when the face lies on the partition interface
  // Per local tet: the "lamina_layer" value (-1: none); empty when the DM has
  // no such label. Operators that change tets leave it to the caller to
  // carry (layers/remove.hpp, LayerIndexByVertices).
  std::vector<int> tet2layer;
  // Set by run_partition_rounds: every cell is on rank 0 this round (a
  // coarse input's first round, see there), so nothing is frozen.
  bool gathered = false;
};

// Collective. Extracts this rank's cells of a distributed (overlap 0) dm.
// Local vertex i is DM vertex point vStart + i; local tet t is cell t.
// Boundary triangles are the true boundary faces (with their Face Sets tag);
// faces on the partition interface have no triangle, are left unlinked
// (kNoLink) and are flagged in face2interface. A tet is frozen when any of
// its vertices is shared with another rank through the point SF (this covers
// interface faces and partitions that touch only at an edge or a vertex).
// vert2global: DMPlexGetVertexNumbering (the same on every rank holding the
// vertex); vert2owner: the rank owning the vertex in the point SF.
PetscErrorCode extract_partition_interior(DM dm, PartitionInterior* part);

// Collective. Rebuilds one distributed DMPlex from every rank's (possibly
// changed) partition: cells keep their rank, vertices keep their global
// number where they had one and new vertices get fresh numbers; labels
// "Face Sets" and "Cell Sets" are rebuilt, and "lamina_layer" from
// part.tet2layer when any rank has one (per tet slot of part.mesh).
// Input rules: live tets of part.mesh are the rank's cells (dead slots are
// skipped); a vertex with vert2global < 0, or beyond the end of vert2global,
// is new and owned by this rank; other vertices keep vert2owner. Shared
// (frozen) vertices must be unchanged. Vertices are renumbered so that every
// rank owns a contiguous block (its owned vertices still in use, in local
// order); unused owned vertices are dropped. Every triangle of part.mesh must
// be a face of its tets (it gets "Face Sets" = tri2tag).
PetscErrorCode rebuild_distributed(MPI_Comm comm, const PartitionInterior& part, DM* dm);

// Collective. Repartitions a distributed dm (DMPlexDistribute on it) so that
// former partition-interface cells become interior on some rank.
PetscErrorCode repartition(DM dm, DM* moved);
// Collective. The interface shift behind repartition: every cell with a
// vertex also held by a higher rank (towards_higher) or a lower rank moves to
// the highest (lowest) such rank, so the cells that were frozen on one side
// become interior on the other. repartition uses towards_higher = true;
// alternate the direction between rounds to keep the load balanced. With
// layers > 1 the cells touching the moving ones go too, `layers` times over:
// the same as that many shifts, in one DMPlexDistribute. On one rank,
// *moved is dm with a new reference.
PetscErrorCode repartition_shift(DM dm, PetscBool towards_higher, DM* moved, PetscInt layers = 1);

// The work a local pass is expected to do on a cell, from its corners
// (Mesh order): finite and > 0. It may throw (an error on every rank).
using CellWork = std::function<double(const std::array<Vec3, 4>& corners)>;

// Collective. A work-balanced partition of dm's cells: recursive coordinate
// bisection of the cell centroids, level l cutting along axis (axis + l) % 3
// where the work on each side is in proportion to its share of the ranks
// (cells on a cut are shared out so that ties do not unbalance it).
// cell2target: per local cell, its rank. A rank's work is then within one
// cell's work of its share, per cut. Successive calls with axis 0, 1, 2 cut
// across each other, so the cells on one partition's interface are interior
// in the next, but for those on the cuts' crossings.
PetscErrorCode balanced_targets(DM dm, const CellWork& work, int axis, std::vector<PetscInt>* cell2target);
// Collective. dm moved to balanced_targets' partition (*moved: a new DM; dm
// itself with a new reference on one rank).
PetscErrorCode repartition_balanced(DM dm, const CellWork& work, int axis, DM* moved);

// A local operator on one rank's partition interior: it may change
// part.mesh (and part.tet2layer) except the tets with tet2frozen set.
// `round` counts from 0. It may throw; the rounds then fail on every rank.
struct PassResult {
  std::int64_t changes = 0;  // changes made
  std::int64_t left = 0;     // work seen but not done (frozen, or declined): a later round may do it
};
using LocalPass = std::function<PassResult(PartitionInterior& part, int round)>;

// Why the rounds ended.
enum class RoundsEnd { NothingLeft, NoChange, NoProgress, MaxRounds };
const char* to_string(RoundsEnd e);

struct PartitionRounds {
  // Per round, summed over the ranks.
  std::vector<std::int64_t> changes, left;
  std::vector<std::int64_t> frozen;  // frozen tets
  // Per round: 1 when the DM was rebuilt. A round whose passes only moved
  // vertices (no rank changed a tet, triangle, edge, tag, layer or vertex
  // reference) keeps the DM's topology and gets the new coordinates.
  std::vector<char> rebuilt;
  // Per round, wall seconds, the largest over the ranks: the pass; and the
  // DM work around it (extraction, rebuild, interface move, balancing, and
  // the wait for the slowest rank's pass). pass_seconds_mean: the pass's
  // mean over the ranks (its ratio to pass_seconds is the balance).
  std::vector<double> pass_seconds, dm_seconds, pass_seconds_mean;
  // Per round: 1 when it ran on a work-balanced partition (the `work`
  // argument of run_partition_rounds), 2 when it ran gathered on rank 0, 0
  // after an interface shift.
  std::vector<char> balanced;
  RoundsEnd end = RoundsEnd::MaxRounds;
  std::string failure;               // this rank's message when its pass threw
};

// Collective. Runs a local operator over a distributed (overlap 0) dm the
// way the brief's cycle does: each rank hands its partition interior (the
// interface frozen) to `pass`, the ranks rebuild one DM, the interface moves
// (repartition_shift by kInterfaceShifts layers, towards higher ranks after
// even rounds and lower after odd ones) and the rest is processed in the next
// round. A vertex can move only when none of its tets is frozen, i.e. when
// it is two edges from the interface, so one move of the interface shifts
// it by three layers of cells: every vertex frozen in round r is free in
// round r + 1. Stops, once min_rounds (>= 1) have run, after a round that
// left nothing on any rank, after two rounds in a row that changed
// nothing, or after a shift round that left no less than the shift round
// two before it (the interface on the same side: what is left is declined
// whenever it is free, not kept by the interface); or after max_rounds (>=
// min_rounds): PartitionRounds::end. A round that changes
// nothing is not rebuilt, nor one that only moves vertices (PartitionRounds::
// rebuilt). *out gets the final DM (a new reference; dm is not changed).
//
// With `work`, the first kBalancedRounds rounds each start from a
// work-balanced partition (repartition_balanced, axis = round) instead of
// a shift: a pass whose work is uneven (refining a coarse mesh towards a
// fine metric) is then shared between the ranks, where a shift would give
// one rank all the cells of the old interface. The shifts take over after
// them, for what was left on the cuts' crossings: a cell on round 0's
// interface is free in round 1 unless it is on round 1's too, then in round
// 2 unless it is on round 2's, and round 3 (the first shift) frees all of
// those. So every cell is free in some round after round 0, whatever its
// edges measure, once kBalancedRounds + 1 rounds have run: that many run at
// least (at most max_rounds). A coarse input (fewer
// than kGatherCellsPerRank cells per rank), whose cells would nearly all
// touch any cut, runs its round 0 with every cell on rank 0 instead
// (PartitionInterior::gathered): the pass should then do only part of its
// work, enough for the cuts of the next rounds to leave most cells free.
inline constexpr int kInterfaceShifts = 3;
inline constexpr int kBalancedRounds = 3;
inline constexpr PetscInt kGatherCellsPerRank = 1000;
PetscErrorCode run_partition_rounds(DM dm, const LocalPass& pass, int min_rounds, int max_rounds, DM* out,
                                    PartitionRounds* report, const CellWork& work = CellWork());

// Collective. A solver's vertex field: `field` is a global Vec of a DM
// with dm's points (dm itself or a DMClone) whose local section has the same
// number of dofs (*components) on every vertex and none on other points.
// Rank 0 gets the values in dmplex_to_mesh's vertex order (by global vertex
// number), *components per vertex; the other ranks an empty vector. Bad
// layouts are errors on every rank, naming the point.
PetscErrorCode gather_vertex_field(DM dm, Vec field, PetscInt* components, std::vector<double>* values);

// Collective. A vertex field as a solver makes one: a global Vec on a
// clone of dm whose local section has `components` dofs on every vertex,
// set at each vertex by f(coordinates, values).
PetscErrorCode create_vertex_field(DM dm, PetscInt components,
                                   const std::function<void(const PetscReal* x, PetscScalar* u)>& f, Vec* field);

// Collective. Distributes a serial DM (every cell on rank 0, as
// mesh_to_dmplex makes it) with vertex fields given on rank 0 (fields[k]:
// components[k] values per vertex, in the Mesh's vertex order): *out is the
// distributed DM (serial itself, with a new reference, on one rank), and
// out_fields[k] a global Vec on a clone of it whose local section has
// components[k] dofs per vertex (DMPlexDistributeField). The caller destroys
// them.
PetscErrorCode distribute_with_fields(DM serial, const std::vector<std::vector<double>>& fields,
                                      const std::vector<PetscInt>& components, DM* out, std::vector<Vec>* out_fields);

// Collective. Rank 0's mesh on every rank: its vertices (with references,
// every slot), live tets, boundary triangles and feature edges with their
// tags; adjacency built on the other ranks (rank 0's mesh is not changed).
// Tag names and hybrid records are not sent. For a background every rank
// queries whole (a metric field, coupling::background_metric).
PetscErrorCode broadcast_mesh(MPI_Comm comm, Mesh* m);
// Collective. Rank 0's values on every rank.
PetscErrorCode broadcast_field(MPI_Comm comm, std::vector<double>* values);

// Collective. HDF5 through PETSc's DMPlex viewer plus an XDMF file beside it
// (path with .h5 replaced by .xmf, or .xmf appended) for ParaView, written by
// us from the datasets /viz/topology/cells and /geometry/vertices (no h5py
// needed). The .h5 is written to "<path>.tmp-<pid>" and renamed; the .xmf
// through AtomicFile. The DM is stored under the name "lamina" (its own name
// is restored afterwards).
PetscErrorCode write_dmplex_h5(DM dm, const std::string& path);
// Collective. Loads on rank 0 (PETSc 3.18 DMLoad), interpolated, labels kept.
// A missing file, a file without the HDF5 signature, a broken HDF5 file or
// one without a DMPlex topology is an error naming the path.
PetscErrorCode read_dmplex_h5(MPI_Comm comm, const std::string& path, DM* dm);

// Convenience for the CLI and tests (PETSc must be initialised): file <-> Mesh
// through DMPlex on PETSC_COMM_SELF. Throw lamina::Error on failure.
void write_mesh_h5(const Mesh& m, const std::string& path, const std::vector<int>* tet2layer = nullptr);
Mesh read_mesh_h5(const std::string& path, std::vector<int>* tet2layer = nullptr);

}  // namespace lamina::plex
