// The layer loop (Algorithm 2): see layers.hpp.
#include "layers/layers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "base/error.hpp"
#include "base/log.hpp"
#include "layers/normals.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"
#include "operators/relocate.hpp"

namespace lamina {
namespace {

// Unit normal of (a, b, c) (right-hand rule); zero when degenerate.
Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 n = cross(sub(b, a), sub(c, a));
  double l = norm(n);
  return l > 0 ? Vec3{n[0] / l, n[1] / l, n[2] / l} : Vec3{0, 0, 0};
}

bool has(const std::vector<Index>& v, Index x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// A volume vertex moved out of the layers' way in a sliding plane re-cuts
// that plane's triangles: they keep at least 1 degree (without it, several
// vertices moved to one offset could land on one line of the plane).
ReinsertOptions clear_options(ReinsertOptions o) {
  o.min_surface_angle_deg = std::max(o.min_surface_angle_deg, 1.0);
  return o;
}

void check_options(const LayerOptions& o) {
  if (o.layers < 1 || o.layers > 10000) throw_error("layers: number of layers must be in [1, 10000], got ", o.layers);
  if (!(o.first_height > 0) || !std::isfinite(o.first_height))
    throw_error("layers: first height must be positive and finite, got ", o.first_height);
  if (!(o.growth > 0) || !std::isfinite(o.growth) || o.growth > 100)
    throw_error("layers: growth ratio must be in (0, 100], got ", o.growth);
  if (!(o.max_thickness > 0)) throw_error("layers: thickness cap must be positive, got ", o.max_thickness);
  if (!(o.gap_fraction >= 0 && o.gap_fraction <= 0.5))
    throw_error("layers: gap fraction must be in [0, 0.5] (each side's share of a gap), got ", o.gap_fraction);
  if (!(o.max_stretch >= 1) || !std::isfinite(o.max_stretch))
    throw_error("layers: max stretch must be >= 1 and finite, got ", o.max_stretch);
  if (o.smoothing_passes < 0 || o.smoothing_passes > 100 || o.level_passes < 0 || o.level_passes > 100)
    throw_error("layers: smoothing and levelling passes must be in [0, 100], got ", o.smoothing_passes, " and ",
                o.level_passes);
  if (o.wall_tags.empty()) throw_error("layers: no wall surface given");
  if (!(o.feature_angle_deg > 0 && o.feature_angle_deg < 180))
    throw_error("layers: feature angle must be in (0, 180) degrees, got ", o.feature_angle_deg);
  if (!(o.fan_angle_deg >= 10 && o.fan_angle_deg <= 180))
    throw_error("layers: fan angle must be in [10, 180] degrees, got ", o.fan_angle_deg);
  if (!(o.merge_min_top_area >= 0 && o.merge_min_top_area < 1))
    throw_error("layers: merge top-area fraction must be in [0, 1), got ", o.merge_min_top_area);
  if (!(o.volume_target_mean_ratio >= 0 && o.volume_target_mean_ratio <= 1))
    throw_error("layers: volume target mean ratio must be in [0, 1], got ", o.volume_target_mean_ratio);
  for (Index t : o.wall_tags)
    if (has(o.slide_tags, t)) throw_error("layers: surface ", t, " is both a wall and a sliding surface");
}

}  // namespace

const char* to_string(ColumnStop s) {
  switch (s) {
    case ColumnStop::Active: return "active";
    case ColumnStop::NoNormal: return "no-visible-normal";
    case ColumnStop::Insertion: return "insertion-declined";
    case ColumnStop::NonSlidingSurface: return "touches-non-sliding-surface";
    case ColumnStop::ThicknessCap: return "thickness-cap";
    case ColumnStop::FacingLayers: return "meets-facing-layers";
    case ColumnStop::GapLimit: return "gap-limit";
    case ColumnStop::FanBound: return "fan-bound-stopped";
    case ColumnStop::kCount: break;
  }
  return "unknown";
}

double first_height_from_yplus(double yplus, double reynolds, double ref_length) {
  if (!(yplus > 0) || !(reynolds > 0) || !(ref_length > 0) || !std::isfinite(yplus * reynolds * ref_length))
    throw_error("y+ estimate: y+, Reynolds number and reference length must be positive and finite");
  const double cf = 0.026 * std::pow(reynolds, -1.0 / 7.0);
  return yplus * ref_length / (reynolds * std::sqrt(cf / 2.0));
}

LayerBuilder::LayerBuilder(Mesh& m, LayerOptions options)
    : m_(m), opt_(std::move(options)), inserter_(m, opt_.insert), clear_inserter_(m, clear_options(opt_.insert)) {
  check_options(opt_);
  collect_wall();
  m_.track_tri_renames(true);
  split_multi_columns();
  find_face_neighbours();
  fit_gaps();
  column_facing_.assign(columns_.size(), 0);
}

LayerBuilder::~LayerBuilder() { m_.track_tri_renames(false); }

// Wall triangles are never removed, but removing other boundary triangles
// (the fans re-cut in sliding planes, conform_hybrids) moves the mesh's
// last triangle into the freed slot: wall_tris_ follows those renames.
void LayerBuilder::sync_wall_tris() {
  for (const auto& [from, to] : m_.take_tri_renames()) {
    const Index top = std::max(from, to);
    if (static_cast<Index>(tri2wall_.size()) <= top) tri2wall_.resize(top + 1, kInvalid);
    const Index f = tri2wall_[from];
    tri2wall_[from] = kInvalid;
    tri2wall_[to] = f;
    if (f != kInvalid) wall_tris_[f] = to;
  }
}

double LayerBuilder::layer_height(int k) const { return opt_.first_height * std::pow(opt_.growth, k); }

void LayerBuilder::collect_wall() {
  for (Index t : opt_.wall_tags)
    if (std::find(m_.tri2tag.begin(), m_.tri2tag.end(), t) == m_.tri2tag.end())
      throw_error("layers: wall surface ", t, " has no boundary triangle");
  for (Index t : opt_.slide_tags)
    if (std::find(m_.tri2tag.begin(), m_.tri2tag.end(), t) == m_.tri2tag.end())
      throw_error("layers: sliding surface ", t, " has no boundary triangle");
  // A first height the mesh cannot hold: larger than the mesh itself, or
  // below the precision of its coordinates (1e-13 of its size).
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (Index v = 0; v < m_.num_verts(); ++v)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], m_.point(v)[d]);
      hi[d] = std::max(hi[d], m_.point(v)[d]);
    }
  const double size = norm(sub(hi, lo));
  if (opt_.first_height > size)
    throw_error("layers: first height ", opt_.first_height, " is larger than the mesh (bounding box diagonal ", size,
                ")");
  if (opt_.first_height < 1e-13 * size)
    throw_error("layers: first height ", opt_.first_height, " is below the precision of the coordinates (1e-13 of the ",
                "mesh's bounding box diagonal ", size, ")");
  vert2wall_.assign(m_.num_verts(), kInvalid);
  for (Index k = 0; k < m_.num_tris(); ++k) {
    if (!has(opt_.wall_tags, m_.tri2tag[k])) continue;
    std::array<Index, 3> cols;
    for (int i = 0; i < 3; ++i) {
      Index v = m_.tri(k)[i];
      if (vert2wall_[v] == kInvalid) {
        vert2wall_[v] = static_cast<Index>(wall_verts_.size());
        wall_verts_.push_back(v);
      }
      cols[i] = vert2wall_[v];
    }
    wall_tris_.push_back(k);
    face2cols_.push_back(cols);
    if (static_cast<Index>(tri2wall_.size()) <= k) tri2wall_.resize(m_.num_tris(), kInvalid);
    tri2wall_[k] = static_cast<Index>(wall_tris_.size()) - 1;
  }
  const Index nc = static_cast<Index>(wall_verts_.size());
  columns_.assign(nc, {});
  for (Index c = 0; c < nc; ++c) {
    columns_[c].reserve(static_cast<std::size_t>(std::min(opt_.layers, 64)) + 1);  // no reallocation per layer
    columns_[c].push_back(wall_verts_[c]);
  }
  rebuild_wall2faces();
  column_layers_.assign(nc, 0);
  column_stop_.assign(nc, ColumnStop::Active);
  column_status_.assign(nc, Status::Applied);
  col_slide_.assign(nc, {kInvalid, kInvalid});
  col_block_tag_.assign(nc, kInvalid);
  slide_normal_.assign(nc, {Vec3{0, 0, 0}, Vec3{0, 0, 0}});
  // Other surfaces meeting the wall: up to two sliding planes (a column on
  // two slides along their intersection), or the column cannot move. A
  // plane is a tag and a normal: one tag on two planes (a box's sides
  // meeting at the column) is two slides, as the inserter sees them.
  const double same_plane = opt_.insert.surface_turn_cos();
  for (Index k = 0; k < m_.num_tris(); ++k) {
    const Index tag = m_.tri2tag[k];
    if (has(opt_.wall_tags, tag)) continue;
    const Vec3 n = unit_normal(m_.point(m_.tri(k)[0]), m_.point(m_.tri(k)[1]), m_.point(m_.tri(k)[2]));
    for (int i = 0; i < 3; ++i) {
      const Index c = vert2wall_[m_.tri(k)[i]];
      if (c == kInvalid) continue;
      auto& slots = col_slide_[c];
      auto plane_of = [&](int j) { return slots[j] == tag && dot(unit(slide_normal_[c][j]), n) >= same_plane; };
      int slot = plane_of(0) ? 0 : (plane_of(1) ? 1 : (slots[0] == kInvalid ? 0 : (slots[1] == kInvalid ? 1 : -1)));
      if (!has(opt_.slide_tags, tag) || slot < 0) {
        column_stop_[c] = ColumnStop::NonSlidingSurface;
        if (!has(opt_.slide_tags, tag)) col_block_tag_[c] = tag;  // a tag to name beats "too many planes"
        continue;
      }
      slots[slot] = tag;
      for (int d = 0; d < 3; ++d) slide_normal_[c][slot][d] += n[d];
    }
  }
  for (auto& pair : slide_normal_)
    for (auto& n : pair) {
      const double l = norm(n);
      if (l > 0)
        for (auto& x : n) x /= l;
    }
}

