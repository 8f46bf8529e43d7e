// A small bounding-volume hierarchy over axis-aligned boxes for closest-point
// queries (flat arrays, depth-first node layout, median split on the longest
// centroid axis). The caller stores its primitives in leaf order (order()).
#pragma once

#include <algorithm>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::geom {

struct Box {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
};

// The box of points pts[0..n), n >= 1.
inline Box box_of(const Vec3* pts, int n) {
  Box b{pts[0], pts[0]};
  for (int i = 1; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], pts[i][k]);
      b.hi[k] = std::max(b.hi[k], pts[i][k]);
    }
  return b;
}

class Bvh {
 public:
  static constexpr int kLeafSize = 4;
  // Builds over boxes[0..n). After this, order()[slot] is the primitive
  // stored at leaf slot `slot`.
  void build(const std::vector<Box>& boxes);
  const std::vector<Index>& order() const { return order_; }
  bool empty() const { return nodes_.empty(); }

  // Visits leaf slots whose box may hold a point closer than sqrt(best2).
  // visit(slot) computes the primitive's squared distance and lowers best2.
  template <typename Visit>
  void closest(const Vec3& p, double& best2, Visit&& visit) const;
  // Depth first: visits the leaf slots of every node whose box passes
  // keep(lo, hi) (asked again as the visits tighten the caller's bounds).
  template <typename Keep, typename Visit>
  void visit_if(Keep&& keep, Visit&& visit) const;

 private:
  struct Node {
    double lo[3], hi[3];
    Index first;  // leaf: first slot; internal: right child (left is this + 1)
    Index count;  // leaf: number of slots; internal: 0
  };
  Index build_node(const std::vector<Box>& boxes, const std::vector<Vec3>& centres, Index begin, Index end);
  static double box_dist2(const Node& n, const Vec3& p) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      double e = p[k] < n.lo[k] ? n.lo[k] - p[k] : (p[k] > n.hi[k] ? p[k] - n.hi[k] : 0.0);
      d2 += e * e;
    }
    return d2;
  }
  std::vector<Node> nodes_;
  std::vector<Index> order_;
};

template <typename Keep, typename Visit>
void Bvh::visit_if(Keep&& keep, Visit&& visit) const {
  if (nodes_.empty()) return;
  Index stack[96];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Index id = stack[--top];
    const Node& n = nodes_[id];
    if (!keep(n.lo, n.hi)) continue;
    if (n.count > 0) {
      for (Index s = n.first; s < n.first + n.count; ++s) visit(s);
      continue;
    }
    stack[top++] = n.first;  // right child
    stack[top++] = id + 1;   // left child, popped first
  }
}

template <typename Visit>
void Bvh::closest(const Vec3& p, double& best2, Visit&& visit) const {
  if (nodes_.empty()) return;
  Index stack[96];
  double stack_d2[96];
  int top = 0;
  stack[top] = 0;
  stack_d2[top++] = box_dist2(nodes_[0], p);
  while (top > 0) {
    --top;
    if (stack_d2[top] >= best2) continue;
    const Node& n = nodes_[stack[top]];
    if (n.count > 0) {
      for (Index s = n.first; s < n.first + n.count; ++s) visit(s);
      continue;
    }
    Index left = stack[top] + 1, right = n.first;
    double dl = box_dist2(nodes_[left], p), dr = box_dist2(nodes_[right], p);
    if (dl > dr) {  // push the farther first so the nearer is popped first
      std::swap(left, right);
      std::swap(dl, dr);
    }
    if (dr < best2) {
      stack[top] = right;
      stack_d2[top++] = dr;
    }
    if (dl < best2) {
      stack[top] = left;
      stack_d2[top++] = dl;
    }
  }
}

}  // namespace lamina::geom
