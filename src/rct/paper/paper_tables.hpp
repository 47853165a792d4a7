// What the paper's tables are: their titles, how their rows group when the reproduction says how
// close it came, and which keys name a cell of them (rather than a condition of a study).
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace rct {

/// "Table 1: high gains (K_D = 50, K_P = 625)", ... by table number (an experiment file's
/// [titles] override them).
const std::map<int, std::string>& paper_table_titles();

/// A group of the paper's rows whose distance to the paper is summarised together.
struct PaperRowGroup {
  std::string name;
  std::function<bool(int table, const std::string& scheme)> has;
};
/// uncompensated; A and B of Tables 1–2; C; feedforward; Table 3's signals.
const std::vector<PaperRowGroup>& paper_row_groups();

/// The keys that say which cell of a paper table a run is: scheme, signal and the gains.
const std::set<std::string>& paper_cell_keys();

}  // namespace rct