// The step x of column c for the current layer (see normals.hpp).
Vec3 LayerBuilder::step(Index c, bool* ok) {
  // The incident face normals: on the stack for the usual valences.
  // Merged columns share their top: the faces of all of them count.
  const Index self[1] = {c};
  const Index* cols_begin = mates_[c].empty() ? self : mates_[c].data();
  const Index ncols = mates_[c].empty() ? 1 : static_cast<Index>(mates_[c].size());
  Index nf = 0;
  for (Index i = 0; i < ncols; ++i) nf += wall2faces_start_[cols_begin[i] + 1] - wall2faces_start_[cols_begin[i]];
  Vec3 local[32];
  std::vector<Vec3> heap(nf > 32 ? nf : 0);
  Vec3* normals = nf > 32 ? heap.data() : local;
  // Faces next to a column that has no visible normal (a saddle vertex:
  // it never grows) end every layer in pyramids and tets whose tops tilt
  // layer after layer: they do not steer the column while it has other
  // faces. (Columns stopped by a declined insertion keep steering: they
  // stop where layers meet, and turning away from them there makes more
  // cavities need frozen tets.)
  auto no_normal = [&](Index u) { return column_stop_[u] == ColumnStop::NoNormal; };
  int count = 0;
  for (bool skip_stopped : {true, false}) {
    for (Index i = 0; i < ncols; ++i) {
      const Index col = cols_begin[i];
      for (Index k = wall2faces_start_[col]; k < wall2faces_start_[col + 1]; ++k) {
        const auto& fc = face2cols_[wall2faces_[k]];
        if (skip_stopped && (no_normal(fc[0]) || no_normal(fc[1]) || no_normal(fc[2]))) continue;
        const Vec3& n = face_up_[wall2faces_[k]];
        if (n != Vec3{0, 0, 0}) normals[count++] = n;
      }
    }
    if (count > 0) break;
  }
  MostNormal mn = most_normal(normals, count);
  // On one sliding plane: the best direction within the plane, not the
  // projection of the best one in space (they differ where the wall meets
  // the plane obliquely, as a swept leading edge meets a symmetry plane).
  if (mn.ok && col_slide_[c][0] != kInvalid && col_slide_[c][1] == kInvalid) {
    const MostNormal in_plane = most_normal_in_plane(normals, count, slide_normal_[c][0]);
    if (in_plane.ok) mn = in_plane;
  }
  if (!mn.ok && count == 0 && columns_[c].size() >= 2) {
    // Every face of the column collapsed (its other columns merged): keep
    // going along its last step.
    const Index* col = columns_[c].data() + columns_[c].size() - 2;
    const Vec3 d = sub(m_.point(col[1]), m_.point(col[0]));
    const double l = norm(d);
    if (l > 0) {
      mn.x = scale(d, 1 / l);
      mn.ok = true;
    }
  }
  *ok = mn.ok;
  if (!mn.ok) return {0, 0, 0};
  Vec3 x = mn.x;
  if (!project_to_slides(c, x)) {
    *ok = false;
    return {0, 0, 0};
  }
  // In a sliding plane: lengthened so every face plane still moves by the
  // layer height (the projection shortened it).
  double low = INFINITY;
  for (int i = 0; i < count; ++i) low = std::min(low, dot(normals[i], x));
  if (low > 0 && low < 1)
    for (auto& v : x) v /= low;
  const double len = norm(x);
  if (len > opt_.max_stretch)
    for (auto& v : x) v *= opt_.max_stretch / len;
  return x;
}

