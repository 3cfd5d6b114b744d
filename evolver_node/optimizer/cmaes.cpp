#include "evolver_node/optimizer/cmaes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace ihu::optimizer {
namespace {

std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

Eigen::VectorXd to_eigen(const std::vector<double>& v, Eigen::Index n, const char* what) {
  if (static_cast<Eigen::Index>(v.size()) != n) {
    throw std::invalid_argument(std::string("CMA-ES state: ") + what + " holds " + std::to_string(v.size()) +
                                " values, expected " + std::to_string(n));
  }
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
}

}  // namespace

CmaesStrategy CmaesStrategy::make(int n, int lambda, bool separable) {
  CmaesStrategy s;
  s.n = n;
  s.lambda = lambda;
  s.separable = separable;
  s.mu = lambda / 2;
  const double nd = n;
  // tutorial eq. 49: w'_i = ln((lambda + 1) / 2) - ln i, i = 1..lambda
  std::vector<double> raw;
  for (int i = 1; i <= lambda; ++i) raw.push_back(std::log((lambda + 1) / 2.0) - std::log(static_cast<double>(i)));
  const auto mu = static_cast<std::size_t>(s.mu);
  double pos = 0, pos_sq = 0, neg = 0, neg_sq = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (i < mu) {
      pos += raw[i];
      pos_sq += raw[i] * raw[i];
    } else {
      neg += raw[i];
      neg_sq += raw[i] * raw[i];
    }
  }
  s.mu_eff = pos * pos / pos_sq;
  const double mu_eff_minus = neg_sq > 0 ? neg * neg / neg_sq : 0;
  // tutorial Table 1 (alpha_cov = 2)
  s.c_sigma = (s.mu_eff + 2) / (nd + s.mu_eff + 5);
  s.d_sigma = 1 + 2 * std::max(0.0, std::sqrt((s.mu_eff - 1) / (nd + 1)) - 1) + s.c_sigma;
  s.c_c = (4 + s.mu_eff / nd) / (nd + 4 + 2 * s.mu_eff / nd);
  s.c_1 = 2 / ((nd + 1.3) * (nd + 1.3) + s.mu_eff);
  s.c_mu = std::min(1 - s.c_1, 2 * (s.mu_eff - 2 + 1 / s.mu_eff) / ((nd + 2) * (nd + 2) + s.mu_eff));
  if (separable) {
    // Ros & Hansen 2008: a diagonal covariance learns (n + 2) / 3 times faster
    const double f = (nd + 2) / 3;
    s.c_1 *= f;
    s.c_mu = std::min(1 - s.c_1, s.c_mu * f);
  }
  // eq. 53: the positive weights sum to 1; the negative ones (full covariance only) to the
  // least of eq. 50-52 (alpha_mu^-, alpha_mu_eff^-, alpha_posdef^-)
  double neg_total = 0;
  if (!separable && s.c_mu > 0 && neg < 0) {
    neg_total = std::min({1 + s.c_1 / s.c_mu, 1 + 2 * mu_eff_minus / (s.mu_eff + 2),
                          (1 - s.c_1 - s.c_mu) / (nd * s.c_mu)});
  }
  for (std::size_t i = 0; i < raw.size(); ++i) {
    s.weights.push_back(i < mu ? raw[i] / pos : neg_total * raw[i] / -neg);
  }
  s.chi_n = std::sqrt(nd) * (1 - 1 / (4 * nd) + 1 / (21 * nd * nd));
  return s;
}

Cmaes::Cmaes(const CmaesParams& params, const Genome& genome, uint64_t seed)
    : FlatOptimizer(genome), params_(params), rng_(seed), n_(genome.size()) {
  if (n_ < 1) throw std::invalid_argument("CMA-ES needs at least one parameter");
  if (params.population != 0 && params.population < 2) {
    throw std::invalid_argument("CMA-ES population must be >= 2, got " + std::to_string(params.population));
  }
  if (!(params.initial_sigma > 0) || !std::isfinite(params.initial_sigma)) {
    throw std::invalid_argument("CMA-ES initial sigma must be positive and finite");
  }
  if (!(params.init_mean_range >= 0) || !std::isfinite(params.init_mean_range)) {
    throw std::invalid_argument("CMA-ES initial mean range must be >= 0 and finite");
  }
  if (!params.initial_mean.empty() && params.initial_mean.size() != static_cast<std::size_t>(n_)) {
    throw std::invalid_argument("CMA-ES initial mean of " + std::to_string(params.initial_mean.size()) +
                                " values for " + std::to_string(n_) + " parameters");
  }
  if (params.restarts && !(params.population_growth >= 1)) {
    throw std::invalid_argument("CMA-ES population growth must be >= 1");
  }
  const int lambda = params.population > 0 ? params.population
                                           : 4 + static_cast<int>(std::floor(3 * std::log(static_cast<double>(n_))));
  start(lambda);
  sample();
}

