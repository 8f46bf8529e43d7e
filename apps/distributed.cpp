// info/check on a distributed mesh: read on rank 0, DMPlexDistribute, check
// each partition interior, reduce onto rank 0.
#include "distributed.hpp"

#include <petscdmplex.h>

#include <cstdint>
#include <exception>
#include <limits>

#include "base/error.hpp"
#include "base/log.hpp"
#include "mesh/predicates.hpp"
#include "plex/plex.hpp"

namespace lamina::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
MPI_Comm world() { return PETSC_COMM_WORLD; }

void bcast_string(std::string& s, int root) {
  long long n = static_cast<long long>(s.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, root, world());
  s.resize(static_cast<std::size_t>(n));
  if (n > 0) MPI_Bcast(&s[0], static_cast<int>(n), MPI_CHAR, root, world());
}

std::vector<Index> bcast_tags(const std::vector<TagCount>& tags) {
  std::vector<Index> out;
  for (const auto& t : tags) out.push_back(t.tag);
  bcast_indices(out);
  return out;
}

// Rank 0 reads; every rank throws the same message when that failed.
Mesh read_on_root(const Context& ctx, const std::string& path) {
  Mesh m;
  on_root(ctx, [&] { m = read_any(path); });
  return m;
}

void sum_int64(std::vector<std::int64_t>& v) {
  if (!v.empty()) MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_INT64_T, MPI_SUM, world());
}

void reduce_measure(MeasureSummary& s) {
  std::int64_t count = s.count;
  double lo = s.count ? s.min : kInf, hi = s.count ? s.max : -kInf, sum = s.mean * double(s.count);
  MPI_Allreduce(MPI_IN_PLACE, &count, 1, MPI_INT64_T, MPI_SUM, world());
  MPI_Allreduce(MPI_IN_PLACE, &lo, 1, MPI_DOUBLE, MPI_MIN, world());
  MPI_Allreduce(MPI_IN_PLACE, &hi, 1, MPI_DOUBLE, MPI_MAX, world());
  MPI_Allreduce(MPI_IN_PLACE, &sum, 1, MPI_DOUBLE, MPI_SUM, world());
  int bins = static_cast<int>(s.histogram.counts.size());
  MPI_Allreduce(MPI_IN_PLACE, &bins, 1, MPI_INT, MPI_MAX, world());
  double range[2] = {s.count ? -s.histogram.lo : -kInf, s.count ? s.histogram.hi : -kInf};
  MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_DOUBLE, MPI_MAX, world());
  s.histogram.counts.resize(bins, 0);
  sum_int64(s.histogram.counts);
  s.count = count;
  s.min = count ? lo : 0;
  s.max = count ? hi : 0;
  s.mean = count ? sum / double(count) : 0;
  if (count) {
    s.histogram.lo = -range[0];
    s.histogram.hi = range[1];
  }
}

void reduce_quality(QualitySummary& q) {
  std::int64_t tets = q.tets;
  MPI_Allreduce(&tets, &q.tets, 1, MPI_INT64_T, MPI_SUM, world());
  reduce_measure(q.mean_ratio);
  reduce_measure(q.min_dihedral_deg);
  reduce_measure(q.max_dihedral_deg);
  reduce_measure(q.aspect_ratio);
}

QualityReport reduce_quality_report(const Mesh& local, const std::vector<Index>& region_tags) {
  QualityReport local_report = quality_report(local), out;
  out.all = local_report.all;
  reduce_quality(out.all);
  for (Index tag : region_tags) {
    auto it = local_report.by_region.find(tag);
    QualitySummary q = it == local_report.by_region.end() ? QualitySummary{} : it->second;
    reduce_quality(q);
    out.by_region[tag] = q;
  }
  return out;
}

// The rank's part, checked with the interface faces allowed open. The
// boundary-closure check needs the whole surface: rank 0 does it on the
// triangles it read.
std::string check_part(const Context& ctx, const plex::PartitionInterior& part, std::int64_t* problems) {
  CheckOptions options;
  options.open_face_ok = part.face2interface;
  options.check_boundary = false;
  const ValidityReport report = check_mesh(part.mesh, options);
  *problems = static_cast<std::int64_t>(report.num_problems());
  if (report.ok()) return std::string();
  return "rank " + std::to_string(ctx.rank) + ": " + report.summary();
}