bool LayerBuilder::insert_column(Index c, const Vec3& q) {
  const Index v = columns_[c].back();
  const MoveConstraint mc = slide_constraint(c);
  Index nv = kInvalid;
  Status s = Status::InvalidInput;
  // Above the first layer a fan column goes into its wedge after both its
  // bounds (before them, its cells' tets can stand in their way).
  if (!shares_bottom(c) && fan_waits(c)) return false;
  if (shares_bottom(c) && !last_sibling(c)) {
    // A sub-column whose siblings are not all extruded yet: the
    // multi-normal cavity (multi.cpp). The last one closes the gaps with
    // the ball minus K (the other sectors' faces are in K by then).
    for (bool close_gaps : {true, false}) {
      multi_seed(c, close_gaps);
      if (!seed_.empty()) s = inserter_.insert_seeded(seed_, q, mc, &frozen_, &nv);
      if (s == Status::Applied) break;
    }
    sync_wall_tris();
  } else {
    m_.ball(v, ball_);
    seed_.clear();
    for (Index t : ball_)
      if (!frozen_.contains(t)) seed_.push_back(t);
    // A column of one wall face (a multi-normal sector of one face, at a
    // trailing-edge corner) thins only its own prism: it may take a quarter
    // step too.
    s = insert_thinning(m_.point(v), q, mc, &nv, wall2faces_start_[c + 1] - wall2faces_start_[c] == 1 ? c : kInvalid);
  }
  note_decline(c, s);
  if (s != Status::Applied) return false;
  if (static_cast<Index>(vert2wall_.size()) < m_.num_verts()) vert2wall_.resize(m_.num_verts(), kInvalid);
  new_top_[c] = nv;
  set_top_col(nv, c);
  freeze_new_tets(c);
  return true;
}

