// VTK XML UnstructuredGrid (.vtu) writer, ASCII data arrays.
//
// Cells: volume cells (volume_cells order: intact prisms / pyramids /
// hexahedra, then live tets not covered by an intact hybrid record), then
// surface cells (intact quad records, then triangles not covered by one).
// VTK types: tet 10, hexahedron 12, wedge 13, pyramid 14, triangle 5, quad 9.
// VTK's wedge has its base triangle 0,1,2 with the right-hand normal pointing
// away from 3,4,5, the opposite of Gmsh's prism: written as (0,2,1,3,5,4).
// VTK's hexahedron has its base 0,1,2,3 with the normal pointing towards
// 4,5,6,7 and i+4 above i, as Gmsh's. Tets, hexahedra, pyramids, quads and
// triangles keep their order.
#include "io/vtu.hpp"

#include <cstdint>

#include "io/file.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::io {
namespace {

constexpr int kVtkTriangle = 5, kVtkQuad = 9, kVtkTet = 10, kVtkHex = 12, kVtkWedge = 13, kVtkPyramid = 14;
constexpr int kWedgeFromGmsh[6] = {0, 2, 1, 3, 5, 4};

// Per HybridType (Prism, Pyramid, Quad, Hex): the VTK cell type and the
// Gmsh slot of each VTK vertex (nullptr: the same order).
struct VtkCell {
  int type;
  const int* order;
};
constexpr VtkCell kVtkOfHybrid[] = {
    {kVtkWedge, kWedgeFromGmsh}, {kVtkPyramid, nullptr}, {kVtkQuad, nullptr}, {kVtkHex, nullptr}};
static_assert(static_cast<int>(HybridType::Prism) == 0 && static_cast<int>(HybridType::Pyramid) == 1 &&
                  static_cast<int>(HybridType::Quad) == 2 && static_cast<int>(HybridType::Hex) == 3,
              "kVtkOfHybrid is indexed by HybridType");

struct Cells {
  std::vector<std::int64_t> conn;
  std::vector<std::int64_t> offsets;
  std::vector<int> types, tags, dims;
  void add(const Index* v, int n, const int* order, int type, Index tag, int dim) {
    for (int i = 0; i < n; ++i) conn.push_back(v[order ? order[i] : i]);
    offsets.push_back(static_cast<std::int64_t>(conn.size()));
    types.push_back(type);
    tags.push_back(tag);
    dims.push_back(dim);
  }
  void add(const HybridElement& e, int dim) {
    const VtkCell& c = kVtkOfHybrid[static_cast<int>(e.type)];
    add(e.verts.data(), hybrid_num_verts(e.type), c.order, c.type, e.tag, dim);
  }
};

std::vector<char> intact_flags(const Mesh& m) {
  std::vector<char> intact(m.hybrids.size());
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) intact[h] = hybrid_intact(m, h) ? 1 : 0;
  return intact;
}

Cells build_cells(const Mesh& m, const std::vector<VolumeCell>& vol) {
  Cells c;
  for (const VolumeCell& vc : vol) {
    if (vc.is_tet) {
      c.add(m.tet(vc.id), 4, nullptr, kVtkTet, m.tet2tag[vc.id], 3);
      continue;
    }
    c.add(m.hybrids[vc.id], 3);
  }
  std::vector<char> intact = intact_flags(m);
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) {
    const HybridElement& e = m.hybrids[h];
    if (e.type == HybridType::Quad && intact[h]) c.add(e, 2);
  }
  std::vector<Index> k2h = tri2hybrid(m);
  for (Index k = 0; k < m.num_tris(); ++k)
    if (k2h[k] == kInvalid || !intact[k2h[k]]) c.add(m.tri(k), 3, nullptr, kVtkTriangle, m.tri2tag[k], 2);
  return c;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

template <typename T>
void write_ints(AtomicFile& f, const char* type, const char* name, const std::vector<T>& v) {
  f.printf("        <DataArray type=\"%s\" Name=\"%s\" format=\"ascii\">\n", type, name);
  for (std::size_t i = 0; i < v.size(); ++i)
    f.printf("%lld%c", static_cast<long long>(v[i]), (i % 12 == 11 || i + 1 == v.size()) ? '\n' : ' ');
  f.printf("        </DataArray>\n");
}

void write_points(AtomicFile& f, const Mesh& m) {
  f.printf("      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (Index v = 0; v < m.num_verts(); ++v)
    f.printf("%.17g %.17g %.17g\n", m.vert2coords[3 * v], m.vert2coords[3 * v + 1], m.vert2coords[3 * v + 2]);
  f.printf("        </DataArray>\n      </Points>\n");
}

void write_array(AtomicFile& f, const CellArray& a, std::size_t total) {
  f.printf("        <DataArray type=\"Float64\" Name=\"%s\" format=\"ascii\">\n", xml_escape(a.name).c_str());
  for (std::size_t i = 0; i < total; ++i) {
    double v = i < a.values.size() ? a.values[i] : 0.0;
    f.printf("%.17g%c", v, (i % 8 == 7 || i + 1 == total) ? '\n' : ' ');
  }
  f.printf("        </DataArray>\n");
}

}  // namespace

std::vector<VolumeCell> volume_cells(const Mesh& m) {
  std::vector<VolumeCell> out;
  std::vector<char> intact = intact_flags(m);
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) {
    const HybridElement& e = m.hybrids[h];
    if (e.type != HybridType::Quad && intact[h]) out.push_back({e.type, false, h});
  }
  std::vector<Index> t2h = tet2hybrid(m);
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && (t2h[t] == kInvalid || !intact[t2h[t]])) out.push_back({HybridType::Prism, true, t});
  return out;
}

void write_vtu(const Mesh& m, const std::string& path, const std::vector<CellArray>& cell_data) {
  std::vector<VolumeCell> vol = volume_cells(m);
  for (const CellArray& a : cell_data) {
    if (a.name.empty()) throw_error(path, ": cell array with an empty name");
    if (a.values.size() != vol.size())
      throw_error(path, ": cell array '", a.name, "' has ", a.values.size(), " values but the mesh has ", vol.size(),
                  " volume cells");
  }
  Cells c = build_cells(m, vol);
  AtomicFile f(path, false);
  f.printf("<?xml version=\"1.0\"?>\n");
  f.printf("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
  f.printf("  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"%d\" NumberOfCells=\"%zu\">\n", m.num_verts(),
           c.types.size());
  write_points(f, m);
  f.printf("      <Cells>\n");
  write_ints(f, "Int64", "connectivity", c.conn);
  write_ints(f, "Int64", "offsets", c.offsets);
  write_ints(f, "UInt8", "types", c.types);
  f.printf("      </Cells>\n      <CellData Scalars=\"tag\">\n");
  write_ints(f, "Int32", "tag", c.tags);
  write_ints(f, "Int32", "dim", c.dims);
  for (const CellArray& a : cell_data) write_array(f, a, c.types.size());
  f.printf("      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  f.commit();
}

}  // namespace lamina::io
