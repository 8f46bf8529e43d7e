#include "layers/features.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "base/error.hpp"
#include "base/json.hpp"
#include "layers/normals.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One directed edge of a face: (lo, hi) sorted, plus whether the face runs lo->hi.
struct HalfEdge {
  Index lo, hi, face;
  bool forward;
  bool operator<(const HalfEdge& o) const {
    return lo != o.lo ? lo < o.lo : hi != o.hi ? hi < o.hi : face < o.face;
  }
};

std::vector<Vec3> face_normals(const Mesh& m, const InterfaceSurface& s) {
  std::vector<Vec3> out(s.faces.size());
  for (std::size_t f = 0; f < s.faces.size(); ++f) {
    const auto& fv = s.faces[f];
    for (int i = 0; i < 3; ++i)
      if (fv[i] < 0 || fv[i] >= m.num_verts())
        throw_error("interface surface: face ", f, ": vertex ", fv[i], " out of range [0, ", m.num_verts(), ")");
    if (fv[0] == fv[1] || fv[1] == fv[2] || fv[0] == fv[2])
      throw_error("interface surface: face ", f, ": repeated vertex (", fv[0], ", ", fv[1], ", ", fv[2], ")");
    const Vec3 p = m.point(fv[0]);
    const Vec3 c = cross(sub(m.point(fv[1]), p), sub(m.point(fv[2]), p));
    const double len = norm(c);
    if (!(len > 0))
      throw_error("interface surface: face ", f, " (", fv[0], ", ", fv[1], ", ", fv[2], "): zero area");
    out[f] = {c[0] / len, c[1] / len, c[2] / len};
  }
  return out;
}

std::vector<HalfEdge> sorted_half_edges(const InterfaceSurface& s) {
  std::vector<HalfEdge> he;
  he.reserve(3 * s.faces.size());
  for (std::size_t f = 0; f < s.faces.size(); ++f)
    for (int i = 0; i < 3; ++i) {
      const Index a = s.faces[f][i], b = s.faces[f][(i + 1) % 3];
      he.push_back({std::min(a, b), std::max(a, b), static_cast<Index>(f), a < b});
    }
  std::sort(he.begin(), he.end());
  return he;
}

Index tag_of(const InterfaceSurface& s, Index f) { return s.face2tag.empty() ? 0 : s.face2tag[f]; }

// Classifies the manifold edge shared by faces f1 (running a->b) and f2.
Ridge make_ridge(const Mesh& m, const std::vector<Vec3>& n, Index a, Index b, Index f1, Index f2) {
  Ridge r;
  r.a = a;
  r.b = b;
  r.faces = {f1, f2};
  Vec3 t = sub(m.point(b), m.point(a));
  const double len = norm(t);
  for (double& x : t) x /= len;
  r.turn_deg = std::atan2(dot(cross(n[f1], n[f2]), t), dot(n[f1], n[f2])) * 180.0 / kPi;
  r.volume_angle_deg = 180.0 + r.turn_deg;
  return r;
}

struct EdgeScan {
  std::vector<Ridge> ridges;
  std::vector<std::array<Index, 2>> border, nonmanifold;
  Index edges = 0;
};

EdgeScan scan_edges(const Mesh& m, const InterfaceSurface& s, const std::vector<Vec3>& n, const FeatureOptions& o) {
  const std::vector<HalfEdge> he = sorted_half_edges(s);
  EdgeScan out;
  for (std::size_t i = 0; i < he.size();) {
    std::size_t j = i;
    while (j < he.size() && he[j].lo == he[i].lo && he[j].hi == he[i].hi) ++j;
    ++out.edges;
    const std::array<Index, 2> e{he[i].lo, he[i].hi};
    if (j - i == 1) {
      out.border.push_back(e);
    } else if (j - i > 2) {
      out.nonmanifold.push_back(e);
    } else {
      const HalfEdge& h1 = he[i];
      const HalfEdge& h2 = he[i + 1];
      if (h1.forward == h2.forward)
        throw_error("interface surface: faces ", h1.face, " and ", h2.face, " both run edge (", h1.lo, ", ", h1.hi,
                    ") the same way: inconsistent orientation");
      const Index a = h1.forward ? h1.lo : h1.hi;
      const Index b = h1.forward ? h1.hi : h1.lo;
      Ridge r = make_ridge(m, n, a, b, h1.face, h2.face);
      r.tag_border = tag_of(s, h1.face) != tag_of(s, h2.face);
      const double turn = std::abs(r.turn_deg);
      if (r.tag_border || turn > o.feature_angle_deg) {
        r.kind = turn < o.flat_angle_deg ? RidgeKind::Flat : r.turn_deg > 0 ? RidgeKind::Convex : RidgeKind::Concave;
        out.ridges.push_back(r);
      }
    }
    i = j;
  }
  return out;
}