// Inserts the point q (cavity seed_) stepping from base; where the cavity
// needs a frozen tet (q lies behind a neighbour's element of this or an
// earlier layer: thick layers at concave ridges), tries 0.75 and 0.5 of the
// step, so the layer gets locally thinner there instead of stopping; for
// column `quarter` (kInvalid: none) 0.25 too, unless what is in the way is
// a facing wall's layers (the stacks would interleave). The inserter keeps
// the mesh valid or declines it untouched.
Status LayerBuilder::insert_thinning(const Vec3& base, const Vec3& q, const MoveConstraint& mc, Index* nv,
                                     Index quarter) {
  Status s = Status::InvalidInput;
  for (double f : {1.0, 0.75, 0.5, 0.25}) {
    if (f == 0.25 && (quarter == kInvalid || blocked_by_facing_layers(quarter, inserter_.last_frozen_tet()))) break;
    s = inserter_.insert_seeded(seed_, f == 1.0 ? q : add(base, scale(sub(q, base), f)), mc, &frozen_, nv);
    if (s != Status::Frozen) break;
  }
  sync_wall_tris();
  return s;
}

// Columns c and u slide in the same planes (tags and normals, slot by slot).
bool LayerBuilder::same_slides(Index c, Index u) const {
  if (col_slide_[c] != col_slide_[u]) return false;
  const double same_plane = opt_.insert.surface_turn_cos();
  for (int k = 0; k < 2; ++k)
    if (col_slide_[c][k] != kInvalid && dot(slide_normal_[c][k], slide_normal_[u][k]) < same_plane) return false;
  return true;
}

