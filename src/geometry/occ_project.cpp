// OccGeometry internals: per-face / per-edge setup and projection.
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Geom2d_Curve.hxx>
#include <Poly_Triangulation.hxx>
#include <ShapeAnalysis_Curve.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>

#include <cmath>
#include <map>
#include <limits>

#include "geometry/closest.hpp"
#include "geometry/occ_detail.hpp"

namespace lamina::geom {
namespace {

Vec3 to_vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
gp_Pnt to_pnt(const Vec3& p) { return gp_Pnt(p[0], p[1], p[2]); }

void build_seeds(OccFace& f) {
  TopLoc_Location loc;
  Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(f.face, loc);
  if (tri.IsNull() || !tri->HasUVNodes() || tri->NbTriangles() == 0) return;
  const gp_Trsf trsf = loc.Transformation();
  const Index n = tri->NbTriangles();
  std::vector<Box> boxes(n);
  std::vector<std::array<int, 3>> corners(n);
  for (Index t = 0; t < n; ++t) {
    int a, b, c;
    tri->Triangle(t + 1).Get(a, b, c);
    corners[t] = {a, b, c};
    for (int j = 0; j < 3; ++j) {
      Vec3 x = to_vec(tri->Node(corners[t][j]).Transformed(trsf));
      for (int k = 0; k < 3; ++k) {
        boxes[t].lo[k] = j == 0 ? x[k] : std::min(boxes[t].lo[k], x[k]);
        boxes[t].hi[k] = j == 0 ? x[k] : std::max(boxes[t].hi[k], x[k]);
      }
    }
  }
  // Nodes on a free edge (an edge of one triangle) are on the boundary.
  std::map<std::pair<int, int>, int> edge2count;
  for (const auto& c : corners)
    for (int j = 0; j < 3; ++j) ++edge2count[{std::min(c[j], c[(j + 1) % 3]), std::max(c[j], c[(j + 1) % 3])}];
  std::vector<char> node2boundary(tri->NbNodes() + 1, 0);
  for (const auto& [e, count] : edge2count)
    if (count == 1) node2boundary[e.first] = node2boundary[e.second] = 1;
  f.bvh.build(boxes);
  f.slot2interior.resize(n);
  f.slot2coords.resize(9 * n);
  f.slot2uv.resize(6 * n);
  for (Index slot = 0; slot < n; ++slot) {
    const auto& c = corners[f.bvh.order()[slot]];
    f.slot2interior[slot] = !node2boundary[c[0]] && !node2boundary[c[1]] && !node2boundary[c[2]];
    for (int j = 0; j < 3; ++j) {
      Vec3 x = to_vec(tri->Node(c[j]).Transformed(trsf));
      gp_Pnt2d uv = tri->UVNode(c[j]);
      for (int k = 0; k < 3; ++k) f.slot2coords[9 * slot + 3 * j + k] = x[k];
      f.slot2uv[6 * slot + 2 * j] = uv.X();
      f.slot2uv[6 * slot + 2 * j + 1] = uv.Y();
    }
  }
}

}  // namespace

void init_edge(OccEdge& e, const TopoDS_Edge& edge) {
  e.edge = edge;
  e.reversed = edge.Orientation() == TopAbs_REVERSED;
  if (BRep_Tool::Degenerated(edge)) return;
  e.curve = BRep_Tool::Curve(edge, e.first, e.last);
}

void init_face(OccFace& f, const TopoDS_Face& face, const TopTools_IndexedMapOfShape& edge_map) {
  f.face = face;
  f.reversed = face.Orientation() == TopAbs_REVERSED;
  f.surface = BRep_Tool::Surface(face);
  f.analysis = new ShapeAnalysis_Surface(f.surface);
  f.classifier = std::make_unique<BRepTopAdaptor_FClass2d>(face, Precision::PConfusion());
  BRepTools::UVBounds(face, f.umin, f.umax, f.vmin, f.vmax);
  for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& e = TopoDS::Edge(ex.Current());
    f.edges.push_back({static_cast<Index>(edge_map.FindIndex(e) - 1), e});
  }
  build_seeds(f);
}

// uv of the closest point of the face's seeding triangulation.
Index OccGeometry::Impl::seed_uv(const OccFace& f, const Vec3& p, gp_Pnt2d& uv) const {
  double best2 = std::numeric_limits<double>::infinity(), best_bary[3] = {1, 0, 0};
  Index best = kInvalid;
  f.bvh.closest(p, best2, [&](Index slot) {
    double bary[3];
    Vec3 q = closest_on_triangle(p, &f.slot2coords[9 * slot], bary);
    Vec3 d = sub(p, q);
    if (dot(d, d) < best2 || best == kInvalid) {
      best2 = dot(d, d);
      best = slot;
      std::copy(bary, bary + 3, best_bary);
    }
  });
  if (best == kInvalid) return kInvalid;
  double u = 0, v = 0;
  for (int j = 0; j < 3; ++j) {
    u += best_bary[j] * f.slot2uv[6 * best + 2 * j];
    v += best_bary[j] * f.slot2uv[6 * best + 2 * j + 1];
  }
  uv.SetCoord(u, v);
  return best;
}

bool OccGeometry::Impl::inside_interior_slot(const OccFace& f, Index slot, const gp_Pnt2d& uv) {
  if (slot == kInvalid || !f.slot2interior[slot]) return false;
  const double* t = &f.slot2uv[6 * slot];
  auto side = [&](int i, int j) {
    return (t[2 * j] - t[2 * i]) * (uv.Y() - t[2 * i + 1]) - (t[2 * j + 1] - t[2 * i + 1]) * (uv.X() - t[2 * i]);
  };
  const double s0 = side(0, 1), s1 = side(1, 2), s2 = side(2, 0);
  return (s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0);
}

