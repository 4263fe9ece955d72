#include "sges/es/decayed_covariance.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sges/core/binary_exponent.h"
#include "sges/core/finite.h"
#include "sges/core/format.h"
#include "sges/core/json_integer.h"
#include "sges/es/rank_one_eigen.h"

namespace sges {
namespace {

// Below this fraction of |g|, a component of g outside the stored span is rounding noise, not a direction.
constexpr double kNewDirectionTolerance = 1e-12;
// B is compacted to Q once it holds more than m + kCompactSlack columns: B's extra columns cost
// O(n r) each per sample, a compaction O(n m0 m), and a slack near m sqrt(2 / r) balances the two.
constexpr int kCompactSlack = 16;
// How far from orthonormal a saved B or R may be: rounding in runs leaves them within 1.2e-14.
constexpr double kOrthonormalTolerance = 1e-6;

// Grows buf to at least size entries, keeping nothing (callers rewrite it).
void Reserve(Eigen::VectorXd* buf, Eigen::Index size) {
  if (buf->size() < size) buf->resize(std::max(size, 2 * buf->size()));
}

std::vector<double> Flat(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  std::vector<double> out(static_cast<size_t>(m.size()));
  Eigen::Map<Eigen::MatrixXd>(out.data(), m.rows(), m.cols()) = m;
  return out;
}

}  // namespace

DecayedCovariance::DecayedCovariance(int n, double decay, double truncation, int min_rank)
    : n_(n), decay_(decay), truncation_(truncation), min_rank_(min_rank), d_(0) {
  if (n < 1) throw std::invalid_argument("DecayedCovariance: n (" + Str(n) + ") must be >= 1");
  if (!(decay >= 0.0 && decay < 1.0)) {
    throw std::invalid_argument("DecayedCovariance: decay (" + Str(decay) + ") must be in [0, 1)");
  }
  if (!(truncation >= 0.0 && truncation < 1.0)) {
    throw std::invalid_argument("DecayedCovariance: truncation (" + Str(truncation) + ") must be in [0, 1)");
  }
  b_.resize(n, 8);
}

DecayedCovariance::Solver::Solver() : solver_(std::make_unique<RankOneEigenSolver>()) {}

DecayedCovariance::Solver::Solver(const Solver& other)
    : solver_(other.solver_ ? std::make_unique<RankOneEigenSolver>(*other.solver_)
                            : std::make_unique<RankOneEigenSolver>()) {}

DecayedCovariance::Solver& DecayedCovariance::Solver::operator=(const Solver& other) {
  if (this != &other) *this = Solver(other);
  return *this;
}

DecayedCovariance::Solver::Solver(Solver&& other) noexcept = default;
DecayedCovariance::Solver& DecayedCovariance::Solver::operator=(Solver&& other) noexcept = default;
DecayedCovariance::Solver::~Solver() = default;

void DecayedCovariance::Push(const Eigen::Ref<const Eigen::VectorXd>& g) {
  if (g.size() != n_) {
    throw std::invalid_argument("DecayedCovariance: estimate has size " + Str(static_cast<int>(g.size())) +
                                ", expected " + Str(n_));
  }
  if (!g.allFinite()) throw std::invalid_argument("DecayedCovariance: estimate has non-finite entries");
  Rescale(LargestEntryExponent(g));  // g is finite (checked above)
  if (exponent_ == 0) {
    PushScaled(g);
    return;
  }
  const int e = exponent_;
  scaled_ = g.unaryExpr([e](double x) { return std::ldexp(x, -e); });
  PushScaled(scaled_);
}

int DecayedCovariance::StateExponent() const {
  if (!(trace_ > 0.0 && std::isfinite(trace_))) return kZeroVectorExponent;
  // trace_ in [2^(t-1), 2^t) puts its root in [2^((t-1)/2), 2^(t/2)): the root's exponent is ceil(t / 2).
  int t = 0;
  std::frexp(trace_, &t);
  return exponent_ + (t >= 0 ? (t + 1) / 2 : -(-t / 2));
}

void DecayedCovariance::Rescale(int g_exponent) {
  const int top = std::max(g_exponent, StateExponent());
  const int want = (top == kZeroVectorExponent || std::abs(top) <= kExponentRange)
                       ? 0
                       : std::clamp(top, kMinBinaryExponent, kMaxBinaryExponent);
  if (want == exponent_) return;
  // Powers of two scale exactly; eigenvalues pushed below the smallest double are negligible next to the
  // trace. The factors B and R are orthonormal and do not depend on the scale.
  const int shift = 2 * (exponent_ - want);
  d_ = d_.unaryExpr([shift](double x) { return std::ldexp(x, shift); });
  trace_ = std::ldexp(trace_, shift);
  dropped_ = std::ldexp(dropped_, shift);
  exponent_ = want;
}

void DecayedCovariance::PushScaled(const Eigen::Ref<const Eigen::VectorXd>& g) {
  const double rho = 1.0 - decay_;
  const int m0 = m0_;
  const int m = rank();
  const double g2 = g.squaredNorm();
  const double trace = decay_ * trace_ + rho * g2;
  double dropped = decay_ * dropped_;
  if (g2 == 0.0) {
    d_ *= decay_;
    trace_ = trace;
    dropped_ = dropped;
    healthy_ = true;
    ++pushes_;
    return;
  }

  // g = Q p + B c + resid, with B c orthogonal to span(Q) and resid to span(B) (two passes of classical
  // Gram-Schmidt keep resid orthogonal to working precision).
  Eigen::VectorXd h = Eigen::VectorXd::Zero(m0);
  resid_ = g;
  if (m0 > 0) {
    const auto b = b_.leftCols(m0);
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::VectorXd hp = b.transpose() * resid_;
      resid_.noalias() -= b * hp;
      h += hp;
    }
  }
  const auto rq = R();
  const Eigen::VectorXd p = rq.transpose() * h;
  const Eigen::VectorXd c = h - rq * p;
  const double small = kNewDirectionTolerance * std::sqrt(g2);
  const double beta = resid_.norm();
  const bool extend = beta > small;
  const double gamma = std::sqrt(c.squaredNorm() + (extend ? beta * beta : 0.0));
  const bool new_dir = gamma > small;

