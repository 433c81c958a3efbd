// CellGrid and NeighborList against an O(N^2) brute-force search that
// computes r^2 exactly as the search does (dx*dx + dy*dy + dz*dz of the
// minimum-image x_j - x_i), so pairs exactly at the cut-off must agree too.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "neighbors/cell_grid.hpp"
#include "neighbors/domain.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

using namespace mpsoil;

namespace {

using Rows = std::vector<std::vector<std::uint32_t>>;

// Portable uniform draw in [0, 1): std::uniform_real_distribution differs
// between standard libraries, and the sets must be the same everywhere.
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

ParticleSet random_set(int dim, std::size_t n, const Vec3& lo, const Vec3& hi, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  ParticleSet ps(dim);
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p{};
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      p[k] = lo[k] + (hi[k] - lo[k]) * uniform(rng);
    }
    ps.add(p, ParticleRole::Fluid, 0, 0);
  }
  return ps;
}

// Square/cubic lattice of spacing h with m points per axis starting at origin.
ParticleSet lattice_set(int dim, int m, double h, const Vec3& origin = {0.0, 0.0, 0.0}) {
  ParticleSet ps(dim);
  const int mz = dim == 3 ? m : 1;
  for (int k = 0; k < mz; ++k) {
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) {
        ps.add({origin[0] + i * h, origin[1] + j * h, origin[2] + k * h}, ParticleRole::Fluid, 0, 0);
      }
    }
  }
  return ps;
}

// Neighbour rows by particle index, each sorted.
Rows brute_force(const ParticleSet& ps, double radius, const MinimumImage& image) {
  const double r2max = radius * radius;
  Rows rows(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    for (std::size_t j = 0; j < ps.size(); ++j) {
      if (i == j) continue;
      double dx = ps.x[j] - ps.x[i];
      double dy = ps.y[j] - ps.y[i];
      double dz = ps.z[j] - ps.z[i];
      image.apply(dx, dy, dz);
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (r2 < r2max) rows[i].push_back(static_cast<std::uint32_t>(j));
    }
  }
  return rows;
}

// Rows from for_each_neighbor; also checks that no j is reported twice and
// that the reported displacement and r2 are the minimum-image ones.
Rows grid_rows(const ParticleSet& ps, const CellGrid& grid, double radius, const MinimumImage& image) {
  Rows rows(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    grid.for_each_neighbor(ps, i, radius, [&](std::size_t j, double dx, double dy, double dz, double r2) {
      double ex = ps.x[j] - ps.x[i], ey = ps.y[j] - ps.y[i], ez = ps.z[j] - ps.z[i];
      image.apply(ex, ey, ez);
      EXPECT_EQ(dx, ex);
      EXPECT_EQ(dy, ey);
      EXPECT_EQ(dz, ez);
      EXPECT_EQ(r2, dx * dx + dy * dy + dz * dz);
      rows[i].push_back(static_cast<std::uint32_t>(j));
    });
    const std::size_t before = rows[i].size();
    std::sort(rows[i].begin(), rows[i].end());
    EXPECT_EQ(std::unique(rows[i].begin(), rows[i].end()), rows[i].end())
        << "particle " << i << " saw a neighbour twice";
    EXPECT_EQ(rows[i].size(), before);
  }
  return rows;
}

Rows list_rows(const NeighborList& nl) {
  Rows rows(nl.size());
  for (std::size_t i = 0; i < nl.size(); ++i) {
    const auto nb = nl.neighbors(i);
    rows[i].assign(nb.begin(), nb.end());
    std::sort(rows[i].begin(), rows[i].end());
    EXPECT_EQ(std::unique(rows[i].begin(), rows[i].end()), rows[i].end());
  }
  return rows;
}

// Rows expressed in stable ids (row by id, entries by id), so that results
// before and after the grid's permutation can be compared.
Rows by_id(const ParticleSet& ps, const Rows& rows) {
  Rows out(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto& r = out[ps.id[i]];
    for (const auto j : rows[i]) r.push_back(ps.id[j]);
    std::sort(r.begin(), r.end());
  }
  return out;
}

std::size_t total(const Rows& rows) {
  std::size_t t = 0;
  for (const auto& r : rows) t += r.size();
  return t;
}

// The near table at `near` holds, row by row and in list order, exactly the
// full row's entries within `near`; neighbors_within picks it for radii up
// to `near` only.
void check_near_table(const ParticleSet& ps, const CellGrid& grid, NeighborList& nl, double radius,
                      double near) {
  nl.build(ps, grid, radius, near);
  ASSERT_EQ(nl.near_radius(), near);
  const Rows expected_near = brute_force(ps, near, nl.image());
  std::size_t entries = 0;
  for (std::size_t i = 0; i < nl.size(); ++i) {
    std::vector<std::uint32_t> filtered;
    for (const std::uint32_t j : nl.neighbors(i)) {
      double dx = ps.x[j] - ps.x[i], dy = ps.y[j] - ps.y[i], dz = ps.z[j] - ps.z[i];
      nl.image().apply(dx, dy, dz);
      if (dx * dx + dy * dy + dz * dz < near * near) filtered.push_back(j);
    }
    const auto nb = nl.neighbors_within(i, near);
    ASSERT_EQ(std::vector<std::uint32_t>(nb.begin(), nb.end()), filtered) << "near row " << i;
    std::sort(filtered.begin(), filtered.end());
    ASSERT_EQ(filtered, expected_near[i]) << "near row " << i << " against brute force";
    ASSERT_EQ(nl.neighbors_within(i, 0.5 * near).data(), nb.data());
    ASSERT_EQ(nl.neighbors_within(i, 1.01 * near).size(), nl.count(i));
    entries += nb.size();
  }
  EXPECT_EQ(nl.near_total(), entries);
}

