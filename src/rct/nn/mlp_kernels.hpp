// The network's forward and backward passes for the shipped layouts at compile-time sizes: Eigen
// fixed-size maps over the weight vector, no temporaries on the heap, loops the compiler unrolls.
// Internal to src/rct/nn.
//
// The sums run in the order of Eigen 3.4's dynamic matrix-vector kernel on SSE2 (the build's
// target) so that the bits are the dynamic products': W x column by column from zero (the
// column-major kernel), and W' e per row as the sum of its even- and odd-indexed terms, each from
// zero, plus the last term when the count is odd (the row-major kernel's two-wide packet, reduced,
// then its remainder).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace rct::mlp_kernels {

/// y = A x for a column-major Rows x Cols matrix: blocks of up to eight rows held in registers
/// over all columns, every row summed column by column from zero.
template <int Rows, int Cols, int Begin = 0>
void times(const double* a, const double* x, double* y) {
  if constexpr (Begin < Rows) {
    constexpr int B = Rows - Begin < 8 ? Rows - Begin : 8;
    const Eigen::Map<const Eigen::Matrix<double, Rows, Cols>> m(a);
    Eigen::Matrix<double, B, 1> acc = Eigen::Matrix<double, B, 1>::Zero();
    for (int j = 0; j < Cols; ++j) acc += m.col(j).template segment<B>(Begin) * x[j];
    Eigen::Map<Eigen::Matrix<double, B, 1>>(y + Begin) = acc;
    times<Rows, Cols, Begin + B>(a, x, y);
  }
}

/// y_i = (column i of the Rows x Cols column-major A) . e for the first Count columns: the even-
/// and odd-indexed terms summed apart from zero, added, then the last term when Rows is odd.
template <int Rows, int Count>
void transposed_times(const double* a, const double* e, double* y) {
  for (int i = 0; i < Count; ++i, a += Rows) {
    double even = 0.0, odd = 0.0;
    for (int j = 0; j + 1 < Rows; j += 2) {
      even += a[j] * e[j];
      odd += a[j + 1] * e[j + 1];
    }
    double sum = even + odd;
    if constexpr (Rows % 2 == 1) sum += a[Rows - 1] * e[Rows - 1];
    y[i] = sum;
  }
}

/// h = [sigma(W1 x); 1] (x holds [x; 1]), y = W2 h.
template <int In, int H, int Out, bool Tanh>
void forward(const double* w, const double* x, double* h, double* y) {
  times<H, In + 1>(w, x, h);
  for (int i = 0; i < H; ++i) h[i] = Tanh ? std::tanh(h[i]) : 1.0 / (1.0 + std::exp(-h[i]));
  times<Out, H + 1>(w + H * (In + 1), h, y);
}

/// One momentum step at the activations of the last forward: delta = sigma'(h) (W2' e),
/// dw = eta (dy/dw)' e + alpha dw, w += dw.
template <int In, int H, int Out, bool Tanh>
void learn(double* w, double* dw, const double* x, const double* h, const double* e, double eta,
           double alpha) {
  double delta[H];
  transposed_times<Out, H>(w + H * (In + 1), e, delta);
  for (int i = 0; i < H; ++i) delta[i] *= Tanh ? 1.0 - h[i] * h[i] : h[i] * (1.0 - h[i]);
  // The fused momentum update, one pass per layer, in the weights' order.
  for (int j = 0; j <= In; ++j) {
    const double xj = eta * x[j];
    for (int i = 0; i < H; ++i, ++w, ++dw) {
      *dw = xj * delta[i] + alpha * *dw;
      *w += *dw;
    }
  }
  for (int j = 0; j <= H; ++j) {
    const double hj = eta * h[j];
    for (int i = 0; i < Out; ++i, ++w, ++dw) {
      *dw = hj * e[i] + alpha * *dw;
      *w += *dw;
    }
  }
}

}  // namespace rct::mlp_kernels
