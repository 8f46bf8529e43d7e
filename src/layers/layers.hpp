// Boundary-layer insertion by constrained point insertion (Section 3,
// Algorithm 2: merged normals, multi-normals, mono-normals).
//
// Every wall vertex owns a column; with multi-normals (multi.cpp) a vertex
// on an open ridge or convex corner owns one column per smooth sector of
// its faces, and the gaps between them get edge- and point-based elements. Layer k moves each column top v to
// Q = v + h_k x (x: the most normal step of the interface faces around v) by
// inserting Q with the cavity seeded by B_v - K (K: the frozen layer tets).
// The cone from Q over the cavity creates the edge v-Q; a wall face whose
// three columns were extruded gets K1 = [A,B,C,A'], K2 = [A',B',B,C],
// K3 = [C',A',B',C]: a prism, recorded in K. A column whose point cannot be
// inserted (after re-sweeps for Schonhardt configurations) stops: its faces
// get pyramids or tets, and the mesh stays valid.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"
#include "operators/frozen.hpp"
#include "operators/improve.hpp"
#include "operators/reinsert.hpp"

namespace lamina {

struct LayerOptions {
  int layers = 10;                 // N
  double first_height = 1e-3;      // h0
  double growth = 1.2;             // r: h_k = h0 r^k
  double max_thickness = std::numeric_limits<double>::infinity();  // cap on the total
  // Where two parts of the wall face each other closer than their two
  // stacks, each column's layers fill at most this fraction of its gap: the
  // growth is lowered per column so the N layers fit (gaps.cpp); 0: off
  // (the stacks meet and stop: ColumnStop::FacingLayers).
  double gap_fraction = 0.3;
  std::vector<Index> wall_tags;    // surfaces that grow layers
  std::vector<Index> slide_tags;   // symmetry planes: column points stay in them
  double max_stretch = 3.0;        // cap on |x| (the step at folds)
  int max_sweeps = 10;             // re-sweeps over points not inserted yet
  int smoothing_passes = 2;        // layer optimisation: direction smoothing passes (0: none)
  int level_passes = 3;            // layer optimisation: offset levelling passes (level.cpp; 0: none)
  bool swap_diagonals = true;      // layer optimisation: quad diagonal swaps
  bool merge_normals = true;       // fictive extrusion: merge normals where predicted elements invert
  double merge_min_top_area = 0.2; // ... or where a face's top would shrink below this fraction of its bottom (0: off)
  // Multi-normals (multi.cpp): a wall vertex on an open (convex) ridge or
  // corner, where the wall turns by more than feature_angle_deg, gets one
  // column per smooth sector of its faces; edge- and point-based elements
  // fill the gaps between them.
  bool multi_normals = true;
  double feature_angle_deg = 30.0;
  // Fans (fans.cpp): where the two sub-columns of a split wall vertex lean
  // more than this apart (a trailing edge: nearly 180 deg), columns with no
  // wall face of their own go between them, evenly spaced, so no wedge of
  // the fan is wider than this; every fan of a ridge line gets as many.
  // None at corners, next to them, or on a ridge line reaching a closed
  // ridge. 180: no fans.
  double fan_angle_deg = 90.0;
  double smoothing_weight = 0.5;   // blend of a column's own step with its neighbours' mean
  // Options of the constrained inserter. New boundary triangles on sliding
  // planes are as thin as the layer (angles ~ h / edge), so no minimum angle
  // is imposed here, only orientation and at most 5 deg of turn (the planes
  // stay planes where one tag covers several); no Steiner points.
  ReinsertOptions insert{0.0, 50000, 64, false, 5.0};
  // After the last layer (run()): improve the tets outside K below this
  // mean ratio (operators/improve.hpp); 0 turns it off.
  double volume_target_mean_ratio = 0.2;
};

// Why a column stopped (or kActive).
enum class ColumnStop : std::uint8_t {
  Active = 0,
  NoNormal,        // empty cone of visible directions (a saddle multi-normals do not split)
  Insertion,       // the constrained inserter declined (see stop_status)
  NonSlidingSurface,  // the wall vertex touches a surface it may not slide on
  ThicknessCap,
  FacingLayers,    // declined on the layers of a wall part facing it across a narrow gap (facing.cpp)
  GapLimit,        // its gap-fitted thickness is reached with growth 1 (gaps.cpp)
  FanBound,        // a fan column whose bounds stopped or turn (nearly) opposite (fans.cpp)
  kCount
};
const char* to_string(ColumnStop s);

// Two wall points a, b with unit normals (into the domain) face each other:
// normals more than 120 deg apart (kWallsFacingCos), and each point within
// 60 deg of the other's normal (kWallsFacingCone). A concave ridge of about
// 90 deg fails the first; the two sides of a thin trailing edge, where one
// side's points lie along the other's tangent plane, fail the second
// (facing.cpp).
constexpr double kWallsFacingCos = -0.5;  // cos 120 deg: normals at least this far apart
constexpr double kWallsFacingCone = 0.5;  // cos 60 deg: each point this near the other's normal
bool walls_face(const Vec3& wa, const Vec3& na, const Vec3& wb, const Vec3& nb);

struct LayerStats {
  int layer = 0;
  double height = 0;      // the nominal height, first_height * growth^layer
  // The least height asked of a column in this layer: below `height` where
  // columns are fitted into a gap (a declined step retried thinner is
  // shorter still: first_height_ratio reports what was reached).
  double height_min = 0;
  Index attempted = 0, inserted = 0;
  Index prisms = 0, pyramids = 0, tets = 0;  // elements of this layer by kind
  int sweeps = 0;
  Index smoothed = 0;     // layer points moved by the optimisation's direction smoothing
  Index levelled = 0;     // moves of layer points by its offset levelling (level.cpp)
  Index swaps = 0;        // quad diagonals swapped by the optimisation
  Index merged = 0;       // points inserted along merged normals (each for 2+ columns)
  Index multi = 0;        // points inserted along multi-normals (sub-columns of a split wall vertex)
  Index cleared = 0;      // volume vertices moved out of the layer's way first (clear_column)
  Index edge_elements = 0;   // gap elements between the sub-columns of a ridge edge
  Index point_elements = 0;  // gap elements between the sub-columns of a corner
  double seconds = 0;
  StatusCounts declines;  // last status of each column that stopped here
};

// Where a layer element stands: on a wall face, or in the gap between the
// sub-columns of a split ridge edge (edge-based) or corner (point-based).
enum class ElementBase : std::uint8_t { Face = 0, Edge, Point };

// A layer element recovered from K: the wall face it stands on (kInvalid
// for gap elements), the layer, and its tets (a gap element may have more
// than three: `gap_tets`).
struct LayerElement {
  Index wall_tri = kInvalid;
  Index face = kInvalid;           // its wall face (index into wall_tris()), base == Face
  ElementBase base = ElementBase::Face;
  Index gap = kInvalid;            // gap cell index (base != Face)
  std::vector<Index> gap_tets;     // all tets of a gap element
  int layer = 0;
  HybridType type = HybridType::Prism;  // Prism, Pyramid, Hex (gap cells); `is_tet` for a single tet
  bool is_tet = false;
  // Gmsh order (prism: bottom 0-2, top 3-5; pyramid: base 0-3, apex 4; hex: bottom 0-3, top 4-7)
  std::array<Index, kMaxHybridVerts> verts{};
  std::array<Index, kMaxHybridParts> tets{kInvalid, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid};
  bool complete = false;  // the frozen tets found are exactly the expected 3 / 2 / 6 / 1
  bool merged = false;    // stands on merged columns (its pyramid base is bent: written as tets)
};

class LayerBuilder {
 public:
  // Throws Error when a wall tag has no triangle or options are out of range.
  LayerBuilder(Mesh& m, LayerOptions options);
  ~LayerBuilder();
  LayerBuilder(const LayerBuilder&) = delete;
  LayerBuilder& operator=(const LayerBuilder&) = delete;

