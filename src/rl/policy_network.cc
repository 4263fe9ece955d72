#include "sges/rl/policy_network.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "sges/core/rng.h"

namespace sges::rl {
namespace {

using RowMajorMap = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

// Throws std::invalid_argument unless size >= 1.
void RequirePositive(const std::string& what, int size) {
  if (size < 1) {
    throw std::invalid_argument("PolicyNetwork: " + what + " = " + std::to_string(size) + " must be >= 1");
  }
}

}  // namespace

PolicyNetwork::PolicyNetwork(int observation_size, int action_size, std::vector<int> hidden)
    : observation_size_(observation_size), action_size_(action_size), hidden_(std::move(hidden)) {
  RequirePositive("observation_size", observation_size_);
  RequirePositive("action_size", action_size_);
  for (std::size_t l = 0; l < hidden_.size(); ++l)
    RequirePositive("hidden[" + std::to_string(l) + "]", hidden_[l]);
  std::int64_t count = 0;
  if (hidden_.empty()) {
    count = std::int64_t{observation_size_} * action_size_;
  } else {
    int in = observation_size_;
    for (int out : hidden_) {
      count += std::int64_t{out} * in + out;
      in = out;
    }
    count += std::int64_t{action_size_} * in + action_size_;
  }
  if (count > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("PolicyNetwork: " + std::to_string(count) + " parameters are too many");
  }
  parameter_count_ = static_cast<int>(count);
}

Eigen::VectorXd PolicyNetwork::InitialParameters(std::uint64_t seed) const {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(parameter_count_);
  Eigen::Index at = 0;
  int in = observation_size_;
  for (std::size_t l = 0; l < hidden_.size(); ++l) {
    const int out = hidden_[l];
    Rng rng(seed, RngDomain::kInitialPoint, l + 1);
    const double scale = 1.0 / std::sqrt(static_cast<double>(in));
    for (Eigen::Index i = 0; i < Eigen::Index{out} * in; ++i) theta[at + i] = scale * rng.Normal();
    at += Eigen::Index{out} * in + out;  // the bias stays 0
    in = out;
  }
  return theta;  // the output layer (or the linear policy's W) stays 0
}

void PolicyNetwork::Act(const Eigen::Ref<const Eigen::VectorXd>& theta,
                        const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> action,
                        PolicyScratch* scratch) const {
  if (hidden_.empty()) {
    action.noalias() = RowMajorMap(theta.data(), action_size_, observation_size_) * z;
    return;
  }
  scratch->hidden.resize(hidden_.size());
  const double* p = theta.data();
  for (std::size_t l = 0; l < hidden_.size(); ++l) {
    const int out = hidden_[l];
    const int in = l == 0 ? observation_size_ : hidden_[l - 1];
    Eigen::VectorXd& x = scratch->hidden[l];
    x.resize(out);
    const RowMajorMap w(p, out, in);
    const Eigen::Map<const Eigen::VectorXd> b(p + std::int64_t{out} * in, out);
    if (l == 0) {
      x.noalias() = w * z;
    } else {
      x.noalias() = w * scratch->hidden[l - 1];
    }
    x = (x + b).array().tanh().matrix();
    p += std::int64_t{out} * in + out;
  }
  const Eigen::VectorXd& last = scratch->hidden.back();
  const int in = hidden_.back();
  action.noalias() = RowMajorMap(p, action_size_, in) * last;
  action += Eigen::Map<const Eigen::VectorXd>(p + std::int64_t{action_size_} * in, action_size_);
}

}  // namespace sges::rl
