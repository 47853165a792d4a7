// `rct merge`: the shards of a sweep directory in one CSV sorted by run id.
#include <iostream>

#include "cli/commands.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/sweep/sweep_store.hpp"

namespace rct::cli {

namespace {
struct MergeCommand {
  std::string dir, out;
  bool partial = false;
};

void merge(const MergeCommand& o) {
  const MergeResult r = merge_shards(o.dir);
  const std::size_t rows = std::size_t(std::count(r.csv.begin(), r.csv.end(), '\n')) - 1;
  if (!r.missing.empty()) {
    std::string first;
    for (std::size_t i = 0; i < r.missing.size() && i < 3; ++i)
      first += (i ? ", " : "") + r.missing[i];
    const std::string what = std::to_string(r.missing.size()) + " of " +
                             std::to_string(rows + r.missing.size()) + " runs have no row yet (" +
                             first + (r.missing.size() > 3 ? ", ..." : "") + ")";
    if (!o.partial)
      throw std::runtime_error(o.dir + ": " + what + "; finish the shards, or --partial");
    std::cerr << "rct: warning: " << what << "\n";
  }
  write_file_atomically(o.out, r.csv);
  std::cout << "wrote " << o.out << ": " << rows << " runs\n";
}
}  // namespace

void add_merge_command(CLI::App& app) {
  auto o = std::make_shared<MergeCommand>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Combine the shards of a sweep directory into one CSV sorted by run id");
  cmd->add_option("dir", o->dir, "sweep directory")->required();
  cmd->add_option("-o,--out", o->out, "merged CSV")->required();
  cmd->add_flag("--partial", o->partial, "write what there is when runs are missing (a warning)");
  cmd->callback([o] { merge(*o); });
}

}  // namespace rct::cli
