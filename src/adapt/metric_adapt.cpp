#include "adapt/metric_adapt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "adapt/gradation.hpp"
#include "base/error.hpp"
#include "base/json.hpp"
#include "geometry/ridge.hpp"
#include "mesh/classify.hpp"
#include "mesh/vec3.hpp"
#include "operators/collapse.hpp"
#include "operators/relocate.hpp"
#include "operators/slide.hpp"
#include "operators/swap.hpp"

namespace lamina {
namespace {

using Edge = std::array<Index, 2>;
using Quad = std::array<Index, 4>;

double length(const Mesh& m, const std::vector<double>& f, Index a, Index b) {
  return metric_edge_length(metric_at(f, a), metric_at(f, b), sub(m.point(b), m.point(a)));
}

double quality(const Mesh& m, const std::vector<double>& f, const Quad& q) {
  const Metric ma = metric_at(f, q[0]), mb = metric_at(f, q[1]), mc = metric_at(f, q[2]), md = metric_at(f, q[3]);
  return metric_mean_ratio({m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3])}, {&ma, &mb, &mc, &md});
}

Quad quad_of(const Mesh& m, Index t) {
  const Index* v = m.tet(t);
  return {v[0], v[1], v[2], v[3]};
}

class MetricQuality final : public TetMeasure {
 public:
  explicit MetricQuality(const std::vector<double>& f) : f_(f) {}
  double operator()(const Mesh& m, const Quad& q) const override { return quality(m, f_, q); }

 private:
  const std::vector<double>& f_;
};

int class_rank(VertexClass k) {
  switch (k) {
    case VertexClass::Interior: return 0;
    case VertexClass::Surface: return 1;
    case VertexClass::Ridge: return 2;
    default: return 3;
  }
}

class Adapter {
 public:
  // graded: per vertex, 1 where f holds a graded metric (gradation.hpp;
  // empty: none). Graded vertices keep theirs when moved, and new vertices
  // next to one interpolate, instead of evaluating the metric function.
  Adapter(Mesh& m, std::vector<double>& f, std::vector<char>& graded, const MetricAdaptOptions& o)
      : m_(m), f_(f), graded_(graded), o_(o), inserter_(m, o.reinsert), measure_(f) {
    for (Index e = 0; e < m.num_edges(); ++e)
      features_[key(m.edge2verts[2 * e], m.edge2verts[2 * e + 1])] = e;
    surface_tags_ = m.tri2tag;
    std::sort(surface_tags_.begin(), surface_tags_.end());
    surface_tags_.erase(std::unique(surface_tags_.begin(), surface_tags_.end()), surface_tags_.end());
  }

