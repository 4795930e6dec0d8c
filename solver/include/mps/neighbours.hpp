#pragma once
// Neighbour search on a uniform cell grid; the result is a compressed (CSR) list of candidates
// within a search radius, built once per time step.
#include <span>
#include <vector>

#include "mps/types.hpp"

namespace mps {

struct NeighbourList {
  double radius = 0.0;         // m: every pair closer than this at build time is listed
  std::vector<Index> offset;   // size n + 1
  std::vector<Index> index;    // neighbours of i: index[offset[i] .. offset[i+1]), i excluded
  // Build scratch, kept so that its storage is reused from step to step: the pairs found by
  // threads 1, 2, ... (thread 0 writes straight into `index`) and the positions in cell order.
  std::vector<std::vector<Index>> thread_pairs;
  std::vector<Vec2> scratch_position;

  std::span<const Index> of(Index i) const {
    return {index.data() + offset[i], static_cast<std::size_t>(offset[i + 1] - offset[i])};
  }
  Index particles() const { return static_cast<Index>(offset.empty() ? 0 : offset.size() - 1); }
  std::size_t pairs() const { return index.size(); }
};

// Builds the list of all pairs with |x_i - x_j| < radius using cells of side radius / 2, so only
// the 5 x 5 surrounding cells are searched. Neighbours of each particle are in ascending index
// order, whatever the thread count (results are reproducible). `out` keeps its storage.
void build_neighbour_list(std::span<const Vec2> positions, double radius, NeighbourList& out);

}  // namespace mps
