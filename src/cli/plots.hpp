// Runs a plotting script of plots/ on a result directory (Debian's python3-matplotlib).
#pragma once

#include <string>

namespace rct::cli {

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
