// Multi-normals at open ridges, convex corners and saddles (Section 3,
// "Possible enhancements with multi-normals and merge"; Algorithm 2, step 4).
//
// A wall vertex whose faces turn by more than the feature angle across a
// convex edge gets one column per smooth sector of its faces (the faces
// between two such edges, edge-adjacent; a mixed corner's closed ridges stay
// inside a sector, and it is split only when each sector and the whole fan
// are visible; a saddle, whose whole fan no direction sees, is cut at the
// subset of its open ridges that leaves every sector visible and its gap
// cells the right way round; where a single open ridge ends and its one
// sector would lean over 45 deg, a smooth fan edge is cut too): the
// sub-columns share the wall vertex, and each wall-face corner at it points
// at the sub-column of its sector, so every sector is extruded along the most
// normal direction of its own faces. A sub-column is inserted with the cavity
// seeded by the shells of the interface edges shared by two of its faces (the
// tet on its face when it has a single one), minus K. Between the sub-columns
// lie gap cells: the ridge edge A-B gives the edge-based element [A, A1, A2,
// B, B1, B2] in the first layer (tets when one end is not split) and the
// hexahedron of the quad A1-A2-B2-B1 above (a prism when one end is not
// split); a corner gives the point-based tet [A, A1, A2, A3] (or a fan) and
// then prisms (3 sub-columns) or hexahedra (4). Their tets join K and the
// layer elements.
//
// Fan columns and the cells next to them: fans.cpp.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "layers/gap_geometry.hpp"
#include "layers/layers.hpp"
#include "layers/normals.hpp"
#include "layers/union_find.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"

