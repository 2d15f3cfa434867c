#include "tracker/align/dense_levenberg_marquardt.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "core/util/parallel_for.h"

namespace sfsat {
namespace {

using MatrixXdRow = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// One residual block as the solver sees it.
struct Term {
  const ceres::CostFunction* cost = nullptr;
  const LinearizableCost* linearizable = nullptr;  // null: generic Jacobian path
  std::vector<double*> blocks;
  std::vector<int> block_sizes;
  // Column in the dense system of each parameter of the term, in block order;
  // -1 for the parameters of constant blocks.
  std::vector<int> columns;
  int num_residuals = 0;
};

// The Gauss-Newton system at the current parameters.
struct Linearization {
  Eigen::MatrixXd jtj;
  Eigen::VectorXd jtr;
  double cost = 0;
};

// Per-worker scratch of the evaluations.
struct Scratch {
  std::vector<double> residuals;
  std::vector<double> jacobian_storage;
  std::vector<double*> jacobians;
  MatrixXdRow local_jtj;
  Eigen::VectorXd local_jtr;
};

bool AddTerm(const Term& term, Scratch* scratch, Linearization* out) {
  const int m = static_cast<int>(term.columns.size());
  scratch->local_jtj.resize(m, m);
  scratch->local_jtr.resize(m);
  double cost = 0;
  if (term.linearizable != nullptr) {
    if (!term.linearizable->Linearize(term.blocks.data(), &cost, scratch->local_jtj.data(),
                                      scratch->local_jtr.data())) {
      return false;
    }
  } else {
    // Generic: the Jacobian of the free blocks, then its normal equations.
    scratch->residuals.resize(term.num_residuals);
    scratch->jacobian_storage.assign(static_cast<size_t>(term.num_residuals) * m, 0.0);
    scratch->jacobians.assign(term.blocks.size(), nullptr);
    std::vector<int> block_start(term.blocks.size());
    int start = 0;
    for (size_t b = 0; b < term.blocks.size(); ++b) {
      block_start[b] = start;
      if (term.columns[start] >= 0) {
        scratch->jacobians[b] =
            scratch->jacobian_storage.data() + static_cast<size_t>(start) * term.num_residuals;
      }
      start += term.block_sizes[b];
    }
    if (!term.cost->Evaluate(term.blocks.data(), scratch->residuals.data(),
                             scratch->jacobians.data())) {
      return false;
    }
    // Each block's Jacobian is row-major (num_residuals x block size); gather the
    // columns into one num_residuals x m matrix (zero for constant blocks).
    MatrixXdRow jacobian = MatrixXdRow::Zero(term.num_residuals, m);
    for (size_t b = 0; b < term.blocks.size(); ++b) {
      if (scratch->jacobians[b] == nullptr) continue;
      const int size = term.block_sizes[b];
      const Eigen::Map<const MatrixXdRow> block(scratch->jacobians[b], term.num_residuals, size);
      jacobian.middleCols(block_start[b], size) = block;
    }
    const Eigen::Map<const Eigen::VectorXd> r(scratch->residuals.data(), term.num_residuals);
    scratch->local_jtj = jacobian.transpose() * jacobian;
    scratch->local_jtr = jacobian.transpose() * r;
    cost = 0.5 * r.squaredNorm();
  }
  if (!std::isfinite(cost)) return false;
  out->cost += cost;
  for (int i = 0; i < m; ++i) {
    const int ci = term.columns[i];
    if (ci < 0) continue;
    out->jtr[ci] += scratch->local_jtr[i];
    for (int j = 0; j < m; ++j) {
      const int cj = term.columns[j];
      if (cj >= 0) out->jtj(ci, cj) += scratch->local_jtj(i, j);
    }
  }
  return true;
}

bool TermCost(const Term& term, Scratch* scratch, double* cost) {
  scratch->residuals.resize(term.num_residuals);
  if (!term.cost->Evaluate(term.blocks.data(), scratch->residuals.data(), nullptr)) return false;
  double sum = 0;
  for (double r : scratch->residuals) sum += r * r;
  *cost = 0.5 * sum;
  return std::isfinite(*cost);
}

// The terms are summed in kNumChunks contiguous, fixed ranges whatever the
// number of threads, and the ranges' sums are added in range order: the result
// is then the same, bit for bit, for any thread count.
constexpr int kNumChunks = 16;

class Evaluator {
 public:
  Evaluator(std::vector<Term> terms, int num_free, int num_threads)
      : terms_(std::move(terms)), num_free_(num_free) {
    const size_t n = terms_.size();
    const int num_chunks = static_cast<int>(std::max<size_t>(1, std::min<size_t>(n, kNumChunks)));
    for (int c = 0; c <= num_chunks; ++c) range_.push_back(n * c / num_chunks);
    num_workers_ = NumWorkers(num_threads, num_chunks);
    scratch_.resize(num_workers_);
    partial_.resize(num_chunks);
  }

