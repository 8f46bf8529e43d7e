// Property test of the reinsertion operator: 10,000 random moves with a
// fixed seed on a 50k-tet box, mixing interior moves (up to ~2 cells, so many
// cavities enlarge and swallow vertices), slides on the plane z = 0 (surface
// tag 5) and slides along the ridge x = 0, z = 0 (tags 1 and 5).
//
// After every call:
//  - Applied: a local validity check of the changed region (orientation of
//    the new tets by exact sign, symmetric adjacency of the new tets and of
//    the old neighbours of the removed ones, every boundary triangle linked
//    both ways to a matching outward face, vert2tet of the touched vertices),
//    the moved vertex at its target, the total volume conserved (the domain
//    never changes shape: all moves keep the box), and for interior moves the
//    boundary (multiset of triangles with tags) unchanged; for slides, the
//    area of the planes z = 0 and x = 0 still exactly 1 and their vertices in
//    their plane.
//  - Declined: the mesh is bit-identical (every array compared).
// A full check_mesh runs every 500 calls (the end of a round, see below).
#include "operators/reinsert.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/predicates.hpp"

using namespace lamina;

namespace {

constexpr int kNx = 22, kNy = 22, kNz = 21;  // 6 * 22 * 22 * 21 = 60,984 tets
constexpr double kH = 1.0 / 22;              // cell size (x, y); z is 1/21
constexpr int kCalls = 10000;
constexpr int kCallsPerRound = 500;          // a full check_mesh after each

enum class Kind { Interior = 0, Surface = 1, Ridge = 2 };
const char* kind_name(Kind k) {
  static const char* names[] = {"interior", "surface", "ridge"};
  return names[static_cast<int>(k)];
}

double total_volume(const Mesh& m) {
  double v = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t)) v += tet_volume(m, t);
  return v;
}

// Every array of the mesh, compared exactly; the first difference is named.
std::string difference(const Mesh& a, const Mesh& b) {
  if (a.vert2coords != b.vert2coords) return "vert2coords";
  if (a.vert2ref != b.vert2ref) return "vert2ref";
  if (a.vert2class != b.vert2class) return "vert2class";
  if (a.vert2tet != b.vert2tet) return "vert2tet";
  if (a.tet2verts != b.tet2verts) return "tet2verts";
  if (a.tet2tets != b.tet2tets) return "tet2tets";
  if (a.tet2tag != b.tet2tag) return "tet2tag";
  if (a.tri2verts != b.tri2verts) return "tri2verts";
  if (a.tri2tag != b.tri2tag) return "tri2tag";
  if (a.tri2face != b.tri2face) return "tri2face";
  if (a.edge2verts != b.edge2verts || a.edge2tag != b.edge2tag) return "edges";
  if (a.hybrids.size() != b.hybrids.size()) return "hybrids";
  if (a.free_tets() != b.free_tets()) return "free_tets";
  return {};
}