// Builds grid and list on `ps` (which is reordered) and checks both against
// brute force computed on the original order, by id; with cells of the
// given size (reach 1) and of half of it (reach 2).
void check_against_brute_force_reach(ParticleSet ps, double cell, double radius, const Domain* domain,
                                     bool sort, int reach, std::size_t* pairs) {
  SCOPED_TRACE(::testing::Message() << "reach " << reach);
  const MinimumImage image = domain ? MinimumImage(*domain) : MinimumImage();
  const Rows expected = by_id(ps, brute_force(ps, radius, image));
  CellGrid grid;
  grid.build(ps, cell, domain, sort, reach);
  ASSERT_EQ(grid.size(), ps.size());
  const Rows from_grid = by_id(ps, grid_rows(ps, grid, radius, image));
  NeighborList nl;
  nl.build(ps, grid, radius);
  const Rows from_list = by_id(ps, list_rows(nl));
  EXPECT_EQ(nl.total(), total(expected));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(from_grid[i], expected[i]) << "grid query, particle id " << i;
    ASSERT_EQ(from_list[i], expected[i]) << "neighbour list, particle id " << i;
  }
  if (pairs) *pairs = total(expected);
  // Rows come in increasing slot order: for a sorted set that is increasing
  // index order; for an unsorted one, the copy in slot order that the scan
  // walks must not change the order of the walk through the grid's order.
  std::vector<std::uint32_t> slot_of(ps.size());
  for (std::size_t k = 0; k < ps.size(); ++k) slot_of[grid.order()[k]] = static_cast<std::uint32_t>(k);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto nb = nl.neighbors(i);
    for (std::size_t k = 1; k < nb.size(); ++k) {
      const std::uint32_t a = grid.sorted() ? nb[k - 1] : slot_of[nb[k - 1]];
      const std::uint32_t b = grid.sorted() ? nb[k] : slot_of[nb[k]];
      ASSERT_LT(a, b) << "row " << i << " is not in slot order at entry " << k;
    }
  }
  check_near_table(ps, grid, nl, radius, 0.6 * radius);
}

void check_against_brute_force(const ParticleSet& ps, double cell, double radius, const Domain* domain,
                               bool sort, std::size_t* pairs = nullptr) {
  for (const int reach : {1, 2})
    check_against_brute_force_reach(ps, cell, radius, domain, sort, reach, pairs);
}

}  // namespace

TEST(NeighborSearch, RandomSets2D3DMatchBruteForce) {
  for (const int dim : {2, 3}) {
    for (const bool sort : {true, false}) {
      SCOPED_TRACE(::testing::Message() << "dim " << dim << " sort " << sort);
      const std::size_t n = dim == 2 ? 3000 : 4000;
      std::size_t pairs = 0;
      check_against_brute_force(random_set(dim, n, {-1.0, 0.5, 2.0}, {1.0, 2.5, 3.0}, 42 + dim), 0.1, 0.1,
                                nullptr, sort, &pairs);
      EXPECT_GT(pairs, n);  // the test must actually exercise neighbours
      // Cells wider than the radius are allowed as well.
      check_against_brute_force(random_set(dim, n, {0, 0, 0}, {1, 1, 1}, 7), 0.13, 0.08, nullptr, sort);
    }
  }
}

TEST(NeighborSearch, LatticeExcludesPairsExactlyAtCutOff) {
  // Spacing 1, radius and cell edge exactly 2: pairs at r = 2 exist along the
  // axes and must be excluded on both sides; every other lattice plane lies
  // exactly on a cell face, and the outer planes on the bounding box.
  for (const int dim : {2, 3}) {
    SCOPED_TRACE(::testing::Message() << "dim " << dim);
    const int m = dim == 2 ? 12 : 8;
    ParticleSet ps = lattice_set(dim, m, 1.0);
    check_against_brute_force(ps, 2.0, 2.0, nullptr, true);

    CellGrid grid;
    grid.build(ps, 2.0);
    NeighborList nl;
    nl.build(ps, grid, 2.0);
    // Interior particle: |k|^2 < 4, i.e. 8 neighbours in 2-D, 26 in 3-D.
    const double c = (m / 2) * 1.0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.x[i] == c && ps.y[i] == c && (dim == 2 || ps.z[i] == c)) {
        EXPECT_EQ(nl.count(i), dim == 2 ? 8u : 26u);
      }
    }
    // A lattice not starting at 0 (so the faces are not at integers) and
    // with a spacing that is not a power of two.
    check_against_brute_force(lattice_set(dim, m, 0.3, {-1.7, 0.9, 4.2}), 0.6, 0.6, nullptr, true);
  }
}