  void pass(MetricAdaptPass& p) {
    auto timed = [&p](double& seconds, auto&& step) {
      const auto t0 = std::chrono::steady_clock::now();
      step();
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    timed(p.split_seconds, [&] { split(p); });
    timed(p.collapse_seconds, [&] { collapse(p); });
    timed(p.swap_seconds, [&] { swap(p); });
    timed(p.smooth_seconds, [&] { smooth(p); });
  }

 private:
  static Edge key(Index a, Index b) { return {std::min(a, b), std::max(a, b)}; }

  bool frozen_in(const std::vector<Index>& tets) const {
    if (!o_.frozen) return false;
    for (Index t : tets)
      if (o_.frozen->contains(t)) return true;
    return false;
  }

  bool graded(Index v) const { return !graded_.empty() && graded_[v]; }
  // The metric function applies at v (not graded).
  bool follows_function(Index v) const { return o_.metric_function && !graded(v); }

  // The metric of a new vertex at x on edge (a, b), and whether it is
  // graded (either end is).
  Metric metric_between(const Vec3& x, Index a, Index b, bool* is_graded) const {
    *is_graded = graded(a) || graded(b);
    if (o_.metric_function && !*is_graded) return o_.metric_function(x);
    const Metric ma = metric_at(f_, a), mb = metric_at(f_, b);
    const Metric* ms[2] = {&ma, &mb};
    const double w[2] = {0.5, 0.5};
    return interpolate_metric(ms, w, 2);
  }

  // A new vertex: its metric, and whether it is graded.
  void set_new_vertex(Index v, const Metric& metric, bool is_graded) {
    f_.resize(6 * static_cast<std::size_t>(m_.num_verts()));
    set_metric(f_, v, metric);
    if (!graded_.empty()) {
      graded_.resize(m_.num_verts(), 0);
      graded_[v] = is_graded;
    }
  }

  // The boundary triangles on edge (a, b), from its shell.
  void edge_tris(Index a, Index b, std::vector<Index>& tris) const {
    tris.clear();
    for (Index t : shell_) {
      const Index* v = m_.tet(t);
      for (int i = 0; i < 4; ++i) {
        if (v[i] == a || v[i] == b) continue;  // face i contains a and b
        const FaceLink l = m_.mirror(t, i);
        if (link_is_tri(l) && std::find(tris.begin(), tris.end(), link_tri_index(l)) == tris.end())
          tris.push_back(link_tri_index(l));
      }
    }
  }

  // How the new point of edge (a, b) is constrained, and where the model
  // puts it (`onto`, the midpoint when there is no model entity); false for
  // an edge the inserter cannot split (non-manifold boundary).
  bool split_plan(Index a, Index b, MoveConstraint& c, Vec3& onto) {
    edge_tris(a, b, tris_);
    const Vec3 mid = scale(add(m_.point(a), m_.point(b)), 0.5);
    onto = mid;
    const auto feature = features_.find(key(a, b));
    if (tris_.empty()) {
      if (feature != features_.end()) return false;  // a feature edge inside the volume
      c = MoveConstraint::interior();
      return true;
    }
    if (tris_.size() != 2) return false;
    const Index t0 = m_.tri2tag[tris_[0]], t1 = m_.tri2tag[tris_[1]];
    const geom::Geometry* g = o_.geometry;
    geom::Projection pr;
    if (t0 == t1 && feature == features_.end()) {
      c = MoveConstraint::surface(t0);
      if (g && g->has_surface(t0)) pr = g->project_surface(t0, mid, nullptr);
    } else {
      c = MoveConstraint::ridge(std::min(t0, t1), std::max(t0, t1));
      if (g && t0 != t1) pr = geom::project_to_ridge(*g, t0, t1, mid);
      else if (g && feature != features_.end() && g->has_curve(m_.edge2tag[feature->second]))
        pr = g->project_curve(m_.edge2tag[feature->second], mid, nullptr);
    }
    if (pr.ok && finite(pr.point)) onto = pr.point;
    return true;
  }

  // Splits (a, b) at its midpoint, then moves the new point onto the model
  // (Algorithm 1: the move's cavity takes what is in the way) when it is off.
  Status split_edge(Index a, Index b, MetricAdaptPass& p) {
    m_.shell(a, b, shell_);
    if (shell_.empty()) return Status::InvalidInput;
    if (frozen_in(shell_)) return Status::Frozen;
    MoveConstraint c;
    Vec3 onto;
    if (!split_plan(a, b, c, onto)) return Status::Topology;
    Index nv = kInvalid;
    const Vec3 mid = scale(add(m_.point(a), m_.point(b)), 0.5);
    bool mid_graded = false;
    const Metric at_mid = metric_between(mid, a, b, &mid_graded);
    const Status s = inserter_.insert_seeded(shell_, mid, c, o_.frozen, &nv);
    if (s != Status::Applied) return s;
    set_new_vertex(nv, at_mid, mid_graded);
    m_.vert2class[nv] = c.motion == Motion::Interior  ? VertexClass::Interior
                        : c.motion == Motion::Surface ? VertexClass::Surface
                                                      : VertexClass::Ridge;
    const auto feature = features_.find(key(a, b));
    if (feature != features_.end()) {
      const Index e = feature->second, tag = m_.edge2tag[e];
      m_.edge2verts[2 * e] = a;
      m_.edge2verts[2 * e + 1] = nv;
      features_.erase(feature);
      features_[key(a, nv)] = e;
      features_[key(nv, b)] = m_.add_edge(nv, b, tag);
    }
    if (dist(onto, mid) > (o_.geometry ? o_.geometry->tolerance() : 0)) {
      const Index before = m_.num_verts();
      const Status moved = inserter_.move(nv, onto, c, o_.frozen);
      p.projection_status.add(moved);
      if (moved == Status::Applied && follows_function(nv)) set_metric(f_, nv, o_.metric_function(onto));
      // A Steiner point that unblocked the move is a vertex too.
      for (Index w = before; w < m_.num_verts(); ++w) {
        bool w_graded = false;
        const Metric mw = metric_between(m_.point(w), a, b, &w_graded);
        set_new_vertex(w, mw, w_graded);
        m_.vert2class[w] = VertexClass::Interior;
      }
    }
    return Status::Applied;
  }

  void split(MetricAdaptPass& p) {
    std::vector<std::pair<double, Edge>> todo;
    for (const Edge& e : tet_edges(m_)) {
      const double l = length(m_, f_, e[0], e[1]);
      if (l > o_.split_length) todo.push_back({l, e});
    }
    std::sort(todo.begin(), todo.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    for (const auto& [l, e] : todo) {
      if (!m_.vert_alive(e[0]) || !m_.vert_alive(e[1])) continue;
      const Status s = split_edge(e[0], e[1], p);
      if (s == Status::InvalidInput) continue;  // the edge is gone (an earlier cavity took it)
      p.split_status.add(s);
      p.splits += s == Status::Applied;
    }
  }

  // The metric checks of collapsing v into u: no new edge longer than the
  // split length, the worst new tet not below min(collapse_quality, worst old).
  bool collapse_ok(Index v, Index u) {
    m_.ball(v, ball_);
    double worst_old = INFINITY, worst_new = INFINITY;
    for (Index t : ball_) {
      Quad q = quad_of(m_, t);
      worst_old = std::min(worst_old, quality(m_, f_, q));
      if (std::find(q.begin(), q.end(), u) != q.end()) continue;
      for (Index& x : q) {
        if (x == v) x = u;
        else if (length(m_, f_, u, x) > o_.split_length) return false;
      }
      worst_new = std::min(worst_new, quality(m_, f_, q));
    }
    return worst_new > 0 && worst_new >= std::min(o_.collapse_quality, worst_old);
  }

  void collapse(MetricAdaptPass& p) {
    std::vector<std::pair<double, Edge>> todo;
    for (const Edge& e : tet_edges(m_)) {
      const double l = length(m_, f_, e[0], e[1]);
      if (l < o_.collapse_length) todo.push_back({l, e});
    }
    std::sort(todo.begin(), todo.end());
    const CollapseOptions co{o_.collapse_turn_deg};
    for (const auto& item : todo) {
      Index a = item.second[0], b = item.second[1];
      if (!m_.vert_alive(a) || !m_.vert_alive(b)) continue;
      m_.shell(a, b, shell_);
      if (shell_.empty() || !(length(m_, f_, a, b) < o_.collapse_length)) continue;
      if (frozen_in(shell_)) {
        p.collapse_status.add(Status::Frozen);
        continue;
      }
      if (class_rank(m_.vert2class[b]) < class_rank(m_.vert2class[a])) std::swap(a, b);
      Status s = Status::Corner;
      for (const Edge& vu : {Edge{a, b}, Edge{b, a}}) {
        if (m_.vert2class[vu[0]] == VertexClass::Corner) continue;
        if (!collapse_ok(vu[0], vu[1])) {
          s = Status::NoGain;
          continue;
        }
        s = collapse_vertex(m_, vu[0], vu[1], o_.frozen, co);
        if (s == Status::Applied) break;
      }
      p.collapse_status.add(s);
      p.collapses += s == Status::Applied;
    }
  }

  void swap(MetricAdaptPass& p) {
    std::vector<std::pair<double, Index>> bad;
    for (Index t = 0; t < m_.num_tet_slots(); ++t) {
      if (!m_.tet_alive(t)) continue;
      const double q = quality(m_, f_, quad_of(m_, t));
      if (q < o_.swap_quality) bad.push_back({q, t});
    }
    std::sort(bad.begin(), bad.end());
    for (const auto& [q, t] : bad) {
      if (!m_.tet_alive(t) || quality(m_, f_, quad_of(m_, t)) != q) continue;  // replaced already
      const Quad v = quad_of(m_, t);
      bool done = false;
      for (const auto& e : kEdgeVerts)
        if (!done && remove_edge(m_, v[e[0]], v[e[1]], o_.frozen, &measure_) == Status::Applied) done = true;
      for (int i = 0; i < 4 && !done; ++i)
        if (swap_face(m_, t, i, o_.frozen, &measure_) == Status::Applied) done = true;
      p.swaps += done;
    }
  }

  // Moves vertex v to where its edges would be unit, or half way; true
  // when the ball stays positive and its worst quality rises. tetq_ holds
  // the quality of every tet and follows the move. A surface vertex moves
  // only within its plane, where every boundary triangle through it lies
  // in one plane of one surface (vertex_slide_plane): it stays on a planar
  // face of the model, and its triangles cannot fold while its tets stay
  // positive.
  bool smooth_vertex(Index v) {
    m_.ball(v, ball_);
    double worst_old = INFINITY;
    for (Index t : ball_) worst_old = std::min(worst_old, tetq_[t]);
    if (worst_old >= o_.swap_quality || frozen_in(ball_)) return false;
    Index plane_tag = kInvalid;
    Vec3 normal{0, 0, 0}, line{0, 0, 0};
    if (m_.vert2class[v] == VertexClass::Surface &&
        (!vertex_slide_plane(m_, v, ball_, surface_tags_, &plane_tag, &normal) || plane_tag == kInvalid))
      return false;
    if (m_.vert2class[v] == VertexClass::Ridge && !straight_ridge(v, &line)) return false;
    const Vec3 x = m_.point(v);
    Vec3 target{0, 0, 0};
    Index n = 0;
    for (Index t : ball_) {
      for (int i = 0; i < 4; ++i) {
        const Index w = m_.tet(t)[i];
        if (w == v) continue;
        const double l = length(m_, f_, v, w);
        target = add(target, add(m_.point(w), scale(sub(x, m_.point(w)), 1.0 / l)));  // each neighbour once per tet
        ++n;
      }
    }
    if (n == 0) return false;
    target = scale(target, 1.0 / static_cast<double>(n));
    if (plane_tag != kInvalid) {
      target = sub(target, scale(normal, dot(sub(target, x), normal)));
      // On a plane across an axis (a symmetry plane, a box face) the
      // coordinate stays exactly: the unit normal is 1 only to rounding.
      for (int d = 0; d < 3; ++d)
        if (std::abs(normal[d]) > 1 - 1e-12) target[d] = x[d];
    }
    if (m_.vert2class[v] == VertexClass::Ridge) {
      target = add(x, scale(line, dot(sub(target, x), line)));
      for (int d = 0; d < 3; ++d)  // along an axis the other coordinates stay exactly
        if (std::abs(line[d]) < 1e-12) target[d] = x[d];
    }
    const Metric keep = metric_at(f_, v);
    for (const Vec3& y : {target, scale(add(target, x), 0.5)}) {
      // The move keeping every tet positive; the gain is the metric's.
      if (relocate_vertex(m_, v, y, RelocateOptions{false}) != Status::Applied) continue;
      if (follows_function(v)) set_metric(f_, v, o_.metric_function(y));
      double worst_new = INFINITY;
      ballq_.clear();
      for (Index t : ball_) {
        ballq_.push_back(quality(m_, f_, quad_of(m_, t)));
        worst_new = std::min(worst_new, ballq_.back());
      }
      if (worst_new > worst_old) {
        for (std::size_t k = 0; k < ball_.size(); ++k) tetq_[ball_[k]] = ballq_[k];
        return true;
      }
      m_.set_point(v, x);
      set_metric(f_, v, keep);
    }
    return false;
  }

  // True when ridge vertex v has exactly two ridge edges (between boundary
  // triangles of two tags, or feature edges) and they run on one straight
  // line, whose unit direction goes to *line: moving along it keeps v on a
  // straight model edge and in both surfaces' planes. The ball is ball_.
  bool straight_ridge(Index v, Vec3* line) {
    ridge_ends_.clear();  // (w, tag) for each boundary triangle edge v-w
    for (Index t : ball_)
      for (int j = 0; j < 4; ++j) {
        const FaceLink l = m_.mirror(t, j);
        if (m_.tet(t)[j] == v || !link_is_tri(l)) continue;
        const Index k = link_tri_index(l);
        for (int i = 0; i < 3; ++i)
          if (m_.tri(k)[i] != v) ridge_ends_.push_back({m_.tri(k)[i], m_.tri2tag[k]});
      }
    std::sort(ridge_ends_.begin(), ridge_ends_.end());
    Index ends[2], n = 0;
    for (std::size_t i = 0; i < ridge_ends_.size(); ++i) {
      const Index w = ridge_ends_[i].first;
      if (i > 0 && ridge_ends_[i - 1].first == w) continue;
      const bool two_tags = i + 1 < ridge_ends_.size() && ridge_ends_[i + 1].first == w && ridge_ends_[i + 1].second != ridge_ends_[i].second;
      if (!two_tags && !features_.count(key(v, w))) continue;
      if (n == 2) return false;
      ends[n++] = w;
    }
    if (n != 2) return false;
    const Vec3 x = m_.point(v), a = unit(sub(m_.point(ends[0]), x)), b = unit(sub(m_.point(ends[1]), x));
    if (!(dot(a, b) < -1 + 1e-12)) return false;
    *line = a;
    return true;
  }

  void smooth(MetricAdaptPass& p) {
    if (o_.smooth_sweeps == 0) return;
    tetq_.assign(m_.num_tet_slots(), 0);
    for (Index t = 0; t < m_.num_tet_slots(); ++t)
      if (m_.tet_alive(t)) tetq_[t] = quality(m_, f_, quad_of(m_, t));
    std::vector<double> vert2worst;
    for (int sweep = 0; sweep < o_.smooth_sweeps; ++sweep) {
      // Each vertex's worst tet, so that good balls are not even walked.
      vert2worst.assign(m_.num_verts(), INFINITY);
      for (Index t = 0; t < m_.num_tet_slots(); ++t)
        if (m_.tet_alive(t))
          for (int i = 0; i < 4; ++i) vert2worst[m_.tet(t)[i]] = std::min(vert2worst[m_.tet(t)[i]], tetq_[t]);
      for (Index v = 0; v < m_.num_verts(); ++v) {
        const VertexClass c = m_.vert2class[v];
        const bool movable =
            c == VertexClass::Interior || (o_.smooth_surface && (c == VertexClass::Surface || c == VertexClass::Ridge));
        if (movable && vert2worst[v] < o_.swap_quality && smooth_vertex(v)) ++p.moves;
      }
    }
  }

  Mesh& m_;
  std::vector<double>& f_;
  std::vector<char>& graded_;
  const MetricAdaptOptions& o_;
  Reinserter inserter_;
  MetricQuality measure_;
  std::map<Edge, Index> features_;  // feature edge (sorted ends) -> its index in edge2verts
  std::vector<Index> shell_, ball_, tris_;
  std::vector<Index> surface_tags_;  // every tag of the boundary triangles (surface smoothing)
  std::vector<std::pair<Index, Index>> ridge_ends_;  // straight_ridge: (other end, tag) of boundary triangle edges
  std::vector<double> tetq_, ballq_;  // smooth: quality per tet slot; of a ball after a trial move
};

void check_options(const MetricAdaptOptions& o) {
  if (o.max_passes < 0 || o.max_passes > 1000) throw_error("adapt: passes ", o.max_passes, " is not in [0, 1000]");
  if (!(o.collapse_length > 0) || !(o.split_length >= 2 * o.collapse_length - 1e-12))
    throw_error("adapt: split length ", o.split_length, " must be at least twice the collapse length ",
                o.collapse_length, " (> 0), or the two would undo each other");
  if (!(o.collapse_quality >= 0 && o.collapse_quality <= 1) || !(o.swap_quality >= 0 && o.swap_quality <= 1))
    throw_error("adapt: the quality bounds must be in [0, 1]");
  if (!(o.frozen_gradation == 0 || o.frozen_gradation > 1))
    throw_error("adapt: the frozen gradation ", o.frozen_gradation, " must be 0 (off) or above 1");
  if (o.frozen_gradation > 0 && !o.metric_function)
    throw_error("adapt: the frozen gradation needs the metric function (the true metric comes back from it)");
  if (!(o.stage_scale >= 1 && o.stage_scale <= 100))
    throw_error("adapt: the stage scale ", o.stage_scale, " is not in [1, 100] (1: no stage)");
  if (o.smooth_sweeps < 0 || !(o.settle_fraction >= 0) || !(o.collapse_turn_deg >= 0 && o.collapse_turn_deg <= 180))
    throw_error("adapt: smoothing sweeps, settle fraction or collapse turn out of range");
}

// A pass changed few vertices, or it changed neither the vertex count nor
// the measures (a few splits and collapses undoing each other, and the
// worst tet rising by less than kSettleQualityGain: smoothing a vertex a
// split and a collapse keep undoing would raise it a little every pass).
constexpr double kSettleQualityGain = 1e-3;
bool settled(const MetricAdaptPass& p, const MetricMeasures& before, double fraction) {
  const double changes = fraction * p.after.verts;
  if (p.splits + p.collapses <= changes) return true;
  return std::abs(p.after.verts - before.verts) <= changes && std::abs(p.after.in_range - before.in_range) < 1e-3 &&
         !(p.after.min_quality > before.min_quality + kSettleQualityGain);
}

// Edges far out of range (out of [collapse_length / 2, 2 split_length],
// where the adaptation leaves a few just out of [collapse_length,
// split_length] everywhere) that the frozen tets kept from being fixed: a
// long one with a frozen tet in its shell (no split), a short one with both
// ends on frozen tets (no collapse either way). Others out of range were
// declined for reasons a later round would meet again.
Index left_at_frozen(const Mesh& m, const std::vector<double>& f, const MetricAdaptOptions& o) {
  if (!o.frozen) return 0;
  std::vector<char> at_frozen(m.num_verts(), 0);
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t) && o.frozen->contains(t))
      for (int i = 0; i < 4; ++i) at_frozen[m.tet(t)[i]] = 1;
  Index left = 0;
  std::vector<Index> shell;
  for (const Edge& e : tet_edges(m)) {
    if (!at_frozen[e[0]] && !at_frozen[e[1]]) continue;
    const double l = length(m, f, e[0], e[1]);
    if (l < 0.5 * o.collapse_length) {
      left += at_frozen[e[0]] && at_frozen[e[1]];
    } else if (l > 2 * o.split_length) {
      m.shell(e[0], e[1], shell);
      left += std::any_of(shell.begin(), shell.end(), [&](Index t) { return o.frozen->contains(t); });
    }
  }
  return left;
}

