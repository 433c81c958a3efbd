// WorkSplit (core/work_split): per-thread ranges that cover [0, n) in
// thread order, start even, and move towards the rates the threads reached,
// within bounds; split_for hands every item to exactly one thread; and
// number_where, the parallel numbering built on contiguous ranges.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <vector>

#include "core/parallel.hpp"
#include "core/work_split.hpp"

using mpsoil::split_for;
using mpsoil::WorkSplit;

namespace {

void expect_ranges_cover(const WorkSplit& s, std::size_t n, int nt) {
  EXPECT_EQ(s.begin(n, 0, nt), 0u);
  EXPECT_EQ(s.begin(n, nt, nt), n);
  for (int t = 0; t < nt; ++t) EXPECT_LE(s.begin(n, t, nt), s.begin(n, t + 1, nt)) << "thread " << t;
}

// Teaches `s` that thread t runs at rates[t] items per second, `times` over.
void teach(WorkSplit& s, const std::vector<double>& rates, int times) {
  const int nt = static_cast<int>(rates.size());
  std::vector<double> items(rates.size()), seconds(rates.size());
  for (int k = 0; k < times; ++k) {
    for (std::size_t t = 0; t < rates.size(); ++t) {
      items[t] = 1000.0 * s.share(static_cast<int>(t), nt);
      seconds[t] = items[t] / rates[t];
    }
    s.learn_rates(nt, items, seconds);
  }
}

}  // namespace

TEST(WorkSplit, EvenUntilItLearns) {
  const WorkSplit s;
  for (const int nt : {1, 2, 3, 7}) {
    expect_ranges_cover(s, 1001, nt);
    for (int t = 0; t < nt; ++t) EXPECT_EQ(s.begin(1001, t, nt), 1001u * t / nt);
  }
  expect_ranges_cover(s, 0, 4);
}

TEST(WorkSplit, SharesFollowTheRates) {
  WorkSplit s;
  teach(s, {2.0, 1.0}, 40);  // thread 1 half as fast
  EXPECT_NEAR(s.share(0, 2), 2.0 / 3.0, 0.01);
  EXPECT_NEAR(s.share(1, 2), 1.0 / 3.0, 0.01);
  expect_ranges_cover(s, 100000, 2);
  EXPECT_NEAR(static_cast<double>(s.begin(100000, 1, 2)), 100000.0 * 2.0 / 3.0, 1000.0);
  // Another team size starts even again.
  EXPECT_EQ(s.begin(900, 1, 3), 300u);
  // The cores change places: the shares follow.
  teach(s, {1.0, 3.0}, 40);
  EXPECT_NEAR(s.share(1, 2), 0.75, 0.01);
}

TEST(WorkSplit, OneMeasurementMovesTheSharesPartWay) {
  WorkSplit s;
  teach(s, {9.0, 1.0}, 1);
  EXPECT_GT(s.share(0, 2), 0.5);
  EXPECT_LT(s.share(0, 2), 0.9);
}

TEST(WorkSplit, NoThreadIsStarvedAndNoiseIsIgnored) {
  WorkSplit s;
  teach(s, {1.0, 1e-9, 1.0}, 60);  // a thread that stalled
  EXPECT_GE(s.share(1, 3), 0.9 * 0.2 / 3);
  expect_ranges_cover(s, 5000, 3);

  WorkSplit quiet;
  // Too short to tell (microseconds), or a thread without items: no change.
  quiet.learn_rates(2, std::vector<double>{10.0, 10.0}, std::vector<double>{1e-7, 3e-6});
  quiet.learn_rates(2, std::vector<double>{0.0, 10.0}, std::vector<double>{1.0, 1.0});
  quiet.learn(100, 2, std::vector<double>{0.0, 1.0});
  EXPECT_EQ(quiet.share(0, 2), 0.5);
  EXPECT_EQ(quiet.begin(100, 1, 2), 50u);
}

TEST(WorkSplit, SplitForHandsEveryItemToOneThread) {
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    WorkSplit s;
    teach(s, std::vector<double>(static_cast<std::size_t>(threads), 1.0), 1);
    if (threads > 1) {
      std::vector<double> rates(static_cast<std::size_t>(threads), 1.0);
      rates[0] = 5.0;
      teach(s, rates, 30);
    }
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{20000}}) {
      std::vector<std::atomic<int>> hits(n);
      for (int repeat = 0; repeat < 3; ++repeat)
        split_for(s, n, true, [&](std::size_t b, std::size_t e) {
          for (std::size_t i = b; i < e; ++i) hits[i].fetch_add(1);
        });
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(hits[i].load(), 3) << "item " << i << ", " << threads << " threads";
    }
  }
  omp_set_num_threads(saved);
}

// number_where (core/parallel.hpp) gives the serial loop's numbering for any
// thread count, including sizes below the parallel threshold and none kept.
TEST(NumberWhere, MatchesTheSerialNumbering) {
  const int threads = omp_get_max_threads();
  for (const std::size_t n : {std::size_t{0}, std::size_t{17}, std::size_t{50001}}) {
    for (const int nt : {1, 2, 3}) {
      omp_set_num_threads(nt);
      for (const int every : {1, 3, 0}) {
        auto keep = [&](std::size_t i) {
          return every > 0 && (i * 7919) % static_cast<std::size_t>(every) == 0;
        };
        std::vector<std::uint32_t> index_of, kept;
        mpsoil::number_where(n, keep, index_of, kept, 0xffffffffu);
        std::vector<std::uint32_t> want_index(n, 0xffffffffu), want_kept;
        for (std::size_t i = 0; i < n; ++i)
          if (keep(i)) {
            want_index[i] = static_cast<std::uint32_t>(want_kept.size());
            want_kept.push_back(static_cast<std::uint32_t>(i));
          }
        EXPECT_EQ(index_of, want_index) << "n " << n << ", threads " << nt << ", every " << every;
        EXPECT_EQ(kept, want_kept) << "n " << n << ", threads " << nt << ", every " << every;
      }
    }
  }
  omp_set_num_threads(threads);
}