namespace lamina {

using detail::inward_normal;
using detail::orient_positive;
using detail::tets_fill;

namespace {

// Inward unit normal of fan face k (cyclic: any k).
template <class Fan>
Vec3 fan_normal(const Mesh& m, const std::vector<Index>& wall_tris, const Fan& fan, int k) {
  const int nf = static_cast<int>(fan.size());
  return inward_normal(m, wall_tris[fan[(k % nf + nf) % nf].face]);
}

// Position of wall face `face` in the fan; fan.size() when it is not there.
template <class Fan>
int fan_position(const Fan& fan, Index face) {
  int j = 0;
  while (j < static_cast<int>(fan.size()) && fan[j].face != face) ++j;
  return j;
}

// Every sector's faces (fan faces with that sector id) are seen by one
// direction with visibility above min_visibility.
template <class Fan>
bool sectors_visible(const Mesh& m, const std::vector<Index>& wall_tris, const Fan& fan, const std::vector<int>& sector,
                     int ns, double min_visibility) {
  std::vector<Vec3> normals;
  for (int s = 0; s < ns; ++s) {
    normals.clear();
    for (std::size_t a = 0; a < fan.size(); ++a)
      if (sector[a] == s) normals.push_back(fan_normal(m, wall_tris, fan, static_cast<int>(a)));
    const MostNormal mn = most_normal(normals.data(), static_cast<int>(normals.size()));
    if (!mn.ok || mn.visibility < min_visibility) return false;
  }
  return true;
}

// Most normal direction of the `count` fan faces from position `from` (cyclic).
template <class Fan>
MostNormal arc_normal(const Mesh& m, const std::vector<Index>& wall_tris, const Fan& fan, int from, int count) {
  std::vector<Vec3> normals;
  for (int k = 0; k < count; ++k) normals.push_back(fan_normal(m, wall_tris, fan, from + k));
  return most_normal(normals.data(), static_cast<int>(normals.size()));
}

// A closed fan where a single open ridge ends (with closed ridges: the
// vertical edge of a box standing on a floor) is one sector, whose column
// leans by acos(visibility) (54.7 deg at the box corner). When that is over
// 45 deg, a second cut along a smooth fan edge (the one giving the best
// least visibility of the two arcs; the two arcs' directions must diverge
// across it, as over an open ridge) makes two sectors, each leaning less:
// the box corner's floor splits along its diagonal, 45 deg on every face.
template <class Fan, class Splits>
int split_ridge_end(const Mesh& m, const std::vector<Index>& wall_tris, double cos_feature, Index v, const Fan& fan,
                    std::vector<int>& sector, Splits& split) {
  const int nf = static_cast<int>(fan.size());
  if (nf < 4 || fan.back().y != fan[0].x) return 1;
  const MostNormal whole = arc_normal(m, wall_tris, fan, 0, nf);
  if (!whole.ok || whole.visibility >= std::cos(45.0 * M_PI / 180.0) - 1e-9) return 1;
  const int cut = fan_position(fan, split.back().f);  // the ridge lies before fan[cut]
  if (cut == nf) return 1;
  auto normal_of = [&](int k) { return fan_normal(m, wall_tris, fan, k); };
  int best = -1;
  double best_vis = whole.visibility + std::sin(5.0 * M_PI / 180.0);  // at least ~5 deg better
  for (int d = 1; d < nf; ++d) {
    const int j = (cut + d) % nf;  // second cut before fan[j]: arcs [cut, j) and [j, cut)
    if (dot(normal_of(j - 1), normal_of(j)) < cos_feature) continue;  // smooth edges only
    const MostNormal n1 = arc_normal(m, wall_tris, fan, cut, d), n2 = arc_normal(m, wall_tris, fan, j, nf - d);
    if (!n1.ok || !n2.ok || std::min(n1.visibility, n2.visibility) <= best_vis) continue;
    // Diverging across the edge v-fan[j].x: each direction leans to its own side.
    const Vec3 d12 = sub(n1.n, n2.n), pv = m.point(v);
    if (dot(d12, sub(m.point(fan[j].y), pv)) >= 0 || dot(d12, sub(m.point(fan[(j + nf - 1) % nf].x), pv)) <= 0)
      continue;
    best = j;
    best_vis = std::min(n1.visibility, n2.visibility);
  }
  if (best < 0) return 1;
  split.push_back({fan[best].face, fan[(best + nf - 1) % nf].face, v, fan[best].x});
  // Sector ids in fan order: fan[0]'s arc is 0.
  auto first_arc = [&](int k) { return (k - cut + nf) % nf < (best - cut + nf) % nf; };
  for (int k = 0; k < nf; ++k) sector[k] = first_arc(k) == first_arc(0) ? 0 : 1;
  return 2;
}

// The worst visibility of the sectors a closed fan cut before fan[cuts[i]]
// gives (cuts sorted, 2 or more), when it is above `floor` and the cuts'
// gap cells are the right way round; -2 otherwise. Right way round: each
// cut's two directions turn about its ridge as the faces' normals do there
// (by sin 2 deg at least: no flat wedge), and with 3 or more sectors the
// point cell of the directions is oriented as at a convex corner. (At
// bl_saddle's saddle vertex the directions of the sectors of all three
// open ridges wind the other way round: that point cell would be inverted.)
template <class Fan>
double cut_set_visibility(const Mesh& m, const std::vector<Index>& wall_tris, Index v, const Fan& fan,
                          const std::vector<int>& cuts, double floor) {
  const int nf = static_cast<int>(fan.size()), k = static_cast<int>(cuts.size());
  auto det3 = [](const Vec3& a, const Vec3& b, const Vec3& c) { return dot(a, cross(b, c)); };
  std::vector<Vec3> dirs;
  double vis = 1;
  for (int i = 0; i < k; ++i) {
    const MostNormal mn = arc_normal(m, wall_tris, fan, cuts[i], (cuts[(i + 1) % k] - cuts[i] + nf) % nf);
    vis = mn.ok ? std::min(vis, mn.visibility) : -2;
    if (vis <= floor) return -2;
    dirs.push_back(mn.n);
  }
  const double min_turn = std::sin(2.0 * M_PI / 180.0);
  double wedge_sign = 0;
  for (int i = 0; i < k; ++i) {  // cut i + 1 lies between arcs i and i + 1
    const int j = cuts[(i + 1) % k];
    const Vec3 e = unit(sub(m.point(fan[j].x), m.point(v)));
    const double faces = det3(fan_normal(m, wall_tris, fan, j - 1), fan_normal(m, wall_tris, fan, j), e);
    const double turn = det3(dirs[i], dirs[(i + 1) % k], e);
    if (faces * turn <= 0 || std::abs(turn) < min_turn) return -2;
    wedge_sign = faces;
  }
  // At a convex corner the point cell's fan of tets has the wedges' opposite sign.
  for (int s = 1; s + 1 < k; ++s)
    if (det3(dirs[0], dirs[s], dirs[s + 1]) * wedge_sign >= 0) return -2;
  return vis;
}

// Positions in the fan of the open ridges split[split0..], in that order
// (a cut lies before fan[pos]); empty when one is not found.
template <class Fan, class Splits>
std::vector<int> cut_positions(const Fan& fan, const Splits& split, std::size_t split0) {
  std::vector<int> pos;
  for (std::size_t i = split0; i < split.size(); ++i) {
    pos.push_back(fan_position(fan, split[i].f));
    if (pos.back() == static_cast<int>(fan.size())) return {};
  }
  return pos;
}

// A saddle: a closed fan no direction sees whole (the paper's F117 corners),
// whose open ridges (`split` from split0 on) may not all be cut
// (cut_set_visibility). It is cut at the subset of them whose worst sector
// leans least, if that sector's visibility is above `floor`. Returns the
// sector count (`sector`, `split` set), or 1 when no subset qualifies.
template <class Fan, class Splits>
int split_open_subset(const Mesh& m, const std::vector<Index>& wall_tris, Index v, const Fan& fan,
                      std::vector<int>& sector, Splits& split, std::size_t split0, double floor) {
  const int nf = static_cast<int>(fan.size());
  const int ncut = static_cast<int>(split.size() - split0);
  if (ncut < 2 || ncut > 12 || fan.back().y != fan[0].x) return 1;
  const std::vector<int> pos = cut_positions(fan, split, split0);
  if (pos.empty()) return 1;
  // Equal worst visibilities (a sector that is the same in both): the
  // subset with more cuts, whose other sectors lean less.
  constexpr double kTie = 1e-12;
  unsigned best_mask = 0;
  double best_vis = floor;
  std::size_t best_cuts = 0;
  std::vector<int> cuts;
  for (unsigned mask = 0; mask < (1u << ncut); ++mask) {
    cuts.clear();
    for (int i = 0; i < ncut; ++i)
      if (mask & (1u << i)) cuts.push_back(pos[i]);
    if (cuts.size() < 2) continue;
    std::sort(cuts.begin(), cuts.end());
    const double vis = cut_set_visibility(m, wall_tris, v, fan, cuts, std::max(floor, best_vis - kTie));
    if (vis <= floor) continue;
    const bool better = vis > best_vis + kTie || (vis > best_vis - kTie && cuts.size() > best_cuts);
    if (best_mask != 0 && !better) continue;
    best_mask = mask;
    best_vis = vis;
    best_cuts = cuts.size();
  }
  if (best_mask == 0) return 1;
  cuts.clear();
  Splits kept(split.begin(), split.begin() + split0);
  for (int i = 0; i < ncut; ++i)
    if (best_mask & (1u << i)) {
      cuts.push_back(pos[i]);
      kept.push_back(split[split0 + i]);
    }
  split = kept;
  std::sort(cuts.begin(), cuts.end());
  const int k = static_cast<int>(cuts.size());
  // Sector ids in fan order, fan[0]'s arc 0.
  for (int j = 0; j < nf; ++j) {
    const int before = static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(), j) - cuts.begin());
    sector[j] = cuts[0] == 0 ? before - 1 : before % k;
  }
  return k;
}

}  // namespace