// The unit tets of field f in m, from its corner metrics (without a
// function to sample inside the tets, as metric_mesh_count does).
double field_tet_count(const Mesh& m, const std::vector<double>& f) {
  double cells = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const Index* v = m.tet(t);
    const Vec3 a = m.point(v[0]);
    double root_det = 0;
    for (int i = 0; i < 4; ++i) root_det += std::sqrt(std::max(metric_det(metric_at(f, v[i])), 0.0)) / 4;
    const double volume = std::abs(dot(sub(m.point(v[1]), a), cross(sub(m.point(v[2]), a), sub(m.point(v[3]), a)))) / 6;
    cells += volume * root_det / (std::sqrt(2.0) / 12);
  }
  return cells;
}

// The stage scale adapt_to_metric uses: options.stage_scale when it is
// above 1, no tet is frozen, and the metric asks for more than
// stage_scale^3 times the live tets (the stage then still refines) and
// more than kStageMinCells unit tets; else 1.
double stage_scale(const Mesh& m, const std::vector<double>& f, const MetricAdaptOptions& o) {
  const double s = o.stage_scale;
  if (!(s > 1) || o.frozen) return 1;
  const double cells = o.metric_function ? metric_mesh_count(m, o.metric_function) : field_tet_count(m, f);
  return cells > s * s * s * m.num_live_tets() && cells > kStageMinCells ? s : 1;
}

