// FrozenSet: tets that operators must not remove (the boundary-layer tets K,
// or tets touching a partition interface). One byte per tet slot; slots past
// the end are not frozen, so new tets start unfrozen.
#pragma once

#include <algorithm>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

class FrozenSet {
 public:
  FrozenSet() = default;
  explicit FrozenSet(std::vector<char> tet2frozen) : tet2frozen_(std::move(tet2frozen)) {}
  bool contains(Index t) const { return t >= 0 && t < static_cast<Index>(tet2frozen_.size()) && tet2frozen_[t]; }
  void insert(Index t) {
    if (t >= static_cast<Index>(tet2frozen_.size()))  // geometric growth: new tets come one by one
      tet2frozen_.resize(std::max(static_cast<std::size_t>(t) + 1, tet2frozen_.size() + tet2frozen_.size() / 2), 0);
    tet2frozen_[t] = 1;
  }
  void erase(Index t) {
    if (t >= 0 && t < static_cast<Index>(tet2frozen_.size())) tet2frozen_[t] = 0;
  }
  Index count() const;
  const std::vector<char>& bytes() const { return tet2frozen_; }

 private:
  std::vector<char> tet2frozen_;
};

inline Index FrozenSet::count() const {
  Index n = 0;
  for (char c : tet2frozen_) n += c != 0;
  return n;
}

}  // namespace lamina