TEST(NeighborSearch, ParticlesOnCellFacesAndDomainEdges) {
  // Periodic box [0, 8)^d with cell edge 2: lattice planes at 0, 2, 4, 6 lie
  // on cell faces, and the planes at 0 and at 7 are the domain edges, which
  // are neighbours through the periodic face.
  for (const int dim : {2, 3}) {
    SCOPED_TRACE(::testing::Message() << "dim " << dim);
    Domain d;
    d.lo = {0.0, 0.0, 0.0};
    d.hi = {8.0, 8.0, 8.0};
    d.periodic = {true, true, dim == 3};
    check_against_brute_force(lattice_set(dim, 8, 1.0), 2.0, 2.0, &d, true);
    // Same on a non-periodic box: the edges are the bounding box.
    check_against_brute_force(lattice_set(dim, 8, 1.0), 2.0, 1.5, nullptr, true);
    // Particles exactly on the upper face hi of a periodic axis belong to lo.
    ParticleSet ps(dim);
    ps.add({0.0, 1.0, 1.0}, ParticleRole::Fluid, 0, 0);
    ps.add({8.0, 1.0, 1.0}, ParticleRole::Fluid, 0, 0);  // the same point as the first
    ps.add({7.5, 1.0, 1.0}, ParticleRole::Fluid, 0, 0);
    ps.add({0.5, 7.9, 1.0}, ParticleRole::Fluid, 0, 0);
    check_against_brute_force(ps, 2.0, 2.0, &d, true);
  }
}

TEST(NeighborSearch, PeriodicAxesMatchMinimumImageBruteForce) {
  // Periods of 1, 2, 3 and many cells per axis; with fewer than 3 cells a
  // periodic axis lists each cell once, so no neighbour may come twice.
  struct Case {
    Vec3 hi;
    std::array<bool, 3> periodic;
    double cell, radius;
  };
  const Case cases[] = {
      {{10.0, 10.0, 10.0}, {true, true, true}, 1.0, 1.0},    // many cells
      {{10.0, 3.3, 10.0}, {true, true, false}, 1.0, 1.0},    // 3 cells on y
      {{2.5, 10.0, 10.0}, {true, false, true}, 1.0, 1.0},    // 2 cells on x
      {{10.0, 10.0, 1.5}, {false, true, true}, 1.0, 0.7},    // 1 cell on z (radius <= period / 2)
      {{1.5, 2.5, 3.3}, {true, true, true}, 1.0, 0.7},       // 1, 2, 3 cells
      {{10.0, 10.0, 10.0}, {false, false, true}, 1.2, 0.9},  // one periodic axis
  };
  for (const int dim : {2, 3}) {
    for (const Case& c : cases) {
      SCOPED_TRACE(::testing::Message()
                   << "dim " << dim << " hi " << c.hi[0] << "," << c.hi[1] << "," << c.hi[2]);
      Domain d;
      d.lo = {0.0, 0.0, 0.0};
      d.hi = c.hi;
      d.periodic = c.periodic;
      // Density chosen so that each case has a few thousand pairs.
      const double volume = c.hi[0] * c.hi[1] * (dim == 3 ? c.hi[2] : 1.0);
      const auto n = static_cast<std::size_t>(std::min(3000.0, 8.0 * volume));
      ParticleSet ps = random_set(dim, n, d.lo, d.hi, 1234);
      // A few particles that left the box and were not wrapped back yet.
      for (std::size_t i = 0; i < ps.size(); i += 97) {
        if (c.periodic[0]) ps.x[i] += (i % 2 ? 1.0 : -1.0) * c.hi[0];
        if (c.periodic[1] && dim >= 2) ps.y[i] -= c.hi[1];
      }
      for (const bool sort : {true, false}) check_against_brute_force(ps, c.cell, c.radius, &d, sort);
    }
  }
}

