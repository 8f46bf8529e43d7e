// OpenCASCADE backend: reading models and projecting onto faces and edges.
#include "geometry/occ.hpp"

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GeomLProp_SLProps.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESControl_Writer.hxx>
#include <Poly_Triangulation.hxx>
#include <Precision.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <ShapeAnalysis_Curve.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <limits>

#include "base/error.hpp"
#include "geometry/bvh.hpp"
#include "geometry/occ_detail.hpp"
#include "geometry/vec.hpp"

namespace lamina::geom {
namespace {

std::string extension(const std::string& path) {
  auto dot = path.find_last_of('.');
  auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

TopoDS_Shape read_shape(const std::string& path) {
  if (!std::ifstream(path)) throw_error(path, ": cannot open CAD file");
  const std::string e = extension(path);
  TopoDS_Shape shape;
  if (e == ".stp" || e == ".step") {
    STEPControl_Reader r;
    if (r.ReadFile(path.c_str()) != IFSelect_RetDone) throw_error(path, ": not a readable STEP file");
    if (r.TransferRoots() == 0) throw_error(path, ": STEP file has no transferable shape");
    shape = r.OneShape();
  } else if (e == ".igs" || e == ".iges") {
    IGESControl_Reader r;
    if (r.ReadFile(path.c_str()) != IFSelect_RetDone) throw_error(path, ": not a readable IGES file");
    if (r.TransferRoots() == 0) throw_error(path, ": IGES file has no transferable shape");
    shape = r.OneShape();
  } else if (e == ".brep" || e == ".brp") {
    BRep_Builder builder;
    if (!BRepTools::Read(shape, path.c_str(), builder)) throw_error(path, ": not a readable BREP file");
  } else {
    throw_error(path, ": unknown CAD file extension '", e, "' (known: .stp .step .igs .iges .brep .brp)");
  }
  if (shape.IsNull()) throw_error(path, ": the model is empty");
  return shape;
}

}  // namespace

OccGeometry::OccGeometry(const std::string& path, const OccOptions& options) : impl_(new Impl) {
  Impl& m = *impl_;
  m.path = path;
  try {
    m.shape = read_shape(path);
    Bnd_Box box;
    BRepBndLib::Add(m.shape, box);
    m.size = box.IsVoid() ? 0.0 : std::sqrt(box.SquareExtent());
    TopTools_IndexedMapOfShape fmap, emap;
    TopExp::MapShapes(m.shape, TopAbs_FACE, fmap);
    TopExp::MapShapes(m.shape, TopAbs_EDGE, emap);
    if (fmap.Extent() == 0) throw_error(path, ": the model has no faces");
    // Relative deflection: each edge's own size sets its chordal tolerance,
    // so a small wing inside a large far field still gets useful seeds.
    BRepMesh_IncrementalMesh mesher(m.shape, options.seed_deflection, Standard_True, options.seed_angle, Standard_False);
    m.edges.resize(emap.Extent());
    for (int i = 1; i <= emap.Extent(); ++i) init_edge(m.edges[i - 1], TopoDS::Edge(emap(i)));
    m.faces.resize(fmap.Extent());
    for (int i = 1; i <= fmap.Extent(); ++i) init_face(m.faces[i - 1], TopoDS::Face(fmap(i)), emap);
  } catch (const Standard_Failure& f) {
    throw_error(path, ": OpenCASCADE failed reading the model: ", f.GetMessageString());
  }
}

OccGeometry::~OccGeometry() = default;

void OccGeometry::write(const std::string& path) const {
  const std::string e = extension(path), tmp = path + ".tmp";
  bool ok = false;
  try {
    if (e == ".brep" || e == ".brp") {
      ok = BRepTools::Write(impl_->shape, tmp.c_str());
    } else if (e == ".stp" || e == ".step") {
      STEPControl_Writer w;
      ok = w.Transfer(impl_->shape, STEPControl_AsIs) == IFSelect_RetDone && w.Write(tmp.c_str()) == IFSelect_RetDone;
    } else if (e == ".igs" || e == ".iges") {
      IGESControl_Controller::Init();
      IGESControl_Writer w("MM", 1);  // BRep mode (faces, not trimmed surfaces)
      ok = w.AddShape(impl_->shape);
      w.ComputeModel();
      ok = ok && w.Write(tmp.c_str());
    } else {
      throw_error(path, ": unknown CAD file extension '", e, "' (known: .stp .step .igs .iges .brep .brp)");
    }
  } catch (const Standard_Failure& f) {
    std::remove(tmp.c_str());
    throw_error(path, ": OpenCASCADE failed writing the model: ", f.GetMessageString());
  }
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw_error(path, ": cannot write the model");
  }
}

const std::string& OccGeometry::path() const { return impl_->path; }
Index OccGeometry::num_faces() const { return static_cast<Index>(impl_->faces.size()); }
Index OccGeometry::num_edges() const { return static_cast<Index>(impl_->edges.size()); }
double OccGeometry::size() const { return impl_->size; }
double OccGeometry::tolerance() const { return Precision::Confusion(); }

bool OccGeometry::has_surface(Index tag) const { return tag >= 1 && tag <= num_faces(); }
bool OccGeometry::has_curve(Index tag) const {
  return tag >= 1 && tag <= num_edges() && !impl_->edges[tag - 1].curve.IsNull();
}

std::vector<Index> OccGeometry::surfaces() const {
  std::vector<Index> out;
  for (Index i = 1; i <= num_faces(); ++i) out.push_back(i);
  return out;
}

std::vector<Index> OccGeometry::curves() const {
  std::vector<Index> out;
  for (Index i = 1; i <= num_edges(); ++i)
    if (has_curve(i)) out.push_back(i);
  return out;
}

Projection OccGeometry::project_surface(Index tag, const Vec3& p, const Vec3* guess) const {
  if (!has_surface(tag) || !finite(p)) return {};
  try {
    return impl_->project_face(impl_->faces[tag - 1], p, guess);
  } catch (const Standard_Failure&) {
    return {};
  }
}

Projection OccGeometry::project_curve(Index tag, const Vec3& p, const Vec3* guess) const {
  if (!has_curve(tag) || !finite(p)) return {};
  try {
    return impl_->project_edge(impl_->edges[tag - 1], p, guess);
  } catch (const Standard_Failure&) {
    return {};
  }
}

bool OccGeometry::last_uv(Index face, double uv[2]) const {
  if (!has_surface(face) || !impl_->faces[face - 1].has_last) return false;
  uv[0] = impl_->faces[face - 1].last.X();
  uv[1] = impl_->faces[face - 1].last.Y();
  return true;
}

namespace {
double shape_distance(const TopoDS_Shape& s, const Vec3& p) {
  try {
    TopoDS_Vertex v = BRepBuilderAPI_MakeVertex(gp_Pnt(p[0], p[1], p[2])).Vertex();
    BRepExtrema_DistShapeShape dss(v, s);
    if (!dss.IsDone() || dss.NbSolution() == 0) return -1;
    return dss.Value();
  } catch (const Standard_Failure&) {
    return -1;
  }
}
}  // namespace

double OccGeometry::reference_distance(Index face, const Vec3& p) const {
  if (!has_surface(face)) return -1;
  return shape_distance(impl_->faces[face - 1].face, p);
}

double OccGeometry::curve_tolerance(Index edge) const {
  if (edge < 1 || edge > num_edges()) return -1;
  return BRep_Tool::Tolerance(impl_->edges[edge - 1].edge);
}

double OccGeometry::boundary_tolerance(Index face) const {
  if (!has_surface(face)) return -1;
  double t = 0;
  for (const OccFaceEdge& fe : impl_->faces[face - 1].edges) t = std::max(t, curve_tolerance(fe.edge + 1));
  return t;
}

double OccGeometry::reference_curve_distance(Index edge, const Vec3& p) const {
  if (!has_curve(edge)) return -1;
  return shape_distance(impl_->edges[edge - 1].edge, p);
}

}  // namespace lamina::geom