// The wall faces `face_ids` (indices into wall_tris_) around v as a fan,
// in walk order (each face followed by the one across its edge v-y); false
// when they do not form a single fan (non-manifold, several components).
bool LayerBuilder::order_fan(Index v, const std::vector<Index>& face_ids, std::vector<FanFace>& fan) const {
  std::vector<FanFace> faces;
  for (Index f : face_ids) {
    const Index* t = m_.tri(wall_tris_[f]);
    const int i = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    faces.push_back({f, t[(i + 1) % 3], t[(i + 2) % 3]});
  }
  const int nf = static_cast<int>(faces.size());
  int start = 0;
  for (int a = 0; a < nf; ++a) {  // an open fan starts where no face precedes
    bool has_prev = false;
    for (int b = 0; b < nf; ++b) has_prev |= faces[b].y == faces[a].x;
    if (!has_prev) start = a;
  }
  std::vector<char> seen(nf, 0);
  fan.clear();
  for (int a = start; a >= 0 && !seen[a];) {
    seen[a] = 1;
    fan.push_back(faces[a]);
    int next = -1;
    for (int b = 0; b < nf; ++b)
      if (faces[b].x == faces[a].y && !seen[b]) next = b;
    a = next;
  }
  return static_cast<int>(fan.size()) == nf;
}