// Index of mesh vertex v in the sorted vertex list.
std::size_t slot(const std::vector<FeatureVertex>& vs, Index v) {
  return static_cast<std::size_t>(
      std::lower_bound(vs.begin(), vs.end(), v, [](const FeatureVertex& f, Index x) { return f.vert < x; }) -
      vs.begin());
}

// Kink at a vertex with exactly two ridges: 180 deg minus the angle between them.
double kink_deg(const Mesh& m, Index v, const std::vector<Index>& others) {
  const Vec3 d1 = sub(m.point(others[0]), m.point(v));
  const Vec3 d2 = sub(m.point(others[1]), m.point(v));
  const double c = std::clamp(dot(d1, d2) / (norm(d1) * norm(d2)), -1.0, 1.0);
  return 180.0 - std::acos(c) * 180.0 / kPi;
}

void classify_vertices(const Mesh& m, const InterfaceSurface& s, const std::vector<Vec3>& n, const EdgeScan& e,
                       const FeatureOptions& o, std::vector<FeatureVertex>& vs) {
  std::set<Index> ids;
  for (const auto& f : s.faces) ids.insert(f.begin(), f.end());
  vs.clear();
  for (Index v : ids) vs.push_back(FeatureVertex{v});
  std::vector<std::vector<Vec3>> vert2normals(vs.size());
  for (std::size_t f = 0; f < s.faces.size(); ++f)
    for (Index v : s.faces[f]) vert2normals[slot(vs, v)].push_back(n[f]);
  std::vector<std::vector<Index>> vert2ridge_nbrs(vs.size());
  for (const Ridge& r : e.ridges)
    for (int k = 0; k < 2; ++k) {
      const std::size_t i = slot(vs, k == 0 ? r.a : r.b);
      int& count = r.kind == RidgeKind::Convex ? vs[i].convex : r.kind == RidgeKind::Concave ? vs[i].concave : vs[i].flat;
      ++count;
      vert2ridge_nbrs[i].push_back(k == 0 ? r.b : r.a);
    }
  for (const auto& b : e.border)
    for (Index v : b) ++vs[slot(vs, v)].border;
  for (const auto& b : e.nonmanifold)
    for (Index v : b) ++vs[slot(vs, v)].nonmanifold;
  for (std::size_t i = 0; i < vs.size(); ++i) {
    FeatureVertex& fv = vs[i];
    fv.faces = static_cast<int>(vert2normals[i].size());
    fv.ridge = fv.ridges() > 0;
    const int kinds = (fv.convex > 0) + (fv.concave > 0);
    fv.corner = fv.nonmanifold > 0 || (fv.ridge && fv.ridges() != 2) || kinds > 1 ||
                (fv.ridges() == 2 && kink_deg(m, fv.vert, vert2ridge_nbrs[i]) > o.feature_angle_deg);
    const MostNormal mn = most_normal(vert2normals[i].data(), fv.faces);
    fv.saddle = !mn.ok;
    fv.visibility = mn.ok ? mn.visibility : 0.0;
  }
}

// Walks from ridge r0 leaving vertex `from` until a corner or back to the start.
RidgeLine walk_line(const std::vector<Ridge>& ridges, const std::vector<FeatureVertex>& vs,
                    const std::vector<std::vector<Index>>& slot2ridges, Index r0, Index from,
                    std::vector<char>& used) {
  RidgeLine line;
  line.kind = ridges[r0].kind;
  line.min_turn_deg = line.max_turn_deg = ridges[r0].turn_deg;
  line.verts.push_back(from);
  Index r = r0, v = from;
  while (true) {
    used[r] = 1;
    line.min_turn_deg = std::min(line.min_turn_deg, ridges[r].turn_deg);
    line.max_turn_deg = std::max(line.max_turn_deg, ridges[r].turn_deg);
    v = ridges[r].a == v ? ridges[r].b : ridges[r].a;
    const std::size_t i = slot(vs, v);
    if (v == from) {
      line.closed = true;
      return line;
    }
    line.verts.push_back(v);
    if (vs[i].corner) return line;
    Index next = kInvalid;
    for (Index q : slot2ridges[i])
      if (!used[q]) next = q;
    if (next == kInvalid) return line;
    r = next;
  }
}

