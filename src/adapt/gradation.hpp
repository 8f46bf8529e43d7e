// Size gradation away from frozen tets. A partition's interior is adapted
// with its interface frozen (plex/rounds). Where the frozen tets are much
// coarser than the metric asks, refining right up to them leaves needles
// along their long edges, and a later round, with those tets free, cannot
// mend them: the split-collapse churn that made the distributed adaptation
// slow and poor. Grading keeps the sizes the frozen tets have next to them
// and lets them fall by a ratio per element walking away, in each direction
// only where the metric asks for smaller ones.
#pragma once

#include <vector>

#include "adapt/metric.hpp"
#include "mesh/mesh.hpp"
#include "operators/frozen.hpp"

namespace lamina {

// Changes vert2metric in place; returns per vertex slot 1 where it did.
// Each vertex of a frozen tet has the mesh's own metric N (the log-Euclidean
// mean of its frozen tets' implied metrics). Walking the edges away from it,
// the graded metric is N / eta^2 with eta = 1 - (1 - 1 / ratio) * (length in
// N walked): one element on, the size is 1 / ratio of the last. A vertex
// takes the largest eta reaching it (a max-plus Dijkstra over the edge
// graph) and its metric becomes the union of its own and the graded one, so
// it asks for sizes no smaller than the graded ones in any direction; the
// walk stops where the graded metric asks for nothing larger than the
// vertex's own. Throws Error for ratio <= 1.
std::vector<char> grade_from_frozen(const Mesh& m, std::vector<double>& vert2metric, const FrozenSet& frozen,
                                    double ratio);

}  // namespace lamina
