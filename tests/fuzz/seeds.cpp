#include "seeds.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>

#include "io/file.hpp"
#include "io/medit.hpp"
#include "io/msh.hpp"
#include "io/sol.hpp"
#include "mesh/generate.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::fuzz {

Mesh seed_box() { return generate_box(2); }

// A prism (Gmsh order: bottom 0,1,2, top 3,4,5) and a pyramid whose base is
// the prism's y = 0 quad (0,1,4,3) and whose apex 6 lies at y < 0.
Mesh seed_hybrid() {
  Mesh m;
  const Vec3 pts[7] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {0.5, -1, 0.5}};
  for (int i = 0; i < 7; ++i) m.add_vertex(pts[i], i % 3);
  const Index prism[6] = {0, 1, 2, 3, 4, 5};
  const Index pyramid[5] = {0, 1, 4, 3, 6};
  add_hybrid(m, HybridType::Prism, prism, 1);
  add_hybrid(m, HybridType::Pyramid, pyramid, 2);
  m.add_tri(0, 2, 1, 1);  // bottom, outward -z
  m.add_tri(3, 4, 5, 2);  // top
  const Index quad_x0[4] = {0, 3, 5, 2};
  const Index quad_hyp[4] = {1, 2, 5, 4};
  add_hybrid(m, HybridType::Quad, quad_x0, 3);
  add_hybrid(m, HybridType::Quad, quad_hyp, 4);
  const Index sides[4][3] = {{0, 1, 6}, {1, 4, 6}, {4, 3, 6}, {3, 0, 6}};
  for (const auto& s : sides) m.add_tri(s[0], s[1], s[2], 5);
  m.add_edge(0, 1, 1);
  m.add_edge(1, 2, 1);
  m.add_edge(3, 6, 2);
  m.region_names = {{1, "prism"}, {2, "pyramid"}};
  m.surface_names = {{1, "bottom"}, {2, "top"}, {3, "x0"}, {4, "slope"}, {5, "cap"}};
  m.curve_names = {{1, "rim"}};
  return m;
}

// A hexahedron on the unit cube (ids scattered, so its smallest vertex 0 is
// its corner 6) with a pyramid on its top face (apex 2 above), the hex's
// bottom as a quad and the pyramid's sides as triangles.
Mesh seed_hex() {
  Mesh m;
  const Vec3 pts[9] = {{1, 1, 1}, {0, 0, 0}, {0.5, 0.5, 2}, {1, 0, 0}, {0, 1, 1},
                       {1, 1, 0}, {0, 0, 1}, {0, 1, 0}, {1, 0, 1}};
  for (int i = 0; i < 9; ++i) m.add_vertex(pts[i], i % 2);
  const Index hex[8] = {1, 3, 5, 7, 6, 8, 0, 4};
  const Index pyramid[5] = {6, 8, 0, 4, 2};
  const Index bottom[4] = {1, 7, 5, 3};  // outward -z
  add_hybrid(m, HybridType::Hex, hex, 1);
  add_hybrid(m, HybridType::Pyramid, pyramid, 2);
  add_hybrid(m, HybridType::Quad, bottom, 3);
  const Index sides[4][3] = {{6, 8, 2}, {8, 0, 2}, {0, 4, 2}, {4, 6, 2}};
  for (const auto& s : sides) m.add_tri(s[0], s[1], s[2], 4);
  m.add_edge(1, 3, 1);
  m.region_names = {{1, "hex"}, {2, "cap"}};
  m.surface_names = {{3, "floor"}, {4, "roof"}};
  return m;
}

