#include "rct/paper/paper_tables.hpp"

namespace rct {

const std::map<int, std::string>& paper_table_titles() {
  static const std::map<int, std::string> titles = {
      {1, "Table 1: high gains (K_D = 50, K_P = 625)"},
      {2, "Table 2: low gains (K_D = 10, K_P = 25)"},
      {3, "Table 3: Scheme B with the training signals v, vPD, vP"}};
  return titles;
}

const std::vector<PaperRowGroup>& paper_row_groups() {
  static const std::vector<PaperRowGroup> groups = {
      {"uncompensated", [](int, const std::string& s) { return s == "uncompensated"; }},
      {"A, B (Tables 1–2)",
       [](int table, const std::string& s) { return table <= 2 && (s == "A" || s == "B"); }},
      {"C", [](int table, const std::string& s) { return table <= 2 && s == "C"; }},
      {"feedforward",
       [](int table, const std::string& s) { return table <= 2 && s == "feedforward"; }},
      {"Table 3 signals (B)", [](int table, const std::string&) { return table == 3; }}};
  return groups;
}

const std::set<std::string>& paper_cell_keys() {
  static const std::set<std::string> keys = {"scheme", "signal", "gains.set", "gains.kp",
                                             "gains.kd"};
  return keys;
}

}  // namespace rct