TEST(NeighborSearch, MinimumImageAndWrapHelpers) {
  EXPECT_DOUBLE_EQ(minimum_image(0.9, 1.0), -0.1);
  EXPECT_DOUBLE_EQ(minimum_image(-0.9, 1.0), 0.1);
  EXPECT_NEAR(minimum_image(3.2, 1.0), 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(minimum_image(0.3, 1.0), 0.3);
  EXPECT_DOUBLE_EQ(wrap_coordinate(2.25, 1.0, 1.0), 1.25);
  EXPECT_DOUBLE_EQ(wrap_coordinate(-0.75, 1.0, 1.0), 1.25);
  EXPECT_DOUBLE_EQ(wrap_coordinate(2.0, 1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(wrap_coordinate(1.0, 1.0, 1.0), 1.0);
  EXPECT_LT(wrap_coordinate(std::nextafter(1.0, 0.0), 1.0, 1.0), 2.0);
  Domain d;
  d.hi = {2.0, 4.0, 8.0};
  d.periodic = {true, false, true};
  const MinimumImage image(d);
  double dx = 1.5, dy = 3.5, dz = -7.0;
  image.apply(dx, dy, dz);
  EXPECT_DOUBLE_EQ(dx, -0.5);
  EXPECT_DOUBLE_EQ(dy, 3.5);  // not periodic: untouched
  EXPECT_DOUBLE_EQ(dz, 1.0);
}

TEST(NeighborSearch, OrderIsThePermutationApplied) {
  ParticleSet ps = random_set(3, 5000, {0, 0, 0}, {1, 1, 1}, 99);
  for (std::size_t i = 0; i < ps.size(); ++i) ps.vx[i] = 10.0 * ps.x[i];  // a field that must travel along
  const ParticleSet before = ps;
  CellGrid grid;
  grid.build(ps, 0.05);
  const std::vector<std::uint32_t> order = grid.order();
  ASSERT_EQ(order.size(), ps.size());
  std::vector<std::uint32_t> sorted(order.begin(), order.end());
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k) << "order() is not a permutation";
  for (std::size_t k = 0; k < ps.size(); ++k) {
    ASSERT_EQ(ps.id[k], before.id[order[k]]);
    ASSERT_EQ(ps.x[k], before.x[order[k]]);
    ASSERT_EQ(ps.y[k], before.y[order[k]]);
    ASSERT_EQ(ps.z[k], before.z[order[k]]);
    ASSERT_EQ(ps.vx[k], 10.0 * ps.x[k]);
  }
  // Cell order: the linear cell index never decreases along the slots, and
  // every slot lies inside its cell's range.
  const auto starts = grid.cell_start();
  ASSERT_EQ(starts.size(), grid.cell_count() + 1);
  std::size_t last = 0;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const std::size_t c = grid.cell_index(ps.x[k], ps.y[k], ps.z[k]);
    ASSERT_GE(c, last);
    ASSERT_GE(k, starts[c]);
    ASSERT_LT(k, starts[c + 1]);
    last = c;
  }
  // Rebuilding a sorted set is the identity.
  grid.build(ps, 0.05);
  for (std::size_t k = 0; k < ps.size(); ++k) ASSERT_EQ(grid.order()[k], k);

  // Without sorting the set stays as it was and order() still describes
  // the cell order.
  ParticleSet unsorted = before;
  CellGrid g2;
  g2.build(unsorted, 0.05, nullptr, false);
  EXPECT_FALSE(g2.sorted());
  EXPECT_EQ(unsorted.id, before.id);
  EXPECT_EQ(unsorted.x, before.x);
  EXPECT_EQ(g2.order(), order);
}

TEST(NeighborSearch, StrayParticleDoesNotBlowUpTheGrid) {
  ParticleSet ps = random_set(3, 2000, {0, 0, 0}, {1, 1, 1}, 5);
  ps.add({1e9, -1e9, 1e9}, ParticleRole::Fluid, 0, 0);
  ps.add({1e9 + 0.01, -1e9, 1e9}, ParticleRole::Fluid, 0, 0);  // and it has a neighbour
  CellGrid grid;
  grid.build(ps, 0.1);
  EXPECT_LE(static_cast<double>(grid.cell_count()), 4.0 * static_cast<double>(ps.size()) + 64.0);
  EXPECT_GT(grid.cell_size(), 0.1);
  EXPECT_GE(grid.max_radius(), 0.1);
  EXPECT_LT(grid.memory_bytes(), 200 * ps.size());
  // Still correct, just coarser.
  check_against_brute_force(random_set(3, 1500, {0, 0, 0}, {1, 1, 1}, 5), 0.1, 0.1, nullptr, true);
  ParticleSet copy = ps;
  check_against_brute_force(copy, 0.1, 0.1, nullptr, true);
}

TEST(NeighborSearch, ResultIsIndependentOfThreadCount) {
  // Large enough for the parallel paths; the sort is stable, so the order and
  // the lists must be identical for any number of threads.
  const ParticleSet original = random_set(3, 40000, {0, 0, 0}, {1, 1, 1}, 11);
  const int saved = omp_get_max_threads();
  std::vector<std::uint32_t> ref_order;
  Rows ref_rows, ref_near;
  for (const int threads : {1, 2, 3, 5}) {
    omp_set_num_threads(threads);
    ParticleSet ps = original;
    CellGrid grid;
    grid.build(ps, 0.04);
    NeighborList nl;
    nl.build(ps, grid, 0.04);
    Rows rows(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const auto nb = nl.neighbors(i);
      rows[i].assign(nb.begin(), nb.end());
      // Sorted grid: rows come in increasing index order.
      ASSERT_TRUE(std::is_sorted(rows[i].begin(), rows[i].end()));
    }
    nl.build(ps, grid, 0.04, 0.025);
    Rows near_rows(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const auto nb = nl.neighbors_within(i, 0.025);
      near_rows[i].assign(nb.begin(), nb.end());
    }
    if (ref_rows.empty()) {
      ref_order = grid.order();
      ref_rows = rows;
      ref_near = near_rows;
    } else {
      EXPECT_EQ(grid.order(), ref_order) << threads << " threads";
      EXPECT_EQ(rows, ref_rows) << threads << " threads";
      EXPECT_EQ(near_rows, ref_near) << threads << " threads";
    }
  }
  omp_set_num_threads(saved);
}

TEST(NeighborSearch, UnsortedBuildIsIndependentOfThreadCount) {
  // The pressure step's build: a sorted set moved a little, grid not sorted.
  ParticleSet ps = random_set(2, 30000, {0, 0, 0}, {1, 1, 0}, 21);
  CellGrid grid;
  grid.build(ps, 0.012);
  for (std::size_t i = 0; i < ps.size(); ++i) ps.x[i] += 4e-3 * std::sin(static_cast<double>(7 * ps.id[i]));
  const int saved = omp_get_max_threads();
  Rows ref_rows, ref_near;
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    grid.build(ps, 0.012, nullptr, false);
    ASSERT_FALSE(grid.sorted());
    NeighborList nl;
    nl.build(ps, grid, 0.012, 0.006);
    Rows rows(ps.size()), near_rows(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const auto nb = nl.neighbors(i);
      rows[i].assign(nb.begin(), nb.end());
      const auto nn = nl.neighbors_within(i, 0.006);
      near_rows[i].assign(nn.begin(), nn.end());
    }
    if (ref_rows.empty()) {
      ref_rows = rows;
      ref_near = near_rows;
      EXPECT_EQ(list_rows(nl), brute_force(ps, 0.012, MinimumImage()));
    } else {
      EXPECT_EQ(rows, ref_rows) << threads << " threads";
      EXPECT_EQ(near_rows, ref_near) << threads << " threads";
    }
  }
  omp_set_num_threads(saved);
}

