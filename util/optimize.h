// Bound-constrained derivative-free minimisation (NLopt's Nelder-Mead and
// BOBYQA). NLopt's types stay inside optimize.cc.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace sleight {

enum class Optimizer { kNelderMead, kBobyqa };

struct MinimizeOptions {
  Optimizer algorithm = Optimizer::kNelderMead;
  std::vector<double> lower, upper;  // bounds, one per parameter (empty: unbounded)
  std::vector<double> initial_step;  // first simplex step per parameter (empty: NLopt's)
  double relative_tolerance = 1e-6;  // on the parameters
  double cost_tolerance = 1e-10;     // absolute, on the cost
  int max_evaluations = 10000;
  double max_seconds = 0;  // 0: no limit

  void Check(size_t num_parameters) const;  // OptionError naming the bad field
};

struct MinimizeSummary {
  std::string termination;  // why it stopped, e.g. "parameter tolerance reached"
  bool converged = false;   // stopped on a tolerance (not a limit or a failure)
  double initial_cost = 0;
  double final_cost = 0;
  int evaluations = 0;
  double seconds = 0;
  std::string OneLine()
      const;  // "nelder-mead: 1.2e3 -> 4.5e-7 in 412 evaluations, 0.01 s (...)"
};

// Called after each evaluation with the count, the cost and the parameters.
// Return false to stop.
using MinimizeCallback =
    std::function<bool(int evaluation, double cost, const std::vector<double>& x)>;

// Minimises cost(x) from x (updated in place to the best point found).
MinimizeSummary Minimize(const std::function<double(const std::vector<double>&)>& cost,
                         std::vector<double>* x, const MinimizeOptions& options,
                         const MinimizeCallback& callback = nullptr);

}  // namespace sleight
