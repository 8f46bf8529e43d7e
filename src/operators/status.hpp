// Outcome of a local operator: applied, or declined with a reason.
//
// "Declined" is not an error: the mesh is left bit-identical and the reason
// is counted. Only bad input (a vertex id out of range, NaN) is InvalidInput.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace lamina {

enum class Status : std::uint8_t {
  Applied = 0,
  InvalidInput,     // vertex out of range / dead, non-finite target, bad constraint
  Corner,           // the vertex is a corner: it never moves
  Frozen,           // the cavity needs a frozen tet (layer K or partition interface)
  ConstrainedFace,  // a kept/constrained boundary face cannot see the target
  Topology,         // the new surface would be non-manifold / lose a feature vertex
  SurfaceQuality,   // a new boundary triangle is inverted or below the angle bound
  SteinerFailed,    // the Steiner point did not unblock the move
  CavityTooLarge,   // the cavity exceeded options.max_cavity_tets
  Outside,          // the point lies outside the mesh
  Disconnected,     // the initial cavity (e.g. ball minus K) is not face-connected
  Inverted,         // a relocation or swap would invert a tet
  NoGain,           // a relocation or swap would not improve quality
  kCount
};

constexpr int kNumStatus = static_cast<int>(Status::kCount);
const char* to_string(Status s);

// Counts of outcomes over many calls.
struct StatusCounts {
  std::array<std::int64_t, kNumStatus> counts{};
  void add(Status s) { ++counts[static_cast<int>(s)]; }
  std::int64_t operator[](Status s) const { return counts[static_cast<int>(s)]; }
  std::int64_t total() const;
  std::int64_t declined() const { return total() - (*this)[Status::Applied]; }
  // "applied 10, constrained-face 2" (zero counts omitted).
  std::string summary() const;
};

}  // namespace lamina