std::vector<Vec3> LayerBuilder::column_slide_normals(Index c) const {
  std::vector<Vec3> out;
  for (int k = 0; k < 2; ++k)
    if (col_slide_[c][k] != kInvalid) out.push_back(slide_normal_[c][k]);
  return out;
}

// How a new point of column c may lie: in its sliding planes, if any.
MoveConstraint LayerBuilder::slide_constraint(Index c) const {
  const auto& slide = col_slide_[c];
  return slide[1] != kInvalid   ? MoveConstraint::ridge(slide[0], slide[1])
         : slide[0] != kInvalid ? MoveConstraint::surface(slide[0])
                                : MoveConstraint::interior();
}

// Favour the shorter quad diagonals: column c before neighbour u when the
// diagonal Q_c - top_u is shorter than Q_u - top_c.
std::vector<Index> LayerBuilder::order_columns(const std::vector<Index>& todo, const std::vector<Vec3>& targets) const {
  std::vector<int> wins(columns_.size(), 0);
  std::vector<char> in(columns_.size(), 0);
  for (Index c : todo) in[c] = 1;
  // Each face's three column pairs once: of c and u, the one whose diagonal
  // is shorter wins (a tie: neither), once per face holding both.
  for (const auto& cols : face2cols_)
    for (int i = 0; i < 3; ++i) {
      const Index c = cols[i], u = cols[(i + 1) % 3];
      if (u == c || !in[c] || !in[u]) continue;
      const double cu = norm(sub(targets[c], m_.point(columns_[u].back())));
      const double uc = norm(sub(targets[u], m_.point(columns_[c].back())));
      if (cu < uc) ++wins[c];
      if (uc < cu) ++wins[u];
    }
  // Only the order of neighbours decides a quad's diagonal: c goes before
  // a neighbour u when it has more wins (ties: the smaller index). Any order
  // keeping that for every pair of neighbours gives the same diagonals; this
  // one walks the columns by index and puts each one's earlier neighbours
  // first (a depth-first topological order), so consecutive insertions are
  // neighbours and find their tets in cache.
  auto before = [&](Index u, Index c) { return wins[u] > wins[c] || (wins[u] == wins[c] && u < c); };
  std::vector<Index> order;
  order.reserve(todo.size());
  std::vector<char> done(columns_.size(), 0);
  std::vector<std::pair<Index, Index>> stack;  // (column, next wall2faces_ entry to look at)
  for (Index c0 : todo) {
    if (done[c0]) continue;
    stack.assign(1, {c0, wall2faces_start_[c0]});
    while (!stack.empty()) {
      auto& [c, k] = stack.back();
      Index next = kInvalid;
      for (; k < wall2faces_start_[c + 1] && next == kInvalid; ++k)
        for (Index u : face2cols_[wall2faces_[k]])
          if (u != c && in[u] && !done[u] && before(u, c)) {
            next = u;
            break;
          }
      if (next != kInvalid) {
        --k;  // the same face may hold another earlier neighbour
        stack.push_back({next, wall2faces_start_[next]});
        continue;
      }
      done[c] = 1;
      order.push_back(c);
      stack.pop_back();
    }
  }
  return order;
}