std::vector<RidgeLine> chain_lines(const std::vector<Ridge>& ridges, const std::vector<FeatureVertex>& vs) {
  std::vector<std::vector<Index>> slot2ridges(vs.size());
  for (std::size_t r = 0; r < ridges.size(); ++r) {
    slot2ridges[slot(vs, ridges[r].a)].push_back(static_cast<Index>(r));
    slot2ridges[slot(vs, ridges[r].b)].push_back(static_cast<Index>(r));
  }
  std::vector<char> used(ridges.size(), 0);
  std::vector<RidgeLine> lines;
  for (std::size_t i = 0; i < vs.size(); ++i)
    if (vs[i].corner)
      for (Index r : slot2ridges[i])
        if (!used[r]) lines.push_back(walk_line(ridges, vs, slot2ridges, r, vs[i].vert, used));
  for (std::size_t r = 0; r < ridges.size(); ++r)  // closed loops without a corner
    if (!used[r]) lines.push_back(walk_line(ridges, vs, slot2ridges, static_cast<Index>(r), ridges[r].a, used));
  return lines;
}

}  // namespace

const char* to_string(RidgeKind k) {
  switch (k) {
    case RidgeKind::Convex: return "convex";
    case RidgeKind::Concave: return "concave";
    case RidgeKind::Flat: return "flat";
  }
  return "?";
}

InterfaceSurface wall_interface(const Mesh& m, const std::vector<Index>& wall_tags) {
  InterfaceSurface s;
  std::map<Index, Index> tag2count;
  for (Index t : wall_tags) tag2count[t] = 0;
  for (Index k = 0; k < m.num_tris(); ++k) {
    auto it = tag2count.find(m.tri2tag[k]);
    if (it == tag2count.end()) continue;
    ++it->second;
    const Index* tv = m.tri(k);
    s.faces.push_back({tv[0], tv[2], tv[1]});  // outward of the domain -> into it
    s.face2tag.push_back(m.tri2tag[k]);
  }
  for (const auto& [tag, count] : tag2count)
    if (count == 0) throw_error("wall_interface: surface tag ", tag, " has no boundary triangle");
  return s;
}

FeatureReport detect_features(const Mesh& m, const InterfaceSurface& s, const FeatureOptions& o) {
  if (!s.face2tag.empty() && s.face2tag.size() != s.faces.size())
    throw_error("interface surface: ", s.face2tag.size(), " tags for ", s.faces.size(), " faces");
  FeatureReport r;
  r.options = o;
  r.faces = static_cast<Index>(s.faces.size());
  const std::vector<Vec3> n = face_normals(m, s);
  EdgeScan e = scan_edges(m, s, n, o);
  r.edges = e.edges;
  classify_vertices(m, s, n, e, o, r.vertices);
  r.ridges = std::move(e.ridges);
  r.lines = chain_lines(r.ridges, r.vertices);
  r.border_edges = std::move(e.border);
  r.nonmanifold_edges = std::move(e.nonmanifold);
  return r;
}

Index FeatureReport::count_ridges(RidgeKind k) const {
  return static_cast<Index>(std::count_if(ridges.begin(), ridges.end(), [k](const Ridge& r) { return r.kind == k; }));
}

Index FeatureReport::count_lines(RidgeKind k) const {
  return static_cast<Index>(std::count_if(lines.begin(), lines.end(), [k](const RidgeLine& l) { return l.kind == k; }));
}

namespace {
template <typename Pred>
Index count_verts(const std::vector<FeatureVertex>& vs, Pred p) {
  return static_cast<Index>(std::count_if(vs.begin(), vs.end(), p));
}
}  // namespace

Index FeatureReport::count_ridge_verts() const {
  return count_verts(vertices, [](const FeatureVertex& v) { return v.ridge; });
}
Index FeatureReport::count_corners() const {
  return count_verts(vertices, [](const FeatureVertex& v) { return v.corner; });
}
Index FeatureReport::count_convex_corners() const {
  return count_verts(vertices, [](const FeatureVertex& v) { return v.corner && v.convex > 0 && v.concave == 0; });
}
Index FeatureReport::count_concave_corners() const {
  return count_verts(vertices, [](const FeatureVertex& v) { return v.corner && v.concave > 0 && v.convex == 0; });
}
Index FeatureReport::count_mixed_corners() const {
  return count_verts(vertices, [](const FeatureVertex& v) { return v.corner && v.concave > 0 && v.convex > 0; });
}
Index FeatureReport::count_saddles() const {
  return count_verts(vertices, [](const FeatureVertex& v) { return v.saddle; });
}