// The rows of a build go to the threads by a WorkSplit that learns from
// the build times (core/work_split.hpp); however uneven it gets, every row
// must be found where it is (Table::segment_of walks either way from its
// even-split guess), for sorted and unsorted grids, full and near rows.
TEST(NeighborSearch, RowsStayExactUnderAnUnevenBuildSplit) {
  const int saved = omp_get_max_threads();
  ParticleSet ps = random_set(2, 3000, {0, 0, 0}, {1, 1, 0}, 33);
  CellGrid grid;
  grid.build(ps, 0.03);
  const Rows expected = brute_force(ps, 0.03, MinimumImage());
  const Rows expected_near = brute_force(ps, 0.015, MinimumImage());
  for (const int threads : {2, 3}) {
    omp_set_num_threads(threads);
    for (const bool sorted : {true, false}) {
      NeighborList nl;
      for (const double fast : {0.1, 1.0, 8.0}) {
        // Thread 0 `fast` times as fast as the others.
        std::vector<double> items(static_cast<std::size_t>(threads), 1.0), seconds(items.size(), 1.0);
        items[0] = fast;
        for (int k = 0; k < 20; ++k) nl.build_split(sorted).learn_rates(threads, items, seconds);
        grid.build(ps, 0.03, nullptr, sorted);
        nl.build(ps, grid, 0.03, 0.015);
        SCOPED_TRACE(std::to_string(threads) + " threads, sorted " + std::to_string(sorted) + ", fast " +
                     std::to_string(fast));
        ASSERT_EQ(list_rows(nl), expected);
        for (std::size_t i = 0; i < ps.size(); ++i) {
          const auto nn = nl.neighbors_within(i, 0.015);
          std::vector<std::uint32_t> got(nn.begin(), nn.end());
          std::sort(got.begin(), got.end());
          ASSERT_EQ(got, expected_near[i]) << "near row " << i;
        }
      }
    }
  }
  omp_set_num_threads(saved);
}

