// The network against a reference written here on Eigen's dynamic-size products: for every shipped
// layout (fixed-size kernels) and both activations, and for layouts outside them (the network's own
// dynamic products), forward outputs and weights after many momentum steps are the same bits.
#include "rct/nn/mlp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <tuple>

namespace rct {
namespace {

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())) == 0;
}

// The network of eq. 17 on Eigen's dynamic-size products, written here from the equations (the
// reference the fixed-size kernels must match): y = W2 [sigma(W1 [x; 1]); 1], delta =
// sigma'(h) (W2' e), dw = eta (dy/dw)' e + alpha dw, w += dw, layer by layer in the weight
// vector's column-major order.
struct DynamicNetwork {
  MlpParams p;
  Eigen::VectorXd w, dw, x, h, y;
  explicit DynamicNetwork(const Mlp& net)
      : p(net.params()),
        w(net.weights()),
        dw(Eigen::VectorXd::Zero(w.size())),
        x(Eigen::VectorXd::Ones(p.inputs + 1)),
        h(Eigen::VectorXd::Ones(p.hidden + 1)) {}
  Eigen::Map<const Eigen::MatrixXd> w1() const { return {w.data(), p.hidden, p.inputs + 1}; }
  Eigen::Map<const Eigen::MatrixXd> w2() const {
    return {w.data() + p.hidden * (p.inputs + 1), p.outputs, p.hidden + 1};
  }
  bool tanh() const { return p.activation == Activation::kTanh; }
  const Eigen::VectorXd& forward(const Eigen::VectorXd& in) {
    x.head(p.inputs) = in;
    h.head(p.hidden).noalias() = w1() * x;
    for (int j = 0; j < p.hidden; ++j)
      h[j] = tanh() ? std::tanh(h[j]) : 1.0 / (1.0 + std::exp(-h[j]));
    y.noalias() = w2() * h;
    return y;
  }
  void learn(const Eigen::VectorXd& e, double eta, double alpha) {
    Eigen::VectorXd delta = w2().leftCols(p.hidden).transpose() * e;
    for (int j = 0; j < p.hidden; ++j) delta[j] *= tanh() ? 1.0 - h[j] * h[j] : h[j] * (1.0 - h[j]);
    Eigen::Index k = 0;
    const auto step = [&](double grad) {
      dw[k] = grad + alpha * dw[k];
      w[k] += dw[k];
      ++k;
    };
    for (int j = 0; j < p.inputs + 1; ++j)
      for (int i = 0; i < p.hidden; ++i) step(eta * x[j] * delta[i]);
    for (int j = 0; j < p.hidden + 1; ++j)
      for (int i = 0; i < p.outputs; ++i) step(eta * h[j] * e[i]);
  }
};

// 200 momentum steps of `net` and the reference side by side: the same outputs and weights.
void expect_reference_bits(Mlp net, const std::string& name) {
  DynamicNetwork reference(net);
  const int n_in = net.params().inputs, n_out = net.params().outputs;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::VectorXd x(n_in), e(n_out);
  for (int step = 0; step < 200; ++step) {
    for (int i = 0; i < n_in; ++i) x[i] = u(rng);
    for (int i = 0; i < n_out; ++i) e[i] = 1e-2 * u(rng);
    ASSERT_TRUE(same_bits(net.forward(x), reference.forward(x))) << name << " step " << step;
    net.learn(e, 0.05, 0.9);
    reference.learn(e, 0.05, 0.9);
  }
  EXPECT_TRUE(same_bits(net.weights(), reference.w)) << name;
  EXPECT_FALSE(same_bits(net.weights(), Mlp(net.params()).weights())) << name << ": it learnt";
}

TEST(Mlp, FixedSizeKernelsGiveTheDynamicProductsBits) {
  for (const Activation act : {Activation::kTanh, Activation::kLogistic})
    for (int hidden : {10, 20, 40})
      for (int outputs : {3, 6, 9}) {
        MlpParams p;
        p.hidden = hidden;
        p.outputs = outputs;
        p.activation = act;
        p.init_output = 0.3;  // non-zero output weights, so that every product matters
        p.seed = std::uint64_t(hidden * outputs);
        const Mlp fixed(p);
        ASSERT_TRUE(fixed.fixed_size());
        expect_reference_bits(fixed, std::string(to_string(act)) + " 9-" + std::to_string(hidden) +
                                         "-" + std::to_string(outputs));
      }
}

TEST(Mlp, OtherLayoutsRunTheDynamicProductsWithTheSameBits) {
  for (const auto& [inputs, hidden, outputs] : {std::tuple{9, 7, 3}, std::tuple{4, 20, 6}}) {
    MlpParams p;
    p.inputs = inputs;
    p.hidden = hidden;
    p.outputs = outputs;
    p.init_output = 0.3;
    const Mlp dynamic(p);
    EXPECT_FALSE(dynamic.fixed_size());
    expect_reference_bits(dynamic, std::to_string(inputs) + "-" + std::to_string(hidden) + "-" +
                                       std::to_string(outputs));
  }
}

}  // namespace
}  // namespace rct