  // The small problem in ascending order: the new direction (eigenvalue 0) first, then the decayed ones.
  const int rows = m0 + (extend ? 1 : 0);
  const int shift = new_dir ? 1 : 0;
  const int cols = m + shift;
  Eigen::VectorXd dasc(cols), zasc(cols);
  Reserve(&r_ext_, Eigen::Index{rows} * cols);
  Eigen::Map<Eigen::MatrixXd> r_ext(r_ext_.data(), rows, cols);
  r_ext.setZero();
  r_ext.block(0, shift, m0, m) = rq;
  dasc.tail(m) = decay_ * d_;
  zasc.tail(m) = p;
  if (new_dir) {
    r_ext.col(0).head(m0) = c / gamma;
    if (extend) r_ext(m0, 0) = beta / gamma;
    dasc(0) = 0.0;
    zasc(0) = gamma;
  }
  if (!solver_->Compute(dasc, zasc, rho)) {
    healthy_ = false;
    return;
  }
  const auto values = solver_->values();
  int first = 0;  // eigenpairs [first, cols) are kept
  while (first < cols) {
    const double v = values(first);
    if (v > 0.0 && (cols - first <= min_rank_ || dropped + v > truncation_ * trace)) break;
    dropped += std::max(v, 0.0);
    ++first;
  }
  const int keep = cols - first;

  if (extend) {
    if (b_.cols() < rows) b_.conservativeResize(Eigen::NoChange, std::max<Eigen::Index>(2 * b_.cols(), rows));
    b_.col(m0) = resid_ / beta;
  }
  m0_ = rows;
  Reserve(&r_, Eigen::Index{rows} * keep);
  Eigen::Map<Eigen::MatrixXd>(r_.data(), rows, keep).noalias() = r_ext * solver_->vectors().rightCols(keep);
  d_ = values.tail(keep);
  trace_ = trace;
  dropped_ = dropped;
  healthy_ = true;
  ++pushes_;
  if (m0_ > keep + kCompactSlack) Compact();
}

