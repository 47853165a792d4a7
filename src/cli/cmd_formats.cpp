// `rct formats`: the keys of every file format, printed from their declarations (docs/formats.md
// is this output, checked by tests/cli_test.sh).
#include <algorithm>
#include <iostream>
#include <vector>

#include "cli/commands.hpp"
#include "rct/file_formats.hpp"

namespace rct::cli {

void add_formats_command(CLI::App& app) {
  auto names = std::make_shared<std::vector<std::string>>();
  std::vector<std::string> choices;
  for (const FileFormat& f : file_formats()) choices.push_back(f.name);
  CLI::App* cmd = app.add_subcommand("formats",
                                     "Print the keys of the experiment, sweep, calibration and "
                                     "robot files (Markdown), as declared");
  cmd->add_option("format", *names, "experiment, sweep, calibration or robot (default: all)")
      ->check(CLI::IsMember(choices));
  cmd->callback([names] {
    std::vector<TomlFormatDoc> tables;
    for (const FileFormat& f : file_formats())
      if (names->empty() || std::find(names->begin(), names->end(), f.name) != names->end())
        tables.insert(tables.end(), f.tables.begin(), f.tables.end());
    std::cout << formats_markdown("File formats", tables)
              << "\nParameter keys (in [base], `set`, sweep axes, [free] and --set): `rct "
                 "params`.\n";
  });
}

}  // namespace rct::cli