bool LayerBuilder::next_layer() {
  if (layer_ >= opt_.layers) return false;
  const auto start = std::chrono::steady_clock::now();
  LayerStats st;
  st.layer = layer_;
  st.height = layer_height(layer_);
  st.height_min = st.height;
  double below = 0;
  for (int k = 0; k < layer_; ++k) below += layer_height(k);
  const Index nc = static_cast<Index>(columns_.size());
  reserve_for_layers();
  new_top_.assign(nc, kInvalid);
  // Emptied, not re-created: each face keeps its buffer from layer to layer.
  face_tets_.resize(face2cols_.size());
  for (auto& tets : face_tets_) tets.clear();
  gap_tets_.resize(gaps_.size());
  for (auto& tets : gap_tets_) tets.clear();
  // The interface normal of every wall face at the layer's start (wall
  // triangles point out of the domain: the opposite orientation), shared by
  // its columns' steps and the smoothing's height test.
  face_up_.resize(face2cols_.size());
  for (std::size_t f = 0; f < face2cols_.size(); ++f) {
    const auto& cols = face2cols_[f];
    face_up_[f] = unit_normal(m_.point(columns_[cols[0]].back()), m_.point(columns_[cols[2]].back()),
                              m_.point(columns_[cols[1]].back()));
  }
  std::vector<Vec3> targets(nc, Vec3{0, 0, 0}), steps(nc, Vec3{0, 0, 0});
  std::vector<double> heights(nc, 0.0);
  std::vector<Index> todo, fans;
  find_mates();
  map_column_tops();
  for (Index c = 0; c < nc; ++c) {
    if (column_stop_[c] != ColumnStop::Active) continue;
    const bool fitted = std::isfinite(col_cap_[c]);
    const double h = fitted ? column_height(c, layer_) : st.height;
    const double thickness = (fitted ? column_below(c, layer_) : below) + h;
    if (thickness > opt_.max_thickness) {
      column_stop_[c] = ColumnStop::ThicknessCap;
      continue;
    }
    if (fitted && thickness > col_cap_[c] * (1 + 1e-9)) {
      column_stop_[c] = ColumnStop::GapLimit;
      continue;
    }
    st.height_min = std::min(st.height_min, h);
    heights[c] = h;
    if (is_fan_column(c)) {
      fans.push_back(c);  // stepped from its bounds' steps, below
      continue;
    }
    bool ok = false;
    steps[c] = step(c, &ok);
    if (!ok) {
      column_stop_[c] = ColumnStop::NoNormal;
      continue;
    }
    todo.push_back(c);
  }
  for (Index c : fans) {
    bool ok = false;
    steps[c] = fan_step(c, steps, &ok);
    if (!ok) {
      column_stop_[c] = ColumnStop::FanBound;
      continue;
    }
    todo.push_back(c);
  }
  for (Index c : todo) {
    const Vec3 top = m_.point(columns_[c].back());
    for (int d = 0; d < 3; ++d) targets[c][d] = top[d] + heights[c] * steps[c][d];
  }
  st.attempted = static_cast<Index>(todo.size());
  // Volume vertices the layer would reach move out of its way first.
  cleared_ = 0;
  clearance_.resize(nc, 0.0);
  std::vector<double> step_len(nc, 0.0);
  for (Index c : todo) {
    step_len[c] = norm(sub(targets[c], m_.point(columns_[c].back())));
    if (clearance_[c] < 3 * step_len[c]) clear_column(c, targets[c]);
  }
  // Columns sharing a top (merged before) and, with merge_normals, columns
  // whose predicted elements invert go in as one point each, first
  // (Algorithm 2's order: merged normals, then mono-normals).
  const std::vector<std::vector<Index>> groups = merge_groups(todo, targets);
  std::vector<char> grouped(nc, 0);
  std::vector<const std::vector<Index>*> failed_groups;
  for (const auto& g : groups) {
    for (Index c : g) grouped[c] = 1;
    if (insert_group(g, targets[g[0]]))
      ++st.merged;
    else
      failed_groups.push_back(&g);
  }
  std::vector<Index> singles;
  for (Index c : todo)
    if (!grouped[c]) singles.push_back(c);
  // Multi-normals (sub-columns sharing their bottom) before mono-normals.
  std::vector<Index> remaining = order_multi_first(order_columns(singles, targets));
  if (layer_ == 0) transition_ends_first(remaining);
  // Fan columns above the first layer after all others (insert_column).
  std::stable_partition(remaining.begin(), remaining.end(),
                        [&](Index c) { return !is_fan_column(c) || shares_bottom(c); });
  std::vector<Index> multi_cols;
  for (Index c : remaining)
    if (shares_bottom(c)) multi_cols.push_back(c);
  for (st.sweeps = 0; st.sweeps < opt_.max_sweeps && !remaining.empty(); ++st.sweeps) {
    std::vector<Index> failed;
    for (Index c : remaining)
      if (!insert_column(c, targets[c])) failed.push_back(c);
    const bool progress = failed.size() < remaining.size();
    remaining.swap(failed);
    if (!progress) break;
  }
  log::debug("layer ", layer_ + 1, ": ", groups.size(), " merged groups, ", failed_groups.size(), " failed first");
  for (const auto* g : failed_groups) {
    if (insert_group(*g, targets[(*g)[0]])) {
      ++st.merged;
      continue;
    }
    remaining.insert(remaining.end(), g->begin(), g->end());
  }
  // Fan columns waiting for a bound that went in with its merged group just now.
  std::vector<Index> still;
  for (Index c : remaining)
    if (!is_fan_column(c) || !insert_column(c, targets[c])) still.push_back(c);
  remaining.swap(still);
  for (Index c : remaining) {
    column_stop_[c] = fan_waits(c) ? ColumnStop::FanBound
                                   : (column_facing_[c] ? ColumnStop::FacingLayers : ColumnStop::Insertion);
    st.declines.add(column_status_[c]);
  }
  for (Index c = 0; c < nc; ++c)
    if (new_top_[c] != kInvalid) {
      clearance_[c] -= step_len[c];  // the column came that much closer to what lies ahead
      columns_[c].push_back(new_top_[c]);
      ++column_layers_[c];
      ++st.inserted;
    }
  for (Index c : multi_cols) st.multi += columns_[c].size() > 1 && columns_[c].back() == new_top_[c];
  st.cleared = cleared_;
  collect_elements(st);
  smooth_layer(st);
  level_layer(st);
  if (opt_.swap_diagonals) swap_diagonals(st);
  // Gap elements after the swaps, which re-cut face prisms only.
  collect_gap_elements(st);
  drop_stale_input_hybrids();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log::info("layer ", layer_ + 1, "/", opt_.layers, ": inserted ", st.inserted, " of ", st.attempted, " points, ",
            st.prisms, " prisms, ", st.pyramids, " pyramids, ", st.tets, " tets, ", st.edge_elements, " edge- and ",
            st.point_elements, " point-based elements, ", st.cleared, " volume vertices moved out of the way, ",
            st.seconds, " s");
  stats_.push_back(st);
  ++layer_;
  return st.inserted > 0 && layer_ < opt_.layers;
}

