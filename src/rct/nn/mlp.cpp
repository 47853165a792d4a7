#include "rct/nn/mlp.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include "rct/nn/mlp_kernels.hpp"
#include "rct/random/random_stream.hpp"

namespace rct {

const char* to_string(Activation a) { return a == Activation::kTanh ? "tanh" : "logistic"; }

Activation parse_activation(const std::string& s) {
  if (s == "tanh") return Activation::kTanh;
  if (s == "logistic") return Activation::kLogistic;
  throw std::invalid_argument("activation '" + s + "' is not one of: tanh, logistic");
}

struct MlpKernels {
  int inputs, hidden, outputs;
  void (*forward)(const double* w, const double* x, double* h, double* y);
  void (*learn)(double* w, double* dw, const double* x, const double* h, const double* e,
                double eta, double alpha);
};

namespace {

template <int H, int Out, Activation A>
constexpr MlpKernels kernels() {
  constexpr bool tanh = A == Activation::kTanh;
  return {9, H, Out, mlp_kernels::forward<9, H, Out, tanh>, mlp_kernels::learn<9, H, Out, tanh>};
}

// The shipped layouts: 9 inputs (q_d, qd_d, qdd_d), the hidden sizes the experiments use, and the
// output counts of the schemes (3, 6, 9).
template <Activation A>
constexpr std::array<MlpKernels, 9> layouts() {
  return {kernels<10, 3, A>(), kernels<10, 6, A>(), kernels<10, 9, A>(),
          kernels<20, 3, A>(), kernels<20, 6, A>(), kernels<20, 9, A>(),
          kernels<40, 3, A>(), kernels<40, 6, A>(), kernels<40, 9, A>()};
}
constexpr std::array<MlpKernels, 9> kTanhKernels = layouts<Activation::kTanh>();
constexpr std::array<MlpKernels, 9> kLogisticKernels = layouts<Activation::kLogistic>();

const MlpKernels* find_kernels(const MlpParams& p) {
  for (const MlpKernels& k : p.activation == Activation::kTanh ? kTanhKernels : kLogisticKernels)
    if (k.inputs == p.inputs && k.hidden == p.hidden && k.outputs == p.outputs) return &k;
  return nullptr;
}

}  // namespace

Mlp::Mlp(const MlpParams& p) : p_(p), kernels_(find_kernels(p)) {
  if (p.inputs < 1 || p.hidden < 1 || p.outputs < 1)
    throw std::invalid_argument("network sizes must be positive");
  n1_ = Eigen::Index(p.hidden) * (p.inputs + 1);
  const Eigen::Index n2 = Eigen::Index(p.outputs) * (p.hidden + 1);
  w_.resize(n1_ + n2);
  dw_ = Eigen::VectorXd::Zero(n1_ + n2);
  RandomStream draws(p.seed);
  const double s1 = p.init_hidden / std::sqrt(double(p.inputs + 1));
  const double s2 = p.init_output / std::sqrt(double(p.hidden + 1));
  for (Eigen::Index i = 0; i < n1_; ++i) w_[i] = draws.symmetric(s1);
  for (Eigen::Index i = n1_; i < n1_ + n2; ++i) w_[i] = draws.symmetric(s2);
  x_ = Eigen::VectorXd::Zero(p.inputs + 1);
  x_[p.inputs] = 1.0;
  h_ = Eigen::VectorXd::Zero(p.hidden + 1);
  h_[p.hidden] = 1.0;
  y_ = Eigen::VectorXd::Zero(p.outputs);
  delta_ = Eigen::VectorXd::Zero(p.hidden);
}

double Mlp::act(double a) const {
  return p_.activation == Activation::kTanh ? std::tanh(a) : 1.0 / (1.0 + std::exp(-a));
}

double Mlp::act_derivative_from_output(double h) const {
  return p_.activation == Activation::kTanh ? 1.0 - h * h : h * (1.0 - h);
}

const Eigen::VectorXd& Mlp::forward(const Eigen::Ref<const Eigen::VectorXd>& x) {
  x_.head(p_.inputs) = x;
  if (kernels_) {
    kernels_->forward(w_.data(), x_.data(), h_.data(), y_.data());
    return y_;
  }
  h_.head(p_.hidden).noalias() = w1() * x_;
  for (int j = 0; j < p_.hidden; ++j) h_[j] = act(h_[j]);
  y_.noalias() = w2() * h_;
  return y_;
}

void Mlp::learn(const Eigen::Ref<const Eigen::VectorXd>& e, double eta, double alpha) {
  if (kernels_) {
    kernels_->learn(w_.data(), dw_.data(), x_.data(), h_.data(), e.data(), eta, alpha);
    return;
  }
  // Hidden error with the output weights as they were in forward().
  delta_.noalias() = w2().leftCols(p_.hidden).transpose() * e;
  for (int j = 0; j < p_.hidden; ++j) delta_[j] *= act_derivative_from_output(h_[j]);
  // Fused momentum update, one pass per layer: dw = eta * err_i * in_j + alpha * dw; w += dw.
  double* w = w_.data();
  double* dw = dw_.data();
  const int n_in = p_.inputs + 1, n_hid = p_.hidden + 1;
  for (int j = 0; j < n_in; ++j) {
    const double xj = eta * x_[j];
    for (int i = 0; i < p_.hidden; ++i, ++w, ++dw) {
      *dw = xj * delta_[i] + alpha * *dw;
      *w += *dw;
    }
  }
  for (int j = 0; j < n_hid; ++j) {
    const double hj = eta * h_[j];
    for (int i = 0; i < p_.outputs; ++i, ++w, ++dw) {
      *dw = hj * e[i] + alpha * *dw;
      *w += *dw;
    }
  }
}

Eigen::VectorXd Mlp::gradient(const Eigen::Ref<const Eigen::VectorXd>& e) const {
  Eigen::VectorXd g(w_.size());
  Eigen::VectorXd delta = w2().leftCols(p_.hidden).transpose() * e;
  for (int j = 0; j < p_.hidden; ++j) delta[j] *= act_derivative_from_output(h_[j]);
  Eigen::Map<Eigen::MatrixXd>(g.data(), p_.hidden, p_.inputs + 1) = delta * x_.transpose();
  Eigen::Map<Eigen::MatrixXd>(g.data() + n1_, p_.outputs, p_.hidden + 1) = e * h_.transpose();
  return g;
}

void Mlp::set_weights(const Eigen::VectorXd& w) {
  if (w.size() != w_.size()) throw std::invalid_argument("set_weights: wrong size");
  w_ = w;
}

}  // namespace rct
