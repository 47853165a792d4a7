// The schemes from the field together (slotine_li, lewis_nn, ilc, in every form): each learns in
// the loop and is deterministic, and bad gains are one-line errors. Each law's own checks are in
// its scheme's file (slotine_li_test.cpp, lewis_nn_test.cpp, ilc_test.cpp; pid_test.cpp).
#include <gtest/gtest.h>

#include "bad_parameters.hpp"
#include "rct/config/assembly.hpp"
#include "rct/config/parameters.hpp"
#include "rct/schemes/scheme.hpp"
#include "schemes/scheme_config.hpp"

namespace rct {
namespace {

// Every baseline learns: far below the uncompensated E_p at the high gains over the fifth cycle, at
// a gain inside its tuner's interval; and the same configuration gives the same bits.
TEST(Baselines, EachLearnsAndIsDeterministic) {
  RunConfig unc_cfg = test::scheme_config("uncompensated");
  unc_cfg.cycles = unc_cfg.measure_cycle = 5;
  const double unc = run_closed_loop(unc_cfg).metrics.position.sum_squared();
  for (const auto& [scheme, key, value] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"slotine_li", "adaptive.gamma", "1e4"},
           {"lewis_nn", "lewis.gain", "1000"},
           {"ilc", "ilc.gain", "1"}}) {
    RunConfig cfg = test::scheme_config(scheme);
    cfg.cycles = cfg.measure_cycle = 5;
    set_parameter(cfg, key, value);
    validate(cfg);
    const RunResult a = run_closed_loop(cfg), b = run_closed_loop(cfg);
    ASSERT_FALSE(a.diverged) << scheme << ": " << a.message;
    EXPECT_LT(a.metrics.position.sum_squared(), 0.01 * unc) << scheme;
    EXPECT_EQ(a.metrics.position.sum_squared(), b.metrics.position.sum_squared()) << scheme;
    EXPECT_EQ(a.metrics.velocity.sum_squared(), b.metrics.velocity.sum_squared()) << scheme;
    const auto gain = scheme_learning_gain(scheme);
    ASSERT_TRUE(gain) << scheme;
    EXPECT_EQ(gain->key, key);
  }
}

TEST(Baselines, BadGainsAreOneLineErrorsNamingTheKey) {
  test::expect_refused_naming_the_key({{"pid.ki", "-1"},
                                       {"pid.ki", "nan"},
                                       {"pid.integral_limit_rad_s", "0"},
                                       {"adaptive.gamma", "-1"},
                                       {"adaptive.gamma", "nan"},
                                       {"lewis.gain", "-2"},
                                       {"lewis.gain", "nan"},
                                       {"lewis.kappa", "-0.1"},
                                       {"lewis.hidden", "0"},
                                       {"lewis.init_scale", "-1"},
                                       {"ilc.gain", "-0.5"},
                                       {"ilc.gain", "nan"},
                                       {"ilc.q_cutoff_hz", "0"},
                                       {"ilc.lead_samples", "0"},
                                       {"ilc.type", "q"}});
}

// Each new form learns in the loop at a gain inside its tuner's interval, deterministically.
TEST(BaselineForms, EachLearnsAndIsDeterministic) {
  RunConfig unc_cfg = test::scheme_config("uncompensated");
  unc_cfg.cycles = unc_cfg.measure_cycle = 5;
  const double unc = run_closed_loop(unc_cfg).metrics.position.sum_squared();
  const std::vector<std::pair<std::string, std::vector<std::pair<std::string, std::string>>>>
      forms = {
          {"slotine_li", {{"adaptive.gamma", "1e4"}, {"adaptive.gamma_scaling", "regressor"}}},
          {"slotine_li",
           {{"adaptive.gamma", "1e4"},
            {"adaptive.gamma_scaling", "regressor"},
            {"adaptive.composite_weight", "1e-3"}}},
          {"lewis_nn",
           {{"lewis.gain", "1000"},
            {"lewis.kz", "0.5"},
            {"lewis.zb", "10"},
            {"lewis.g_ratio", "0.1"},
            {"lewis.scale_inputs", "true"}}},
          {"ilc", {{"ilc.gain", "0.5"}, {"ilc.type", "model"}, {"ilc.q_wrap", "true"}}},
      };
  for (const auto& [scheme, keys] : forms) {
    RunConfig cfg = test::scheme_config(scheme);
    cfg.cycles = cfg.measure_cycle = 5;
    std::string name = scheme;
    for (const auto& [k, v] : keys) {
      set_parameter(cfg, k, v);
      name += " " + k + "=" + v;
    }
    validate(cfg);
    const RunResult a = run_closed_loop(cfg), b = run_closed_loop(cfg);
    ASSERT_FALSE(a.diverged) << name << ": " << a.message;
    EXPECT_LT(a.metrics.position.sum_squared(), 0.01 * unc) << name;
    EXPECT_EQ(a.metrics.position.sum_squared(), b.metrics.position.sum_squared()) << name;
    EXPECT_EQ(a.metrics.velocity.sum_squared(), b.metrics.velocity.sum_squared()) << name;
  }
}

TEST(BaselineForms, BadValuesAreOneLineErrorsNamingTheKey) {
  test::expect_refused_naming_the_key({{"lewis.kz", "-1"},
                                       {"lewis.kz", "nan"},
                                       {"lewis.zb", "-0.5"},
                                       {"lewis.g_ratio", "-1"},
                                       {"lewis.g_ratio", "inf"},
                                       {"lewis.scale_inputs", "yes"},
                                       {"adaptive.gamma_scaling", "unit"},
                                       {"adaptive.composite_weight", "-1"},
                                       {"adaptive.composite_cutoff_hz", "0"},
                                       {"adaptive.composite_cutoff_hz", "nan"},
                                       {"ilc.type", "inverse"},
                                       {"ilc.q_wrap", "2"},
                                       {"sim.reset_each_cycle", "sometimes"}});
}

}  // namespace
}  // namespace rct
