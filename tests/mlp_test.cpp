// The network's fixed-size kernels against its dynamic-size products: for every shipped layout and
// both activations, forward outputs and weights after many momentum steps are the same bits; and
// a layout outside the shipped ones runs the dynamic products.
#include "rct/nn/mlp.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace rct {
namespace {

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())) == 0;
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
        Mlp fixed(p), dynamic(p);
        ASSERT_TRUE(fixed.fixed_size());
        dynamic.use_dynamic_products();
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> u(-2.0, 2.0);
        Eigen::VectorXd x(9), e(outputs);
        for (int step = 0; step < 200; ++step) {
          for (int i = 0; i < 9; ++i) x[i] = u(rng);
          for (int i = 0; i < outputs; ++i) e[i] = 1e-2 * u(rng);
          ASSERT_TRUE(same_bits(fixed.forward(x), dynamic.forward(x)))
              << to_string(act) << " 9-" << hidden << "-" << outputs << " step " << step;
          fixed.learn(e, 0.05, 0.9);
          dynamic.learn(e, 0.05, 0.9);
        }
        EXPECT_TRUE(same_bits(fixed.weights(), dynamic.weights()))
            << to_string(act) << " 9-" << hidden << "-" << outputs;
        EXPECT_FALSE(same_bits(fixed.weights(), Mlp(p).weights()));  // it learnt
      }
}

TEST(Mlp, OtherLayoutsRunTheDynamicProducts) {
  MlpParams p;
  p.hidden = 7;
  EXPECT_FALSE(Mlp(p).fixed_size());
  p.hidden = 20;
  p.inputs = 4;
  EXPECT_FALSE(Mlp(p).fixed_size());
}

}  // namespace
}  // namespace rct