// Sectors of a fan (sector id per face, ids in fan order): faces joined
// across edges that are not open ridges; the open-ridge edges go to `split`.
// A closed (concave) ridge edge stays inside its sector (the normals cross
// there: the sector's most normal direction bisects it, as a mono column
// would). A mixed corner (open and closed ridges) is split like an open one
// when every sector is visible on its own (most_normal of its faces, with
// visibility above cos 85 deg); otherwise it counts as one sector:
// mono-normal (merged normals). A saddle is cut at some of its open ridges
// (split_open_subset), or stays one sector, which has no visible normal, when
// no subset of them will do. A fan where one open ridge ends may get a
// second cut (split_ridge_end).
int LayerBuilder::fan_sectors(Index v, const std::vector<FanFace>& fan, std::vector<int>& sector,
                              std::vector<SplitEdgeRef>& split, bool* closed_ridge) const {
  const double cos_feature = std::cos(opt_.feature_angle_deg * M_PI / 180.0);
  const int nf = static_cast<int>(fan.size());
  UnionFind sets(nf);
  bool closed = false;
  const std::size_t split0 = split.size();
  for (int a = 0; a < nf; ++a)
    for (int b = 0; b < nf; ++b) {
      if (fan[a].x != fan[b].y) continue;  // a = (v, x, y), b = (v, z, x): they share v-x
      const Vec3 na = inward_normal(m_, wall_tris_[fan[a].face]);
      const Vec3 nb = inward_normal(m_, wall_tris_[fan[b].face]);
      // Open (convex): b's far vertex lies behind a's plane.
      const bool open = dot(na, sub(m_.point(fan[b].x), m_.point(v))) < 0;
      if (dot(na, nb) < cos_feature && open) {
        split.push_back({fan[a].face, fan[b].face, v, fan[a].x});
      } else {
        closed = closed || dot(na, nb) < cos_feature;
        sets.unite(a, b);
      }
    }
  if (closed_ridge) *closed_ridge = closed;
  std::vector<int> roots;
  sector.assign(nf, 0);
  for (int a = 0; a < nf; ++a) {
    const int r = sets.find(a);
    auto it = std::find(roots.begin(), roots.end(), r);
    sector[a] = static_cast<int>(it - roots.begin());
    if (it == roots.end()) roots.push_back(r);
  }
  const int ns = static_cast<int>(roots.size());
  if (ns == 1 && split.size() == split0 + 1)
    return split_ridge_end(m_, wall_tris_, cos_feature, v, fan, sector, split);
  if (!closed || ns < 2) return ns;
  // A saddle (no direction sees the whole fan) is cut at some of its open
  // ridges only (split_open_subset).
  const double cos85 = std::cos(85.0 * M_PI / 180.0);
  const std::vector<int> whole(fan.size(), 0);
  if (!sectors_visible(m_, wall_tris_, fan, whole, 1, 0.0)) {
    const int k = split_open_subset(m_, wall_tris_, v, fan, sector, split, split0, cos85);
    if (k >= 2) return k;
  } else if (sectors_visible(m_, wall_tris_, fan, sector, ns, cos85)) {
    return ns;
  }
  split.resize(split0);
  sector.assign(nf, 0);
  return 1;
}

// The sectors of column c's wall vertex, its wall faces `faces` (fan order
// in `fan`, sector id per fan face, split edges in `split`): 1 when the
// vertex stays whole, as on two sliding planes (the column runs along their
// line), where the faces are not a single fan of 2 or more, or where they
// would give more than 8 sectors (a corner gap holds at most 8 columns).
int LayerBuilder::vertex_sectors(Index c, const std::vector<Index>& faces, std::vector<FanFace>& fan,
                                 std::vector<int>& sector, std::vector<SplitEdgeRef>& split,
                                 bool* closed_ridge) const {
  split.clear();
  if (closed_ridge) *closed_ridge = false;
  if (col_slide_[c][1] != kInvalid || !order_fan(wall_verts_[c], faces, fan) || fan.size() < 2) return 1;
  const int ns = fan_sectors(wall_verts_[c], fan, sector, split, closed_ridge);
  if (ns >= 2 && ns <= 8) return ns;
  split.clear();
  return 1;
}

std::vector<std::vector<Vec3>> LayerBuilder::wall_vertex_sectors(Index c, const std::vector<Index>& faces) const {
  std::vector<FanFace> fan;
  std::vector<int> sector;
  std::vector<SplitEdgeRef> split;
  const int ns = vertex_sectors(c, faces, fan, sector, split);
  if (ns == 1) {
    std::vector<Vec3> whole;
    for (Index f : faces) whole.push_back(inward_normal(m_, wall_tris_[f]));
    return {whole};
  }
  std::vector<std::vector<Vec3>> out(ns);
  for (std::size_t a = 0; a < fan.size(); ++a) out[sector[a]].push_back(inward_normal(m_, wall_tris_[fan[a].face]));
  return out;
}

// A new column at wall vertex v, a sibling of column c (same slides).
Index LayerBuilder::add_sub_column(Index c, Index v) {
  const Index nc = static_cast<Index>(columns_.size());
  columns_.push_back({v});
  wall_verts_.push_back(v);
  column_layers_.push_back(0);
  column_stop_.push_back(ColumnStop::Active);
  column_status_.push_back(Status::Applied);
  col_block_tag_.push_back(kInvalid);
  col_slide_.push_back(col_slide_[c]);
  slide_normal_.push_back(slide_normal_[c]);
  col_sibling_.push_back(c);
  siblings_.emplace_back();
  siblings_[c].push_back(nc);
  ++num_split_;
  return nc;
}

