#include "geometry/bvh.hpp"

#include <algorithm>
#include <limits>

namespace lamina::geom {

void Bvh::build(const std::vector<Box>& boxes) {
  nodes_.clear();
  const Index n = static_cast<Index>(boxes.size());
  order_.resize(n);
  if (n == 0) return;
  std::vector<Vec3> centres(n);
  for (Index i = 0; i < n; ++i) {
    order_[i] = i;
    for (int k = 0; k < 3; ++k) centres[i][k] = 0.5 * (boxes[i].lo[k] + boxes[i].hi[k]);
  }
  nodes_.reserve(2 * (n / kLeafSize + 1));
  build_node(boxes, centres, 0, n);
}

// Median split keeps the depth at log2(n / kLeafSize), far below the query
// stack size (96) for any Index-sized input.
Index Bvh::build_node(const std::vector<Box>& boxes, const std::vector<Vec3>& centres, Index begin, Index end) {
  Index id = static_cast<Index>(nodes_.size());
  nodes_.push_back(Node{});
  Node node{};
  double clo[3], chi[3];
  for (int k = 0; k < 3; ++k) {
    node.lo[k] = clo[k] = std::numeric_limits<double>::infinity();
    node.hi[k] = chi[k] = -std::numeric_limits<double>::infinity();
  }
  for (Index s = begin; s < end; ++s) {
    const Box& b = boxes[order_[s]];
    const Vec3& c = centres[order_[s]];
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = std::min(node.lo[k], b.lo[k]);
      node.hi[k] = std::max(node.hi[k], b.hi[k]);
      clo[k] = std::min(clo[k], c[k]);
      chi[k] = std::max(chi[k], c[k]);
    }
  }
  if (end - begin <= kLeafSize) {
    node.first = begin;
    node.count = end - begin;
    nodes_[id] = node;
    return id;
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
  Index mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](Index a, Index b) { return centres[a][axis] < centres[b][axis]; });
  build_node(boxes, centres, begin, mid);
  node.first = build_node(boxes, centres, mid, end);
  node.count = 0;
  nodes_[id] = node;
  return id;
}

}  // namespace lamina::geom