  bool Linearize(Linearization* out) {
    const int num_chunks = static_cast<int>(range_.size()) - 1;
    std::vector<Linearization>& partial = partial_;
    std::vector<char> ok(num_chunks, 1);
    ParallelFor(num_chunks, num_workers_, [&](int64_t c, int worker) {
      Linearization& mine = partial[c];
      mine.jtj.setZero(num_free_, num_free_);
      mine.jtr.setZero(num_free_);
      mine.cost = 0;
      for (size_t t = range_[c]; t < range_[c + 1]; ++t) {
        if (!AddTerm(terms_[t], &scratch_[worker], &mine)) {
          ok[c] = 0;
          return;
        }
      }
    });
    *out = partial[0];
    if (!ok[0]) return false;
    for (int c = 1; c < num_chunks; ++c) {
      if (!ok[c]) return false;
      out->jtj += partial[c].jtj;
      out->jtr += partial[c].jtr;
      out->cost += partial[c].cost;
    }
    return true;
  }

  bool Cost(double* cost) {
    const int num_chunks = static_cast<int>(range_.size()) - 1;
    std::vector<double> partial(num_chunks, 0.0);
    std::vector<char> ok(num_chunks, 1);
    ParallelFor(num_chunks, num_workers_, [&](int64_t c, int worker) {
      for (size_t t = range_[c]; t < range_[c + 1]; ++t) {
        double term_cost = 0;
        if (!TermCost(terms_[t], &scratch_[worker], &term_cost)) {
          ok[c] = 0;
          return;
        }
        partial[c] += term_cost;
      }
    });
    *cost = 0;
    for (int c = 0; c < num_chunks; ++c) {
      if (!ok[c]) return false;
      *cost += partial[c];
    }
    return true;
  }

  size_t num_residuals() const {
    size_t n = 0;
    for (const Term& t : terms_) n += t.num_residuals;
    return n;
  }

 private:
  std::vector<Term> terms_;
  int num_free_;
  int num_workers_ = 1;
  std::vector<Scratch> scratch_;
  std::vector<size_t> range_;
  std::vector<Linearization> partial_;  // per range, reused by every Linearize
};

}  // namespace

Status DenseLmOptions::Check() const {
  if (max_iterations < 0) return Status::Error("max_iterations: expected >= 0");
  if (!(function_tolerance >= 0) || !(gradient_tolerance >= 0) || !(parameter_tolerance >= 0)) {
    return Status::Error("tolerances: expected numbers >= 0");
  }
  if (!(initial_radius > 0) || !(max_radius >= initial_radius) || !(min_radius >= 0)) {
    return Status::Error("radii: expected 0 <= min_radius, 0 < initial_radius <= max_radius");
  }
  if (!(min_relative_decrease >= 0 && min_relative_decrease < 1)) {
    return Status::Error("min_relative_decrease: expected a number in [0, 1)");
  }
  if (!(min_lm_diagonal > 0) || !(max_lm_diagonal >= min_lm_diagonal)) {
    return Status::Error("lm diagonal: expected 0 < min_lm_diagonal <= max_lm_diagonal");
  }
  if (num_threads < 1) return Status::Error("num_threads: expected >= 1");
  return Status::Ok();
}

namespace {

// The problem's free parameters, in its block order, as one vector x.
struct FreeParameters {
  std::vector<double*> blocks;
  std::vector<int> sizes;
  std::unordered_map<const double*, int> first_column;  // of each free block in x
  int num_free = 0;

