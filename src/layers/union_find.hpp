// Disjoint sets over 0..n-1 with path halving (merge groups, normal sectors).
#pragma once

#include <numeric>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

struct UnionFind {
  std::vector<Index> parent;
  explicit UnionFind(Index n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  Index find(Index x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(Index a, Index b) { parent[find(a)] = find(b); }
};

}  // namespace lamina
