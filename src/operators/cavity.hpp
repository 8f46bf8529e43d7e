// The cavity C_P: a face-connected set of tets (the paper's property (1)),
// with its external faces split into internal faces (a tet outside the
// cavity across them) and boundary triangles.
//
// A Cavity is a reusable workspace: its membership marks live in the object
// (generation counter, never cleared), so the mesh's own walk marks (ball,
// shell) can be used while a cavity is being grown.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

class Cavity {
 public:
  // Empties the cavity for a new operation on m.
  void reset(const Mesh& m);
  bool contains(Index t) const { return t < static_cast<Index>(mark_.size()) && mark_[t] == gen_; }
  // Adds t; returns false if it was already in.
  bool add(Index t) {
    if (t >= static_cast<Index>(mark_.size())) mark_.resize(t + 1, 0);
    if (mark_[t] == gen_) return false;
    mark_[t] = gen_;
    tets_.push_back(t);
    return true;
  }
  const std::vector<Index>& tets() const { return tets_; }
  Index size() const { return static_cast<Index>(tets_.size()); }

  // External faces (4*t+i, t in the cavity): across `internal` lies a tet
  // outside the cavity (or nothing: an open face); across `boundary` a
  // boundary triangle.
  void external_faces(const Mesh& m, std::vector<FaceLink>& internal, std::vector<FaceLink>& boundary) const;
  // Property (1): every tet reachable from the first through faces inside
  // the cavity.
  bool connected(const Mesh& m) const;

 private:
  std::vector<Index> tets_;
  mutable std::vector<std::uint32_t> mark_;  // gen_ (even): in; gen_ + 1 only inside connected()
  std::uint32_t gen_ = 0;
  mutable std::vector<Index> stack_;
};

// A small open-addressing map from an edge (a, b), a < b, to an int, for
// the operators' per-call edge pairing (cavities are small: tens of tets).
// reset() is O(1) amortised (generation stamps); the table doubles when
// needed, so any size works.
class EdgeTable {
 public:
  // Empties the table for up to `expected` keys.
  void reset(std::size_t expected) {
    std::size_t cap = 64;
    while (cap < 2 * expected) cap *= 2;
    if (slots_.size() < cap) {
      slots_.assign(cap, Slot{});
      gen_ = 0;
    }
    mask_ = slots_.size() - 1;
    if (++gen_ == 0) {
      for (Slot& s : slots_) s.gen = 0;
      gen_ = 1;
    }
  }
  // The value of key (a, b), inserted as `fresh` (and *inserted set) if absent.
  int& get(Index a, Index b, int fresh, bool* inserted) {
    const std::uint32_t gen = gen_;  // locals: the slot stores below may alias members
    const std::size_t mask = mask_;
    Slot* slots = slots_.data();
    std::size_t h = (static_cast<std::uint32_t>(a) * 0x9E3779B1u) ^ (static_cast<std::uint32_t>(b) * 0x85EBCA77u);
    for (h = (h ^ (h >> 15)) & mask;; h = (h + 1) & mask) {
      Slot& s = slots[h];
      if (s.gen != gen) {
        s = {a, b, fresh, gen};
        *inserted = true;
        return s.value;
      }
      if (s.a == a && s.b == b) {
        *inserted = false;
        return s.value;
      }
    }
  }

 private:
  struct Slot {
    Index a = 0, b = 0;
    int value = 0;
    std::uint32_t gen = 0;
  };
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::uint32_t gen_ = 0;
};

// A connected set of the cavity's boundary triangles (connected through
// shared edges, one surface tag).
struct SurfaceComponent {
  Index tag = 0;
  std::vector<FaceLink> faces;  // cavity tet faces (4*t+i) the triangles lie on
  bool contains_vertex = false; // some triangle has the moving vertex P
  bool slides = false;          // type (iii): re-triangulated as a fan (set by the operator)
};

// Groups boundary faces (as from Cavity::external_faces) into components;
// `p` marks components touching the moving vertex (kInvalid: none). Faces
// sharing an edge join when their tags agree and, for the tags in
// split_tags (kInvalid: none), their unit normals' dot is at least
// split_cos (one sliding tag on several planes: a component per plane).
std::vector<SurfaceComponent> surface_components(const Mesh& m, const std::vector<FaceLink>& boundary, Index p,
                                                 double split_cos = -2.0,
                                                 std::array<Index, 2> split_tags = {kInvalid, kInvalid});
// The unit normal of cavity boundary face f (4*t+i) as the tet sees it.
Vec3 boundary_face_normal(const Mesh& m, FaceLink f);

// The boundary edges of a component: edges (a, b) used by exactly one of
// its triangles, oriented as in that triangle, with c the triangle's third
// vertex; returned flat (stride 3: a, b, c).
std::vector<Index> component_boundary_edges(const Mesh& m, const SurfaceComponent& c);

}  // namespace lamina
