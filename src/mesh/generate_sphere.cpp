// The built-in curved-wall case: a sphere inside a box, by our own code.
//
// Construction: the integer lattice [-n..n]^3 minus the open inner cube
// (-k..k)^3, every lattice cube split into 6 tets by the conforming Kuhn
// split (the same as generate_box), then each lattice point p with
// s = |p|_inf in [k, n] is mapped to
//   (1 - w) R p/|p|_2 + w (L/n) p,   w = (s - k)/(n - k),
// which puts s = k on the sphere of radius R and s = n on the box [-L, L]^3.
// k is about n/3, raised when R/L is large so that the blend stays monotone.
// Boundary triangles close the open tet faces (close_boundary, outward of
// the domain): tags 1..6 on the box faces, 7 on the sphere.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "base/error.hpp"
#include "mesh/generate.hpp"
#include "mesh/predicates.hpp"

namespace lamina {
namespace {

struct Lattice {
  int n = 2, k = 1;
  int side() const { return 2 * n + 1; }
  bool in_domain(int i, int j, int l) const {
    int s = std::max({std::abs(i), std::abs(j), std::abs(l)});
    return s >= k && s <= n;
  }
  std::int64_t key(int i, int j, int l) const {
    return ((std::int64_t(i + n) * side()) + (j + n)) * side() + (l + n);
  }
};

Vec3 map_point(const Lattice& lat, int i, int j, int l, double radius, double half_width) {
  const double p[3] = {double(i), double(j), double(l)};
  const double s = std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
  const double norm = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  const double w = (s - lat.k) / double(lat.n - lat.k);
  Vec3 x{};
  for (int d = 0; d < 3; ++d) x[d] = (1 - w) * radius * p[d] / norm + w * (half_width / lat.n) * p[d];
  // The box faces exactly at +-half_width.
  for (int d = 0; d < 3; ++d)
    if (std::abs(p[d]) == lat.n) x[d] = p[d] > 0 ? half_width : -half_width;
  return x;
}

// Lattice vertices of the domain, numbered in lattice order.
std::unordered_map<std::int64_t, Index> add_vertices(Mesh& m, const Lattice& lat, double radius,
                                                     double half_width) {
  std::unordered_map<std::int64_t, Index> key2vert;
  for (int i = -lat.n; i <= lat.n; ++i)
    for (int j = -lat.n; j <= lat.n; ++j)
      for (int l = -lat.n; l <= lat.n; ++l) {
        if (!lat.in_domain(i, j, l)) continue;
        key2vert[lat.key(i, j, l)] = m.add_vertex(map_point(lat, i, j, l, radius, half_width));
      }
  return key2vert;
}

void add_tets(Mesh& m, const Lattice& lat, const std::unordered_map<std::int64_t, Index>& key2vert) {
  for (int i = -lat.n; i < lat.n; ++i)
    for (int j = -lat.n; j < lat.n; ++j)
      for (int l = -lat.n; l < lat.n; ++l) {
        // A cube is in the domain unless it lies inside the inner cube.
        const bool inside = i >= -lat.k && i + 1 <= lat.k && j >= -lat.k && j + 1 <= lat.k &&
                            l >= -lat.k && l + 1 <= lat.k;
        if (inside) continue;
        Index corner[8], tets[6][4];
        for (int c = 0; c < 8; ++c)
          corner[c] = key2vert.at(lat.key(i + (c & 1), j + ((c >> 1) & 1), l + ((c >> 2) & 1)));
        kuhn_split_cube(corner, tets);
        for (auto& t : tets) m.add_tet(t[0], t[1], t[2], t[3], 1);
      }
}

}  // namespace

Mesh generate_sphere_in_box(const SphereCaseOptions& options) {
  if (!(options.radius > 0) || !std::isfinite(options.radius))
    throw_error("generate_sphere_in_box: radius must be positive and finite, got ", options.radius);
  if (!(options.half_width > options.radius) || !std::isfinite(options.half_width))
    throw_error("generate_sphere_in_box: half_width must be finite and greater than the radius (",
                options.radius, "), got ", options.half_width);
  if (options.n < 1 || options.n > 400)
    throw_error("generate_sphere_in_box: n must be in [1, 400], got ", options.n);
  Lattice lat;
  lat.n = std::max(2, (options.n + 1) / 2);
  lat.k = std::max(1, static_cast<int>(std::lround(lat.n / 3.0)));
  // The inner cube must be large enough that the radial blend stays
  // monotone along the axes (k/n > R/L, with a margin); all tets are then
  // positive (verified below with exact signs).
  lat.k = std::max(lat.k, static_cast<int>(std::ceil(1.25 * lat.n * options.radius / options.half_width)));
  if (lat.k >= lat.n)
    throw_error("generate_sphere_in_box: radius ", options.radius, " is too close to half_width ",
                options.half_width, " for n = ", options.n, " (increase n or the box)");
  Mesh m;
  const auto key2vert = add_vertices(m, lat, options.radius, options.half_width);
  add_tets(m, lat, key2vert);
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (tet_orientation(m, t) <= 0)
      throw_error("generate_sphere_in_box: tet ", t, " is not positive (n = ", options.n, ", radius = ",
                  options.radius, ", half_width = ", options.half_width, ")");
  m.build_adjacency();
  const double L = options.half_width;
  close_boundary(m, [L](const Vec3& c) {
    for (int d = 0; d < 3; ++d) {
      if (std::abs(c[d] + L) < 1e-9 * L) return static_cast<Index>(2 * d + 1);
      if (std::abs(c[d] - L) < 1e-9 * L) return static_cast<Index>(2 * d + 2);
    }
    return static_cast<Index>(7);
  });
  m.region_names[1] = "volume";
  const char* names[7] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax", "sphere"};
  for (int tag = 1; tag <= 7; ++tag) m.surface_names[tag] = names[tag - 1];
  return m;
}

}  // namespace lamina
