// A sweep directory's shard file (rct sweep resumes from it, rct merge reads it), beside the
// manifest of experiments/sweep-smoke.toml. When reading accepts a shard, the writer that resumes
// it accepts it too and keeps every complete row (it only drops a torn tail).
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "fuzz_input.hpp"
#include "rct/sweep/sweep_plan.hpp"
#include "rct/sweep/sweep_store.hpp"

using namespace rct;

namespace {

const std::filesystem::path& sweep_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d = fuzz::workspace() / "sweep";
    std::filesystem::create_directories(d);
    write_manifest(d, load_sweep(fuzz::workspace() / "sweep-smoke.toml", {}));
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path shard = shard_path(sweep_dir(), 1, 1);
  fuzz::write_input(std::filesystem::relative(shard, fuzz::workspace()).string(),
                    fuzz::text_of(data, size));
  std::map<std::string, std::string> rows;
  const bool read = fuzz::accepted([&] { rows = read_shard_rows(sweep_dir()); });
  fuzz::accepted([&] { (void)merge_shards(sweep_dir()); });
  if (!read) return 0;
  try {
    { ShardWriter resume(shard); }
    if (read_shard_rows(sweep_dir()) != rows) fuzz::finding("resuming a shard changed its rows");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("a shard that reads is refused on resume: ") + e.what());
  }
  return 0;
}
