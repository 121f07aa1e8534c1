#include "util/optimize.h"

#include <nlopt.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "util/error.h"

namespace sleight {
namespace {

struct Context {
  const std::function<double(const std::vector<double>&)>* cost;
  const MinimizeCallback* callback;
  std::vector<double> x;
  int evaluations = 0;
  bool stopped_by_callback = false;
  nlopt_opt opt = nullptr;
};

double Evaluate(unsigned n, const double* x, double* gradient, void* data) {
  auto* context = static_cast<Context*>(data);
  context->x.assign(x, x + n);
  const double cost = (*context->cost)(context->x);
  ++context->evaluations;
  if (*context->callback &&
      !(*context->callback)(context->evaluations, cost, context->x)) {
    context->stopped_by_callback = true;
    nlopt_force_stop(context->opt);
  }
  return std::isfinite(cost) ? cost : std::numeric_limits<double>::max();
}

const char* Describe(nlopt_result result) {
  switch (result) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "cost target reached";
    case NLOPT_FTOL_REACHED:
      return "cost tolerance reached";
    case NLOPT_XTOL_REACHED:
      return "parameter tolerance reached";
    case NLOPT_MAXEVAL_REACHED:
      return "evaluation limit reached";
    case NLOPT_MAXTIME_REACHED:
      return "time limit reached";
    case NLOPT_FAILURE:
      return "failed";
    case NLOPT_INVALID_ARGS:
      return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY:
      return "out of memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "limited by round-off";
    case NLOPT_FORCED_STOP:
      return "stopped";
    default:
      break;
  }
  return "unknown";
}

}  // namespace

void MinimizeOptions::Check(size_t n) const {
  if (n == 0) throw OptionError("minimize: no parameters");
  if (!lower.empty() && lower.size() != n)
    throw OptionError("minimize: lower bounds size");
  if (!upper.empty() && upper.size() != n)
    throw OptionError("minimize: upper bounds size");
  if (!initial_step.empty() && initial_step.size() != n)
    throw OptionError("minimize: initial_step size");
  for (size_t i = 0; i < lower.size() && i < upper.size(); ++i)
    if (!(lower[i] <= upper[i]))
      throw OptionError("minimize: lower bound above upper bound");
  if (max_evaluations < 1) throw OptionError("max_evaluations", "must be at least 1");
  if (algorithm == Optimizer::kBobyqa && n < 2)
    throw OptionError("minimize: BOBYQA needs at least two parameters");
}

std::string MinimizeSummary::OneLine() const {
  char line[256];
  std::snprintf(line, sizeof line, "%.4g -> %.4g in %d evaluations, %.2f s (%s)",
                initial_cost, final_cost, evaluations, seconds, termination.c_str());
  return line;
}

MinimizeSummary Minimize(const std::function<double(const std::vector<double>&)>& cost,
                         std::vector<double>* x, const MinimizeOptions& options,
                         const MinimizeCallback& callback) {
  const size_t n = x->size();
  options.Check(n);
  const auto start = std::chrono::steady_clock::now();
  MinimizeSummary summary;
  // Start inside the bounds.
  for (size_t i = 0; i < n; ++i) {
    if (!options.lower.empty()) (*x)[i] = std::max((*x)[i], options.lower[i]);
    if (!options.upper.empty()) (*x)[i] = std::min((*x)[i], options.upper[i]);
  }
  summary.initial_cost = cost(*x);

  Context context{&cost, &callback, {}, 0, false, nullptr};
  context.opt = nlopt_create(
      options.algorithm == Optimizer::kBobyqa ? NLOPT_LN_BOBYQA : NLOPT_LN_NELDERMEAD,
      unsigned(n));
  if (!context.opt) throw ResourceError("NLopt could not create an optimiser");
  nlopt_set_min_objective(context.opt, Evaluate, &context);
  if (!options.lower.empty()) nlopt_set_lower_bounds(context.opt, options.lower.data());
  if (!options.upper.empty()) nlopt_set_upper_bounds(context.opt, options.upper.data());
  if (!options.initial_step.empty())
    nlopt_set_initial_step(context.opt, options.initial_step.data());
  nlopt_set_xtol_rel(context.opt, options.relative_tolerance);
  nlopt_set_ftol_abs(context.opt, options.cost_tolerance);
  nlopt_set_maxeval(context.opt, options.max_evaluations);
  if (options.max_seconds > 0) nlopt_set_maxtime(context.opt, options.max_seconds);

  std::vector<double> best = *x;
  double best_cost = summary.initial_cost;
  const nlopt_result result = nlopt_optimize(context.opt, best.data(), &best_cost);
  nlopt_destroy(context.opt);

  summary.evaluations = context.evaluations + 1;
  summary.termination =
      context.stopped_by_callback ? "stopped by callback" : Describe(result);
  summary.converged = result == NLOPT_XTOL_REACHED || result == NLOPT_FTOL_REACHED ||
                      result == NLOPT_SUCCESS || result == NLOPT_STOPVAL_REACHED;
  if (result > 0 || result == NLOPT_FORCED_STOP || result == NLOPT_ROUNDOFF_LIMITED) {
    if (best_cost <= summary.initial_cost) *x = best;
  }
  summary.final_cost = std::min(best_cost, summary.initial_cost);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace sleight
