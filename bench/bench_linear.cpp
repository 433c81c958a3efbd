// Linear solver benchmarks on the MPS model matrices (src/linear/test_problems.hpp).
//
// Two modes:
//   bench_linear [google-benchmark flags]    spmv, preconditioner setup and
//       PCG solve as Google Benchmark cases (manual time; iterations, setup
//       time and residual as counters). Sizes 1e4 and 1e5 by default.
//   bench_linear --table [--sizes 1e4,1e5,1e6] [--kinds LIST] [--precs LIST]
//                [--max-iterations N] [--contrast] [--reuse]
//       prints the markdown tables of docs/PERFORMANCE.md "Linear solvers":
//       one row per matrix x preconditioner with setup time (first, and a
//       second setup on the same matrix), solve time and iterations to
//       ||r||/||b|| <= 1e-8 from x = 0; --contrast adds
//       iterations against the viscosity ratio, --reuse adds the cost of
//       keeping a preconditioner over changed matrices.
// Kinds: p2 (pressure 2-D), p3 (pressure 3-D), vu3 (viscosity uniform 3-D),
// vb3 (viscosity blob x5000 3-D), vr3 (viscosity random half x5000 3-D),
// vr2 (the same in 2-D).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "linear/kernels.hpp"
#include "linear/pcg.hpp"
#include "linear/test_problems.hpp"

namespace ml = mpsoil::linear;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct KindDef {
  std::string key;
  ml::ProblemKind kind;
  int dim;
  ml::ViscosityField field;
};

const std::vector<KindDef>& kinds() {
  static const std::vector<KindDef> k = {
      {"p2", ml::ProblemKind::pressure, 2, ml::ViscosityField::uniform},
      {"p3", ml::ProblemKind::pressure, 3, ml::ViscosityField::uniform},
      {"vu3", ml::ProblemKind::viscosity, 3, ml::ViscosityField::uniform},
      {"vb3", ml::ProblemKind::viscosity, 3, ml::ViscosityField::blob},
      {"vr3", ml::ProblemKind::viscosity, 3, ml::ViscosityField::random_half},
      {"vr2", ml::ProblemKind::viscosity, 2, ml::ViscosityField::random_half},
  };
  return k;
}

