#include "rct/experiment/tuner_settings.hpp"

#include <stdexcept>

namespace rct {

namespace {

using P = TunerParams;
using Kind = TunerSetting::Kind;
using Role = TunerSetting::Role;

TunerSetting setting(ParameterRow<P> row, Kind kind, Role role, std::string expected) {
  return {std::move(row), kind, role, std::move(expected)};
}

std::vector<TunerSetting> declare() {
  const Domain count = interval(0, false, 1e6, false, "expected a count >= 0 (at most 1000000)");
  return {
      setting(number_row<P>("log10_lo", "lower bound of log10(eta), the network schemes' gain",
                            RCT_FIELD(log10_lo)),
              Kind::kNumber, Role::kInterval, "expected a number"),
      setting(number_row<P>("log10_hi", "upper bound of log10(eta)", RCT_FIELD(log10_hi)),
              Kind::kNumber, Role::kInterval, "expected a number"),
      setting(integer_row<P>("global_evals", "evaluations of the global pass",
                             RCT_FIELD(global_evals), count),
              Kind::kCount, Role::kSearch, count.rule),
      setting(integer_row<P>("local_evals", "evaluations of the local polish",
                             RCT_FIELD(local_evals), count),
              Kind::kCount, Role::kSearch, count.rule),
      setting(name_row<P>("global_algorithm",
                          "NLopt global algorithm (GN_*, derivative-free), or GRID (a log grid "
                          "from the smallest gain up, ending at the divergence edge)",
                          RCT_FIELD(global_algorithm), nullptr),
              Kind::kName, Role::kSearch, "expected an NLopt algorithm name"),
      setting(name_row<P>("local_algorithm",
                          "NLopt local algorithm (LN_*, derivative-free), or GOLDEN (golden "
                          "section around the global pass's best)",
                          RCT_FIELD(local_algorithm), nullptr),
              Kind::kName, Role::kSearch, "expected an NLopt algorithm name"),
      setting(name_row<P>("objective", "measure minimised: Ep, Ev or Ec of the measured cycle",
                          RCT_FIELD(objective),
                          [](const P& p) {
                            return p.objective == "Ep" || p.objective == "Ev" || p.objective == "Ec"
                                       ? ""
                                       : "expected \"Ep\", \"Ev\" or \"Ec\"";
                          }),
              Kind::kName, Role::kSearch, "expected \"Ep\", \"Ev\" or \"Ec\""),
      setting(integer_row<P>("guard_cycles",
                             "stability guard: the best must also run this many cycles without "
                             "diverging (0: off)",
                             RCT_FIELD(guard_cycles), count),
              Kind::kCount, Role::kGuard, count.rule),
      setting(number_row<P>(
                  "guard_margin",
                  "stability guard: the gain this many decades above the best must be "
                  "stable too (0: off)",
                  RCT_FIELD(guard_margin),
                  interval(0, false, Domain{}.hi, false, "expected decades >= 0 (0: no margin)")),
              Kind::kNumber, Role::kGuard, "expected decades >= 0 (0: no margin)"),
      setting(number_row<P>("guard_ev_factor",
                            "stability guard: the best's E_v at most this times uncompensated's "
                            "(0: off)",
                            RCT_FIELD(guard_ev_factor),
                            interval(0, false, Domain{}.hi, false,
                                     "expected a number >= 0 (0: no E_v bound)")),
              Kind::kNumber, Role::kGuard, "expected a number >= 0 (0: no E_v bound)"),
      setting(name_row<P>("scale",
                          "the axis candidates are spaced on: log (log10 of the gain) or linear "
                          "(the gain itself, for one known within a decade; the bounds stay log10)",
                          RCT_FIELD(scale),
                          [](const P& p) {
                            return p.scale == "log" || p.scale == "linear"
                                       ? ""
                                       : "expected \"log\" or \"linear\"";
                          }),
              Kind::kName, Role::kScale, "expected \"log\" or \"linear\""),
  };
}

}  // namespace

const std::vector<TunerSetting>& tuner_settings() {
  static const std::vector<TunerSetting> settings = declare();
  return settings;
}

bool written(const TunerSetting& s, const TunerParams& p) {
  if (s.role == Role::kGuard) return p.guarded();
  if (s.role == Role::kScale) return p.scale != TunerParams{}.scale;
  return true;
}

const TunerSetting* find_tuner_setting(const std::string& key) {
  for (const TunerSetting& s : tuner_settings())
    if (s.row.key == key) return &s;
  return nullptr;
}

void set_tuner_setting(TunerParams& p, const std::string& key, const std::string& text) {
  const TunerSetting* s = find_tuner_setting(key);
  if (!s) throw std::invalid_argument("unknown");
  TunerParams next = p;
  try {
    s->row.set(next, text);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(s->expected);
  }
  if (!s->row.check(next).empty()) throw std::invalid_argument(s->expected);
  p = next;
}

}  // namespace rct