  // Inserts the next layer; returns false when every column has stopped
  // or all N layers are done.
  bool next_layer();
  // All N layers, then the volume outside K improved (improve_volume).
  void run();
  // Swaps and moves outside K where tets are below
  // options.volume_target_mean_ratio (no-op when that is 0).
  void improve_volume();
  const ImproveStats& volume_stats() const { return volume_stats_; }

  const std::vector<LayerStats>& stats() const { return stats_; }
  const FrozenSet& frozen() const { return frozen_; }
  const std::vector<LayerElement>& elements() const { return elements_; }
  // Per wall vertex (index into wall_verts()): number of layers reached and stop reason.
  const std::vector<Index>& wall_verts() const { return wall_verts_; }
  const std::vector<int>& column_layers() const { return column_layers_; }
  // Per column: its growth (LayerOptions::growth unless fitted into a gap)
  // and its gap-fitted thickness (infinity where no facing wall is near).
  const std::vector<double>& column_growth() const { return col_growth_; }
  const std::vector<double>& column_gap_thickness() const { return col_cap_; }
  // The stack the options ask for: N layers from h0 at the growth, at most
  // the thickness cap.
  double requested_thickness() const;
  const std::vector<ColumnStop>& column_stops() const { return column_stop_; }
  const std::vector<Status>& column_status() const { return column_status_; }
  // Per column stopped as NonSlidingSurface: the surface tag it touches that
  // is not in slide_tags, or kInvalid when it touches three or more sliding
  // planes (a column slides along at most two); kInvalid for other columns.
  const std::vector<Index>& column_blocking_tag() const { return col_block_tag_; }
  // Column c's sliding planes: none, one or two unit normals (at its wall
  // vertex); its points stay in them.
  std::vector<Vec3> column_slide_normals(Index c) const;
  // The sectors multi-normals split the wall vertex of column c into, by the
  // builder's rules whatever multi_normals is (multi.cpp: split at open
  // ridges, mixed corners when every sector is visible, saddles at a subset
  // of their open ridges, a second cut where one open ridge ends; whole on
  // two sliding planes, for a fan that is not a single one, or of more than 8
  // sectors): the inward unit normals of each sector's faces. `faces`: all
  // the vertex's wall faces (indices into wall_tris()).
  std::vector<std::vector<Vec3>> wall_vertex_sectors(Index c, const std::vector<Index>& faces) const;
  // Column c, layer k: the vertex (k = 0: its wall vertex). With
  // multi-normals a wall vertex has several columns (wall_verts()[c] is the
  // wall vertex of column c, repeated).
  Index column_vertex(Index w, int k) const { return columns_[w][k]; }
  // Wall face (index into wall_tris()) -> its 3 columns (wall order).
  const std::vector<std::array<Index, 3>>& face_columns() const { return face2cols_; }
  // Gap cells between sub-columns: columns in cyclic order (ridge edge:
  // a1, a2, b2, b1, or a1, a2, b, b where one end is not split; corner: the
  // fan of its sub-columns). Between ends with different fans, one cell:
  // the first `ends` columns are one end's wedge path, the others the
  // other end's, reversed.
  struct GapCell {
    std::vector<Index> cols;
    ElementBase base = ElementBase::Edge;
    int ends = 0;
  };
  const std::vector<GapCell>& gaps() const { return gaps_; }
  // Columns created by multi-normal splits (not the first of each vertex),
  // fan columns among them.
  Index num_split_columns() const { return num_split_; }
  // Fan columns: no wall face, between the two sub-columns lo and hi of a
  // split wall vertex, at fraction t of the turn from lo to hi.
  struct FanColumn {
    Index lo = kInvalid, hi = kInvalid;
    double t = 0;
  };
  Index num_fan_columns() const { return num_fan_; }
  bool is_fan_column(Index c) const { return c < static_cast<Index>(fan_.size()) && fan_[c].lo != kInvalid; }
  FanColumn fan_column(Index c) const { return is_fan_column(c) ? fan_[c] : FanColumn{}; }
  const std::vector<Index>& wall_tris() const { return wall_tris_; }
  // Records the layer elements as HybridElement (prisms, pyramids) in the
  // mesh, tagged with their layer: first every element that can is re-cut
  // to the smallest-vertex rule readers use (conform_hybrids), so writing and
  // reading it back gives the same tets; the others stay tets, and so do
  // elements with an inverted corner (hybrid_corners_consistent). Returns
  // how many complete elements stayed tets for that reason.
  Index record_hybrids();
  // Returns how many elements were re-cut.
  Index conform_hybrids();
  double layer_height(int k) const;

