#include "harness.hpp"

#include <cmath>
#include <exception>
#include <sstream>
#include <typeinfo>

#include "base/error.hpp"
#include "io/medit.hpp"
#include "io/msh.hpp"
#include "mesh/check.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::fuzz {

const char* format_name(Format f) {
  switch (f) {
    case Format::Msh: return "msh";
    case Format::Medit: return "mesh";
    case Format::MeditBinary: return "meshb";
    case Format::Sol: return "sol";
    case Format::SolBinary: return "solb";
  }
  return "?";
}

const char* format_family(Format f) {
  switch (f) {
    case Format::Msh: return "msh";
    case Format::Medit:
    case Format::MeditBinary: return "medit";
    case Format::Sol:
    case Format::SolBinary: return "sol";
  }
  return "?";
}

bool format_is_binary(Format f) { return f == Format::MeditBinary || f == Format::SolBinary; }

std::vector<Format> family_formats(const std::string& family) {
  if (family == "msh") return {Format::Msh};
  if (family == "medit") return {Format::Medit, Format::MeditBinary};
  if (family == "sol") return {Format::Sol, Format::SolBinary};
  return {};
}

namespace {

template <typename... Parts>
std::string cat(const Parts&... parts) {
  std::ostringstream os;
  (os << ... << parts);
  return os.str();
}

// Ids in [0, bound) for an array of stride `stride`, with a tag array of one entry per element.
std::string check_ids(const char* what, const std::vector<Index>& ids, int stride, std::size_t ntags,
                      Index bound) {
  if (ids.size() % stride != 0) return cat(what, ": size ", ids.size(), " not a multiple of ", stride);
  if (ntags != ids.size() / stride) return cat(what, ": ", ids.size() / stride, " elements but ", ntags, " tags");
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] < 0 || ids[i] >= bound)
      return cat(what, " ", i / stride, ": vertex id ", ids[i], " out of range [0,", bound, ")");
  return "";
}

std::string check_vertices(const Mesh& m) {
  if (m.vert2coords.size() % 3 != 0) return cat("vert2coords size ", m.vert2coords.size(), " not a multiple of 3");
  const std::size_t nv = static_cast<std::size_t>(m.num_verts());
  if (m.vert2ref.size() != nv) return cat("vert2ref has ", m.vert2ref.size(), " entries for ", nv, " vertices");
  if (!m.vert2class.empty() && m.vert2class.size() != nv)
    return cat("vert2class has ", m.vert2class.size(), " entries for ", nv, " vertices");
  for (std::size_t i = 0; i < m.vert2coords.size(); ++i)
    if (!std::isfinite(m.vert2coords[i])) return cat("vertex ", i / 3, ": non-finite coordinate");
  return "";
}

std::string check_hybrids(const Mesh& m) {
  for (std::size_t h = 0; h < m.hybrids.size(); ++h) {
    const HybridElement& e = m.hybrids[h];
    if (e.type != HybridType::Prism && e.type != HybridType::Pyramid && e.type != HybridType::Quad &&
        e.type != HybridType::Hex)
      return cat("hybrid ", h, ": bad type ", int(e.type));
    for (int i = 0; i < hybrid_num_verts(e.type); ++i)
      if (e.verts[i] < 0 || e.verts[i] >= m.num_verts()) return cat("hybrid ", h, ": vertex id ", e.verts[i]);
    const Index bound = e.type == HybridType::Quad ? m.num_tris() : m.num_tet_slots();
    for (int i = 0; i < hybrid_num_parts(e.type); ++i)
      if (e.parts[i] < 0 || e.parts[i] >= bound) return cat("hybrid ", h, ": part id ", e.parts[i]);
  }
  return "";
}