// The wide scans (AVX2: four candidates a step, compressed stores; AVX-512:
// eight, masked last step) against the portable SSE2 one: the same rows in
// the same order, full and near, for sorted and unsorted grids in 2-D and
// 3-D, on a lattice (pairs exactly at the cut-off) and on random sets.
TEST(NeighborSearch, WideAndPortableScansGiveTheSameRows) {
  using Kernel = NeighborList::ScanKernel;
  std::vector<Kernel> wide_kernels;
  for (const Kernel k : {Kernel::avx2, Kernel::avx512})
    if (NeighborList::has_scan_kernel(k)) wide_kernels.push_back(k);
  if (wide_kernels.empty()) GTEST_SKIP() << "this CPU (or compiler) has no wide scan";
  auto rows_of = [](const NeighborList& nl, double near) {
    Rows full(nl.size()), close(nl.size());
    for (std::size_t i = 0; i < nl.size(); ++i) {
      const auto a = nl.neighbors(i);
      full[i].assign(a.begin(), a.end());
      if (near > 0) {
        const auto b = nl.neighbors_within(i, near);
        close[i].assign(b.begin(), b.end());
      }
    }
    return std::make_pair(full, close);
  };
  std::size_t compared = 0;
  const Kernel before = NeighborList::limit_scan_kernel(Kernel::sse2);
  EXPECT_EQ(NeighborList::scan_kernel(), Kernel::sse2);
  for (const int dim : {2, 3}) {
    // A spacing and radii that are powers of two times small integers:
    // many pairs lie exactly at either cut-off, in exact arithmetic.
    const ParticleSet lattice = lattice_set(dim, dim == 2 ? 60 : 16, 0.0625);
    const ParticleSet moved =
        random_set(dim, dim == 2 ? 20000 : 12000, {0, 0, 0}, {1, 1, dim == 3 ? 1.0 : 0.0}, 5);
    for (const ParticleSet* base : {&lattice, &moved}) {
      ParticleSet ps = *base;
      const double radius = base == &lattice ? 3 * 0.0625 : (dim == 2 ? 0.012 : 0.05);
      for (const bool sort : {true, false}) {
        for (const double near : {0.0, 2.0 / 3.0 * radius}) {
          CellGrid grid;
          grid.build(ps, radius, nullptr, sort, dim == 3 ? 2 : 1);
          NeighborList nl;
          NeighborList::limit_scan_kernel(Kernel::sse2);
          nl.build(ps, grid, radius, near);
          const auto portable = rows_of(nl, near);
          for (const Kernel k : wide_kernels) {
            SCOPED_TRACE(::testing::Message() << NeighborList::scan_kernel_name(k) << " dim " << dim
                                              << (base == &lattice ? " lattice" : " random") << " sort "
                                              << sort << " near " << near);
            NeighborList::limit_scan_kernel(k);
            EXPECT_EQ(NeighborList::scan_kernel(), k);
            nl.build(ps, grid, radius, near);
            const auto wide = rows_of(nl, near);
            EXPECT_EQ(wide.first, portable.first);
            EXPECT_EQ(wide.second, portable.second);
            for (const auto& r : wide.first) compared += r.size();
          }
        }
      }
    }
  }
  NeighborList::limit_scan_kernel(before);
  EXPECT_GT(compared, 1000000u);
}

TEST(NeighborSearch, RefilterNearAfterASmallMove) {
  // The classic step's shifting pass: the list was built at x*, the
  // correction moved the particles by a little; the refiltered near rows
  // hold the full rows' entries within the near radius at the new
  // positions, in row order, and so every pair the brute force finds.
  for (const int dim : {2, 3}) {
    SCOPED_TRACE(::testing::Message() << "dim " << dim);
    const std::size_t n = dim == 2 ? 20000 : 12000;
    const double radius = dim == 2 ? 0.02 : 0.08, near = 0.5 * radius;
    for (const bool periodic : {false, true}) {
      SCOPED_TRACE(::testing::Message() << "periodic " << periodic);
      ParticleSet ps = random_set(dim, n, {0, 0, 0}, {1, 1, dim == 3 ? 1.0 : 0.0}, 5 + dim);
      Domain domain;
      domain.hi = {1.0, 1.0, 1.0};
      domain.periodic = {periodic, false, false};
      CellGrid grid;
      grid.build(ps, radius, &domain);
      NeighborList nl;
      nl.build(ps, grid, radius, near);
      // Moves of up to 0.1 radius: pairs within `near` now were within
      // 0.7 radius before, so in the full rows.
      for (std::size_t i = 0; i < ps.size(); ++i) {
        ps.x[i] += 0.1 * radius * std::sin(static_cast<double>(3 * i));
        ps.y[i] += 0.1 * radius * std::cos(static_cast<double>(5 * i));
      }
      nl.refilter_near(ps, near);
      ASSERT_EQ(nl.near_radius(), near);
      const MinimumImage image = nl.image();
      const Rows expected = brute_force(ps, near, image);
      std::size_t entries = 0;
      for (std::size_t i = 0; i < ps.size(); ++i) {
        std::vector<std::uint32_t> filtered;
        for (const auto j : nl.neighbors(i)) {
          double dx = ps.x[j] - ps.x[i], dy = ps.y[j] - ps.y[i], dz = ps.z[j] - ps.z[i];
          image.apply(dx, dy, dz);
          if (dx * dx + dy * dy + dz * dz < near * near) filtered.push_back(j);
        }
        const auto nb = nl.neighbors_within(i, near);
        ASSERT_EQ(std::vector<std::uint32_t>(nb.begin(), nb.end()), filtered) << "near row " << i;
        std::sort(filtered.begin(), filtered.end());
        ASSERT_EQ(filtered, expected[i]) << "near row " << i << " against brute force";
        entries += filtered.size();
      }
      EXPECT_EQ(nl.near_total(), entries);
      EXPECT_GT(entries, n);  // the test must exercise neighbours
    }
  }
}