void Cmaes::start(int lambda) {
  const bool separable = params_.covariance == CmaesParams::Covariance::kSeparable ||
                         (params_.covariance == CmaesParams::Covariance::kAuto &&
                          n_ > CmaesParams::kFullCovarianceLimit);
  strategy_ = CmaesStrategy::make(n_, lambda, separable);
  mean_.resize(n_);
  for (Eigen::Index i = 0; i < n_; ++i) {
    if (!params_.initial_mean.empty()) {
      mean_[i] = params_.initial_mean[static_cast<std::size_t>(i)];
    } else {
      mean_[i] = params_.init_mean_range > 0 ? rng_.uniform(-params_.init_mean_range, params_.init_mean_range) : 0.0;
    }
  }
  sigma_ = params_.initial_sigma;
  p_sigma_ = Eigen::VectorXd::Zero(n_);
  p_c_ = Eigen::VectorXd::Zero(n_);
  scales_ = Eigen::VectorXd::Ones(n_);
  if (separable) {
    diag_ = Eigen::VectorXd::Ones(n_);
    cov_.resize(0, 0);
    basis_.resize(0, 0);
  } else {
    cov_ = Eigen::MatrixXd::Identity(n_, n_);
    basis_ = Eigen::MatrixXd::Identity(n_, n_);
    diag_.resize(0);
  }
  since_restart_ = 0;
  eigen_generation_ = 0;
  recent_best_.clear();
  restart_best_ = 0;
  restart_best_age_ = 0;
}

int Cmaes::window() const { return 10 + (30 * n_ + strategy_.lambda - 1) / strategy_.lambda; }

void Cmaes::sample() {
  rng_before_draw_ = rng_.state();
  samples_.resize(n_, strategy_.lambda);
  Eigen::VectorXd z(n_);
  for (int k = 0; k < strategy_.lambda; ++k) {
    for (Eigen::Index i = 0; i < n_; ++i) z[i] = rng_.normal();
    const Eigen::VectorXd dz = scales_.cwiseProduct(z);
    samples_.col(k) = mean_ + sigma_ * (strategy_.separable ? dz : Eigen::VectorXd(basis_ * dz));
  }
}

std::span<const double> Cmaes::trial(int t) const {
  if (t < 0 || t >= strategy_.lambda) throw std::out_of_range("CMA-ES trial index");
  return {samples_.col(t).data(), static_cast<std::size_t>(n_)};
}

void Cmaes::decompose() {
  // C = B diag(D^2) B^T; Eigen reads the lower triangle, so mirror the upper first
  cov_ = cov_.selfadjointView<Eigen::Upper>();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov_);
  basis_ = eig.eigenvectors();
  scales_ = eig.eigenvalues().cwiseMax(1e-300).cwiseSqrt();
  eigen_generation_ = since_restart_;
}

double Cmaes::condition() const {
  const double hi = scales_.maxCoeff(), lo = scales_.minCoeff();
  return (hi * hi) / (lo * lo);
}

