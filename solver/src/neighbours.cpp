#include "mps/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "parallel.hpp"

namespace mps {

void build_neighbour_list(std::span<const Vec2> positions, double radius, NeighbourList& out) {
  const Index n = static_cast<Index>(positions.size());
  out.radius = radius;
  out.offset.assign(n + 1, 0);
  if (n == 0) {
    out.index.clear();
    return;
  }
  if (!(radius > 0.0)) throw Error("neighbour search radius must be positive");

  Vec2 lo = positions[0], hi = positions[0];
  for (const Vec2& x : positions) {
    if (!x.allFinite()) throw Error("neighbour search: a particle position is not finite");
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  // Cells of half the radius, searched two cells out (5 x 5): the candidates cover (5/2)^2 = 6.25
  // radii squared instead of the 9 of 3 x 3 cells of the full radius, about 30 % fewer distance
  // tests for the same pairs.
  constexpr Index kReach = 2;
  const double inv = kReach / radius;
  const auto cells_along = [&](double extent) {
    const double c = std::floor(extent * inv) + 1.0;
    if (c > 1e7) throw Error("neighbour search: domain spans more than 1e7 cells");
    return static_cast<Index>(c);
  };
  const Index nx = cells_along(hi.x() - lo.x());
  const Index ny = cells_along(hi.y() - lo.y());
  if (static_cast<double>(nx) * ny > 1e8) throw Error("neighbour search: more than 1e8 cells");

  // Counting sort of the particles by cell (stable, so each cell lists ascending indices).
  std::vector<Index> cell_of(n);
  std::vector<Index> cell_start(static_cast<std::size_t>(nx) * ny + 1, 0);
  for (Index i = 0; i < n; ++i) {
    const Index cx = std::min(nx - 1, static_cast<Index>((positions[i].x() - lo.x()) * inv));
    const Index cy = std::min(ny - 1, static_cast<Index>((positions[i].y() - lo.y()) * inv));
    cell_of[i] = cy * nx + cx;
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
  std::vector<Index> sorted(n);
  {
    std::vector<Index> fill(cell_start.begin(), cell_start.end() - 1);
    for (Index i = 0; i < n; ++i) sorted[fill[cell_of[i]]++] = i;
  }

  // Positions in cell order, so the candidates of a row of five cells are one contiguous run.
  std::vector<Vec2>& cell_position = out.scratch_position;
  cell_position.resize(n);
  for (Index k = 0; k < n; ++k) cell_position[k] = positions[sorted[k]];
  const double r2 = radius * radius;
  // Writes the neighbours of i into dst (branch-free: every candidate is stored, the count only
  // advances for those in range), returns how many.
  const auto fill_neighbours = [&](Index i, Index* dst) {
    const Index c = cell_of[i];
    const Index cx = c % nx, cy = c / nx;
    const Vec2 xi = positions[i];
    Index count = 0;
    for (Index by = std::max<Index>(0, cy - kReach); by <= std::min(ny - 1, cy + kReach); ++by) {
      const Index k0 = cell_start[by * nx + std::max<Index>(0, cx - kReach)];
      const Index k1 = cell_start[by * nx + std::min(nx - 1, cx + kReach) + 1];
      for (Index k = k0; k < k1; ++k) {
        const Index j = sorted[k];
        dst[count] = j;
        count += static_cast<Index>((cell_position[k] - xi).squaredNorm() < r2) & static_cast<Index>(j != i);
      }
    }
    return count;
  };

  // One distance pass over contiguous blocks of particles, one block per thread. Each thread
  // appends the sorted pairs of its particles to its own buffer (thread 0 to `index` itself, so
  // one thread copies nothing); once every count is known the buffers are copied into place.
  // The pairs need about 4 bytes each and no slot of the 5 x 5 cells' candidate count (about
  // twice the pair count), which the memory target of issue #8 could not afford.
  const auto candidates = [&](Index i) {
    const Index c = cell_of[i];
    const Index cx = c % nx, cy = c / nx;
    Index count = 0;
    for (Index by = std::max<Index>(0, cy - kReach); by <= std::min(ny - 1, cy + kReach); ++by) {
      const Index b0 = by * nx + std::max<Index>(0, cx - kReach), b1 = by * nx + std::min(nx - 1, cx + kReach);
      count += cell_start[b1 + 1] - cell_start[b0];
    }
    return count;
  };
  if (out.thread_pairs.size() < static_cast<std::size_t>(detail::max_threads())) out.thread_pairs.resize(detail::max_threads());
#pragma omp parallel
  {
    const int t = detail::thread_id(), threads = detail::team_size();
    const auto [begin, end] = detail::block_of(n, t, threads);
    std::vector<Index>& pairs = t == 0 ? out.index : out.thread_pairs[t];
    std::size_t used = 0;
    for (Index i = begin; i < end; ++i) {
      detail::grow_to(pairs, used + static_cast<std::size_t>(candidates(i)), 4);
      Index* dst = pairs.data() + used;
      const Index k = fill_neighbours(i, dst);
      std::sort(dst, dst + k);
      out.offset[i + 1] = k;
      used += static_cast<std::size_t>(k);
    }
#pragma omp barrier
#pragma omp single
    {
      for (Index i = 0; i < n; ++i) out.offset[i + 1] += out.offset[i];
      detail::resize_with_headroom(out.index, static_cast<std::size_t>(out.offset[n]));
    }
    if (t > 0) std::copy_n(pairs.data(), used, out.index.data() + out.offset[begin]);
  }
}

VerletList::VerletList(double radius, double half_skin) : radius_(radius), half_skin_(half_skin) {
  if (!(half_skin >= 0.0) || !(radius > 2.0 * half_skin)) throw Error("Verlet list: need 0 <= 2 half_skin < radius");
}

bool VerletList::update(std::span<const Vec2> positions) {
  const Index n = static_cast<Index>(positions.size());
  if (current_ && static_cast<Index>(built_at_.size()) == n) {
    double moved2 = 0.0;
#pragma omp parallel for schedule(dynamic, detail::kParticleChunk) reduction(max : moved2)
    for (Index i = 0; i < n; ++i) moved2 = std::max(moved2, (positions[i] - built_at_[i]).squaredNorm());
    if (moved2 <= half_skin_ * half_skin_) return false;
  }
  build_neighbour_list(positions, radius_, list_);
  built_at_.assign(positions.begin(), positions.end());
  current_ = true;
  return true;
}

}  // namespace mps