// Rank 0 collects the non-empty summaries of all ranks.
std::string gather_summaries(const Context& ctx, std::string mine) {
  std::string all;
  for (int r = 0; r < ctx.size; ++r) {
    std::string s = r == ctx.rank ? mine : std::string();
    bcast_string(s, r);
    if (!s.empty()) all += (all.empty() ? "" : "\n") + s;
  }
  return all;
}

void fill_counts(const Context& ctx, const plex::PartitionInterior& part, MeshInfo& info) {
  const Mesh& m = part.mesh;
  std::vector<std::int64_t> totals(3, 0);
  for (Index v = 0; v < m.num_verts(); ++v) totals[0] += part.vert2owner[v] == ctx.rank;
  totals[1] = m.num_live_tets();
  totals[2] = m.num_tris();
  info.tets_per_rank.assign(ctx.size, 0);
  info.tets_per_rank[ctx.rank] = totals[1];
  sum_int64(totals);
  sum_int64(info.tets_per_rank);
  info.vertices = totals[0];
  info.tets += totals[1] - info.simplex_tets;  // hybrid counts come from rank 0's read
  info.triangles += totals[2] - info.simplex_triangles;
  info.simplex_tets = totals[1];
  info.simplex_triangles = totals[2];
}

void fill_tag_counts(const Mesh& m, std::vector<TagCount>& tags, bool regions) {
  const std::vector<Index> tag_ids = bcast_tags(tags);
  std::vector<std::int64_t> counts(tag_ids.size(), 0);
  const auto& ids = regions ? m.tet2tag : m.tri2tag;
  for (std::size_t e = 0; e < ids.size(); ++e) {
    if (regions && !m.tet_alive(static_cast<Index>(e))) continue;
    for (std::size_t i = 0; i < tag_ids.size(); ++i)
      if (tag_ids[i] == ids[e]) ++counts[i];
  }
  sum_int64(counts);
  tags.resize(tag_ids.size());
  for (std::size_t i = 0; i < tag_ids.size(); ++i) {
    tags[i].tag = tag_ids[i];
    tags[i].count = counts[i];
  }
}

void fill_bounding_box(const Mesh& m, MeshInfo& info) {
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (Index v = 0; v < m.num_verts(); ++v)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], m.vert2coords[3 * v + d]);
      hi[d] = std::max(hi[d], m.vert2coords[3 * v + d]);
    }
  MPI_Allreduce(MPI_IN_PLACE, lo, 3, MPI_DOUBLE, MPI_MIN, world());
  MPI_Allreduce(MPI_IN_PLACE, hi, 3, MPI_DOUBLE, MPI_MAX, world());
  for (int d = 0; d < 3; ++d) {
    info.lower[d] = lo[d];
    info.upper[d] = hi[d];
  }
}

// Rank 0: boundary closure (edges counted in *problems on entry),
// non-positive tets and inward triangles, added to *problems; returns their
// summary. These depend on the vertex order in the file, which the partition
// interiors do not keep (they are oriented from geometry).
std::string check_on_root(const Mesh& m, std::int64_t* problems) {
  std::string summary;
  if (*problems > 0)
    summary = "boundary: " + std::to_string(*problems) + " edges not used by exactly 2 triangles (not closed and manifold)";
  std::vector<Index> bad;
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && tet_orientation(m, t) <= 0) bad.push_back(t);
  if (!bad.empty()) {
    summary += (summary.empty() ? "" : "\n") + std::to_string(bad.size()) + " non-positive tets:";
    for (std::size_t i = 0; i < bad.size() && i < 10; ++i) summary += " " + std::to_string(bad[i]);
    if (bad.size() > 10) summary += " ...";
  }
  *problems += static_cast<std::int64_t>(bad.size());
  const std::vector<Index> inward = inward_boundary_triangles(m);
  if (!inward.empty()) {
    summary += (summary.empty() ? "" : "\n") + std::to_string(inward.size()) + " inward boundary triangles:";
    for (std::size_t i = 0; i < inward.size() && i < 10; ++i) summary += " " + std::to_string(inward[i]);
    if (inward.size() > 10) summary += " ...";
  }
  *problems += static_cast<std::int64_t>(inward.size());
  return summary;
}