void DecayedCovariance::Compact() {
  const int m = rank();
  const Eigen::MatrixXd q = b_.leftCols(m0_) * R();
  b_.leftCols(m) = q;
  m0_ = m;
  Eigen::Map<Eigen::MatrixXd>(r_.data(), m, m).setIdentity();
}

int DecayedCovariance::ComponentsFor(double threshold) const {
  if (!(trace_ > 0.0)) return 0;
  const double target = threshold * trace_;
  double sum = 0.0;
  for (int j = 0; j < rank(); ++j) {
    sum += d_(rank() - 1 - j);
    if (sum >= target) return j + 1;
  }
  return rank();
}

void DecayedCovariance::CheckRank(int r) const {
  if (r < 0 || r > rank()) {
    throw std::invalid_argument("DecayedCovariance: r = " + Str(r) + " must be in [0, rank = " + Str(rank()) +
                                "]");
  }
}

void DecayedCovariance::TopCoordinates(int r, const Eigen::Ref<const Eigen::MatrixXd>& v,
                                       Eigen::MatrixXd* coords) const {
  CheckRank(r);
  const Eigen::MatrixXd bv = b_.leftCols(m0_).transpose() * v;
  coords->noalias() = R().rightCols(r).transpose() * bv;
}

void DecayedCovariance::AddTopCombination(int r, const Eigen::Ref<const Eigen::MatrixXd>& coords,
                                          Eigen::Ref<Eigen::MatrixXd> out) const {
  CheckRank(r);
  const Eigen::MatrixXd w = R().rightCols(r) * coords;
  out.noalias() += b_.leftCols(m0_) * w;
}

Eigen::MatrixXd DecayedCovariance::TopEigenvectors(int r) const {
  CheckRank(r);
  const Eigen::MatrixXd rr = R().rightCols(r).rowwise().reverse();
  return b_.leftCols(m0_) * rr;
}

Eigen::MatrixXd DecayedCovariance::ToDense() const {
  const Eigen::MatrixXd q = b_.leftCols(m0_) * R();
  return q * d_.asDiagonal() * q.transpose();
}

void DecayedCovariance::SaveState(nlohmann::json* state) const {
  *state = {{"n", n_},
            {"decay", decay_},
            {"truncation", truncation_},
            {"min_rank", min_rank_},
            {"stored_columns", m0_},
            {"rank", rank()},
            {"basis", Flat(b_.leftCols(m0_))},
            {"rotation", Flat(R())},
            {"eigenvalues", Flat(d_)},
            {"trace", trace_},
            {"dropped", dropped_},
            {"pushes", pushes_},
            {"healthy", healthy_}};
  // Written only when the covariance is scaled, so that ordinary states are as before.
  if (exponent_ != 0) (*state)["exponent"] = exponent_;
}