// Runs the checker and the adjacency build; they must not crash or throw
// anything but lamina::Error (build_adjacency may reject a mesh).
std::string exercise_core(const Mesh& parsed) {
  Mesh m = parsed;
  try {
    CheckOptions raw;
    raw.check_adjacency = false;
    (void)check_mesh(m, raw).summary();
    for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) (void)hybrid_intact(m, h);
  } catch (const std::exception& e) {
    return cat("check_mesh threw on a parsed mesh: ", e.what());
  }
  try {
    m.build_adjacency();
  } catch (const Error&) {
    return "";  // a legitimate refusal (e.g. a face in three tets)
  } catch (const std::exception& e) {
    return cat("build_adjacency threw a non-lamina exception: ", e.what());
  }
  try {
    (void)check_mesh(m).summary();
  } catch (const std::exception& e) {
    return cat("check_mesh threw after build_adjacency: ", e.what());
  }
  return "";
}

}  // namespace

std::string mesh_problem(const Mesh& m) {
  std::string p = check_vertices(m);
  const Index nv = m.num_verts();
  if (p.empty()) p = check_ids("tet", m.tet2verts, 4, m.tet2tag.size(), nv);
  if (p.empty()) p = check_ids("triangle", m.tri2verts, 3, m.tri2tag.size(), nv);
  if (p.empty()) p = check_ids("edge", m.edge2verts, 2, m.edge2tag.size(), nv);
  if (p.empty() && !m.tet2tets.empty() && m.tet2tets.size() != m.tet2verts.size())
    p = cat("tet2tets size ", m.tet2tets.size(), " for ", m.num_tet_slots(), " tets");
  if (p.empty() && !m.free_tets().empty()) p = cat(m.free_tets().size(), " dead tets after reading");
  if (p.empty()) p = check_hybrids(m);
  if (p.empty()) p = exercise_core(m);
  return p;
}

std::string sol_problem(const std::vector<io::SolField>& fields) {
  for (std::size_t f = 0; f < fields.size(); ++f) {
    const io::SolField& s = fields[f];
    if (s.type != io::SolType::Scalar && s.type != io::SolType::Vector && s.type != io::SolType::SymMatrix)
      return cat("field ", f, ": bad type ", int(s.type));
    if (s.values.size() % s.components() != 0)
      return cat("field ", f, ": ", s.values.size(), " values, not a multiple of ", s.components());
    if (s.num_verts() != fields[0].num_verts())
      return cat("field ", f, ": ", s.num_verts(), " vertices, field 0 has ", fields[0].num_verts());
    for (double v : s.values)
      if (!std::isfinite(v)) return cat("field ", f, ": non-finite value");
  }
  return "";
}

namespace {

std::string parse_and_check(Format f, const std::string& contents, const std::string& source) {
  switch (f) {
    case Format::Msh: return mesh_problem(io::parse_msh(contents, source));
    case Format::Medit: return mesh_problem(io::parse_medit(contents, source, false));
    case Format::MeditBinary: return mesh_problem(io::parse_medit(contents, source, true));
    case Format::Sol: return sol_problem(io::parse_sol(contents, source, false));
    case Format::SolBinary: return sol_problem(io::parse_sol(contents, source, true));
  }
  return "unknown format";
}

}  // namespace

ParseResult parse_checked(Format f, const std::string& contents, const std::string& source) {
  ParseResult r;
  try {
    r.failure = parse_and_check(f, contents, source);
    r.accepted = true;
    if (!r.failure.empty()) r.failure = "accepted but insane: " + r.failure;
  } catch (const Error& e) {
    r.error = e.what();
    if (r.error.empty())
      r.failure = "lamina::Error with an empty message";
    else if (r.error.find(source) == std::string::npos)
      r.failure = "lamina::Error not naming the source '" + source + "': " + r.error;
  } catch (const std::exception& e) {
    r.failure = cat("non-lamina exception (", typeid(e).name(), "): ", e.what());
  } catch (...) {
    r.failure = "non-std exception";
  }
  return r;
}

}  // namespace lamina::fuzz
