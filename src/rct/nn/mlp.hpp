// A one-hidden-layer perceptron trained online by back-propagation with momentum (eq. 17).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <string>

namespace rct {

enum class Activation { kTanh, kLogistic };
struct MlpKernels;  ///< a fixed-size layout's forward and learn (mlp.cpp)
const char* to_string(Activation a);
Activation parse_activation(const std::string& s);

/// Layout and initialisation. Weights of the hidden layer are drawn uniformly from
/// +-init_hidden/sqrt(inputs + 1) and those of the (linear) output layer from
/// +-init_output/sqrt(hidden + 1), by a RandomStream seeded with `seed`. The default
/// init_output = 0 starts every scheme as the uncompensated controller, so that learning, not
/// the initial draw, makes the difference between schemes.
struct MlpParams {
  int inputs = 9;
  int hidden = 20;
  int outputs = 3;
  Activation activation = Activation::kTanh;
  std::uint64_t seed = 1;
  double init_hidden = 1.0;
  double init_output = 0.0;
};

/// y = W2 [sigma(W1 [x; 1]); 1]. Weights live in one contiguous vector (W1 then W2, column
/// major) with a momentum vector of the same layout. forward() and learn() allocate nothing.
///
/// The shipped sizes (9 inputs; 10, 20 or 40 hidden; 3, 6 or 9 outputs) run as fixed-size Eigen
/// products (nn/mlp_kernels.hpp) that sum in the order of Eigen's dynamic matrix-vector kernel,
/// so they give its bits (tests/nn/mlp_test.cpp compares them); other sizes run the dynamic ones.
class Mlp {
 public:
  explicit Mlp(const MlpParams& p);

  /// Evaluates the network and remembers the activations for the next learn().
  const Eigen::VectorXd& forward(const Eigen::Ref<const Eigen::VectorXd>& x);

  /// One step of eq. 17 at the activations of the last forward(): dw = eta (dy/dw)' e +
  /// alpha dw_prev, w += dw; `e` is the error injected at the outputs.
  void learn(const Eigen::Ref<const Eigen::VectorXd>& e, double eta, double alpha);

  /// (dy/dw)' e at the last forward(), in the layout of weights() (for gradient checks).
  Eigen::VectorXd gradient(const Eigen::Ref<const Eigen::VectorXd>& e) const;

  const Eigen::VectorXd& weights() const { return w_; }
  void set_weights(const Eigen::VectorXd& w);
  const Eigen::VectorXd& output() const { return y_; }
  const MlpParams& params() const { return p_; }
  /// Whether this layout runs on fixed-size kernels.
  bool fixed_size() const { return kernels_ != nullptr; }

 private:
  using MatMap = Eigen::Map<Eigen::MatrixXd>;
  using ConstMatMap = Eigen::Map<const Eigen::MatrixXd>;
  ConstMatMap w1() const { return {w_.data(), p_.hidden, p_.inputs + 1}; }
  ConstMatMap w2() const { return {w_.data() + n1_, p_.outputs, p_.hidden + 1}; }
  double act(double a) const;
  double act_derivative_from_output(double h) const;

  MlpParams p_;
  const MlpKernels* kernels_;  ///< this layout's fixed-size kernels (mlp_kernels.hpp), or null
  Eigen::Index n1_;
  Eigen::VectorXd w_, dw_;
  Eigen::VectorXd x_;  // [x; 1]
  Eigen::VectorXd h_;  // [sigma(W1 x); 1]
  Eigen::VectorXd y_;
  Eigen::VectorXd delta_;  // hidden back-propagated error
};

}  // namespace rct