// Splits the columns of open-ridge and convex-corner wall vertices into one
// column per sector (see the file comment).
void LayerBuilder::split_multi_columns() {
  const Index nc0 = static_cast<Index>(columns_.size());
  col_sibling_.resize(nc0);
  std::iota(col_sibling_.begin(), col_sibling_.end(), 0);
  siblings_.assign(nc0, {});
  col2gaps_start_.assign(nc0 + 1, 0);
  if (!opt_.multi_normals) return;
  std::vector<SplitEdgeRef> split_edges, mine;
  std::vector<FanFace> fan;
  std::vector<int> sector, col2sectors(nc0, 1);
  std::vector<Index> faces;
  for (Index c = 0; c < nc0; ++c) {
    if (column_stop_[c] != ColumnStop::Active) continue;
    faces.assign(wall2faces_.begin() + wall2faces_start_[c], wall2faces_.begin() + wall2faces_start_[c + 1]);
    bool closed = false;
    const int ns = vertex_sectors(c, faces, fan, sector, mine, &closed);
    col2sectors[c] = closed ? -ns : ns;  // negative: a closed ridge meets it too
    if (ns == 1) continue;
    // The first sector keeps column c; the others get new columns.
    siblings_[c] = {c};
    std::vector<Index> sector2col{c};
    for (int s = 1; s < ns; ++s) sector2col.push_back(add_sub_column(c, wall_verts_[c]));
    for (std::size_t a = 0; a < fan.size(); ++a)
      for (Index& col : face2cols_[fan[a].face])
        if (col == c) col = sector2col[sector[a]];
    split_edges.insert(split_edges.end(), mine.begin(), mine.end());
  }
  rebuild_wall2faces();
  add_fans(split_edges, col2sectors);
  fan_.resize(columns_.size());
  rebuild_wall2faces();
  add_gap_cells(split_edges);
}

// Column of wall face f at its vertex v.
Index LayerBuilder::face_column(Index f, Index v) const {
  const Index* t = m_.tri(wall_tris_[f]);
  for (int i = 0; i < 3; ++i)
    if (t[i] == v) return face2cols_[f][i];
  return kInvalid;
}

void LayerBuilder::rebuild_wall2faces() {
  const Index nc = static_cast<Index>(columns_.size());
  wall2faces_start_.assign(nc + 1, 0);
  for (const auto& f : face2cols_)
    for (Index c : f) ++wall2faces_start_[c + 1];
  for (Index c = 0; c < nc; ++c) wall2faces_start_[c + 1] += wall2faces_start_[c];
  wall2faces_.resize(wall2faces_start_[nc]);
  std::vector<Index> fill(wall2faces_start_.begin(), wall2faces_start_.end() - 1);
  for (Index f = 0; f < static_cast<Index>(face2cols_.size()); ++f)
    for (Index c : face2cols_[f]) wall2faces_[fill[c]++] = f;
}

// Ridge gaps (one per split edge) and corner gaps (vertices with 3+ sectors).
void LayerBuilder::add_gap_cells(const std::vector<SplitEdgeRef>& edges) {
  std::vector<std::pair<Index, Index>> done;
  for (const auto& e : edges) {
    const auto key = std::minmax(e.v, e.u);
    if (std::find(done.begin(), done.end(), std::pair<Index, Index>(key.first, key.second)) != done.end()) continue;
    done.emplace_back(key.first, key.second);
    const Index a1 = face_column(e.f, e.v), a2 = face_column(e.g, e.v);
    const Index b1 = face_column(e.f, e.u), b2 = face_column(e.g, e.u);
    if (a1 == a2 && b1 == b2) continue;
    // With as many fan columns at both ends (none, or a ridge line's fans):
    // a ladder of quads (a, a', b', b), hexahedra above the first layer. An
    // end not split: a fan of triangles (a, a', b, b), prisms. Ends with
    // different fans: one cell of all their columns (tets): split in a
    // ladder, the tets a column's cone makes before the other end's columns
    // stand would cross its cells and lie in none, unfrozen in the way of
    // the next columns.
    const std::vector<Index> pa = wedge_path(a1, a2), pb = wedge_path(b1, b2);
    const std::size_t na = pa.size() - 1, nb = pb.size() - 1;
    if (na == nb) {
      for (std::size_t i = 0; i < na; ++i) gaps_.push_back({{pa[i], pa[i + 1], pb[i + 1], pb[i]}, ElementBase::Edge});
    } else if (na == 0 || nb == 0) {
      const std::vector<Index>& p = na == 0 ? pb : pa;
      const Index end = na == 0 ? pa[0] : pb[0];
      for (std::size_t i = 0; i + 1 < p.size(); ++i)
        gaps_.push_back({na == 0 ? std::vector<Index>{end, end, p[i + 1], p[i]}
                                 : std::vector<Index>{p[i], p[i + 1], end, end},
                         ElementBase::Edge});
    } else {
      std::vector<Index> cols(pa);
      cols.insert(cols.end(), pb.rbegin(), pb.rend());
      gaps_.push_back({cols, ElementBase::Edge, static_cast<int>(pa.size())});
    }
  }
  for (Index c = 0; c < static_cast<Index>(siblings_.size()); ++c)
    if (static_cast<Index>(siblings_[c].size()) - fan_siblings(c) >= 3)
      gaps_.push_back({siblings_[c], ElementBase::Point});
  const Index nc = static_cast<Index>(columns_.size());
  col2gaps_start_.assign(nc + 1, 0);
  std::vector<std::vector<Index>> lists(nc);
  for (Index g = 0; g < static_cast<Index>(gaps_.size()); ++g)
    for (Index c : gaps_[g].cols)
      if (std::find(lists[c].begin(), lists[c].end(), g) == lists[c].end()) lists[c].push_back(g);
  for (Index c = 0; c < nc; ++c) {
    col2gaps_start_[c + 1] = col2gaps_start_[c] + static_cast<Index>(lists[c].size());
    col2gaps_.insert(col2gaps_.end(), lists[c].begin(), lists[c].end());
  }
}