const GenerationStats& Cmaes::tell(std::span<const double> fitness) {
  const int lambda = strategy_.lambda;
  if (fitness.size() != static_cast<std::size_t>(lambda)) {
    throw std::invalid_argument("CMA-ES told " + std::to_string(fitness.size()) + " fitness values for " +
                                std::to_string(lambda) + " trials");
  }
  stats_ = GenerationStats{};
  stats_.generation = generation_;
  // rank: best first, ties by trial index (deterministic)
  std::vector<int> order(static_cast<std::size_t>(lambda));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return fitness[static_cast<std::size_t>(a)] > fitness[static_cast<std::size_t>(b)];
  });
  stats_.best = fitness[static_cast<std::size_t>(order[0])];
  stats_.mean = std::accumulate(fitness.begin(), fitness.end(), 0.0) / lambda;
  offer_best(fitness, generation_);
  stats_.best_ever = best_fitness();

  // recombination: y_w = sum_i w_i y_{i:lambda}, y = (x - m) / sigma
  const CmaesStrategy& s = strategy_;
  Eigen::MatrixXd y(n_, lambda);
  for (int i = 0; i < lambda; ++i) y.col(i) = (samples_.col(order[static_cast<std::size_t>(i)]) - mean_) / sigma_;
  const Eigen::Map<const Eigen::VectorXd> w(s.weights.data(), lambda);
  const Eigen::VectorXd y_w = y.leftCols(s.mu) * w.head(s.mu);
  mean_ += sigma_ * y_w;
  ++since_restart_;

  // step-size path: C^{-1/2} y_w = B D^{-1} B^T y_w
  const Eigen::VectorXd c_inv_half_y =
      s.separable ? Eigen::VectorXd(y_w.cwiseQuotient(scales_))
                  : Eigen::VectorXd(basis_ * (basis_.transpose() * y_w).cwiseQuotient(scales_));
  p_sigma_ = (1 - s.c_sigma) * p_sigma_ + std::sqrt(s.c_sigma * (2 - s.c_sigma) * s.mu_eff) * c_inv_half_y;
  const double ps_norm = p_sigma_.norm();
  const double h_sigma_bound = (1.4 + 2.0 / (n_ + 1)) * s.chi_n;
  const bool h_sigma =
      ps_norm / std::sqrt(1 - std::pow(1 - s.c_sigma, 2.0 * since_restart_)) < h_sigma_bound;
  p_c_ = (1 - s.c_c) * p_c_;
  if (h_sigma) p_c_ += std::sqrt(s.c_c * (2 - s.c_c) * s.mu_eff) * y_w;
  // covariance: rank-one and rank-mu (eq. 47); a negative weight is rescaled by
  // n / ||C^{-1/2} y_i||^2 (eq. 46)
  const double keep = 1 - s.c_1 - s.c_mu * w.sum() + (h_sigma ? 0.0 : s.c_1 * s.c_c * (2 - s.c_c));
  if (s.separable) {
    Eigen::VectorXd rank_mu = Eigen::VectorXd::Zero(n_);
    for (int i = 0; i < s.mu; ++i) rank_mu += w[i] * y.col(i).cwiseAbs2();  // no negative weights
    diag_ = keep * diag_ + s.c_1 * p_c_.cwiseAbs2() + s.c_mu * rank_mu;
    scales_ = diag_.cwiseMax(1e-300).cwiseSqrt();
  } else {
    Eigen::VectorXd w_o = w;
    for (int i = s.mu; i < lambda; ++i) {
      const double z2 = (basis_.transpose() * y.col(i)).cwiseQuotient(scales_).squaredNorm();
      w_o[i] *= n_ / std::max(z2, 1e-300);
    }
    const Eigen::MatrixXd yw = y * w_o.asDiagonal();
    cov_ = keep * cov_ + s.c_1 * p_c_ * p_c_.transpose() + s.c_mu * yw * y.transpose();
    // the tutorial's lazy decomposition: O(n^3) only every lambda / ((c1 + c_mu) n 10) evaluations
    if (static_cast<double>(since_restart_ - eigen_generation_) * s.lambda >
        s.lambda / ((s.c_1 + s.c_mu) * n_ * 10.0)) {
      decompose();
    }
  }
  // step size (the exponent capped at 1, as the reference implementations do)
  sigma_ *= std::exp(std::min(1.0, (s.c_sigma / s.d_sigma) * (ps_norm / s.chi_n - 1)));

  recent_best_.push_back(stats_.best);
  if (recent_best_.size() > static_cast<std::size_t>(window())) recent_best_.erase(recent_best_.begin());
  if (since_restart_ == 1 || stats_.best > restart_best_) {
    restart_best_ = stats_.best;
    restart_best_age_ = 0;
  } else {
    ++restart_best_age_;
  }
  if (params_.restarts && restarts_ < params_.max_restarts && should_restart(fitness)) {
    ++restarts_;
    stats_.burst = true;  // reported in the burst column
    start(static_cast<int>(std::ceil(s.lambda * params_.population_growth)));
  }
  ++generation_;
  sample();
  return stats_;
}

bool Cmaes::should_restart(std::span<const double> fitness) const {
  const int stagnation = params_.stagnation == 0 ? window() : params_.stagnation;
  if (stagnation > 0 && restart_best_age_ >= stagnation) return true;
  const auto [lo, hi] = std::minmax_element(fitness.begin(), fitness.end());
  if (recent_best_.size() >= static_cast<std::size_t>(window())) {
    const auto [rlo, rhi] = std::minmax_element(recent_best_.begin(), recent_best_.end());
    if (*rhi - *rlo < params_.tol_fun && *hi - *lo < params_.tol_fun) return true;  // flat
  }
  const double spread = strategy_.separable ? diag_.cwiseSqrt().maxCoeff() : cov_.diagonal().cwiseSqrt().maxCoeff();
  if (sigma_ * std::max(spread, p_c_.cwiseAbs().maxCoeff()) < params_.tol_x * params_.initial_sigma) return true;
  return condition() > params_.max_condition;
}