void DecayedCovariance::LoadState(const nlohmann::json& state) {
  // Everything is read and checked into locals first: a state that does not fit leaves the object as it was.
  int n = 0, min_rank = 0, m0 = 0, m = 0;
  double decay = 0.0, truncation = 0.0, trace = 0.0, dropped = 0.0;
  std::vector<double> basis, rotation, values;
  std::int64_t pushes = 0;
  bool healthy = true;
  int exponent = 0;
  try {
    n = JsonInteger<int>(state.at("n"));
    decay = state.at("decay").get<double>();
    truncation = state.at("truncation").get<double>();
    min_rank = JsonInteger<int>(state.at("min_rank"));
    m0 = JsonInteger<int>(state.at("stored_columns"));
    m = JsonInteger<int>(state.at("rank"));
    basis = state.at("basis").get<std::vector<double>>();
    rotation = state.at("rotation").get<std::vector<double>>();
    values = state.at("eigenvalues").get<std::vector<double>>();
    trace = state.at("trace").get<double>();
    dropped = state.at("dropped").get<double>();
    pushes = JsonCounter(state.at("pushes"));
    healthy = state.at("healthy").get<bool>();
    if (state.contains("exponent")) {
      const nlohmann::json& saved = state.at("exponent");
      // A saved exponent is always an integer in range: a fraction or one outside is no run's.
      if (!IsSavedBinaryExponent(saved)) {
        throw std::invalid_argument("DecayedCovariance: saved exponent = " + saved.dump() +
                                    " must be an integer in [" + Str(kMinBinaryExponent) + ", " +
                                    Str(kMaxBinaryExponent) + "]");
      }
      exponent = saved.get<int>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("DecayedCovariance: malformed state (") + e.what() + ")");
  }
  if (n != n_ || decay != decay_ || truncation != truncation_ || min_rank != min_rank_) {
    throw std::invalid_argument("DecayedCovariance: saved state has n = " + Str(n) +
                                ", decay = " + Str(decay) + ", truncation = " + Str(truncation) +
                                ", min_rank = " + Str(min_rank) + "; expected " + Str(n_) + ", " +
                                Str(decay_) + ", " + Str(truncation_) + ", " + Str(min_rank_));
  }
  if (m0 < 0 || m < 0 || m > m0 || basis.size() != static_cast<size_t>(n) * static_cast<size_t>(m0) ||
      rotation.size() != static_cast<size_t>(m0) * static_cast<size_t>(m) ||
      values.size() != static_cast<size_t>(m)) {
    throw std::invalid_argument("DecayedCovariance: saved state is inconsistent");
  }
  // B's columns are unit vectors (residuals of finite estimates over their norm) and R's come from the
  // secular solver's eigenvectors, kept only when it succeeded: a run never stores a non-finite entry, and
  // one would make every later direction NaN.
  RequireFinite("DecayedCovariance: saved basis", basis);
  RequireFinite("DecayedCovariance: saved rotation", rotation);
  // B and R have orthonormal columns (two passes of Gram-Schmidt; R is a product of orthogonal factors) to
  // rounding: |B^T B - I| and |R^T R - I| stayed below 1.2e-14 in the paper's ASEBO runs (n = 1000, 1e5 and
  // 1e6 evaluations, all four functions). A state off by more is no run's, and its pushes would break the
  // sizes' invariants (a push found a direction outside span(R) that R does not have room for).
  const auto check_orthonormal = [](const char* name, const std::vector<double>& entries, int rows,
                                    int cols) {
    if (cols == 0) return;
    const Eigen::Map<const Eigen::MatrixXd> q(entries.data(), rows, cols);
    const double off = (q.transpose() * q - Eigen::MatrixXd::Identity(cols, cols)).cwiseAbs().maxCoeff();
    if (!(off <= kOrthonormalTolerance)) {
      throw std::invalid_argument(std::string("DecayedCovariance: saved ") + name +
                                  " is not orthonormal (largest |Q^T Q - I| entry " + Str(off) +
                                  "; a run keeps it below " + Str(kOrthonormalTolerance) + ")");
    }
  };
  check_orthonormal("basis", basis, n_, m0);
  check_orthonormal("rotation", rotation, m0, m);
  if (pushes < 0)
    throw std::invalid_argument("DecayedCovariance: saved pushes = " + Str(pushes) + " must be >= 0");
  // A push adds at most one column to B (a failed one adds none, and is not counted).
  if (m0 > pushes) {
    throw std::invalid_argument("DecayedCovariance: saved stored_columns = " + Str(m0) +
                                " must be <= pushes = " + Str(pushes));
  }
  // Both are decayed sums of squares and of dropped eigenvalues clamped at 0: never below 0 (NaN is left
  // alone: 0 * inf, after a squared norm that overflowed, makes the trace NaN when decay = 0).
  if (trace < 0.0)
    throw std::invalid_argument("DecayedCovariance: saved trace = " + Str(trace) + " must be >= 0");
  if (dropped < 0.0)
    throw std::invalid_argument("DecayedCovariance: saved dropped = " + Str(dropped) + " must be >= 0");
  b_.resize(n_, std::max(8, m0));
  if (m0 > 0) b_.leftCols(m0) = Eigen::Map<const Eigen::MatrixXd>(basis.data(), n_, m0);
  m0_ = m0;
  r_ = Eigen::Map<const Eigen::VectorXd>(rotation.data(), static_cast<Eigen::Index>(rotation.size()));
  d_ = Eigen::Map<const Eigen::VectorXd>(values.data(), m);
  trace_ = trace;
  dropped_ = dropped;
  pushes_ = pushes;
  healthy_ = healthy;
  exponent_ = exponent;
}

}  // namespace sges