// Every live vertex's metric with unit edges s times as long.
void scale_field(const Mesh& m, std::vector<double>& f, double s) {
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.vert_alive(v)) set_metric(f, v, scale_metric(metric_at(f, v), s));
}

// Passes until one settles or options.max_passes, appended to the report.
void run_passes(Adapter& adapter, Mesh& m, std::vector<double>& f, const MetricAdaptOptions& options,
                MetricAdaptReport& report) {
  for (int k = 0; k < options.max_passes; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    MetricAdaptPass p;
    adapter.pass(p);
    p.after = measure_in_metric(m, f);
    p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report.passes.push_back(p);
    if (options.on_pass) options.on_pass(static_cast<int>(report.passes.size()) - 1, p.after);
    if (settled(p, report.passes.size() > 1 ? report.passes[report.passes.size() - 2].after : report.before,
                options.settle_fraction))
      break;
  }
}

}  // namespace

MetricMeasures measure_in_metric(const Mesh& m, const std::vector<double>& f) {
  MetricMeasures r;
  r.length_histogram.assign(16, 0);
  r.quality_histogram.assign(10, 0);
  for (Index v = 0; v < m.num_verts(); ++v) r.verts += m.vert_alive(v);
  const std::vector<Edge> edges = tet_edges(m);
  r.edges = static_cast<Index>(edges.size());
  r.min_length = INFINITY;
  r.max_length = 0;
  Index in = 0;
  double sum = 0;
  for (const Edge& e : edges) {
    const double l = length(m, f, e[0], e[1]);
    r.min_length = std::min(r.min_length, l);
    r.max_length = std::max(r.max_length, l);
    sum += l;
    in += l >= 0.7071067811865476 && l <= 1.4142135623730951;
    const int bin = static_cast<int>(std::floor((std::log2(l) + 4) * 2));
    ++r.length_histogram[std::clamp(bin, 0, 15)];
  }
  if (r.edges) {
    r.in_range = static_cast<double>(in) / r.edges;
    r.mean_length = sum / r.edges;
  } else {
    r.min_length = 0;
  }
  r.min_quality = INFINITY;
  double qsum = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const double q = quality(m, f, quad_of(m, t));
    ++r.tets;
    r.min_quality = std::min(r.min_quality, q);
    qsum += q;
    r.below_02 += q < 0.2;
    ++r.quality_histogram[std::clamp(static_cast<int>(std::floor(q * 10)), 0, 9)];
  }
  if (r.tets) r.mean_quality = qsum / r.tets;
  else r.min_quality = 0;
  return r;
}

