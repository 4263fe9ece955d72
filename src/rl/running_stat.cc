#include "sges/rl/running_stat.h"

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sges/core/format.h"
#include "sges/core/json_integer.h"

namespace sges::rl {

RunningStat::RunningStat(int n) : mean_(Eigen::VectorXd::Zero(n)), m2_(Eigen::VectorXd::Zero(n)) {}

void RunningStat::Push(const Eigen::Ref<const Eigen::VectorXd>& x) {
  ++count_;
  if (count_ == 1) {
    mean_ = x;
    return;
  }
  const Eigen::VectorXd delta = x - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_.array() += delta.array() * (x - mean_).array();
}

void RunningStat::Merge(const RunningStat& other) {
  if (other.size() != size()) {
    throw std::invalid_argument("RunningStat::Merge: sizes " + std::to_string(size()) + " and " +
                                std::to_string(other.size()));
  }
  if (other.count_ == 0) return;
  if (count_ == 0) {
    *this = other;
    return;
  }
  const double na = static_cast<double>(count_), nb = static_cast<double>(other.count_);
  const double n = na + nb;
  const Eigen::VectorXd delta = other.mean_ - mean_;
  mean_ += delta * (nb / n);
  m2_ += other.m2_ + delta.cwiseProduct(delta) * (na * nb / n);
  count_ += other.count_;
}

void RunningStat::Clear() {
  count_ = 0;
  mean_.setZero();
  m2_.setZero();
}

void RunningStat::Assign(std::int64_t count, const Eigen::Ref<const Eigen::VectorXd>& mean,
                         const Eigen::Ref<const Eigen::VectorXd>& m2) {
  if (mean.size() != size() || m2.size() != size()) {
    throw std::invalid_argument("RunningStat::Assign: lengths " + std::to_string(mean.size()) + " and " +
                                std::to_string(m2.size()) + ", expected " + std::to_string(size()));
  }
  count_ = count;
  mean_ = mean;
  m2_ = m2;
}

Eigen::VectorXd RunningStat::Variance() const {
  if (count_ == 0) return Eigen::VectorXd::Zero(size());
  if (count_ == 1) return mean_.cwiseProduct(mean_);
  return m2_ / static_cast<double>(count_ - 1);
}

void RunningStat::SaveState(nlohmann::json* state) const {
  *state = {{"count", count_},
            {"mean", std::vector<double>(mean_.data(), mean_.data() + mean_.size())},
            {"m2", std::vector<double>(m2_.data(), m2_.data() + m2_.size())}};
}

void RunningStat::LoadState(const nlohmann::json& state) {
  const auto mean = state.at("mean").get<std::vector<double>>();
  const auto m2 = state.at("m2").get<std::vector<double>>();
  if (static_cast<int>(mean.size()) != size() || static_cast<int>(m2.size()) != size()) {
    throw std::invalid_argument("RunningStat: saved statistic has length " + std::to_string(mean.size()) +
                                ", expected " + std::to_string(size()));
  }
  const auto count = JsonCounter(state.at("count"));
  if (count < 0) throw std::invalid_argument("RunningStat: saved count = " + Str(count) + " must be >= 0");
  // Sums of products of two deviations of the same sign (Welford) and of squares (Chan): never below 0.
  for (int i = 0; i < size(); ++i) {
    if (m2[static_cast<size_t>(i)] < 0.0) {
      throw std::invalid_argument("RunningStat: saved m2[" + Str(i) +
                                  "] = " + Str(m2[static_cast<size_t>(i)]) + " must be >= 0");
    }
  }
  count_ = count;
  mean_ = Eigen::Map<const Eigen::VectorXd>(mean.data(), size());
  m2_ = Eigen::Map<const Eigen::VectorXd>(m2.data(), size());
}

}  // namespace sges::rl
