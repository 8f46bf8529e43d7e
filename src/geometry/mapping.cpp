// Mesh surface tags -> CAD faces, by gmsh entity tags or nearest face.
#include "geometry/mapping.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <sstream>

#include "geometry/vec.hpp"

namespace lamina::geom {
namespace {

struct TagSamples {
  std::vector<Vec3> centroids, vertices;
};

std::map<Index, TagSamples> collect(const Mesh& m, double& diag) {
  std::map<Index, TagSamples> out;
  std::vector<Index> vert2tag(m.num_verts(), kInvalid);  // last tag the vertex was added to
  std::map<Index, std::vector<Index>> tag2verts;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  for (Index k = 0; k < m.num_tris(); ++k) {
    const Index tag = m.tri2tag[k];
    Vec3 c{0, 0, 0};
    for (int j = 0; j < 3; ++j) {
      Index v = m.tri2verts[3 * k + j];
      Vec3 x = m.point(v);
      c = add(c, scale(x, 1.0 / 3.0));
      for (int d = 0; d < 3; ++d) {
        lo[d] = k == 0 && j == 0 ? x[d] : std::min(lo[d], x[d]);
        hi[d] = k == 0 && j == 0 ? x[d] : std::max(hi[d], x[d]);
      }
      if (vert2tag[v] != tag) tag2verts[tag].push_back(v), vert2tag[v] = tag;
    }
    out[tag].centroids.push_back(c);
  }
  for (auto& [tag, verts] : tag2verts) {
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    for (Index v : verts) out[tag].vertices.push_back(m.point(v));
  }
  diag = dist(lo, hi);
  return out;
}

// Mean and max distance of the points (every `stride`-th) to a surface; a
// failed projection counts as infinitely far.
void distances(const Geometry& g, Index face, const std::vector<Vec3>& pts, std::size_t stride, double& mean,
               double& max) {
  double sum = 0;
  std::size_t n = 0;
  max = 0;
  const Vec3* guess = nullptr;
  Vec3 last;
  for (std::size_t i = 0; i < pts.size(); i += stride, ++n) {
    Projection pr = g.project_surface(face, pts[i], guess);
    double d = pr.ok ? pr.distance : std::numeric_limits<double>::infinity();
    sum += d;
    max = std::max(max, d);
    if (pr.ok) last = pr.point, guess = &last;
  }
  mean = n > 0 ? sum / static_cast<double>(n) : 0.0;
}

TagMapEntry choose_nearest(const Geometry& cad, Index tag, const TagSamples& s, const MapOptions& o) {
  TagMapEntry e;
  e.tag = tag;
  std::size_t stride = std::max<std::size_t>(1, s.centroids.size() / std::max<Index>(1, o.max_samples));
  double best = std::numeric_limits<double>::infinity(), second = best;
  for (Index f : cad.surfaces()) {
    double mean, max;
    distances(cad, f, s.centroids, stride, mean, max);
    if (mean < best) {
      second = best, e.runner_up = e.face;
      best = mean, e.face = f;
    } else if (mean < second) {
      second = mean, e.runner_up = f;
    }
  }
  e.runner_up_mean = second;
  e.ambiguous = e.runner_up != kInvalid && second <= o.ambiguity_ratio * best + 1e-300;
  return e;
}

}  // namespace

TagMapping map_tags_to_faces(const Mesh& m, const Geometry& cad, MapMode mode, const MapOptions& options) {
  TagMapping out;
  out.mode = mode;
  double diag = 0;
  for (const auto& [tag, s] : collect(m, diag)) {
    TagMapEntry e;
    if (mode == MapMode::NearestFace) {
      e = choose_nearest(cad, tag, s, options);
    } else {
      e.tag = tag;
      if (cad.has_surface(tag)) e.face = tag;
    }
    e.triangles = static_cast<Index>(s.centroids.size());
    e.tolerance = options.tolerance * diag;
    if (e.face != kInvalid) {
      double vertex_mean;
      distances(cad, e.face, s.centroids, 1, e.mean, e.max);
      distances(cad, e.face, s.vertices, 1, vertex_mean, e.vertex_max);
      e.within_tolerance = e.vertex_max <= e.tolerance;
    }
    if (e.within_tolerance) out.tag2face[tag] = e.face;
    out.entries.push_back(e);
  }
  return out;
}

bool TagMapping::complete() const {
  for (const TagMapEntry& e : entries)
    if (!e.within_tolerance || e.ambiguous) return false;
  return true;
}

std::string TagMapping::report() const {
  std::ostringstream os;
  os << "tag mapping (" << (mode == MapMode::GmshEntityTags ? "gmsh entity tags" : "nearest face") << "): "
     << entries.size() << " tags\n";
  char line[256];
  for (const TagMapEntry& e : entries) {
    std::snprintf(line, sizeof line, "  tag %d -> face %d: %d triangles, centroids mean %.3e max %.3e, vertices max %.3e (tol %.3e)",
                  e.tag, e.face, e.triangles, e.mean, e.max, e.vertex_max, e.tolerance);
    os << line;
    if (e.runner_up != kInvalid) {
      std::snprintf(line, sizeof line, ", runner-up face %d mean %.3e", e.runner_up, e.runner_up_mean);
      os << line;
    }
    if (e.face == kInvalid) os << " [NO FACE]";
    else if (!e.within_tolerance) os << " [OUT OF TOLERANCE]";
    if (e.ambiguous) os << " [AMBIGUOUS]";
    os << "\n";
  }
  return os.str();
}

MappedGeometry::MappedGeometry(const Geometry& cad, TagMapping mapping, std::map<Index, Index> curve_map)
    : cad_(cad), mapping_(std::move(mapping)), curve_map_(std::move(curve_map)) {
  if (curve_map_.empty() && mapping_.mode == MapMode::GmshEntityTags)
    for (Index c : cad_.curves()) curve_map_[c] = c;
}

bool MappedGeometry::has_surface(Index tag) const { return mapping_.tag2face.count(tag) > 0; }
bool MappedGeometry::has_curve(Index tag) const { return curve_map_.count(tag) > 0; }

std::vector<Index> MappedGeometry::surfaces() const {
  std::vector<Index> out;
  for (const auto& kv : mapping_.tag2face) out.push_back(kv.first);
  return out;
}

std::vector<Index> MappedGeometry::curves() const {
  std::vector<Index> out;
  for (const auto& kv : curve_map_) out.push_back(kv.first);
  return out;
}

Projection MappedGeometry::project_surface(Index tag, const Vec3& p, const Vec3* guess) const {
  auto it = mapping_.tag2face.find(tag);
  if (it == mapping_.tag2face.end()) return {};
  return cad_.project_surface(it->second, p, guess);
}

Projection MappedGeometry::project_curve(Index tag, const Vec3& p, const Vec3* guess) const {
  auto it = curve_map_.find(tag);
  if (it == curve_map_.end()) return {};
  return cad_.project_curve(it->second, p, guess);
}

}  // namespace lamina::geom