// Layer optimisation: each new point's step is blended with its neighbours'
// (Laplacian smoothing of the directions), kept at least the layer height
// above every incident interface face and in its sliding planes; a point
// moves only if its whole ball stays positive and its worst tet does not
// get worse (relocate_vertex), so validity is never lost.
void LayerBuilder::smooth_layer(LayerStats& st) {
  const Index nc = static_cast<Index>(columns_.size());
  // Each extruded column's bottom and step, computed once and kept up to
  // date as points move (the passes see every move made before, as when
  // read from the mesh).
  std::vector<Index> base(nc, kInvalid);
  std::vector<Vec3> steps(nc, Vec3{0, 0, 0});
  auto refresh = [&](Index c) { steps[c] = sub(m_.point(new_top_[c]), m_.point(base[c])); };
  // (new top, column) of the columns whose new top is shared (merged), so
  // that moving it refreshes them all.
  std::vector<std::pair<Index, Index>> shared;
  for (Index c = 0; c < nc; ++c)
    if (new_top_[c] != kInvalid) {
      base[c] = columns_[c][columns_[c].size() - 2];
      refresh(c);
      const TopCol& tc = top_col_[new_top_[c]];
      if (tc.gen != top_col_stamp_ || tc.col != c) shared.emplace_back(new_top_[c], c);
    }
  std::sort(shared.begin(), shared.end());
  for (int pass = 0; pass < opt_.smoothing_passes; ++pass) {
    for (Index c = 0; c < nc; ++c) {
      if (new_top_[c] == kInvalid) continue;
      const Vec3 b = m_.point(base[c]);
      Vec3 own = steps[c], mean{0, 0, 0};
      int n = 0;
      for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k)
        for (Index u : face2cols_[wall2faces_[k]]) {
          if (u == c || new_top_[u] == kInvalid) continue;
          const Vec3& d = steps[u];
          for (int i = 0; i < 3; ++i) mean[i] += d[i];
          ++n;
        }
      if (n == 0) continue;
      // Same length as the own step, the direction blended.
      const double w = opt_.smoothing_weight, len = norm(own);
      Vec3 x;
      for (int i = 0; i < 3; ++i) x[i] = (1 - w) * own[i] / len + w * mean[i] / n / std::max(norm(mean) / n, 1e-300);
      const double xl = norm(x);
      if (!(xl > 0)) continue;
      for (auto& v : x) v *= len / xl;
      // The neighbours step alike (a flat or evenly curved patch): no move.
      if (norm(sub(x, own)) <= 1e-6 * len) continue;
      if (!keeps_height(c, x, column_height(c, layer_)) || !project_to_slides(c, x)) continue;
      Vec3 target;
      for (int i = 0; i < 3; ++i) target[i] = b[i] + x[i];
      if (relocate_vertex(m_, new_top_[c], target) != Status::Applied) continue;
      ++st.smoothed;
      // The moved point may be the top of merged columns too.
      const auto group = std::equal_range(shared.begin(), shared.end(), std::make_pair(new_top_[c], Index{-1}),
                                          [](const auto& p, const auto& q) { return p.first < q.first; });
      if (group.first == group.second) refresh(c);
      for (auto it = group.first; it != group.second; ++it) refresh(it->second);
    }
  }
}

