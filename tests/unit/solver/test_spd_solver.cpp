// Tests of SpdSolver::solve_remapped (src/solver/linear_solve.hpp): the
// pressure solve that carries its AMG hierarchy over from step to step.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "linear/kernels.hpp"
#include "linear/test_problems.hpp"
#include "solver/linear_solve.hpp"

namespace ml = mpsoil::linear;

namespace {

ml::TestProblem pressure_problem() {
  return ml::make_problem(ml::lattice_for(ml::ProblemKind::pressure, 2, 12000));
}

std::vector<ml::Index> identity(std::size_t n) {
  std::vector<ml::Index> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<ml::Index>(i);
  return v;
}

// Three solves in a row through solve_remapped (identity map) give the
// iterations and the bits of three plain solves.
void expect_remapped_matches_plain(const ml::TestProblem& tp, const mpsoil::LinearSolveSettings& s) {
  mpsoil::SpdSolver plain, remapped;
  const auto map = identity(tp.a.rows());
  for (int step = 0; step < 3; ++step) {
    std::vector<double> x1(tp.b.size(), 0.0), x2(tp.b.size(), 0.0);
    const auto r1 = plain.solve(tp.a, tp.b, x1, s, false);
    const auto r2 = remapped.solve_remapped(tp.a, tp.b, x2, s, map);
    EXPECT_EQ(r1.iterations, r2.iterations);
    EXPECT_EQ(std::memcmp(x1.data(), x2.data(), x1.size() * sizeof(double)), 0);
  }
}

}  // namespace

TEST(SpdSolverRemapped, FirstSolveAndNoReuseMatchAFreshSetupBitwise) {
  const ml::TestProblem tp = pressure_problem();
  mpsoil::LinearSolveSettings s;
  s.amg_min_rows = 1000;  // AMG
  s.max_setup_reuse = 0;
  expect_remapped_matches_plain(tp, s);
}

TEST(SpdSolverRemapped, CarriedOverHierarchyConvergesWithSimilarIterations) {
  const ml::TestProblem tp = pressure_problem();
  mpsoil::LinearSolveSettings s;
  s.amg_min_rows = 1000;
  s.max_setup_reuse = 10;
  mpsoil::SpdSolver solver;
  const auto map = identity(tp.a.rows());
  std::vector<double> x(tp.b.size(), 0.0);
  const auto first = solver.solve_remapped(tp.a, tp.b, x, s, map);
  ASSERT_TRUE(first.converged);
  for (int step = 0; step < 5; ++step) {
    std::fill(x.begin(), x.end(), 0.0);
    const auto r = solver.solve_remapped(tp.a, tp.b, x, s, map);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.relative_residual, s.tolerance);
    EXPECT_LE(r.iterations, first.iterations + 1);
  }
}

TEST(SpdSolverRemapped, JacobiIsSetUpForEverySolveAsBySolve) {
  const ml::TestProblem tp = ml::make_problem(ml::lattice_for(ml::ProblemKind::pressure, 2, 3000));
  mpsoil::LinearSolveSettings s;  // 3000 rows: Jacobi
  expect_remapped_matches_plain(tp, s);
}