plex::PartitionInterior distribute(const Mesh& m) {
  DM dm = distribute_mesh(m, {});
  plex::PartitionInterior part;
  petsc_check(plex::extract_partition_interior(dm, &part), "extract_partition_interior");
  DMDestroy(&dm);
  return part;
}

}  // namespace

void petsc_check(PetscErrorCode ierr, const char* what) {
  int failed = ierr != 0, any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, world());
  if (any) throw_error("PETSc failed in ", what);
}

void bcast_indices(std::vector<Index>& v) {
  static_assert(sizeof(Index) == sizeof(std::int32_t), "Index is sent as MPI_INT32_T");
  int n = static_cast<int>(v.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, world());
  v.resize(n);
  if (n > 0) MPI_Bcast(v.data(), n, MPI_INT32_T, 0, world());
}

void agree_or_throw(const std::string& message) {
  int rank = 0, size = 1;
  MPI_Comm_rank(world(), &rank);
  MPI_Comm_size(world(), &size);
  int first = message.empty() ? size : rank, failed = size;
  MPI_Allreduce(&first, &failed, 1, MPI_INT, MPI_MIN, world());
  if (failed == size) return;
  std::string text = message;
  bcast_string(text, failed);
  throw Error(text);
}

void on_root(const Context& ctx, const std::function<void()>& fn) {
  std::string message;
  if (ctx.rank == 0) {
    try {
      fn();
    } catch (const Error& e) {
      message = e.what();
    } catch (const std::exception& e) {  // e.g. out of memory: the others must not wait for rank 0
      message = std::string("internal error on rank 0: ") + e.what();
    }
  }
  agree_or_throw(message);
}

DM distribute_mesh(const Mesh& m, const std::vector<int>& tet2layer) {
  DM dm = nullptr, dist = nullptr;
  petsc_check(plex::mesh_to_dmplex(world(), m, &dm, tet2layer.empty() ? nullptr : &tet2layer), "mesh_to_dmplex");
  const PetscErrorCode ierr = DMPlexDistribute(dm, 0, nullptr, &dist);
  if (!ierr && dist) {
    DMDestroy(&dm);
    dm = dist;
  }
  if (ierr) DMDestroy(&dm);
  petsc_check(ierr, "DMPlexDistribute");
  return dm;
}

MeshInfo distributed_info(const Context& ctx, const std::string& path, bool want_quality) {
  const Mesh whole = read_on_root(ctx, path);
  MeshInfo info = count_mesh(whole);  // rank 0: names, hybrid counts; others: empty
  info.path = path;
  info.ranks = ctx.size;
  // What DMPlex does not carry is checked on rank 0, on the mesh it read:
  // the closure of the boundary surface and the vertex order of tets and
  // triangles (a partition interior is oriented from geometry, so an
  // inverted input tet or an inward triangle would come back right).
  std::int64_t open_edges = ctx.rank == 0 ? count_nonmanifold_boundary_edges(whole) : 0;
  std::string root_summary = ctx.rank == 0 ? check_on_root(whole, &open_edges) : std::string();
  log::debug("distributing ", path, " over ", ctx.size, " ranks");
  const plex::PartitionInterior part = distribute(whole);
  fill_counts(ctx, part, info);
  fill_tag_counts(part.mesh, info.regions, true);
  fill_tag_counts(part.mesh, info.surfaces, false);
  fill_bounding_box(part.mesh, info);
  std::int64_t problems = 0;
  std::string summary = check_part(ctx, part, &problems);
  if (!root_summary.empty()) summary += (summary.empty() ? "" : "\n") + root_summary;
  summary = gather_summaries(ctx, summary);
  problems += open_edges;
  MPI_Allreduce(MPI_IN_PLACE, &problems, 1, MPI_INT64_T, MPI_SUM, world());
  info.problems = problems;
  info.valid = problems == 0;
  info.validity_summary = summary;
  if (want_quality) {
    std::vector<Index> region_tags = bcast_tags(info.regions);
    info.quality = reduce_quality_report(part.mesh, region_tags);
  }
  return info;
}

int status_from_root(const Context& ctx, const std::function<int()>& fn) {
  int status = kExitOk;
  on_root(ctx, [&] { status = fn(); });
  MPI_Bcast(&status, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  return status;
}

}  // namespace lamina::cli