namespace {

// Gmsh element type per HybridType (Prism, Pyramid, Quad, Hex).
constexpr int kGmshOfHybrid[] = {6, 7, 3, 5};

struct Element22 {
  int type;
  Index tag;
  std::vector<Index> verts;
};

std::vector<Element22> elements22(const Mesh& m) {
  std::vector<Element22> out;
  for (Index e = 0; e < m.num_edges(); ++e)
    out.push_back({1, m.edge2tag[e], {m.edge2verts[2 * e], m.edge2verts[2 * e + 1]}});
  const std::vector<Index> t2h = tet2hybrid(m), k2h = tri2hybrid(m);
  for (Index k = 0; k < m.num_tris(); ++k)
    if (k2h[k] == kInvalid) out.push_back({2, m.tri2tag[k], {m.tri(k), m.tri(k) + 3}});
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && t2h[t] == kInvalid) out.push_back({4, m.tet2tag[t], {m.tet(t), m.tet(t) + 4}});
  for (const HybridElement& h : m.hybrids) {
    out.push_back({kGmshOfHybrid[static_cast<int>(h.type)], h.tag,
                   {h.verts.begin(), h.verts.begin() + hybrid_num_verts(h.type)}});
  }
  std::stable_sort(out.begin(), out.end(), [](const Element22& a, const Element22& b) { return a.type < b.type; });
  return out;
}

template <typename T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

void names22(const Mesh& m, std::ostringstream& os) {
  const std::size_t n = m.region_names.size() + m.surface_names.size() + m.curve_names.size();
  if (n == 0) return;
  os << "$PhysicalNames\n" << n << "\n";
  for (const auto& [tag, name] : m.curve_names) os << "1 " << tag << " \"" << name << "\"\n";
  for (const auto& [tag, name] : m.surface_names) os << "2 " << tag << " \"" << name << "\"\n";
  for (const auto& [tag, name] : m.region_names) os << "3 " << tag << " \"" << name << "\"\n";
  os << "$EndPhysicalNames\n";
}

std::string nodes22(const Mesh& m, const std::vector<int>& node_tag, bool binary) {
  std::ostringstream os;
  os.precision(17);
  os << "$Nodes\n" << m.num_verts() << "\n";
  std::string s = os.str();
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Vec3 p = m.point(v);
    if (binary) {
      put<int>(s, node_tag[v]);
      for (double x : p) put<double>(s, x);
    } else {
      std::ostringstream line;
      line.precision(17);
      line << node_tag[v] << " " << p[0] << " " << p[1] << " " << p[2] << "\n";
      s += line.str();
    }
  }
  return s + (binary ? "\n$EndNodes\n" : "$EndNodes\n");
}

std::string elements22_text(const std::vector<Element22>& els, const std::vector<int>& node_tag, bool binary) {
  std::string s = "$Elements\n" + std::to_string(els.size()) + "\n";
  for (std::size_t i = 0; i < els.size();) {
    std::size_t j = i;
    while (j < els.size() && els[j].type == els[i].type) ++j;
    if (binary) {
      put<int>(s, els[i].type);
      put<int>(s, static_cast<int>(j - i));
      put<int>(s, 2);
    }
    for (std::size_t e = i; e < j; ++e) {
      const int id = static_cast<int>(100 + e);
      if (binary) {
        for (int x : {id, int(els[e].tag), int(els[e].tag)}) put<int>(s, x);
        for (Index v : els[e].verts) put<int>(s, node_tag[v]);
      } else {
        s += std::to_string(id) + " " + std::to_string(els[e].type) + " 2 " + std::to_string(els[e].tag) + " " +
             std::to_string(els[e].tag);
        for (Index v : els[e].verts) s += " " + std::to_string(node_tag[v]);
        s += "\n";
      }
    }
    i = j;
  }
  return s + (binary ? "\n$EndElements\n" : "$EndElements\n");
}

}  // namespace

std::string msh22(const Mesh& m, bool binary) {
  std::vector<int> perm(m.num_verts());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<int>(i);
  std::mt19937 rng(42);
  for (std::size_t i = perm.size(); i > 1; --i) std::swap(perm[i - 1], perm[rng() % i]);
  std::vector<int> node_tag(perm.size());
  for (std::size_t i = 0; i < perm.size(); ++i) node_tag[i] = 7 + 3 * perm[i];

  std::ostringstream head;
  head << "$MeshFormat\n2.2 " << (binary ? 1 : 0) << " 8\n";
  std::string s = head.str();
  if (binary) {
    put<int>(s, 1);
    s += "\n";
  }
  s += "$EndMeshFormat\n";
  std::ostringstream names;
  names22(m, names);
  return s + names.str() + nodes22(m, node_tag, binary) + elements22_text(elements22(m), node_tag, binary);
}

