// rct: the rct-bench command line. Subcommands are defined one per file (cmd_*.cpp).
#include <cstdio>
#include <exception>
#include <iostream>

#include "cli/commands.hpp"
#include "rct/build_info.hpp"
#include "rct/io/one_line.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "rct-bench: reproduce and extend Jung & Hsia's neural-network reference compensation "
      "technique (RCT) on the first three links of the PUMA 560."};
  app.set_version_flag("--version", rct::version_line());
  app.require_subcommand(1);
  // One line per error, naming the culprit, like every other error of rct.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("rct: error: ") + e.what() + " (run with --help for usage)\n";
  });
  rct::cli::add_model_command(app);
  rct::cli::add_run_command(app);
  rct::cli::add_list_command(app);
  rct::cli::add_params_command(app);
  rct::cli::add_formats_command(app);
  rct::cli::add_tune_command(app);
  rct::cli::add_reproduce_command(app);
  rct::cli::add_sweep_command(app);
  rct::cli::add_merge_command(app);
  rct::cli::add_report_command(app);
  rct::cli::add_calibrate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const rct::cli::ExitStatus& e) {
    std::cerr << "rct: " << e.what() << "\n";
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "rct: error: " << rct::one_line(e.what()) << "\n";
    return 1;
  }
  return 0;
}
