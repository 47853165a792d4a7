// `rct formats`: the keys of every file format, printed from their declarations (docs/formats.md
// is this output, checked by a test).
#include <iostream>
#include <map>
#include <vector>

#include "cli/commands.hpp"
#include "rct/calibrate/calibration_file.hpp"
#include "rct/experiment/reproduce.hpp"
#include "rct/sweep/sweep_plan.hpp"

namespace rct::cli {

namespace {

std::vector<TomlFormatDoc> format_docs(const std::string& name) {
  if (name == "experiment") return experiment_file_docs();
  if (name == "sweep") return sweep_file_docs();
  return calibration_file_docs();
}

}  // namespace

void add_formats_command(CLI::App& app) {
  auto names = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "formats",
      "Print the keys of the experiment, sweep and calibration files (Markdown), as declared");
  cmd->add_option("format", *names, "experiment, sweep or calibration (default: all three)")
      ->check(CLI::IsMember({"experiment", "sweep", "calibration"}));
  cmd->callback([names] {
    std::vector<TomlFormatDoc> tables;
    for (const std::string& n :
         names->empty() ? std::vector<std::string>{"experiment", "sweep", "calibration"} : *names)
      for (TomlFormatDoc& t : format_docs(n)) tables.push_back(std::move(t));
    std::cout << formats_markdown("File formats", tables)
              << "\nParameter keys (in [base], `set`, sweep axes, [free] and --set): `rct "
                 "params`.\n";
  });
}

}  // namespace rct::cli