// A sub-column still at the vertex it shares with a sibling.
bool LayerBuilder::shares_bottom(Index c) const {
  if (c >= static_cast<Index>(col_sibling_.size())) return false;
  const auto& sibs = siblings_[col_sibling_[c]];
  for (Index u : sibs)
    if (u != c && columns_[u].back() == columns_[c].back()) return true;
  return false;
}

// Every other sub-column sharing c's bottom has its point of this layer.
bool LayerBuilder::last_sibling(Index c) const {
  for (Index u : siblings_[col_sibling_[c]])
    if (u != c && columns_[u].back() == columns_[c].back() && new_top_[u] == kInvalid) return false;
  return true;
}

// Seed of a sub-column (the paper's multi-normal cavity): tets of the ball of
// its bottom, not in K, around the interface edges shared by two of its faces
// or on its faces. With close_gaps, also the tets touching a ridge gap whose
// other sub-column at this vertex is extruded already (the gap's end closes
// here; at a corner a later sub-column lies in the planes of that gap's
// lateral quads and could not close it).
void LayerBuilder::multi_seed(Index c, bool close_gaps) {
  const Index v = columns_[c].back();
  auto cur = [&](Index u) { return new_top_[u] != kInvalid ? new_top_[u] : columns_[u].back(); };
  std::vector<std::pair<Index, int>> edge_count;  // interface vertex -> own faces using edge v-it
  std::vector<std::array<Index, 2>> tris;
  for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k) {
    std::array<Index, 2> other{kInvalid, kInvalid};
    int n = 0;
    for (Index u : face2cols_[wall2faces_[k]])
      if (u != c && n < 2) other[n++] = cur(u);
    tris.push_back(other);
    for (Index x : other) {
      auto it = std::find_if(edge_count.begin(), edge_count.end(), [&](const auto& p) { return p.first == x; });
      if (it == edge_count.end())
        edge_count.emplace_back(x, 1);
      else
        ++it->second;
    }
  }
  std::vector<Index> closing;  // per gap closing here: count, then its interface vertices besides v
  for (Index k = col2gaps_start_[c]; close_gaps && k < col2gaps_start_[c + 1]; ++k) {
    const GapCell& g = gaps_[col2gaps_[k]];
    if (g.base != ElementBase::Edge) continue;
    bool other_up = false;
    for (Index u : g.cols) other_up = other_up || (u != c && col_sibling_[u] == col_sibling_[c] && new_top_[u] != kInvalid);
    if (!other_up) continue;
    std::vector<Index> ends;
    for (Index u : g.cols)
      if (cur(u) != v && std::find(ends.begin(), ends.end(), cur(u)) == ends.end()) ends.push_back(cur(u));
    closing.push_back(static_cast<Index>(ends.size()));
    closing.insert(closing.end(), ends.begin(), ends.end());
  }
  m_.ball(v, ball_);
  seed_.clear();
  std::vector<Index> extra;
  for (Index t : ball_) {
    if (frozen_.contains(t)) continue;
    const Index* tv = m_.tet(t);
    auto in = [&](Index x) { return std::find(tv, tv + 4, x) != tv + 4; };
    bool take = false;
    for (const auto& [x, count] : edge_count) take = take || (count >= 2 && in(x));
    for (const auto& tr : tris) take = take || (in(tr[0]) && in(tr[1]));
    if (take) {
      seed_.push_back(t);
      continue;
    }
    // In a closing gap: two of its interface vertices besides v.
    for (std::size_t k = 0; k < closing.size() && !take; k += closing[k] + 1)
      take = std::count_if(closing.begin() + k + 1, closing.begin() + k + 1 + closing[k], in) >= 2;
    if (take) extra.push_back(t);
  }
  seed_.insert(seed_.end(), extra.begin(), extra.end());
  keep_connected_seed(c);
}

