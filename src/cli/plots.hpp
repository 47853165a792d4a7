// Runs a plotting script of plots/ on a result directory (Debian's python3-matplotlib).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace rct::cli {

/// --no-plots, --python, --plots-dir of a command that draws figures with a script of plots/.
struct PlotOptions {
  bool no_plots = false;
  std::string python;
  std::string plots_dir;
  std::string script;  ///< the script's file name in plots_dir, e.g. "reproduce_figures.py"

  explicit PlotOptions(std::string script_name);
  void add_to(CLI::App* cmd);
  std::string script_path() const { return plots_dir + "/" + script; }
  /// Throws std::invalid_argument when the script is missing (call before any work is done).
  void check() const;
  /// Draws into `dir` unless --no-plots; a missing matplotlib is a warning on stderr. Returns
  /// whether figures were drawn.
  bool draw(const std::string& dir) const;
};

/// Where plots/ is: the source tree this binary was built from.
std::string default_plots_dir();

/// Debian's interpreter (/usr/bin/python3), where its python3-matplotlib lives, if present;
/// else whatever `python3` is on PATH.
std::string default_python();

enum class PlotOutcome { drawn, no_matplotlib };

/// Runs `python script dir`. Returns no_matplotlib when the script says so (exit status 3);
/// throws std::runtime_error naming the script on any other failure.
PlotOutcome run_plot_script(const std::string& python, const std::string& script,
                            const std::string& dir);

}  // namespace rct::cli