std::string Cmaes::describe() const {
  std::ostringstream d;
  d << (strategy_.separable ? "sep-CMA-ES" : "CMA-ES") << ", n " << n_ << ", lambda " << strategy_.lambda
    << ", mu " << strategy_.mu << ", sigma0 " << params_.initial_sigma;
  if (!params_.initial_mean.empty()) {
    d << ", mean0 given";
  } else if (params_.init_mean_range > 0) {
    d << ", mean0 uniform +-" << params_.init_mean_range;
  }
  if (params_.restarts) {
    d << ", IPOP restarts x" << params_.population_growth << " after "
      << (params_.stagnation == 0 ? window() : params_.stagnation) << " generations without gain";
  }
  return d.str();
}

CmaesState Cmaes::state() const {
  CmaesState st;
  st.generation = generation_;
  st.rng_before_draw = rng_before_draw_;
  st.lambda = strategy_.lambda;
  st.restarts = restarts_;
  st.since_restart = since_restart_;
  st.eigen_generation = eigen_generation_;
  st.mean = to_std(mean_);
  st.p_sigma = to_std(p_sigma_);
  st.p_c = to_std(p_c_);
  st.sigma = sigma_;
  if (strategy_.separable) {
    st.covariance = to_std(diag_);
  } else {
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c = cov_, b = basis_;
    st.covariance.assign(c.data(), c.data() + c.size());
    st.basis.assign(b.data(), b.data() + b.size());
  }
  st.scales = to_std(scales_);
  st.recent_best = recent_best_;
  st.restart_best = restart_best_;
  st.restart_best_age = restart_best_age_;
  st.has_best = has_best();
  st.best_fitness = best_fitness();
  st.best = best();
  st.last_improvement = last_improvement();
  return st;
}

void Cmaes::restore(const CmaesState& st) {
  if (st.lambda < 2 || st.restarts < 0 || st.generation < 0 || st.since_restart < 0 ||
      st.eigen_generation < 0 || st.eigen_generation > st.since_restart || !(st.sigma > 0)) {
    throw std::invalid_argument("CMA-ES state: bad counters, population or sigma");
  }
  const bool separable = st.basis.empty();
  const std::size_t n = static_cast<std::size_t>(n_);
  if (separable != strategy_.separable) {
    throw std::invalid_argument(std::string("CMA-ES state: a ") + (separable ? "separable" : "full") +
                                " covariance for a " + (strategy_.separable ? "separable" : "full") + " run");
  }
  if (st.covariance.size() != (separable ? n : n * n) || (!separable && st.basis.size() != n * n)) {
    throw std::invalid_argument("CMA-ES state: covariance of " + std::to_string(st.covariance.size()) +
                                " values for dimension " + std::to_string(n));
  }
  if (st.has_best && st.best.size() != n) throw std::invalid_argument("CMA-ES state: best of the wrong size");
  Eigen::VectorXd mean = to_eigen(st.mean, n_, "mean"), ps = to_eigen(st.p_sigma, n_, "p_sigma"),
                  pc = to_eigen(st.p_c, n_, "p_c"), scales = to_eigen(st.scales, n_, "scales");
  strategy_ = CmaesStrategy::make(n_, st.lambda, separable);
  generation_ = st.generation;
  restarts_ = st.restarts;
  since_restart_ = st.since_restart;
  eigen_generation_ = st.eigen_generation;
  mean_ = std::move(mean);
  p_sigma_ = std::move(ps);
  p_c_ = std::move(pc);
  scales_ = std::move(scales);
  sigma_ = st.sigma;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  if (separable) {
    diag_ = Eigen::Map<const Eigen::VectorXd>(st.covariance.data(), n_);
  } else {
    cov_ = Eigen::Map<const RowMajor>(st.covariance.data(), n_, n_);
    basis_ = Eigen::Map<const RowMajor>(st.basis.data(), n_, n_);
  }
  recent_best_ = st.recent_best;
  restart_best_ = st.restart_best;
  restart_best_age_ = st.restart_best_age;
  restore_best(st.has_best, st.best_fitness, st.best, st.last_improvement);
  rng_.set_state(st.rng_before_draw);
  sample();
}

}  // namespace ihu::optimizer