TEST(NeighborSearch, RefilterOfFlaggedRowsOnly) {
  // The shifting pass reads the rows of fluid particles off the free
  // surface only: with row flags, the flagged rows are what the plain
  // refilter gives, entry for entry, and the others are empty.
  for (const int dim : {2, 3}) {
    SCOPED_TRACE(::testing::Message() << "dim " << dim);
    const std::size_t n = dim == 2 ? 20000 : 12000;
    const double radius = dim == 2 ? 0.02 : 0.08, near = 0.5 * radius;
    ParticleSet ps = random_set(dim, n, {0, 0, 0}, {1, 1, dim == 3 ? 1.0 : 0.0}, 11 + dim);
    CellGrid grid;
    grid.build(ps, radius);
    NeighborList all, some;
    all.build(ps, grid, radius, near);
    some.build(ps, grid, radius, near);
    for (std::size_t i = 0; i < ps.size(); ++i)
      ps.x[i] += 0.05 * radius * std::sin(static_cast<double>(7 * i));
    std::vector<std::uint8_t> flags(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) flags[i] = (i % 3 != 0) ? 1 : 0;
    all.refilter_near(ps, near);
    some.refilter_near(ps, near, flags);
    ASSERT_EQ(some.near_radius(), near);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const auto a = all.neighbors_within(i, near), b = some.neighbors_within(i, near);
      if (flags[i]) {
        ASSERT_EQ(std::vector<std::uint32_t>(b.begin(), b.end()),
                  std::vector<std::uint32_t>(a.begin(), a.end()))
            << "row " << i;
        kept += b.size();
      } else {
        ASSERT_TRUE(b.empty()) << "row " << i;
      }
    }
    EXPECT_EQ(some.near_total(), kept);
    EXPECT_GT(kept, n / 2);  // the test must exercise neighbours
    EXPECT_THROW(some.refilter_near(ps, near, std::span<const std::uint8_t>(flags).first(n - 1)),
                 std::invalid_argument);
  }
}

TEST(NeighborSearch, ShrunkNearRowsHoldEveryPairWithinTheSmallerRadius) {
  // The classic step's collision term after the correction: the near rows
  // were filtered before a move of at most D; within near - 2D they still
  // hold every pair, in the order of the full rows filtered the same way.
  for (const int dim : {2, 3}) {
    SCOPED_TRACE(::testing::Message() << "dim " << dim);
    const std::size_t n = dim == 2 ? 20000 : 12000;
    const double radius = dim == 2 ? 0.02 : 0.08, near = 0.7 * radius;
    ParticleSet ps = random_set(dim, n, {0, 0, 0}, {1, 1, dim == 3 ? 1.0 : 0.0}, 9 + dim);
    CellGrid grid;
    grid.build(ps, radius);
    NeighborList nl;
    nl.build(ps, grid, radius, near);
    const double moved = 0.2 * near;  // every particle moves by exactly this
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double a = static_cast<double>(7 * i);
      ps.x[i] += moved * std::cos(a);
      ps.y[i] += moved * std::sin(a);
    }
    nl.shrink_near(moved);
    EXPECT_LT(nl.near_radius(), near - 2 * moved);
    EXPECT_GT(nl.near_radius(), near - 2 * moved - 1e-6 * near);
    const double R = nl.near_radius();
    const Rows expected = brute_force(ps, R, MinimumImage());
    std::size_t entries = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      auto within = [&](std::span<const std::uint32_t> row) {
        std::vector<std::uint32_t> kept;
        for (const auto j : row) {
          const double dx = ps.x[j] - ps.x[i], dy = ps.y[j] - ps.y[i], dz = ps.z[j] - ps.z[i];
          if (dx * dx + dy * dy + dz * dz < R * R) kept.push_back(j);
        }
        return kept;
      };
      std::vector<std::uint32_t> from_near = within(nl.neighbors_within(i, R));
      ASSERT_EQ(from_near, within(nl.neighbors(i))) << "row " << i;
      std::sort(from_near.begin(), from_near.end());
      ASSERT_EQ(from_near, expected[i]) << "row " << i << " against brute force";
      entries += from_near.size();
    }
    EXPECT_GT(entries, n);
    // Beyond the shrunk radius the full rows serve again.
    EXPECT_EQ(nl.neighbors_within(0, 0.9 * near).data(), nl.neighbors(0).data());
    nl.shrink_near(near);
    EXPECT_EQ(nl.near_radius(), 0.0);
  }
}