const KindDef& kind_by_key(const std::string& key) {
  for (const auto& k : kinds())
    if (k.key == key) return k;
  std::fprintf(stderr, "unknown kind %s\n", key.c_str());
  std::exit(2);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// One problem kept at a time: a 1e6-unknown 3-D matrix is 1.5 GB.
const ml::TestProblem& cached_problem(const ml::ProblemSpec& spec) {
  static std::string key;
  static std::unique_ptr<ml::TestProblem> tp;
  const std::string k = ml::describe(spec) + "/" + std::to_string(spec.seed);
  if (!tp || key != k) {
    tp.reset();
    tp = std::make_unique<ml::TestProblem>(ml::make_problem(spec));
    key = k;
  }
  return *tp;
}

struct Measurement {
  double setup_s = 0, resetup_s = 0, solve_s = 0;
  ml::SolveResult result;
  std::string describe;
};

Measurement measure(const ml::TestProblem& tp, ml::Preconditioner prec, int max_iterations,
                    const ml::PreconditionerSettings& opts = {}) {
  ml::SolverSettings s;
  s.preconditioner = prec;
  s.max_iterations = max_iterations;
  s.options = opts;
  ml::PcgSolver solver(s);
  Measurement m;
  auto t0 = Clock::now();
  solver.setup(tp.a);
  m.setup_s = seconds_since(t0);
  // A second setup on the same matrix: what a simulation pays when it
  // rebuilds the preconditioner of a step (memory already there).
  t0 = Clock::now();
  solver.setup(tp.a);
  m.resetup_s = seconds_since(t0);
  std::vector<double> x(tp.b.size(), 0.0);
  t0 = Clock::now();
  m.result = solver.solve(tp.a, tp.b, x);
  m.solve_s = seconds_since(t0);
  m.describe = solver.preconditioner().describe();
  return m;
}

double spmv_seconds(const ml::TestProblem& tp, int reps) {
  std::vector<double> x(tp.b), y(tp.b.size());
  tp.a.spmv(x, y);
  const auto t0 = Clock::now();
  for (int r = 0; r < reps; ++r) tp.a.spmv(x, y);
  return seconds_since(t0) / reps;
}

std::size_t parse_size(const std::string& s) { return static_cast<std::size_t>(std::stod(s)); }

int run_table(int argc, char** argv) {
  std::vector<std::string> sizes = {"1e4", "1e5"};
  std::vector<std::string> kind_keys = {"p2", "p3", "vu3", "vb3", "vr3", "vr2"};
  std::vector<std::string> prec_names = {"jacobi", "ssor", "ic0", "amg"};
  int max_it = 20000;
  bool contrast = false, reuse = false, main_table = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--sizes") sizes = split(next());
    else if (a == "--kinds") kind_keys = split(next());
    else if (a == "--precs") prec_names = split(next());
    else if (a == "--max-iterations") max_it = std::stoi(next());
    else if (a == "--contrast") contrast = true;
    else if (a == "--reuse") reuse = true;
    else if (a == "--no-main") main_table = false;
  }
  std::printf("threads: %d\n\n", omp_get_max_threads());
  if (main_table) {
    std::printf("| matrix | unknowns | nnz | spmv ms | preconditioner | setup s | again s | solve s | iterations | "
                "ms/iteration | rel. residual |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& sz : sizes) {
      for (const auto& kk : kind_keys) {
        const KindDef& k = kind_by_key(kk);
        const ml::TestProblem& tp = cached_problem(ml::lattice_for(k.kind, k.dim, parse_size(sz), k.field));
        const double sp = spmv_seconds(tp, tp.b.size() > 300000 ? 5 : 20);
        for (const auto& pn : prec_names) {
          const Measurement m = measure(tp, ml::parse_preconditioner(pn), max_it);
          std::printf("| %s | %zu | %zu | %.2f | %s | %.3f | %.3f | %.3f | %d%s | %.2f | %.1e |\n", tp.name.c_str(),
                      tp.b.size(), tp.a.nnz(), sp * 1e3, pn.c_str(), m.setup_s, m.resetup_s, m.solve_s,
                      m.result.iterations,
                      m.result.converged ? "" : " (not converged)",
                      m.result.iterations ? 1e3 * m.solve_s / m.result.iterations : 0.0, m.result.relative_residual);
          std::fprintf(stderr, "  %s %s: %s\n", tp.name.c_str(), pn.c_str(), m.describe.c_str());
          std::fflush(stdout);
        }
      }
    }
  }
  if (contrast) {
    // Iterations against the viscosity ratio (random half rigid, 3-D, 1e5).
    std::printf("\n| viscosity ratio | field | unknowns |");
    for (const auto& pn : prec_names) std::printf(" %s it (solve s) |", pn.c_str());
    std::printf("\n|---|---|---|");
    for (std::size_t i = 0; i < prec_names.size(); ++i) std::printf("---|");
    std::printf("\n");
    for (const double ratio : {1.0, 10.0, 100.0, 1e3, 5e3, 1e5}) {
      for (const auto field : {ml::ViscosityField::blob, ml::ViscosityField::random_half}) {
        ml::ProblemSpec spec = ml::lattice_for(ml::ProblemKind::viscosity, 3, parse_size(sizes.front()), field);
        spec.viscosity_ratio = ratio;
        const ml::TestProblem& tp = cached_problem(spec);
        std::printf("| %g | %s | %zu |", ratio, ml::to_string(field).c_str(), tp.b.size());
        for (const auto& pn : prec_names) {
          const Measurement m = measure(tp, ml::parse_preconditioner(pn), max_it);
          std::printf(" %d%s (%.2f) |", m.result.iterations, m.result.converged ? "" : "*", m.solve_s);
          std::fflush(stdout);
        }
        std::printf("\n");
      }
    }
  }
  if (reuse) {
    // A preconditioner built for one matrix, used on the next step's: the
    // coefficients change a little between steps. Modelled by scaling A
    // symmetrically, a_ij * sqrt(f_i f_j) with f = 1 + 5 % noise.
    std::printf("\n| matrix | preconditioner | fresh setup s | fresh it | reused (setup kept) it | update() s | "
                "update it |\n|---|---|---|---|---|---|---|\n");
    for (const auto& sz : sizes) {
      ml::ProblemSpec s1 = ml::lattice_for(ml::ProblemKind::viscosity, 3, parse_size(sz), ml::ViscosityField::blob);
      const ml::TestProblem p1 = ml::make_problem(s1);
      // Perturbed matrix: values scaled row/col-symmetrically by (1 + 5% noise).
      ml::CsrMatrix a2 = p1.a;
      {
        std::vector<double> f(p1.b.size());
        for (std::size_t i = 0; i < f.size(); ++i) f[i] = 1.0 + 0.05 * p1.b[(i * 7919) % f.size()];
        auto v = a2.val();
        for (std::size_t i = 0; i < a2.rows(); ++i) {
          const auto cols = a2.row_cols(i);
          const std::size_t base = a2.row_ptr()[i];
          for (std::size_t q = 0; q < cols.size(); ++q) v[base + q] *= std::sqrt(f[i] * f[cols[q]]);
        }
      }
      for (const auto& pn : prec_names) {
        ml::SolverSettings s;
        s.preconditioner = ml::parse_preconditioner(pn);
        s.max_iterations = max_it;
        ml::PcgSolver fresh(s), kept(s);
        auto t0 = Clock::now();
        fresh.setup(a2);
        const double fresh_setup = seconds_since(t0);
        std::vector<double> x(p1.b.size(), 0.0);
        const auto rf = fresh.solve(a2, p1.b, x);
        kept.setup(p1.a);
        std::fill(x.begin(), x.end(), 0.0);
        const auto rk = kept.solve(a2, p1.b, x);
        t0 = Clock::now();
        kept.update(a2);
        const double upd = seconds_since(t0);
        std::fill(x.begin(), x.end(), 0.0);
        const auto ru = kept.solve(a2, p1.b, x);
        std::printf("| %s (5%% perturbed) | %s | %.3f | %d | %d | %.3f | %d |\n", p1.name.c_str(), pn.c_str(),
                    fresh_setup, rf.iterations, rk.iterations, upd, ru.iterations);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

// ---- Google Benchmark cases ------------------------------------------------

void register_benchmarks() {
  for (const std::size_t size : {std::size_t{10000}, std::size_t{100000}}) {
    for (const auto& k : kinds()) {
      const ml::ProblemSpec spec = ml::lattice_for(k.kind, k.dim, size, k.field);
      const std::string pname = ml::describe(spec);
      benchmark::RegisterBenchmark(("Spmv/" + pname).c_str(), [spec](benchmark::State& st) {
        const ml::TestProblem& tp = cached_problem(spec);
        std::vector<double> x(tp.b), y(tp.b.size());
        for (auto _ : st) {
          tp.a.spmv(x, y);
          benchmark::DoNotOptimize(y.data());
        }
        st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) *
                             static_cast<std::int64_t>(tp.a.nnz() * 12 + tp.b.size() * 16));
      })->UseRealTime()->Unit(benchmark::kMillisecond);
      for (const ml::Preconditioner p : ml::all_preconditioners()) {
        if (p == ml::Preconditioner::none) continue;
        benchmark::RegisterBenchmark(("Setup/" + ml::to_string(p) + "/" + pname).c_str(),
                                     [spec, p](benchmark::State& st) {
                                       const ml::TestProblem& tp = cached_problem(spec);
                                       ml::SolverSettings s;
                                       s.preconditioner = p;
                                       ml::PcgSolver solver(s);
                                       for (auto _ : st) solver.setup(tp.a);
                                     })
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(
            ("Solve/" + ml::to_string(p) + "/" + pname).c_str(),
            [spec, p](benchmark::State& st) {
              const ml::TestProblem& tp = cached_problem(spec);
              ml::SolverSettings s;
              s.preconditioner = p;
              s.max_iterations = 20000;
              ml::PcgSolver solver(s);
              solver.setup(tp.a);
              std::vector<double> x(tp.b.size());
              ml::SolveResult r;
              for (auto _ : st) {
                std::fill(x.begin(), x.end(), 0.0);
                const auto t0 = Clock::now();
                r = solver.solve(tp.a, tp.b, x);
                st.SetIterationTime(seconds_since(t0));
              }
              st.counters["iterations"] = r.iterations;
              st.counters["residual"] = r.relative_residual;
              st.counters["converged"] = r.converged ? 1 : 0;
            })
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--table") return run_table(argc, argv);
  register_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
