#include "lab/calibration/nlopt_search.hpp"

#include <nlopt.h>

#include <exception>
#include <stdexcept>

namespace mpsoil::calibration {

namespace {

struct Context {
  const std::function<double(const std::vector<double>&, bool&)>* objective;
  nlopt_opt opt;
  MinimiseResult* result;
  std::exception_ptr error;
};

double trampoline(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  (void)grad;  // derivative-free algorithms only
  std::vector<double> z(x, x + n);
  bool stop = false;
  double value = 0;
  try {
    value = (*ctx->objective)(z, stop);
  } catch (...) {
    ctx->error = std::current_exception();
    nlopt_force_stop(ctx->opt);
    return 1e30;
  }
  ++ctx->result->evaluations;
  if (ctx->result->best.empty() || value < ctx->result->best_value) {
    ctx->result->best = z;
    ctx->result->best_value = value;
  }
  if (stop) {
    ctx->result->stopped_by_objective = true;
    nlopt_force_stop(ctx->opt);
  }
  return value;
}

nlopt_algorithm algorithm_of(const std::string& name) {
  if (name == "bobyqa") return NLOPT_LN_BOBYQA;
  if (name == "cobyla") return NLOPT_LN_COBYLA;
  if (name == "sbplx") return NLOPT_LN_SBPLX;
  if (name == "neldermead") return NLOPT_LN_NELDERMEAD;
  throw std::invalid_argument("unknown NLopt algorithm " + name);
}

}  // namespace

MinimiseResult minimise(const MinimiseOptions& o,
                        const std::function<double(const std::vector<double>&, bool&)>& objective) {
  const unsigned n = static_cast<unsigned>(o.start.size());
  MinimiseResult result;
  nlopt_opt opt = nlopt_create(algorithm_of(o.algorithm), n);
  if (!opt) throw std::runtime_error("NLopt could not create the optimiser " + o.algorithm);
  const std::vector<double> lower(n, 0.0), upper(n, 1.0), step(n, o.initial_step);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_initial_step(opt, step.data());
  nlopt_set_maxeval(opt, o.max_evaluations);
  nlopt_set_xtol_abs1(opt, 1e-4);  // 0.01 % of a bound interval: below any useful precision
  Context ctx{&objective, opt, &result, nullptr};
  nlopt_set_min_objective(opt, trampoline, &ctx);
  std::vector<double> x = o.start;
  double fx = 0;
  const nlopt_result code = nlopt_optimize(opt, x.data(), &fx);
  nlopt_destroy(opt);
  if (ctx.error) std::rethrow_exception(ctx.error);
  result.nlopt_result = nlopt_result_to_string(code);
  return result;
}

}  // namespace mpsoil::calibration