MetricAdaptReport adapt_to_metric(Mesh& m, std::vector<double>& vert2metric, const MetricAdaptOptions& options,
                                  const std::string& source) {
  check_options(options);
  check_metric_field(m, vert2metric, source);
  const auto start = std::chrono::steady_clock::now();
  // With a function, every vertex's metric follows it from here on: new
  // vertices and moved ones get it where they are.
  if (options.metric_function)
    for (Index v = 0; v < m.num_verts(); ++v)
      if (m.vert_alive(v)) set_metric(vert2metric, v, options.metric_function(m.point(v)));
  MetricAdaptReport report;
  report.before = measure_in_metric(m, vert2metric);
  // The passes adapt to the graded metric; the true one comes back at the end.
  std::vector<char> graded;
  if (options.frozen_gradation > 0 && options.frozen) {
    graded = grade_from_frozen(m, vert2metric, *options.frozen, options.frozen_gradation);
    report.graded = static_cast<Index>(std::count(graded.begin(), graded.end(), 1));
  }
  classify_vertices(m);
  // A first stage towards the metric s times coarser (MetricAdaptOptions::
  // stage_scale): the field and the function scaled, then scaled back.
  report.stage_scale = stage_scale(m, vert2metric, options);
  if (report.stage_scale > 1) {
    const double scale = report.stage_scale;
    MetricAdaptOptions stage = options;
    if (options.metric_function)
      stage.metric_function = [&options, scale](const Vec3& x) { return scale_metric(options.metric_function(x), scale); };
    scale_field(m, vert2metric, scale);
    Adapter adapter(m, vert2metric, graded, stage);
    run_passes(adapter, m, vert2metric, stage, report);
    report.stage_passes = static_cast<int>(report.passes.size());
    scale_field(m, vert2metric, 1 / scale);
  }
  Adapter adapter(m, vert2metric, graded, options);
  run_passes(adapter, m, vert2metric, options, report);
  for (std::size_t v = 0; v < graded.size(); ++v) {
    const Index i = static_cast<Index>(v);
    if (graded[v] && m.vert_alive(i)) set_metric(vert2metric, i, options.metric_function(m.point(i)));
  }
  report.left = left_at_frozen(m, vert2metric, options);
  if (!options.compact) {
    report.after = measure_in_metric(m, vert2metric);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }
  std::vector<Index> old2new;
  m.compact(&old2new);
  vert2metric = renumbered_slots(vert2metric, 6, old2new, m.num_verts());
  report.after = measure_in_metric(m, vert2metric);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string MetricAdaptReport::summary() const {
  std::ostringstream os;
  auto line = [&](const char* what, const MetricMeasures& x) {
    os << what << ": " << x.verts << " vertices, " << x.tets << " tets, " << 100 * x.in_range
       << " % of edges in [1/sqrt2, sqrt2], length " << x.min_length << " .. " << x.max_length << ", quality min "
       << x.min_quality << " mean " << x.mean_quality << ", " << x.below_02 << " below 0.2\n";
  };
  line("before", before);
  if (stage_passes > 0)
    os << "passes 1-" << stage_passes << ": a first stage towards the metric " << stage_scale
       << " times coarser (its measures in that metric)\n";
  for (std::size_t k = 0; k < passes.size(); ++k) {
    const MetricAdaptPass& p = passes[k];
    os << "pass " << k + 1 << ": " << p.splits << " splits, " << p.collapses << " collapses, " << p.swaps
       << " swaps, " << p.moves << " moves (" << p.seconds << " s); declined splits: "
       << p.split_status.declined() << ", collapses: " << p.collapse_status.declined();
    if (p.projection_status.total())
      os << "; new boundary points moved onto the model: " << p.projection_status[Status::Applied] << ", left at the midpoint: "
         << p.projection_status.declined();
    os << '\n';
  }
  line("after", after);
  os << "adaptation took " << seconds << " s\n";
  return os.str();
}

namespace {

void write_measures(JsonWriter& j, const MetricMeasures& x) {
  j.begin_object();
  j.key("vertices").value(x.verts).key("tets").value(x.tets).key("edges").value(x.edges);
  j.key("edges_in_range").value(x.in_range);
  j.key("length_min").value(x.min_length).key("length_max").value(x.max_length).key("length_mean").value(x.mean_length);
  j.key("quality_min").value(x.min_quality).key("quality_mean").value(x.mean_quality);
  j.key("quality_below_0.2").value(x.below_02);
  j.key("length_log2_histogram_from_-4_by_0.5").begin_array();
  for (auto c : x.length_histogram) j.value(static_cast<long long>(c));
  j.end_array();
  j.key("quality_histogram_by_0.1").begin_array();
  for (auto c : x.quality_histogram) j.value(static_cast<long long>(c));
  j.end_array();
  j.end_object();
}

void write_status(JsonWriter& j, const StatusCounts& c) {
  j.begin_object();
  for (int s = 0; s < kNumStatus; ++s)
    if (c.counts[s]) j.key(to_string(static_cast<Status>(s))).value(static_cast<long long>(c.counts[s]));
  j.end_object();
}

}  // namespace

void write_metric_adapt_json(const MetricAdaptReport& report, std::ostream& os) {
  JsonWriter j(os);
  j.begin_object();
  j.key("before");
  write_measures(j, report.before);
  j.key("after");
  write_measures(j, report.after);
  j.key("stage_scale").value(report.stage_scale).key("stage_passes").value(report.stage_passes);
  j.key("passes").begin_array();
  for (const MetricAdaptPass& p : report.passes) {
    j.begin_object();
    j.key("splits").value(p.splits).key("collapses").value(p.collapses).key("swaps").value(p.swaps);
    j.key("moves").value(p.moves).key("seconds").value(p.seconds);
    j.key("split_seconds").value(p.split_seconds).key("collapse_seconds").value(p.collapse_seconds);
    j.key("swap_seconds").value(p.swap_seconds).key("smooth_seconds").value(p.smooth_seconds);
    j.key("split_calls");
    write_status(j, p.split_status);
    j.key("collapse_calls");
    write_status(j, p.collapse_status);
    j.key("projection_moves");
    write_status(j, p.projection_status);
    j.key("after");
    write_measures(j, p.after);
    j.end_object();
  }
  j.end_array();
  j.key("seconds").value(report.seconds);
  j.end_object();
  os << '\n';
}

}  // namespace lamina