 private:
  void collect_wall();
  void sync_wall_tris();
  Vec3 step(Index w, bool* ok);
  bool insert_column(Index w, const Vec3& q);
  MoveConstraint slide_constraint(Index c) const;
  Status insert_thinning(const Vec3& base, const Vec3& q, const MoveConstraint& mc, Index* nv,
                         Index quarter = kInvalid);
  void freeze_new_tets(Index w);
  void drop_stale_input_hybrids();
  void collect_elements(LayerStats& st);
  void smooth_layer(LayerStats& st);
  // level.cpp
  void level_layer(LayerStats& st);
  bool levels(Index c, const Vec3& step) const;
  void swap_diagonals(LayerStats& st);
  std::vector<std::vector<Index>> merge_groups(const std::vector<Index>& todo, std::vector<Vec3>& targets);
  bool insert_group(const std::vector<Index>& group, const Vec3& q);
  void find_mates();
  void shared_top_heads(const std::vector<Index>& cols, std::vector<Index>& head);
  std::uint32_t vertex_stamp();
  void map_column_tops();
  void reserve_for_layers();
  void find_face_neighbours();
  void set_top_col(Index v, Index c);
  bool freeze_by_columns(Index c);
  bool keeps_height(Index c, const Vec3& x, double h) const;
  // facing.cpp
  void note_decline(Index c, Status s);
  Vec3 column_wall_normal(Index c) const;
  Index column_of_vertex(Index v);
  bool blocked_by_facing_layers(Index c, Index t);
  // gaps.cpp
  std::vector<double> facing_gaps(const std::vector<Index>& tris, double radius) const;
  void fit_gaps();
  double column_height(Index c, int k) const;
  double column_below(Index c, int k) const;
  std::vector<double> col_growth_;  // column -> its growth (opt_.growth unless fitted into a gap)
  std::vector<double> col_cap_;     // column -> its gap-fitted thickness, or infinity
  std::vector<char> column_facing_;  // column -> its last Frozen decline met a facing wall's layers
  std::vector<Index> vert2col_;      // column_of_vertex's map, for layer vert2col_layer_
  int vert2col_layer_ = -1;
  // clear.cpp
  Index clear_column(Index c, const Vec3& q);
  Index cleared_ = 0;  // volume vertices moved by clear_column in the current layer
  std::vector<double> clearance_;  // column -> how far ahead of its top the nearest volume vertex is (estimate)
  bool is_layer_vertex(Index v) const { return v < static_cast<Index>(layer_vertex_.size()) && layer_vertex_[v]; }
  bool project_to_slides(Index c, Vec3& x) const;
  bool same_slides(Index c, Index u) const;
  std::vector<Index> order_columns(const std::vector<Index>& todo, const std::vector<Vec3>& targets) const;
  // multi.cpp
  void split_multi_columns();
  // An edge of a vertex fan where the wall turns sharply over a convex edge:
  // faces f, g sharing it, endpoints v (the split vertex) and u.
  struct SplitEdgeRef {
    Index f, g, v, u;
  };
  // A wall face seen from one of its vertices v: face (v, x, y), wall order.
  struct FanFace {
    Index face, x, y;
  };
  bool order_fan(Index v, const std::vector<Index>& faces, std::vector<FanFace>& fan) const;
  int fan_sectors(Index v, const std::vector<FanFace>& fan, std::vector<int>& sector,
                  std::vector<SplitEdgeRef>& split, bool* closed_ridge = nullptr) const;
  int vertex_sectors(Index c, const std::vector<Index>& faces, std::vector<FanFace>& fan, std::vector<int>& sector,
                     std::vector<SplitEdgeRef>& split, bool* closed_ridge = nullptr) const;
  Index add_sub_column(Index c, Index v);
  void add_fans(const std::vector<SplitEdgeRef>& edges, const std::vector<int>& col2sectors);
  static constexpr double kMaxFanTurnDeg = 175.0;  // wider wedges get no fan
  double wedge_turn_deg(Index lo, Index hi) const;
  void add_fan_columns(Index lo, Index hi, int wedges);
  // The fan columns among the columns of c's wall vertex.
  Index fan_siblings(Index c) const;
  std::vector<Index> wedge_path(Index a1, Index a2) const;
  Vec3 fan_step(Index c, const std::vector<Vec3>& steps, bool* ok) const;
  // A fan column whose bounds do not both have this layer's point yet.
  bool fan_waits(Index c) const {
    return is_fan_column(c) && (new_top_[fan_[c].lo] == kInvalid || new_top_[fan_[c].hi] == kInvalid);
  }
  void add_gap_cells(const std::vector<SplitEdgeRef>& edges);
  void rebuild_wall2faces();
  Index face_column(Index f, Index v) const;
  bool shares_bottom(Index c) const;
  bool last_sibling(Index c) const;
  void multi_seed(Index c, bool close_gaps);
  void keep_connected_seed(Index c);
  void collect_gap_elements(LayerStats& st);
  static constexpr int kMaxGapColumns = 8;  // a corner gap holds at most 8 columns
  bool gap_element(const Index* bottom, const Index* top, int n, LayerElement& e) const;
  void settle_gap_elements();
  void split_transition_elements();
  bool split_transition(const LayerElement& e, std::vector<LayerElement>& parts) const;
  std::vector<Index> order_multi_first(const std::vector<Index>& order) const;
  void transition_ends_first(std::vector<Index>& order) const;