namespace {

std::vector<io::SolField> seed_fields(Index nv, bool multi) {
  io::SolField scalar, metric, vec;
  scalar.type = io::SolType::Scalar;
  metric.type = io::SolType::SymMatrix;
  vec.type = io::SolType::Vector;
  for (Index v = 0; v < nv; ++v) {
    scalar.values.push_back(0.25 * v - 1.0);
    for (double x : {1.0 + v, 0.1, 2.0, -0.2, 0.3, 3.0 + 1e-3 * v}) metric.values.push_back(x);
    for (double x : {1.0 * v, -1.0, 1e-20}) vec.values.push_back(x);
  }
  if (!multi) return {scalar};
  return {scalar, metric, vec};
}

Seed mesh_seed(const std::string& name, Format f, std::string contents, const Mesh& m) {
  Seed s;
  s.name = name;
  s.format = f;
  s.contents = std::move(contents);
  s.num_verts = m.num_verts();
  s.num_tets = m.num_live_tets();
  s.num_tris = m.num_tris();
  return s;
}

void add_mesh_seeds(const std::string& dir, const std::string& base, const Mesh& m, std::vector<Seed>& out) {
  const std::string p = dir + "/" + base;
  io::MshWriteOptions bin;
  bin.binary = true;
  io::write_msh(m, p + ".ascii.msh");
  io::write_msh(m, p + ".binary.msh", bin);
  io::write_medit(m, p + ".mesh");
  io::write_medit(m, p + ".meshb");
  out.push_back(mesh_seed(base + ".msh41a", Format::Msh, io::read_file(p + ".ascii.msh"), m));
  out.push_back(mesh_seed(base + ".msh41b", Format::Msh, io::read_file(p + ".binary.msh"), m));
  // With a layer index ($ElementData "lamina_layer"), some tets listed.
  std::vector<int> layer(m.num_tet_slots());
  for (Index t = 0; t < m.num_tet_slots(); ++t) layer[t] = t % 3 - 1;
  io::MshWriteOptions with_layers = bin;
  with_layers.tet2layer = &layer;
  io::write_msh(m, p + ".layers.binary.msh", with_layers);
  with_layers.binary = false;
  io::write_msh(m, p + ".layers.ascii.msh", with_layers);
  out.push_back(mesh_seed(base + ".msh41la", Format::Msh, io::read_file(p + ".layers.ascii.msh"), m));
  out.push_back(mesh_seed(base + ".msh41lb", Format::Msh, io::read_file(p + ".layers.binary.msh"), m));
  out.push_back(mesh_seed(base + ".msh22a", Format::Msh, msh22(m, false), m));
  out.push_back(mesh_seed(base + ".msh22b", Format::Msh, msh22(m, true), m));
  out.push_back(mesh_seed(base + ".mesh", Format::Medit, io::read_file(p + ".mesh"), m));
  out.push_back(mesh_seed(base + ".meshb", Format::MeditBinary, io::read_file(p + ".meshb"), m));
}

void add_sol_seeds(const std::string& dir, Index nv, std::vector<Seed>& out) {
  for (bool multi : {false, true}) {
    const std::string base = multi ? "multi" : "scalar";
    const std::vector<io::SolField> fields = seed_fields(nv, multi);
    for (Format f : {Format::Sol, Format::SolBinary}) {
      const std::string path = dir + "/" + base + "." + format_name(f);
      io::write_sol(fields, path);
      Seed s;
      s.name = base + "." + format_name(f);
      s.format = f;
      s.contents = io::read_file(path);
      s.num_verts = nv;
      s.num_fields = fields.size();
      out.push_back(std::move(s));
    }
  }
}

}  // namespace

std::vector<Seed> make_seeds(const std::string& workdir) {
  std::filesystem::create_directories(workdir);
  std::vector<Seed> seeds;
  const Mesh box = seed_box();
  add_mesh_seeds(workdir, "box2", box, seeds);
  add_mesh_seeds(workdir, "hybrid", seed_hybrid(), seeds);
  add_mesh_seeds(workdir, "hex", seed_hex(), seeds);
  add_sol_seeds(workdir, box.num_verts(), seeds);
  return seeds;
}

}  // namespace lamina::fuzz
