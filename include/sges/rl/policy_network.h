// The shape of a policy, linear or an MLP with tanh hidden layers, and its forward pass over a flat
// parameter vector.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sges::rl {

/// Per-worker buffers of PolicyNetwork::Act, so that a step allocates nothing.
struct PolicyScratch {
  std::vector<Eigen::VectorXd> hidden;  ///< Activations of each hidden layer.
};

/// A policy a = f(z) of the filtered observation z, its parameters one flat vector theta.
///
/// With no hidden layer it is the linear policy of ARS and the paper, a = W z, theta = W row-major
/// (action_size x observation_size, no bias). With hidden layers h_1, ..., h_L it is the MLP
///   x_0 = z, x_l = tanh(W_l x_{l-1} + b_l) for l = 1..L, a = W_{L+1} x_L + b_{L+1},
/// and theta holds the layers in order, each as W_l row-major (out x in) followed by b_l (out): the output
/// is linear, as the linear policy's is, and the task clips it as it clips any action.
class PolicyNetwork {
 public:
  /// The linear policy (no hidden layer) of an empty hidden; throws std::invalid_argument if a size is
  /// below 1.
  PolicyNetwork(int observation_size, int action_size, std::vector<int> hidden = {});

  /// Returns the observation length.
  int observation_size() const { return observation_size_; }
  /// Returns the action length.
  int action_size() const { return action_size_; }
  /// Returns the hidden layers' widths (empty: linear).
  const std::vector<int>& hidden() const { return hidden_; }
  /// Returns true if there is no hidden layer.
  bool linear() const { return hidden_.empty(); }
  /// Returns the length of theta: observation_size x action_size if linear, else the sum over layers of
  /// out x in + out.
  int parameter_count() const { return parameter_count_; }

  /// Returns the starting theta of a run with this seed. The linear policy starts at zero (ARS, the
  /// paper). An MLP's hidden weights are drawn N(0, 1 / in) from the seed (RngDomain::kInitialPoint, a =
  /// the layer's number from 1), so that a unit-variance filtered input gives pre-activations of unit
  /// variance, where tanh is neither flat nor saturated; its biases and its output layer are zero, so it
  /// starts, as the linear policy does, at the action 0, with the output layer's gradient nonzero (an
  /// all-zero MLP would have no gradient for its hidden layers).
  Eigen::VectorXd InitialParameters(std::uint64_t seed) const;

  /// Writes f(z) for theta into action (of action_size); theta must have parameter_count() entries and
  /// action must not alias z.
  void Act(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& z,
           Eigen::Ref<Eigen::VectorXd> action, PolicyScratch* scratch) const;

 private:
  int observation_size_;
  int action_size_;
  std::vector<int> hidden_;
  int parameter_count_;
};

}  // namespace sges::rl
