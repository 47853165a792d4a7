#include "cli/plots.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <utility>
#include <vector>

extern char** environ;

#ifndef RCT_SOURCE_DIR
#define RCT_SOURCE_DIR "."
#endif

namespace rct::cli {

std::string default_plots_dir() { return std::string(RCT_SOURCE_DIR) + "/plots"; }

std::string default_python() {
  return access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
}

PlotOutcome run_plot_script(const std::string& python, const std::string& script,
                            const std::string& dir) {
  if (access(script.c_str(), R_OK) != 0)
    throw std::runtime_error("plot script " + script + " not found (see --plots-dir)");
  std::vector<std::string> args = {python, script, dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  // The child's stdout (the list of figures) goes to ours; its errors go to our stderr.
  if (const int rc = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
      rc != 0) {
    if (rc == ENOENT) return PlotOutcome::no_matplotlib;  // no python at all: same advice
    throw std::runtime_error("cannot start " + python + ": " + std::strerror(rc));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waiting for " + script + " failed");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return PlotOutcome::drawn;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) return PlotOutcome::no_matplotlib;
  throw std::runtime_error(script + " failed (exit status " +
                           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}

PlotOptions::PlotOptions(std::string script_name)
    : python(default_python()), plots_dir(default_plots_dir()), script(std::move(script_name)) {}

void PlotOptions::add_to(CLI::App* cmd) {
  cmd->add_flag("--no-plots", no_plots, "do not draw the figures (plots/" + script + ")");
  cmd->add_option("--python", python, "interpreter for the plot script")->capture_default_str();
  cmd->add_option("--plots-dir", plots_dir, "where " + script + " is")->capture_default_str();
}

void PlotOptions::check() const {
  if (!no_plots && access(script_path().c_str(), R_OK) != 0)
    throw std::invalid_argument("plot script " + script_path() +
                                " not found (--plots-dir, or --no-plots)");
}

bool PlotOptions::draw(const std::string& dir) const {
  if (no_plots) return false;
  std::cout.flush();  // before the script writes to the same stream
  if (run_plot_script(python, script_path(), dir) == PlotOutcome::drawn) return true;
  std::cerr << "rct: warning: figures not drawn: no matplotlib for " << python
            << " (Debian: apt-get install python3-matplotlib; or --python PATH)\n";
  return false;
}

}  // namespace rct::cli