// Makes seed_ face-connected (the inserter needs that): its parts are
// joined by the shortest paths through the unfrozen ball of v that touch
// no wall face but c's own; parts that cannot be joined are dropped.
void LayerBuilder::keep_connected_seed(Index c) {
  if (seed_.size() < 2) return;
  std::vector<Index> own;
  for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k) own.push_back(wall_tris_[wall2faces_[k]]);
  auto allowed = [&](Index t) {
    if (std::find(ball_.begin(), ball_.end(), t) == ball_.end() || frozen_.contains(t)) return false;
    for (int i = 0; i < 4; ++i) {
      const FaceLink l = m_.tet2tets[4 * t + i];
      if (link_is_tri(l) && std::find(own.begin(), own.end(), link_tri_index(l)) == own.end()) return false;
    }
    return true;
  };
  auto in = [](const std::vector<Index>& v, Index t) { return std::find(v.begin(), v.end(), t) != v.end(); };
  std::vector<Index> part{seed_[0]};
  auto flood = [&](std::size_t from) {  // seed tets face-connected to part[from..]
    for (std::size_t k = from; k < part.size(); ++k)
      for (int i = 0; i < 4; ++i) {
        const FaceLink l = m_.tet2tets[4 * part[k] + i];
        if (link_is_tet(l) && in(seed_, link_tet(l)) && !in(part, link_tet(l))) part.push_back(link_tet(l));
      }
  };
  flood(0);
  while (part.size() < seed_.size()) {
    // Breadth first from part through allowed tets to a seed tet outside it.
    std::vector<Index> queue = part, parent(part.size(), kInvalid);
    Index hit = kInvalid;
    for (std::size_t k = 0; k < queue.size() && hit == kInvalid; ++k)
      for (int i = 0; i < 4 && hit == kInvalid; ++i) {
        const FaceLink l = m_.tet2tets[4 * queue[k] + i];
        if (!link_is_tet(l) || in(queue, link_tet(l))) continue;
        const Index u = link_tet(l);
        if (!in(seed_, u) && !allowed(u)) continue;
        queue.push_back(u);
        parent.push_back(static_cast<Index>(k));
        if (in(seed_, u)) hit = static_cast<Index>(queue.size() - 1);
      }
    if (hit == kInvalid) break;
    const std::size_t from = part.size();
    for (Index k = hit; k != kInvalid && !in(part, queue[k]); k = parent[k]) part.push_back(queue[k]);
    flood(from);
  }
  seed_.swap(part);
}

// Sub-columns first (multi-normals), then the others (mono-normals) in the
// given order. The split vertices go one after the other along their ridges
// (breadth first over the gap cells), the sub-columns of each in fan order:
// each wedge then closes at one end before its other end is extruded (in
// the other order a sub-column can meet a planar lateral quad it lies in).
std::vector<Index> LayerBuilder::order_multi_first(const std::vector<Index>& order) const {
  std::vector<char> todo(columns_.size(), 0), seen(columns_.size(), 0);
  for (Index c : order)
    if (shares_bottom(c)) todo[c] = 1;
  std::vector<Index> out, queue;
  for (Index start : order) {
    if (!todo[start] || seen[col_sibling_[start]]) continue;
    queue.assign(1, col_sibling_[start]);
    seen[col_sibling_[start]] = 1;
    for (std::size_t k = 0; k < queue.size(); ++k) {
      const Index r = queue[k];
      for (Index c : siblings_[r]) {
        if (todo[c]) out.push_back(c);
        for (Index g = col2gaps_start_[c]; g < col2gaps_start_[c + 1]; ++g)
          for (Index u : gaps_[col2gaps_[g]].cols) {
            const Index ru = col_sibling_[u];
            if (seen[ru] || !shares_bottom(u)) continue;
            seen[ru] = 1;
            queue.push_back(ru);
          }
      }
    }
  }
  for (Index c : order)
    if (!todo[c]) out.push_back(c);
  return out;
}

// Elements of the gap cells in this layer (edge- and point-based).

