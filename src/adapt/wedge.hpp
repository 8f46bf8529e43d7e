// The paper's Fig. 5 (Section 2): the bottom surface of a box is moved along
// its normal by a profile, one Reinserter::move call per vertex, so that
// several layers of vertices and elements disappear in one shot.
//
// Box: generate_box(nx, ny, nz) over [lower, upper]; the bottom is z = lower_z
// (tag 5). A bottom vertex (x, y, z0) goes to (x, y, lower_z + f(x)) with
//   sine:     f(x) = a sin(pi t),   t = (x - x0) / (x1 - x0)
//   parabola: f(x) = 4 a t (1 - t)
// a > 0 moves the bottom into the volume (inward), a < 0 out of it (outward:
// the tets over the bottom stretch and the domain grows). Bottom vertices
// inside the face slide on tag 5; those on the side edges y = y0 / y1 slide
// on the ridge with the side face (which they stay in); the x = x0 / x1
// edges and the corners have f = 0 and do not move.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"
#include "operators/reinsert.hpp"
#include "operators/status.hpp"

namespace lamina {

enum class WedgeProfile : std::uint8_t { Sine, Parabola };
const char* to_string(WedgeProfile p);

struct WedgeOptions {
  int nx = 30, ny = 10, nz = 10;
  Vec3 lower{0, 0, 0}, upper{3, 1, 1};
  Index bottom_tag = 5;
  ReinsertOptions reinsert;
};

// f(x) of the profile over [x0, x1] with amplitude a.
double wedge_profile(WedgeProfile p, double a, double x, double x0, double x1);

struct WedgeStepReport {
  std::string name;
  WedgeProfile profile = WedgeProfile::Sine;
  double amplitude = 0;
  Index bottom_vertices = 0;   // bottom vertices with a target different from their position
  Index applied = 0;
  Index on_profile = 0;        // bottom vertices exactly at their target afterwards
  StatusCounts status;
  std::int64_t removed_vertices = 0;  // vertices swallowed by the cavities
  std::int64_t steiner_points = 0;
  Index largest_cavity = 0;
  Index tets_before = 0, tets_after = 0;
  bool valid = false;
  std::string validity;        // check_mesh summary when invalid
  double applied_fraction() const { return bottom_vertices ? double(applied) / bottom_vertices : 1.0; }
  std::string summary() const;
};

Mesh make_wedge_box(const WedgeOptions& options = {});
// Moves every bottom vertex once to z = lower_z + f(x); classifies first.
WedgeStepReport move_bottom(Mesh& m, WedgeProfile profile, double amplitude, const WedgeOptions& options = {},
                            const std::string& name = "");

// The demo: run 1 sine inward (a = 0.3); run 2 parabola inward (a = 0.3)
// then outward from the deformed state (to a = -0.3, below the original
// bottom). Each run starts from a fresh box; meshes are compacted.
struct WedgeRun {
  std::string name;
  Mesh mesh;
  std::vector<WedgeStepReport> steps;
};
std::vector<WedgeRun> run_wedge_demo(const WedgeOptions& options = {}, double amplitude = 0.3);

}  // namespace lamina