std::vector<Index> FeatureReport::saddle_verts() const {
  std::vector<Index> out;
  for (const FeatureVertex& v : vertices)
    if (v.saddle) out.push_back(v.vert);
  return out;
}

std::map<std::string, Index> FeatureReport::corner_patterns() const {
  std::map<std::string, Index> out;
  for (const FeatureVertex& v : vertices)
    if (v.corner) ++out[std::to_string(v.convex) + "x" + std::to_string(v.concave)];
  return out;
}

const FeatureVertex* FeatureReport::find(Index v) const {
  const std::size_t i = slot(vertices, v);
  return i < vertices.size() && vertices[i].vert == v ? &vertices[i] : nullptr;
}

namespace {

void write_point(JsonWriter& j, const Mesh& m, Index v) {
  const Vec3 p = m.point(v);
  j.key("xyz").begin_array().value(p[0]).value(p[1]).value(p[2]).end_array();
}

void write_vertex(JsonWriter& j, const Mesh& m, const FeatureVertex& v) {
  j.begin_object();
  j.key("vertex").value(static_cast<long>(v.vert));
  write_point(j, m, v.vert);
  j.key("faces").value(v.faces).key("convex").value(v.convex).key("concave").value(v.concave);
  j.key("flat").value(v.flat).key("border").value(v.border).key("nonmanifold").value(v.nonmanifold);
  j.key("saddle").value(v.saddle).key("visibility").value(v.visibility);
  j.end_object();
}

void write_counts(JsonWriter& j, const FeatureReport& r) {
  j.key("faces").value(static_cast<long>(r.faces)).key("edges").value(static_cast<long>(r.edges));
  j.key("vertices").value(static_cast<unsigned long>(r.vertices.size()));
  j.key("convex_ridges").value(static_cast<long>(r.count_ridges(RidgeKind::Convex)));
  j.key("concave_ridges").value(static_cast<long>(r.count_ridges(RidgeKind::Concave)));
  j.key("flat_ridges").value(static_cast<long>(r.count_ridges(RidgeKind::Flat)));
  j.key("convex_lines").value(static_cast<long>(r.count_lines(RidgeKind::Convex)));
  j.key("concave_lines").value(static_cast<long>(r.count_lines(RidgeKind::Concave)));
  j.key("flat_lines").value(static_cast<long>(r.count_lines(RidgeKind::Flat)));
  j.key("border_edges").value(static_cast<unsigned long>(r.border_edges.size()));
  j.key("nonmanifold_edges").value(static_cast<unsigned long>(r.nonmanifold_edges.size()));
  j.key("ridge_vertices").value(static_cast<long>(r.count_ridge_verts()));
  j.key("corners").value(static_cast<long>(r.count_corners()));
  j.key("convex_corners").value(static_cast<long>(r.count_convex_corners()));
  j.key("concave_corners").value(static_cast<long>(r.count_concave_corners()));
  j.key("mixed_corners").value(static_cast<long>(r.count_mixed_corners()));
  j.key("saddles").value(static_cast<long>(r.count_saddles()));
}

}  // namespace

void write_features_json(const Mesh& m, const FeatureReport& r, std::ostream& os) {
  JsonWriter j(os);
  j.begin_object();
  j.key("feature_angle_deg").value(r.options.feature_angle_deg);
  j.key("flat_angle_deg").value(r.options.flat_angle_deg);
  write_counts(j, r);
  j.key("corner_patterns_convex_x_concave").begin_object();
  for (const auto& [pattern, count] : r.corner_patterns()) j.key(pattern).value(static_cast<long>(count));
  j.end_object();
  j.key("ridge_lines").begin_array();
  for (const RidgeLine& l : r.lines) {
    j.begin_object().key("kind").value(to_string(l.kind)).key("closed").value(l.closed);
    j.key("edges").value(static_cast<unsigned long>(l.closed ? l.verts.size() : l.verts.size() - 1));
    j.key("min_turn_deg").value(l.min_turn_deg).key("max_turn_deg").value(l.max_turn_deg);
    j.key("vertices").begin_array();
    for (Index v : l.verts) j.value(static_cast<long>(v));
    j.end_array().end_object();
  }
  j.end_array();
  j.key("corner_vertices").begin_array();
  for (const FeatureVertex& v : r.vertices)
    if (v.corner) write_vertex(j, m, v);
  j.end_array();
  j.key("saddle_vertices").begin_array();
  for (const FeatureVertex& v : r.vertices)
    if (v.saddle) write_vertex(j, m, v);
  j.end_array();
  j.end_object();
}

}  // namespace lamina