  Eigen::VectorXd Read() const {
    Eigen::VectorXd x(num_free);
    int c = 0;
    for (size_t b = 0; b < blocks.size(); ++b) {
      for (int j = 0; j < sizes[b]; ++j) x[c++] = blocks[b][j];
    }
    return x;
  }
  void Write(const Eigen::VectorXd& x) const {
    int c = 0;
    for (size_t b = 0; b < blocks.size(); ++b) {
      for (int j = 0; j < sizes[b]; ++j) blocks[b][j] = x[c++];
    }
  }
};

StatusOr<FreeParameters> CollectFreeParameters(ceres::Problem* problem) {
  std::vector<double*> blocks;
  problem->GetParameterBlocks(&blocks);
  FreeParameters free;
  for (double* block : blocks) {
    if (problem->HasManifold(block)) {
      return Status::Error("SolveDenseLevenbergMarquardt: manifolds are not supported");
    }
    if (problem->IsParameterBlockConstant(block)) continue;
    free.first_column[block] = free.num_free;
    free.blocks.push_back(block);
    free.sizes.push_back(problem->ParameterBlockSize(block));
    free.num_free += free.sizes.back();
  }
  return free;
}

// The residual blocks that touch a free parameter (the others only add a constant).
StatusOr<std::vector<Term>> CollectTerms(ceres::Problem* problem, const FreeParameters& free) {
  std::vector<ceres::ResidualBlockId> residual_blocks;
  problem->GetResidualBlocks(&residual_blocks);
  std::vector<Term> terms;
  terms.reserve(residual_blocks.size());
  for (ceres::ResidualBlockId id : residual_blocks) {
    if (problem->GetLossFunctionForResidualBlock(id) != nullptr) {
      return Status::Error("SolveDenseLevenbergMarquardt: loss functions are not supported");
    }
    Term term;
    term.cost = problem->GetCostFunctionForResidualBlock(id);
    term.linearizable = dynamic_cast<const LinearizableCost*>(term.cost);
    term.num_residuals = term.cost->num_residuals();
    problem->GetParameterBlocksForResidualBlock(id, &term.blocks);
    bool any_free = false;
    for (size_t b = 0; b < term.blocks.size(); ++b) {
      const int size = term.cost->parameter_block_sizes()[b];
      term.block_sizes.push_back(size);
      const auto it = free.first_column.find(term.blocks[b]);
      for (int j = 0; j < size; ++j) {
        term.columns.push_back(it == free.first_column.end() ? -1 : it->second + j);
      }
      any_free |= it != free.first_column.end();
    }
    if (any_free) terms.push_back(std::move(term));
  }
  return terms;
}

// The LM step (J^T J + D / radius) step = -J^T r and the decrease the linear
// model predicts for it; false when the system cannot be solved or the step
// does not decrease the model.
bool DampedStep(const Linearization& lin, double radius, const DenseLmOptions& options,
                Eigen::VectorXd* step, double* model_decrease) {
  Eigen::MatrixXd damped = lin.jtj;
  for (int i = 0; i < damped.rows(); ++i) {
    const double d = std::clamp(lin.jtj(i, i), options.min_lm_diagonal, options.max_lm_diagonal);
    damped(i, i) += d / radius;
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(damped);
  if (llt.info() != Eigen::Success) return false;
  *step = llt.solve(-lin.jtr);
  *model_decrease = -(lin.jtr.dot(*step) + 0.5 * step->dot(lin.jtj * *step));
  return step->allFinite() && *model_decrease > 0;
}

}  // namespace

StatusOr<DenseLmSummary> SolveDenseLevenbergMarquardt(ceres::Problem* problem,
                                                      const DenseLmOptions& options) {
  SFSAT_RETURN_IF_ERROR(options.Check().WithContext("SolveDenseLevenbergMarquardt options"));
  SFSAT_ASSIGN_OR_RETURN(const FreeParameters free, CollectFreeParameters(problem));
  SFSAT_ASSIGN_OR_RETURN(std::vector<Term> terms, CollectTerms(problem, free));
  const int num_free = free.num_free;
  Evaluator evaluator(std::move(terms), num_free, options.num_threads);
  DenseLmSummary summary;
  summary.num_free_parameters = num_free;
  summary.num_residuals = static_cast<int>(evaluator.num_residuals());

  Linearization lin;
  if (!evaluator.Linearize(&lin)) {
    return Status::Error("SolveDenseLevenbergMarquardt: the cost cannot be evaluated at the start");
  }
  summary.initial_cost = summary.final_cost = lin.cost;
  if (num_free == 0) {
    summary.converged = true;
    summary.termination = "no_free_parameters";
    return summary;
  }
  Eigen::VectorXd x = free.Read();
  double radius = options.initial_radius;
  double decrease_factor = 2.0;
  summary.termination = "max_iterations";
  while (summary.num_iterations < options.max_iterations) {
    if (lin.jtr.lpNorm<Eigen::Infinity>() <= options.gradient_tolerance) {
      summary.converged = true;
      summary.termination = "gradient_tolerance";
      break;
    }
    ++summary.num_iterations;
    Eigen::VectorXd step;
    double model_decrease = 0;
    bool step_ok = DampedStep(lin, radius, options, &step, &model_decrease);
    if (step_ok &&
        step.norm() <= options.parameter_tolerance * (x.norm() + options.parameter_tolerance)) {
      summary.converged = true;
      summary.termination = "parameter_tolerance";
      break;
    }
    // The candidate is linearized at once, not just evaluated: most steps are
    // accepted, and an accepted step then needs no second pass over the points.
    // Except when the linear model predicts less decrease than the function
    // tolerance (twice, for margin): that step most likely ends the run, where
    // the derivatives would be wasted. Either way the steps are the same.
    const bool linearize_now = options.linearize_candidates &&
                               model_decrease > 2.0 * options.function_tolerance * lin.cost;
    Linearization candidate;
    if (step_ok) {
      free.Write(x + step);
      step_ok = linearize_now ? evaluator.Linearize(&candidate) : evaluator.Cost(&candidate.cost);
    }
    if (step_ok) {
      const double cost_change = lin.cost - candidate.cost;
      if (std::abs(cost_change) <= options.function_tolerance * lin.cost) {
        // Converged; the candidate is kept when it is no worse.
        if (cost_change >= 0) {
          x += step;
          lin.cost = candidate.cost;
          ++summary.num_successful_steps;
        }
        summary.converged = true;
        summary.termination = "function_tolerance";
        break;
      }
      const double rho = cost_change / model_decrease;
      if (rho > options.min_relative_decrease) {
        x += step;
        if (linearize_now) {
          lin = std::move(candidate);
        } else if (!evaluator.Linearize(&lin)) {
          return Status::Error(
              "SolveDenseLevenbergMarquardt: the cost evaluated but did not linearize");
        }
        ++summary.num_successful_steps;
        const double t = 2.0 * rho - 1.0;
        radius = std::min(options.max_radius, radius / std::max(1.0 / 3.0, 1.0 - t * t * t));
        decrease_factor = 2.0;
        continue;
      }
    }
    // Rejected (no decrease, or not evaluable): back to x, smaller trust region.
    free.Write(x);
    radius /= decrease_factor;
    decrease_factor *= 2.0;
    if (radius < options.min_radius) {
      summary.converged = true;
      summary.termination = "min_radius";
      break;
    }
  }
  free.Write(x);
  summary.final_cost = lin.cost;
  return summary;
}

}  // namespace sfsat