std::array<Index, 3> sorted3(std::array<Index, 3> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// Boundary triangles as a sorted multiset of (sorted vertex triple, tag).
std::vector<std::array<Index, 4>> boundary_of(const Mesh& m) {
  std::vector<std::array<Index, 4>> out;
  for (Index k = 0; k < m.num_tris(); ++k) {
    auto s = sorted3({m.tri(k)[0], m.tri(k)[1], m.tri(k)[2]});
    out.push_back({s[0], s[1], s[2], m.tri2tag[k]});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Order-independent hash of the boundary multiset (cheap, every call).
std::uint64_t boundary_hash(const Mesh& m) {
  std::uint64_t h = 0;
  for (Index k = 0; k < m.num_tris(); ++k) {
    auto s = sorted3({m.tri(k)[0], m.tri(k)[1], m.tri(k)[2]});
    std::uint64_t x = 0x9E3779B97F4A7C15ULL;
    for (Index v : {s[0], s[1], s[2], m.tri2tag[k]}) x = (x ^ static_cast<std::uint32_t>(v)) * 0x100000001B3ULL;
    h += x ^ (x >> 29);
  }
  return h;
}

// --- the local validator -------------------------------------------------

// Links of live tet t: positive, each face linked to a live tet that links
// back through the same vertex set, or to a triangle with the same
// vertices, outward, that links back. Appends problems to out.
void check_tet(const Mesh& m, Index t, std::ostringstream& out) {
  if (!m.tet_alive(t)) {
    out << "tet " << t << " is dead; ";
    return;
  }
  if (tet_orientation(m, t) <= 0) out << "tet " << t << " not positive; ";
  for (int i = 0; i < 4; ++i) {
    const FaceLink l = m.mirror(t, i);
    const auto face = m.face_verts(t, i);
    if (link_is_tet(l)) {
      const Index n = link_tet(l);
      if (n >= m.num_tet_slots() || !m.tet_alive(n)) {
        out << "tet " << t << " face " << i << " links dead tet " << n << "; ";
      } else if (m.mirror(n, link_face(l)) != link_tet_face(t, i)) {
        out << "tet " << t << " face " << i << " link to " << n << " not symmetric; ";
      } else if (sorted3(m.face_verts(n, link_face(l))) != sorted3(face)) {
        out << "tet " << t << " face " << i << " vertices differ across the link; ";
      }
    } else if (link_is_tri(l)) {
      const Index k = link_tri_index(l);
      if (k >= m.num_tris() || m.tri2face[k] != link_tet_face(t, i)) {
        out << "tet " << t << " face " << i << " triangle " << k << " does not link back; ";
        continue;
      }
      const Index* v = m.tri(k);
      // Same cyclic order as the outward face.
      bool same = false;
      for (int r = 0; r < 3; ++r)
        same |= v[0] == face[r] && v[1] == face[(r + 1) % 3] && v[2] == face[(r + 2) % 3];
      if (!same) out << "tet " << t << " face " << i << " triangle " << k << " differs or is inward; ";
    } else {
      out << "tet " << t << " face " << i << " unlinked; ";
    }
  }
}

// Every triangle links to a live tet face that links back (triangles are
// renumbered by remove_tri, so all of them are checked: ~5k, cheap).
void check_tri_links(const Mesh& m, std::ostringstream& out) {
  for (Index k = 0; k < m.num_tris(); ++k) {
    const FaceLink f = m.tri2face[k];
    if (!link_is_tet(f) || link_tet(f) >= m.num_tet_slots() || !m.tet_alive(link_tet(f)) ||
        m.tet2tets[f] != link_tri(k))
      out << "triangle " << k << " not linked both ways; ";
  }
}

// The changed region after an Applied call: the new tets are the balls of
// the moved vertex and of any new (Steiner) vertex; the removed tets are
// the slots that were alive before and are now dead or reused.
struct Change {
  std::vector<Index> added, removed;
};

Change changed_tets(const Mesh& before, const Mesh& m, Index p) {
  Change c;
  std::vector<Index> centres{p};
  for (Index v = before.num_verts(); v < m.num_verts(); ++v)
    if (m.vert_alive(v) && m.vert2tet[v] != kInvalid) centres.push_back(v);
  for (Index v : centres) {
    std::vector<Index> b = m.ball(v);
    c.added.insert(c.added.end(), b.begin(), b.end());
  }
  std::sort(c.added.begin(), c.added.end());
  c.added.erase(std::unique(c.added.begin(), c.added.end()), c.added.end());
  for (Index t : c.added)
    if (t < before.num_tet_slots() && before.tet_alive(t)) c.removed.push_back(t);
  for (Index t : m.free_tets())
    if (t < before.num_tet_slots() && before.tet_alive(t)) c.removed.push_back(t);
  return c;
}

std::string local_problems(const Mesh& before, const Mesh& m, Index p, const Change& c) {
  std::ostringstream out;
  for (Index t : c.added) check_tet(m, t, out);
  // Old neighbours of removed tets that survived: their links must be right.
  for (Index r : c.removed)
    for (int i = 0; i < 4; ++i) {
      const FaceLink l = before.mirror(r, i);
      if (!link_is_tet(l)) continue;
      const Index n = link_tet(l);
      if (m.tet_alive(n) && !std::binary_search(c.added.begin(), c.added.end(), n)) check_tet(m, n, out);
    }
  check_tri_links(m, out);
  // vert2tet of every vertex of the new tets.
  for (Index t : c.added)
    for (int i = 0; i < 4; ++i) {
      const Index v = m.tet(t)[i];
      const Index s = m.vert2tet[v];
      if (s == kInvalid || !m.tet_alive(s) || m.local_vertex(s, v) < 0) out << "vert2tet of " << v << " wrong; ";
    }
  if (c.added.empty()) out << "the moved vertex " << p << " has an empty ball; ";
  return out.str();
}

// Volume of the new tets minus that of the removed ones.
double volume_change(const Mesh& before, const Mesh& m, const Change& c) {
  double d = 0;
  for (Index t : c.added) d += tet_volume(m, t);
  for (Index t : c.removed) d -= tet_volume(before, t);
  return d;
}

// Area of the triangles of one tag (projected on the plane of `axis`) and
// whether all their vertices have coordinate `axis` == 0.
struct PlaneReport {
  double area = 0;
  bool flat = true;
};
PlaneReport plane_report(const Mesh& m, Index tag, int axis) {
  PlaneReport r;
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (m.tri2tag[k] != tag) continue;
    const Vec3 a = m.point(m.tri(k)[0]), b = m.point(m.tri(k)[1]), c = m.point(m.tri(k)[2]);
    r.area += 0.5 * std::abs((b[u] - a[u]) * (c[w] - a[w]) - (b[w] - a[w]) * (c[u] - a[u]));
    r.flat = r.flat && a[axis] == 0 && b[axis] == 0 && c[axis] == 0;
  }
  return r;
}

// --- choosing moves ------------------------------------------------------

bool strictly_inside(double x) { return x > 0 && x < 1; }

// The kind of vertex v from its coordinates (every boundary triangle lies on
// a box plane and every move keeps its vertex on its planes), or false when
// it is dead or on a face/ridge this test does not move.
bool classify(const Mesh& m, Index v, Kind& kind) {
  if (!m.vert_alive(v) || m.vert2tet[v] == kInvalid) return false;
  const Vec3 q = m.point(v);
  if (strictly_inside(q[0]) && strictly_inside(q[1]) && strictly_inside(q[2])) {
    kind = Kind::Interior;
    return true;
  }
  if (q[2] == 0 && strictly_inside(q[0]) && strictly_inside(q[1])) {
    kind = Kind::Surface;
    return true;
  }
  if (q[2] == 0 && q[0] == 0 && strictly_inside(q[1])) {
    kind = Kind::Ridge;
    return true;
  }
  return false;
}

struct Move {
  Index vertex = kInvalid;
  Kind kind = Kind::Interior;
  Vec3 target{};
  MoveConstraint constraint;
};

class MovePicker {
 public:
  MovePicker(const Mesh& m, std::uint64_t seed) : rng_(seed) {
    for (Index v = 0; v < m.num_verts(); ++v) {
      Kind k;
      if (classify(m, v, k)) lists_[static_cast<int>(k)].push_back(v);
    }
    seen_verts_ = m.num_verts();
  }
  Index candidates(Kind k) const { return static_cast<Index>(lists_[static_cast<int>(k)].size()); }

  // 60% interior, 32% surface, 8% ridge (interior when a list ran dry).
  Move next(const Mesh& m) {
    for (; seen_verts_ < m.num_verts(); ++seen_verts_) {  // Steiner points
      Kind k;
      if (classify(m, seen_verts_, k)) lists_[static_cast<int>(k)].push_back(seen_verts_);
    }
    const double u = uniform(0, 1);
    Move mv;
    mv.kind = u < 0.60 ? Kind::Interior : u < 0.92 ? Kind::Surface : Kind::Ridge;
    mv.vertex = draw(m, mv.kind);
    if (mv.vertex == kInvalid) {
      mv.kind = Kind::Interior;
      mv.vertex = draw(m, mv.kind);
    }
    target(m, mv);
    return mv;
  }

 private:
  // A random vertex still of kind k (swallowed vertices leave the list).
  Index draw(const Mesh& m, Kind want) {
    std::vector<Index>& list = lists_[static_cast<int>(want)];
    while (!list.empty()) {
      const std::size_t i = static_cast<std::size_t>(uniform(0, 1) * list.size()) % list.size();
      Kind k;
      if (classify(m, list[i], k) && k == want) return list[i];
      list[i] = list.back();
      list.pop_back();
    }
    return kInvalid;
  }
  void target(const Mesh& m, Move& mv) {
    const Vec3 p = m.point(mv.vertex);
    mv.target = p;
    if (mv.kind == Kind::Interior) {
      const Vec3 d = in_ball();
      for (int i = 0; i < 3; ++i) mv.target[i] += 2 * kH * d[i];  // may leave the box: must decline
    } else if (mv.kind == Kind::Surface) {
      const Vec3 d = in_disc();
      for (int i = 0; i < 2; ++i) mv.target[i] = std::clamp(p[i] + 2 * kH * d[i], 0.25 * kH, 1 - 0.25 * kH);
      mv.target[2] = 0;
      mv.constraint = MoveConstraint::surface(5);
    } else {
      mv.target[1] = std::clamp(p[1] + uniform(-2 * kH, 2 * kH), 0.25 * kH, 1 - 0.25 * kH);
      mv.constraint = MoveConstraint::ridge(1, 5);
    }
  }

 private:
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  Vec3 in_ball() {
    for (;;) {
      Vec3 d{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= 1) return d;
    }
  }
  Vec3 in_disc() {
    for (;;) {
      Vec3 d{uniform(-1, 1), uniform(-1, 1), 0};
      if (d[0] * d[0] + d[1] * d[1] <= 1) return d;
    }
  }
  std::mt19937_64 rng_;
  std::vector<Index> lists_[3];
  Index seen_verts_ = 0;
};

// --- the run -------------------------------------------------------------

struct Tally {
  StatusCounts by_kind[3];
};

std::string describe(int call, const Move& mv, Status s) {
  std::ostringstream o;
  o.precision(17);
  o << "call " << call << ": " << kind_name(mv.kind) << " move of vertex " << mv.vertex << " to (" << mv.target[0]
    << ", " << mv.target[1] << ", " << mv.target[2] << ") -> " << to_string(s);
  return o.str();
}

// The checks of one Applied call. Returns false (after reporting) on failure.
bool check_applied(const Mesh& before, const Mesh& m, const Move& mv, const std::string& what, double volume) {
  const Change c = changed_tets(before, m, mv.vertex);
  const std::string problems = local_problems(before, m, mv.vertex, c);
  EXPECT_TRUE(problems.empty()) << what << ": " << problems;
  EXPECT_EQ(m.point(mv.vertex), mv.target) << what;
  EXPECT_LE(std::abs(volume_change(before, m, c)), 1e-12 * volume) << what;
  if (mv.kind == Kind::Interior) {
    EXPECT_EQ(m.num_tris(), before.num_tris()) << what;
    EXPECT_EQ(boundary_hash(m), boundary_hash(before)) << what << ": the boundary changed";
  } else {
    const PlaneReport z0 = plane_report(m, 5, 2);
    EXPECT_NEAR(z0.area, 1.0, 1e-12) << what;
    EXPECT_TRUE(z0.flat) << what << ": a vertex of z = 0 left the plane";
    if (mv.kind == Kind::Ridge) {
      const PlaneReport x0 = plane_report(m, 1, 0);
      EXPECT_NEAR(x0.area, 1.0, 1e-12) << what;
      EXPECT_TRUE(x0.flat) << what << ": a vertex of x = 0 left the plane";
    }
  }
  return problems.empty() && !::testing::Test::HasFailure();
}

void full_check(const Mesh& m, double volume0, int call) {
  const ValidityReport r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << "after call " << call << ": " << r.summary();
  EXPECT_NEAR(total_volume(m), volume0, 1e-12 * volume0) << "after call " << call;
}

void print_report(const Tally& tally, const Reinserter& r, const Mesh& m) {
  std::cout << "[ property ] mesh now " << m.num_live_tets() << " tets, " << m.num_tris() << " boundary triangles\n";
  for (int k = 0; k < 3; ++k)
    std::cout << "[ property ] " << kind_name(static_cast<Kind>(k)) << ": " << tally.by_kind[k].summary() << "\n";
  const ReinsertStats& s = r.stats();
  std::cout << "[ property ] all: " << s.status.summary() << "; applied fraction "
            << static_cast<double>(s.status[Status::Applied]) / static_cast<double>(s.status.total())
            << "; enlargements " << s.enlargements << ", removed vertices " << s.removed_vertices
            << ", Steiner points " << s.steiner_points << "\n[ property ] cavity sizes (log2 bins):";
  for (std::size_t b = 0; b < s.cavity_log2.size(); ++b)
    std::cout << " [" << (1 << b) << "," << (2 << b) << "):" << s.cavity_log2[b];
  std::cout << std::endl;
}

}  // namespace

// The calls run in rounds on a fresh copy of the box: the operator swallows
// vertices (about one per applied move here), so one unbroken run of 10,000
// moves collapses the 50k-tet box to a few thousand tets with no interior
// vertex left. Each round ends on more than 50k tets (asserted).
TEST(ReinsertProperty, TenThousandRandomMovesKeepTheMeshValid) {
  const Mesh pristine = generate_box(kNx, kNy, kNz, {0, 0, 0}, {1, 1, 1});
  ASSERT_GE(pristine.num_live_tets(), 50000);
  ASSERT_TRUE(check_mesh(pristine).ok());
  const double volume0 = total_volume(pristine);
  const auto boundary0 = boundary_of(pristine);
  Mesh m = pristine;
  Reinserter r(m);
  Tally tally;
  Mesh before;
  std::int64_t interior_applied = 0;
  Index smallest = pristine.num_live_tets();
  for (int round = 0; round < kCalls / kCallsPerRound; ++round) {
    m = pristine;
    MovePicker picker(m, 20240611 + round);
    ASSERT_GT(picker.candidates(Kind::Surface), 300);
    ASSERT_GT(picker.candidates(Kind::Ridge), 15);
    for (int k = 1; k <= kCallsPerRound; ++k) {
      const int call = round * kCallsPerRound + k;
      const Move mv = picker.next(m);
      ASSERT_NE(mv.vertex, kInvalid) << "call " << call << ": no movable vertex left";
      before = m;
      const Status s = r.move(mv.vertex, mv.target, mv.constraint);
      tally.by_kind[static_cast<int>(mv.kind)].add(s);
      const std::string what = describe(call, mv, s);
      if (s == Status::Applied) {
        ASSERT_TRUE(check_applied(before, m, mv, what, volume0));
        interior_applied += mv.kind == Kind::Interior;
      } else {
        const std::string diff = difference(before, m);
        ASSERT_TRUE(diff.empty()) << what << ": a declined move changed " << diff;
      }
    }
    full_check(m, volume0, (round + 1) * kCallsPerRound);
    ASSERT_FALSE(HasFailure());
    // Tags 2, 3, 4, 6 are never touched by a move.
    auto untouched = [](std::vector<std::array<Index, 4>> b) {
      b.erase(std::remove_if(b.begin(), b.end(), [](const auto& e) { return e[3] == 1 || e[3] == 5; }), b.end());
      return b;
    };
    EXPECT_EQ(untouched(boundary_of(m)), untouched(boundary0));
    smallest = std::min(smallest, m.num_live_tets());
    std::cout << "[ property ] round " << round << ": " << m.num_live_tets() << " tets left; all so far "
              << r.stats().status.summary() << std::endl;
  }
  print_report(tally, r, m);
  EXPECT_GE(smallest, 50000) << "every move ran on a mesh of at least 50k tets";

  // The test exercised the operator: most moves applied, in every kind, and
  // many cavities grew beyond the ball and swallowed vertices.
  const ReinsertStats& st = r.stats();
  EXPECT_EQ(st.status.total(), kCalls);
  EXPECT_GT(st.status[Status::Applied], kCalls / 2);
  for (int k = 0; k < 3; ++k)
    EXPECT_GT(tally.by_kind[k][Status::Applied], tally.by_kind[k].total() / 4) << kind_name(static_cast<Kind>(k));
  EXPECT_GT(st.enlargements, interior_applied);
  EXPECT_GT(st.removed_vertices, 100);
  EXPECT_EQ(st.status[Status::InvalidInput], 0);
}
