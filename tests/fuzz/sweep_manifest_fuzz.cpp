// A sweep directory's manifest.txt, as rct merge reads it and as rct sweep meets it when resuming
// (experiments/sweep-smoke.toml into that directory).
#include <filesystem>

#include "fuzz_input.hpp"
#include "rct/sweep/sweep_plan.hpp"
#include "rct/sweep/sweep_store.hpp"

using namespace rct;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const SweepPlan plan = load_sweep(fuzz::workspace() / "sweep-smoke.toml", {});
  const std::filesystem::path dir = fuzz::workspace() / "manifest";
  std::filesystem::create_directories(dir);
  fuzz::write_input("manifest/manifest.txt", fuzz::text_of(data, size));
  fuzz::accepted([&] { (void)read_manifest(dir); });
  fuzz::accepted([&] { (void)merge_shards(dir); });
  fuzz::accepted([&] { check_resumable(dir, plan); });
  return 0;
}