// Closest point on the face's boundary edges; uv from the edge's pcurve.
bool OccGeometry::Impl::project_boundary(const OccFace& f, const Vec3& p, gp_Pnt2d& uv, Vec3& q) const {
  ShapeAnalysis_Curve sac;
  const gp_Pnt P = to_pnt(p);
  double best = std::numeric_limits<double>::infinity(), best_param = 0;
  const OccFaceEdge* best_edge = nullptr;
  gp_Pnt best_point;
  for (const OccFaceEdge& fe : f.edges) {
    const OccEdge& e = edges[fe.edge];
    if (e.curve.IsNull()) continue;
    gp_Pnt proj;
    double param = 0;
    double d = sac.Project(e.curve, P, precision(), proj, param, e.first, e.last, Standard_False);
    if (d < best) {
      best = d, best_param = param, best_edge = &fe, best_point = proj;
    }
  }
  if (!best_edge) return false;
  // The 3D curve may lie off the surface by the edge's tolerance (up to
  // 2e-5 on the M6): take the point of the pcurve, which is on the surface.
  double pf, pl;
  Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(best_edge->oriented, f.face, pf, pl);
  if (!pc.IsNull() && BRep_Tool::SameParameter(best_edge->oriented))
    uv = pc->Value(best_param);
  else
    uv = f.analysis->NextValueOfUV(uv, best_point, precision());
  q = to_vec(f.surface->Value(uv.X(), uv.Y()));
  return true;
}

Projection OccGeometry::Impl::finish(const OccFace& f, const Vec3& p, const gp_Pnt2d& uv, const Vec3& q) const {
  Projection out;
  out.ok = true;
  out.point = q;
  out.distance = dist(p, q);
  f.last = uv;
  f.has_last = true;
  if (f.uv_cache.size() >= OccFace::kMaxCache) f.uv_cache.clear();
  f.uv_cache[uv_key(q)] = uv;
  double u = uv.X(), v = uv.Y();
  for (int attempt = 0; attempt < 3; ++attempt) {
    GeomLProp_SLProps props(f.surface, u, v, 1, Precision::Confusion());
    if (props.IsNormalDefined()) {
      gp_Dir n = props.Normal();
      double s = f.reversed ? -1.0 : 1.0;
      out.direction = {s * n.X(), s * n.Y(), s * n.Z()};
      return out;
    }
    // Singular point (a pole): step toward the middle of the face's uv box.
    u += 1e-6 * (0.5 * (f.umin + f.umax) - u) * (attempt + 1);
    v += 1e-6 * (0.5 * (f.vmin + f.vmax) - v) * (attempt + 1);
  }
  return out;  // normal undefined: ok with a zero direction
}

Projection OccGeometry::Impl::project_face(const OccFace& f, const Vec3& p, const Vec3* guess) const {
  const gp_Pnt P = to_pnt(p);
  const double tol = Precision::Confusion();
  gp_Pnt2d uv;
  bool have = false;
  if (guess) {
    auto it = f.uv_cache.find(uv_key(*guess));
    if (it != f.uv_cache.end()) {
      uv = f.analysis->NextValueOfUV(it->second, P, precision());
      // The guess is on the face: the answer is no farther than it.
      have = f.surface->Value(uv.X(), uv.Y()).Distance(P) <= dist(p, *guess) * (1 + 1e-9) + tol;
    }
  }
  Index slot = kInvalid;
  if (!have) {
    slot = seed_uv(f, p, uv);
    if (slot != kInvalid)
      uv = f.analysis->NextValueOfUV(uv, P, precision());
    else
      uv = f.analysis->ValueOfUV(P, precision());
  }
  if (inside_interior_slot(f, slot, uv) || f.classifier->Perform(uv) != TopAbs_OUT) return finish(f, p, uv, to_vec(f.surface->Value(uv.X(), uv.Y())));
  Vec3 q;
  if (project_boundary(f, p, uv, q)) return finish(f, p, uv, q);
  // Last resort: the distance solver on the whole face.
  TopoDS_Vertex vtx = BRepBuilderAPI_MakeVertex(P).Vertex();
  BRepExtrema_DistShapeShape dss(vtx, f.face);
  if (!dss.IsDone() || dss.NbSolution() == 0) return {};
  if (dss.SupportTypeShape2(1) == BRepExtrema_IsInFace) {
    double u, v;
    dss.ParOnFaceS2(1, u, v);
    uv.SetCoord(u, v);
  }
  return finish(f, p, uv, to_vec(dss.PointOnShape2(1)));
}

Projection OccGeometry::Impl::project_edge(const OccEdge& e, const Vec3& p, const Vec3* guess) const {
  ShapeAnalysis_Curve sac;
  const gp_Pnt P = to_pnt(p);
  gp_Pnt proj;
  double param = 0, d = -1;
  if (guess && e.has_last && finite(*guess)) {
    d = sac.NextProject(e.last_param, e.curve, P, precision(), proj, param, e.first, e.last, Standard_False);
    if (d > dist(p, *guess) * (1 + 1e-9) + Precision::Confusion()) d = -1;
  }
  if (d < 0) d = sac.Project(e.curve, P, precision(), proj, param, e.first, e.last, Standard_False);
  e.last_param = param;
  e.has_last = true;
  gp_Pnt x;
  gp_Vec d1;
  e.curve->D1(param, x, d1);
  Projection out;
  out.ok = true;
  out.point = to_vec(proj);
  out.distance = dist(p, out.point);
  Vec3 t = unit({d1.X(), d1.Y(), d1.Z()});
  out.direction = e.reversed ? scale(t, -1.0) : t;
  return out;
}

}  // namespace lamina::geom