// The element a gap cell forms in this layer, from its n columns' bottoms
// and tops in cyclic order. Above the first layer the columns (merged ones
// counted once) give the bottom and top polygons: a prism (3) or a hex (4).
// In the first layer a ridge split at both ends gives the prism
// [A, A1, A2 / B, B1, B2]. Anything else stays tets. False when no element.
// Oriented here (positive split); whether the tets fill the element is
// settled before the hybrids are recorded (settle_gap_elements), not in
// every layer.
bool LayerBuilder::gap_element(const Index* bottom, const Index* top, int n, LayerElement& e) const {
  if (std::find(top, top + n, kInvalid) != top + n) return false;
  Index b[kMaxGapColumns], t[kMaxGapColumns];
  int nb = 0;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (bottom[i] != bottom[j] || top[i] != top[j]) b[nb] = bottom[i], t[nb++] = top[i];
  }
  Index all[2 * kMaxGapColumns];
  std::copy(b, b + nb, all);
  std::copy(t, t + nb, all + nb);
  std::sort(all, all + 2 * nb);
  if ((nb == 3 || nb == 4) && std::adjacent_find(all, all + 2 * nb) == all + 2 * nb) {
    e.type = nb == 3 ? HybridType::Prism : HybridType::Hex;
    std::copy(b, b + nb, e.verts.begin());
    std::copy(t, t + nb, e.verts.begin() + nb);
  } else if (n == 4 && bottom[0] == bottom[1] && bottom[2] == bottom[3] && bottom[0] != bottom[2] &&
             top[0] != top[1] && top[2] != top[3]) {
    e.type = HybridType::Prism;
    e.verts = {bottom[0], top[0], top[1], bottom[3], top[3], top[2]};
  } else {
    return false;
  }
  orient_positive(m_, e.type, e.verts);
  return true;
}

// Each gap element (as gap_element left it) oriented, and kept only where
// its tets fill it exactly; a 4-column corner tries its three cyclic orders
// (sub-columns are listed in creation order). The others become tets.
void LayerBuilder::settle_gap_elements() {
  static const int orders[3][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 1, 3}};
  for (LayerElement& e : elements_) {
    if (e.base == ElementBase::Face || e.is_tet) continue;
    const int half = hybrid_num_verts(e.type) / 2;
    bool alive = static_cast<int>(e.gap_tets.size()) == hybrid_num_parts(e.type);
    for (Index t : e.gap_tets) alive = alive && m_.tet_alive(t);
    bool filled = false;
    for (int k = 0; alive && !filled && k < (e.type == HybridType::Hex ? 3 : 1); ++k) {
      std::array<Index, kMaxHybridVerts> v = e.verts;
      for (int i = 0; i < half && e.type == HybridType::Hex; ++i)
        v[i] = e.verts[orders[k][i]], v[i + half] = e.verts[orders[k][i] + half];
      orient_positive(m_, e.type, v);
      if (!tets_fill(m_, e.gap_tets, e.type, v.data())) continue;
      e.verts = v;
      filled = true;
    }
    if (filled) continue;
    e.is_tet = true;
    if (!e.gap_tets.empty() && m_.tet_alive(e.gap_tets[0])) std::copy_n(m_.tet(e.gap_tets[0]), 4, e.verts.begin());
  }
}

void LayerBuilder::collect_gap_elements(LayerStats& st) {
  for (Index g = 0; g < static_cast<Index>(gaps_.size()); ++g) {
    const auto& tets = gap_tets_[g];
    if (tets.empty()) continue;
    const auto& cols = gaps_[g].cols;
    const int n = static_cast<int>(std::min<std::size_t>(cols.size(), kMaxGapColumns));
    Index bottom[kMaxGapColumns], top[kMaxGapColumns];
    for (int i = 0; i < n; ++i) {
      const Index c = cols[i];
      const bool up = new_top_[c] != kInvalid;
      bottom[i] = up ? columns_[c][columns_[c].size() - 2] : columns_[c].back();
      top[i] = up ? new_top_[c] : kInvalid;
    }
    LayerElement e;
    e.base = gaps_[g].base;
    e.gap = g;
    e.layer = layer_;
    e.gap_tets = tets;
    std::copy_n(tets.begin(), std::min<std::size_t>(kMaxHybridParts, tets.size()), e.tets.begin());
    if (n != static_cast<int>(cols.size()) || !gap_element(bottom, top, n, e)) {
      e.is_tet = true;
      std::copy_n(m_.tet(tets[0]), 4, e.verts.begin());
    }
    e.complete = true;
    ++(e.base == ElementBase::Edge ? st.edge_elements : st.point_elements);
    elements_.push_back(std::move(e));
  }
}

}  // namespace lamina