  Mesh& m_;
  LayerOptions opt_;
  Reinserter inserter_;
  Reinserter clear_inserter_;  // clear_column's moves: opt_.insert with a minimum angle for new boundary triangles
  FrozenSet frozen_;
  std::vector<Index> wall_tris_;       // triangle ids of the wall (followed through renames: sync_wall_tris)
  std::vector<Index> tri2wall_;        // triangle id -> its index in wall_tris_, or kInvalid
  std::vector<Index> wall_verts_;      // distinct wall vertices (column ids)
  std::vector<Index> vert2wall_;       // mesh vertex -> column id of its wall vertex, or kInvalid
  std::vector<Index> wall2faces_, wall2faces_start_;  // CSR column -> wall faces (index into wall_tris_)
  std::vector<std::array<Index, 3>> face2cols_;      // wall face -> its 3 columns (wall order)
  std::vector<std::array<Index, 2>> col_slide_;  // up to two sliding planes of each column
  std::vector<std::array<Vec3, 2>> slide_normal_;  // their unit normals at the wall vertex
  std::vector<std::vector<Index>> face_tets_;  // wall face -> tets frozen for it in the current layer
  std::vector<Vec3> face_up_;                  // wall face -> unit interface normal at the current layer's start
  std::vector<GapCell> gaps_;                  // gap cells between sub-columns
  std::vector<Index> col2gaps_, col2gaps_start_;  // CSR column -> gap cells
  std::vector<std::vector<Index>> gap_tets_;   // gap cell -> tets frozen for it in the current layer
  std::vector<Index> col_sibling_;             // column -> first column of its wall vertex
  std::vector<std::vector<Index>> siblings_;   // first column of a split vertex -> its columns (fan order), else empty
  Index num_split_ = 0;
  std::vector<FanColumn> fan_;                 // column -> its fan bounds (lo == kInvalid: not a fan column)
  Index num_fan_ = 0;
  std::vector<std::vector<Index>> columns_;  // column -> vertices bottom to top
  std::vector<int> column_layers_;
  std::vector<ColumnStop> column_stop_;
  std::vector<Status> column_status_;
  std::vector<Index> col_block_tag_;  // see column_blocking_tag()
  std::vector<LayerStats> stats_;
  std::vector<LayerElement> elements_;
  std::vector<Index> new_top_;         // column -> vertex inserted in the current layer
  std::vector<Index> ball_, seed_;     // walk buffers
  std::vector<int> vslot_;             // freeze_new_tets: vertex -> slot (valid where vslot_gen_ == vslot_stamp_)
  std::vector<std::uint32_t> vslot_gen_;
  std::uint32_t vslot_stamp_ = 0;
  struct TopCol {
    std::uint32_t gen = 0;  // valid when == top_col_stamp_
    Index col = kInvalid;
  };
  std::vector<char> layer_vertex_;  // vertex -> a column's (wall vertex or inserted point)
  std::vector<TopCol> top_col_;  // vertex -> column it is the bottom or new top of (see map_column_tops)
  std::uint32_t top_col_stamp_ = 0;
  std::vector<Index> face2faces_;  // 3 per wall face: the face across edge (col e, col e+1), or kInvalid
  std::vector<Index> face2elem_;   // swap_diagonals: wall face -> its complete prism of the layer
  std::vector<std::vector<Index>> mates_;  // column -> all active columns sharing its top (incl. itself), or empty
  int layer_ = 0;
  Index first_element_of_layer_ = 0;  // elements_ index where the current layer starts
  ImproveStats volume_stats_;         // what improve_volume did
};

// y+ based first height (documented in layers.cpp): flat-plate skin friction
// cf = 0.026 Re_x^(-1/7) (Schlichting-type power law, Re_x = Re at x = L),
// u_tau = U sqrt(cf / 2), y = y+ nu / u_tau; in units of L with U = nu Re / L:
//   h0 = y+ L / (Re sqrt(cf / 2)).
double first_height_from_yplus(double yplus, double reynolds, double ref_length);

}  // namespace lamina
