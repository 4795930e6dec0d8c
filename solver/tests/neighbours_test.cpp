#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "mps/neighbours.hpp"

namespace {

std::vector<mps::Vec2> random_points(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<mps::Vec2> x(n);
  for (auto& p : x) p = {u(rng), 0.5 * u(rng)};
  return x;
}

// Every thread count splits the particles into other blocks, whose buffers are joined: the list
// must be the brute-force one each time. One list object is reused across the builds, so stale
// storage from a larger build must not leak into a smaller one.
TEST(NeighbourSearch, MatchesBruteForceOnRandomPoints) {
  mps::NeighbourList list;
#ifdef _OPENMP
  const int max_threads = omp_get_max_threads();
#endif
  for (const unsigned seed : {1u, 2u, 3u}) {
#ifdef _OPENMP
    omp_set_num_threads(static_cast<int>(seed));
#endif
    const auto x = random_points(1500 - 200 * static_cast<int>(seed), seed);
    const double radius = 0.031;
    mps::build_neighbour_list(x, radius, list);
    std::size_t pairs = 0;
    for (mps::Index i = 0; i < static_cast<mps::Index>(x.size()); ++i) {
      std::vector<mps::Index> expected;
      for (mps::Index j = 0; j < static_cast<mps::Index>(x.size()); ++j) {
        if (j != i && (x[j] - x[i]).norm() < radius) expected.push_back(j);
      }
      const auto got = list.of(i);
      ASSERT_EQ(std::vector<mps::Index>(got.begin(), got.end()), expected) << "particle " << i << " seed " << seed;
      pairs += expected.size();
    }
    EXPECT_EQ(list.pairs(), pairs);
    EXPECT_GT(pairs, 0u);
  }
#ifdef _OPENMP
  omp_set_num_threads(max_threads);
#endif
}

// The kept list must give every reader within radius - 2 half_skin the pairs a new list gives,
// in the same order, after any motion. Each particle flies at its own constant random velocity
// (pairs close at up to twice the largest speed, the case the skin is sized for), 0.3 half_skin
// a step at most: the list is kept for a few steps, then rebuilt. A list kept until a particle
// has moved the whole skin instead of half of it loses pairs here.
TEST(VerletList, KeptListHoldsEveryPairWithinTheInnerRadius) {
  const double radius = 0.031, half_skin = 0.003, inner = radius - 2.0 * half_skin;
  auto x = random_points(1200, 7);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586), speed(0.0, 0.3 * half_skin);
  std::vector<mps::Vec2> v(x.size());
  for (auto& vi : v) {
    const double a = angle(rng), s = speed(rng);
    vi = {s * std::cos(a), s * std::sin(a)};
  }
  mps::VerletList verlet(radius, half_skin);
  int builds = 0;
  const int moves = 60;
  for (int step = 0; step < moves; ++step) {
    builds += verlet.update(x);
    mps::NeighbourList fresh;
    mps::build_neighbour_list(x, inner, fresh);
    for (mps::Index i = 0; i < static_cast<mps::Index>(x.size()); ++i) {
      std::vector<mps::Index> kept;
      for (const mps::Index j : verlet.list().of(i)) {
        if ((x[j] - x[i]).norm() < inner) kept.push_back(j);
      }
      const auto want = fresh.of(i);
      ASSERT_EQ(kept, std::vector<mps::Index>(want.begin(), want.end())) << "particle " << i << " after move " << step;
    }
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += v[i];
  }
  // No particle moves more than 0.3 half_skin a step, so a list is kept for 3 steps at least:
  // one build in 4 moves or fewer, and more than one build (both branches ran).
  EXPECT_GE(builds, 2);
  EXPECT_LE(builds, moves / 4);
  // Invalidated, or another particle count: rebuilt whatever the motion.
  EXPECT_FALSE(verlet.update(x) && verlet.update(x));
  verlet.invalidate();
  EXPECT_TRUE(verlet.update(x));
  x.pop_back();
  EXPECT_TRUE(verlet.update(x));
  EXPECT_THROW(mps::VerletList(1.0, 0.5), mps::Error);
}

TEST(NeighbourSearch, ReusesStorageAndHandlesEmptyAndSingle) {
  mps::NeighbourList list;
  mps::build_neighbour_list({}, 1.0, list);
  EXPECT_EQ(list.particles(), 0);
  const std::vector<mps::Vec2> one = {{0.0, 0.0}};
  mps::build_neighbour_list(one, 1.0, list);
  EXPECT_EQ(list.of(0).size(), 0u);
}

TEST(NeighbourSearch, RejectsNonFinitePositions) {
  const std::vector<mps::Vec2> x = {{0.0, 0.0}, {std::nan(""), 0.0}};
  mps::NeighbourList list;
  EXPECT_THROW(mps::build_neighbour_list(x, 1.0, list), mps::Error);
}

}  // namespace