// The step x from the layer's base vertex offsets every incident interface
// face plane by at least the layer height (1e-9 relative slack).
bool LayerBuilder::keeps_height(Index c, const Vec3& x, double h) const {
  for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k) {
    // The face's bottoms (tops at the layer's start) have not moved since
    // next_layer computed its normal.
    const Vec3& nrm = face_up_[wall2faces_[k]];
    if (dot(nrm, x) < h * (1 - 1e-9)) return false;
  }
  return true;
}

// Keeps a step in the column's sliding planes: along the intersection line
// of two, in the plane of one. False when two planes are parallel.
bool LayerBuilder::project_to_slides(Index c, Vec3& x) const {
  const auto& slide = col_slide_[c];
  if (slide[1] != kInvalid) {
    const Vec3 dir = cross(slide_normal_[c][0], slide_normal_[c][1]);
    const double l2 = dot(dir, dir);
    if (l2 < 1e-16) return false;
    const double xd = dot(x, dir) / l2;
    for (int d = 0; d < 3; ++d) x[d] = xd * dir[d];
  } else if (slide[0] != kInvalid) {
    const Vec3& s = slide_normal_[c][0];
    const double xs = dot(x, s);
    for (int d = 0; d < 3; ++d) x[d] -= xs * s[d];
  }
  return true;
}

// Room for the next layers (up to 16 at a time) in the mesh and the element
// list, so they are not regrown (and copied) layer after layer: a layer adds
// about one vertex per column and four tets and one element per wall face.
void LayerBuilder::reserve_for_layers() {
  const std::size_t per_layer = face2cols_.size() + gaps_.size();
  if (elements_.capacity() >= elements_.size() + per_layer) return;
  const Index ahead = std::min(opt_.layers - layer_, 16);
  const Index nc = static_cast<Index>(columns_.size()), nf = static_cast<Index>(face2cols_.size());
  m_.reserve(m_.num_verts() + ahead * nc, m_.num_tet_slots() + ahead * 4 * nf);
  elements_.reserve(elements_.size() + static_cast<std::size_t>(ahead) * per_layer);
}

void LayerBuilder::run() {
  while (next_layer()) {
  }
  improve_volume();
  drop_stale_input_hybrids();
}

// Prisms and pyramids the input had where cavities went are plain tets now
// (the builder's own are recorded only by record_hybrids): their records go,
// so the mesh checks valid after every layer.
void LayerBuilder::drop_stale_input_hybrids() {
  if (m_.hybrids.empty()) return;
  const Index stale = drop_broken_hybrids(m_);
  if (stale > 0) log::info("hybrid elements of the input re-meshed by the layers (now tets): ", stale);
}

void LayerBuilder::improve_volume() {
  if (opt_.volume_target_mean_ratio == 0) return;
  ImproveOptions io;
  io.target_mean_ratio = opt_.volume_target_mean_ratio;
  io.slide_tags = opt_.slide_tags;
  volume_stats_ = improve_unfrozen(m_, &frozen_, io);
  log::info("volume outside the layers: ", volume_stats_.below_before, " -> ", volume_stats_.below_after,
            " tets below mean ratio ", io.target_mean_ratio, ", worst ", volume_stats_.worst_before, " -> ",
            volume_stats_.worst_after, " (", volume_stats_.edge_removals, " edge removals, ", volume_stats_.face_swaps,
            " face swaps, ", volume_stats_.moves, " vertex moves, ", volume_stats_.insertions, " new vertices)");
}

}  // namespace lamina