TEST(NeighborSearch, RebuildReusesStorageAndStaysCorrect) {
  // A time-stepping pattern: move, rebuild grid and list. The second build
  // works on an already sorted set and recycled buffers.
  ParticleSet ps = random_set(2, 10000, {0, 0, 0}, {1, 1, 0}, 3);
  CellGrid grid;
  NeighborList nl;
  for (int step = 0; step < 3; ++step) {
    for (std::size_t i = 0; i < ps.size(); ++i)
      ps.x[i] += 1e-3 * std::sin(static_cast<double>(ps.id[i] + step));
    grid.build(ps, 0.03);
    nl.build(ps, grid, 0.03);
    const Rows expected = brute_force(ps, 0.03, MinimumImage());
    ASSERT_EQ(nl.total(), total(expected));
    for (std::size_t i = 0; i < ps.size(); i += 37) {
      const auto nb = nl.neighbors(i);
      ASSERT_EQ(std::vector<std::uint32_t>(nb.begin(), nb.end()), expected[i])
          << "step " << step << " particle " << i;
    }
  }
  EXPECT_GT(nl.memory_bytes(), nl.total() * sizeof(std::uint32_t));
}

TEST(NeighborSearch, EmptyAndTinySets) {
  ParticleSet empty(3);
  CellGrid grid;
  grid.build(empty, 1.0);
  EXPECT_EQ(grid.size(), 0u);
  NeighborList nl;
  nl.build(empty, grid, 1.0);
  EXPECT_EQ(nl.size(), 0u);
  EXPECT_EQ(nl.total(), 0u);

  ParticleSet one(2);
  one.add({5.0, 5.0, 0.0}, ParticleRole::Fluid, 0, 0);
  grid.build(one, 1.0);
  nl.build(one, grid, 1.0);
  EXPECT_EQ(nl.count(0), 0u);

  ParticleSet twins(3);  // coincident particles are neighbours (r = 0 < R)
  twins.add({1.0, 1.0, 1.0}, ParticleRole::Fluid, 0, 0);
  twins.add({1.0, 1.0, 1.0}, ParticleRole::Fluid, 0, 0);
  grid.build(twins, 1.0);
  nl.build(twins, grid, 1.0);
  EXPECT_EQ(nl.count(0), 1u);
  EXPECT_EQ(nl.count(1), 1u);
}

TEST(NeighborSearch, RejectsBadInput) {
  // Enough particles that the cell guard leaves the 0.1 cells alone.
  ParticleSet ps = random_set(3, 2000, {0, 0, 0}, {1, 1, 1}, 1);
  CellGrid grid;
  EXPECT_THROW(grid.build(ps, 0.0), std::invalid_argument);
  EXPECT_THROW(grid.build(ps, -1.0), std::invalid_argument);
  EXPECT_THROW(grid.build(ps, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(grid.build(ps, 0.1, nullptr, true, 3), std::invalid_argument);  // reach 1 or 2 only
  Domain bad;
  bad.periodic = {true, false, false};  // hi == lo
  EXPECT_THROW(grid.build(ps, 0.1, &bad), std::invalid_argument);

  grid.build(ps, 0.1);
  EXPECT_THROW(grid.for_each_neighbor(ps, 0, 0.11, [](std::size_t, double, double, double, double) {}),
               std::invalid_argument);
  NeighborList nl;
  EXPECT_THROW(nl.build(ps, grid, 0.11), std::invalid_argument);
  EXPECT_NO_THROW(nl.build(ps, grid, 0.1));  // radius == cell size is fine
  EXPECT_THROW(nl.build(ps, grid, 0.1, -0.05), std::invalid_argument);
  EXPECT_THROW(nl.build(ps, grid, 0.1, 0.11), std::invalid_argument);  // beyond the list's radius
  EXPECT_NO_THROW(nl.build(ps, grid, 0.1, 0.1));
  EXPECT_EQ(nl.near_radius(), 0.1);
  nl.drop_near();
  EXPECT_EQ(nl.near_radius(), 0.0);
  nl.build(ps, grid, 0.1, 0.05);
  nl.build(ps, grid, 0.1);  // a rebuild without a near radius has no near table
  EXPECT_EQ(nl.near_radius(), 0.0);
  EXPECT_EQ(nl.neighbors_within(0, 0.05).size(), nl.count(0));
  EXPECT_THROW(nl.refilter_near(ps, 0.11), std::invalid_argument);  // beyond the list's radius
  EXPECT_THROW(nl.refilter_near(ps, 0.0), std::invalid_argument);
  EXPECT_NO_THROW(nl.refilter_near(ps, 0.05));
  EXPECT_EQ(nl.near_radius(), 0.05);
  ParticleSet fewer = random_set(3, 50, {0, 0, 0}, {1, 1, 1}, 2);
  EXPECT_THROW(nl.refilter_near(fewer, 0.05), std::invalid_argument);

  // Periodic axis shorter than two radii: a particle would see two images.
  Domain thin;
  thin.hi = {1.0, 1.0, 0.3};
  thin.periodic = {false, false, true};
  grid.build(ps, 0.2, &thin);
  EXPECT_THROW(nl.build(ps, grid, 0.2), std::invalid_argument);
  EXPECT_NO_THROW(nl.build(ps, grid, 0.15));

  ParticleSet other = random_set(3, 50, {0, 0, 0}, {1, 1, 1}, 2);
  EXPECT_THROW(nl.build(other, grid, 0.1), std::invalid_argument);

  ps.y[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(grid.build(ps, 0.1), RuntimeFailure);
}
