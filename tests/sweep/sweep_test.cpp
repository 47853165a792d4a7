// Sweep files: grid expansion, run ids, shard assignment, the shard store and merge, and the
// messages for malformed sweep files.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "rct/config/parameters.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/csv_text.hpp"
#include "rct/sweep/shard_estimate.hpp"
#include "rct/sweep/slurm_script.hpp"
#include "rct/sweep/sweep_plan.hpp"
#include "rct/sweep/sweep_runner.hpp"
#include "rct/sweep/sweep_store.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

SweepPlan parse(const std::string& text) { return parse_sweep(text, "t.toml", {}); }

std::set<std::string> values_of(const SweepPlan& p, const std::string& key) {
  std::set<std::string> v;
  for (const SweepRun& r : p.runs) v.insert(get_parameter(r.config, key));
  return v;
}

TEST(SweepPlan, ExpandsTheProductOfAxesAndZipGroups) {
  const SweepPlan p = parse(
      "[axes]\nscheme = [\"A\", \"B\"]\n\"network.seed\" = { from = 1, to = 3 }\n"
      "[[zip]]\n\"gains.kp\" = [625, 25]\n\"gains.kd\" = [50, 10]\n");
  EXPECT_EQ(p.runs.size(), 2u * 3u * 2u);
  std::set<std::string> pairs;
  for (const SweepRun& r : p.runs)
    pairs.insert(get_parameter(r.config, "gains.kp") + "/" + get_parameter(r.config, "gains.kd"));
  // zip: the pairs vary together, never crossed
  EXPECT_EQ(pairs, (std::set<std::string>{"625/50", "25/10"}));
  EXPECT_EQ(values_of(p, "network.seed"), (std::set<std::string>{"1", "2", "3"}));
}

TEST(SweepPlan, LogAndLinearRangesHitTheirEnds) {
  const SweepPlan p = parse(
      "[base]\nscheme = \"B\"\n[axes]\n\"learning.eta\" = { from = 1e-5, to = 1e-2, count = 4, "
      "scale = \"log\" }\n\"learning.alpha\" = { from = 0.5, to = 0.9, count = 3 }\n");
  ASSERT_EQ(p.runs.size(), 12u);
  std::set<double> eta, alpha;
  for (const SweepRun& r : p.runs) eta.insert(r.config.eta), alpha.insert(r.config.alpha);
  const std::vector<double> e(eta.begin(), eta.end()), a(alpha.begin(), alpha.end());
  ASSERT_EQ(e.size(), 4u);
  EXPECT_DOUBLE_EQ(e[0], 1e-5);
  EXPECT_NEAR(e[1], 1e-4, 1e-18);
  EXPECT_NEAR(e[2], 1e-3, 1e-17);
  EXPECT_EQ(e[3], 1e-2);  // the end is the given value, not pow's rounding of it
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0], 0.5);
  EXPECT_NEAR(a[1], 0.7, 1e-15);
  EXPECT_EQ(a[2], 0.9);
}

TEST(SweepPlan, IdsDependOnParametersNotOnGridOrder) {
  const SweepPlan a = parse("[axes]\nscheme = [\"A\", \"B\"]\n\"network.seed\" = [1, 2, 3]\n");
  const SweepPlan b = parse("[axes]\n\"network.seed\" = [3, 1, 2]\nscheme = [\"B\", \"A\"]\n");
  ASSERT_EQ(a.runs.size(), 6u);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (std::size_t i = 0; i < a.runs.size(); ++i) EXPECT_EQ(a.runs[i].id, b.runs[i].id);
  EXPECT_EQ(a.hash, b.hash);
  // Extending the grid keeps the ids of the runs it had.
  const SweepPlan c = parse("[axes]\nscheme = [\"A\", \"B\"]\n\"network.seed\" = [1, 2, 3, 4]\n");
  std::set<std::string> ids_c;
  for (const SweepRun& r : c.runs) ids_c.insert(r.id);
  for (const SweepRun& r : a.runs) EXPECT_TRUE(ids_c.count(r.id)) << r.id;
  EXPECT_NE(a.hash, c.hash);
  // Any parameter changes the id.
  RunConfig x;
  RunConfig y = x;
  y.integrator.rtol *= 2;
  EXPECT_NE(run_id(x, false, {}), run_id(y, false, {}));
}

TEST(SweepPlan, RunsWithoutNetworkIgnoreTheNetworkAxes) {
  const SweepPlan p = parse(
      "[axes]\nscheme = [\"B\", \"uncompensated\"]\n\"learning.eta\" = [1e-4, 1e-3, \"tuned\"]\n");
  EXPECT_EQ(p.runs.size(), 3u + 1u);
  int tuned = 0;
  for (const SweepRun& r : p.runs) tuned += r.tuned;
  EXPECT_EQ(tuned, 1);
}

TEST(SweepPlan, TunerSettingsArePartOfATunedRunsId) {
  const SweepPlan a = parse("[base]\nscheme = \"B\"\n\"learning.eta\" = \"tuned\"\n");
  const SweepPlan b =
      parse("[base]\nscheme = \"B\"\n\"learning.eta\" = \"tuned\"\n[tuner]\nglobal_evals = 5\n");
  ASSERT_EQ(a.runs.size(), 1u);
  EXPECT_TRUE(a.runs[0].tuned);
  EXPECT_NE(a.runs[0].id, b.runs[0].id);
}

// "tuned" tunes a baseline's own gain: its id ignores that gain's value and hashes its interval.
TEST(SweepPlan, ATunedBaselineTunesItsOwnGain) {
  const SweepPlan a = parse("[base]\nscheme = \"pid\"\n\"learning.eta\" = \"tuned\"\n");
  const SweepPlan b =
      parse("[base]\nscheme = \"pid\"\n\"learning.eta\" = \"tuned\"\n\"pid.ki\" = 50\n");
  const SweepPlan c = parse(
      "[base]\nscheme = \"pid\"\n\"learning.eta\" = \"tuned\"\n[tuner.bounds]\n\"pid.ki\" = [1, "
      "3]\n");
  const SweepPlan fixed = parse("[base]\nscheme = \"pid\"\n");
  ASSERT_EQ(a.runs.size(), 1u);
  EXPECT_TRUE(a.runs[0].tuned);
  EXPECT_FALSE(fixed.runs[0].tuned);
  EXPECT_EQ(a.runs[0].id, b.runs[0].id);
  EXPECT_NE(a.runs[0].id, c.runs[0].id);
  EXPECT_NE(a.runs[0].id, fixed.runs[0].id);
}

// The shards a sweep runs, asked one at a time as separate processes would: for N = 1..7 every id
// is in exactly one shard, the union is the whole plan, and no shard is empty for these 60 ids.
// A guarded search is another search: its runs get other ids (and an unguarded one keeps its own).
TEST(SweepPlan, TheStabilityGuardIsPartOfATunedRunsId) {
  const char* base = "[base]\nscheme = \"B\"\n\"learning.eta\" = \"tuned\"\n";
  const SweepPlan plain = parse(base);
  const SweepPlan guarded = parse(std::string(base) + "[tuner]\nguard_cycles = 30\n");
  const SweepPlan margin =
      parse(std::string(base) + "[tuner]\nguard_cycles = 30\nguard_margin = 0.1\n");
  const SweepPlan fixed = parse("[base]\nscheme = \"B\"\n[tuner]\nguard_cycles = 30\n");
  EXPECT_NE(plain.runs[0].id, guarded.runs[0].id);
  EXPECT_NE(guarded.runs[0].id, margin.runs[0].id);
  EXPECT_EQ(fixed.runs[0].id, parse("[base]\nscheme = \"B\"\n").runs[0].id);  // nothing tuned
}

TEST(SweepPlan, ShardsCoverEveryIdExactlyOnce) {
  const SweepPlan p =
      parse("[axes]\nscheme = [\"A\", \"B\", \"C\"]\n\"network.seed\" = { from = 1, to = 20 }\n");
  ASSERT_EQ(p.runs.size(), 60u);
  std::set<std::string> all;
  for (const SweepRun& r : p.runs) all.insert(r.id);
  ASSERT_EQ(all.size(), 60u);
  for (int n = 1; n <= 7; ++n) {
    std::map<std::string, int> owner;
    for (int k = 1; k <= n; ++k) {
      const auto mine = runs_of_shard(p, {k, n});
      EXPECT_FALSE(mine.empty()) << "shard " << k << "/" << n;
      for (const SweepRun* r : mine) {
        const auto [it, fresh] = owner.emplace(r->id, k);
        EXPECT_TRUE(fresh) << r->id << " in shards " << it->second << " and " << k << " of " << n;
      }
      EXPECT_EQ(runs_of_shard(p, {k, n}).size(), mine.size());  // deterministic
    }
    std::set<std::string> covered;
    for (const auto& [id, k] : owner) covered.insert(id);
    EXPECT_EQ(covered, all) << "n=" << n;
  }
  EXPECT_THROW(runs_of_shard(p, {0, 3}), std::invalid_argument);
  EXPECT_THROW(runs_of_shard(p, {4, 3}), std::invalid_argument);
}

TEST(SweepPlan, TheQuickVariantReplacesAxesBaseAndTuner) {
  const char* text =
      "[base]\n\"sim.cycles\" = 2\n\"learning.eta\" = \"tuned\"\nscheme = \"B\"\n"
      "[tuner]\nglobal_evals = 18\n"
      "[axes]\n\"network.seed\" = { from = 1, to = 10 }\n\"gains.set\" = [\"high\", \"low\"]\n"
      "[quick]\nbase = { \"sim.cycles\" = 1, \"sim.measure_cycle\" = 1 }\ntuner = { global_evals = "
      "4 }\n"
      "axes = { \"network.seed\" = [1, 2] }\n";
  const SweepPlan full = parse_sweep(text, "t.toml", {}),
                  quick = parse_sweep(text, "t.toml", {}, true);
  EXPECT_EQ(full.runs.size(), 20u);
  ASSERT_EQ(quick.runs.size(), 4u);
  EXPECT_EQ(quick.runs[0].config.cycles, 1);
  EXPECT_EQ(quick.tuner.global_evals, 4);
  EXPECT_EQ(quick.tuner.local_evals, TunerParams{}.local_evals);
  EXPECT_EQ(values_of(quick, "gains.set"), (std::set<std::string>{"high", "low"}));
  EXPECT_THROW(parse_sweep("[axes]\nscheme = [\"A\"]\n", "t.toml", {}, true), ConfigError);
  // A quick axis that replaces nothing is refused with or without --quick (the variant CI runs
  // must stay valid), and so is one when the file has no [axes] at all.
  for (const bool q : {true, false})
    for (const char* axes : {"[axes]\nscheme = [\"A\"]\n", "[base]\n"}) {
      try {
        parse_sweep(std::string(axes) + "[quick]\naxes = { \"gains.kp\" = [1] }\n", "t.toml", {},
                    q);
        ADD_FAILURE() << "accepted: " << axes;
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(": quick.axes.gains.kp: not an axis of [axes]"),
                  std::string::npos)
            << e.what();
      }
    }
}

// --- the store -------------------------------------------------------------------------------

test::ScratchDir fresh_dir(const std::string& name) {
  return test::ScratchDir("sweep_test_" + name);
}

const char* kTiny =
    "[base]\n\"sim.cycles\" = 1\n\"sim.measure_cycle\" = 1\n\"task.period_s\" = 0.5\n"
    "[axes]\nscheme = [\"B\", \"uncompensated\"]\n\"network.seed\" = [1, 2]\n";

TEST(SweepStore, ShardsMergeToTheSingleProcessResult) {
  const SweepPlan p = parse(kTiny);
  ASSERT_EQ(p.runs.size(), 3u);
  const auto one = fresh_dir("one"), three = fresh_dir("three");
  run_sweep(p, one, {1, 1}, 2, nullptr, nullptr);
  for (int k = 1; k <= 3; ++k) run_sweep(p, three, {k, 3}, 1, nullptr, nullptr);
  const MergeResult a = merge_shards(one), b = merge_shards(three);
  EXPECT_TRUE(a.missing.empty());
  EXPECT_TRUE(b.missing.empty());
  EXPECT_EQ(a.csv, b.csv);
  EXPECT_EQ(std::count(a.csv.begin(), a.csv.end(), '\n'), 4);
  // A rerun finds everything done and runs nothing.
  const SweepSummary again = run_sweep(p, one, {1, 1}, 2, nullptr, nullptr);
  EXPECT_EQ(again.ran, 0);
  EXPECT_EQ(again.skipped, 3);
}

TEST(SweepStore, MergeReportsMissingIdsAndRefusesAForeignShard) {
  const SweepPlan p = parse(kTiny);
  const auto d = fresh_dir("partial");
  run_sweep(p, d, {1, 2}, 1, nullptr, nullptr);  // half of the shards
  const MergeResult r = merge_shards(d);
  std::size_t in_shard_1 = 0;
  for (const SweepRun& run : p.runs) in_shard_1 += shard_of(run.id, 2) == 1;
  EXPECT_EQ(r.missing.size(), p.runs.size() - in_shard_1);

  // A shard of another sweep copied into the directory.
  const SweepPlan other = parse(
      "[base]\n\"sim.cycles\" = 1\n\"sim.measure_cycle\" = 1\n\"task.period_s\" = 0.5\n"
      "scheme = \"uncompensated\"\n\"gains.set\" = \"low\"\n");
  const auto o = fresh_dir("other");
  run_sweep(other, o, {1, 1}, 1, nullptr, nullptr);
  std::filesystem::copy_file(shard_path(o, 1, 1), shard_path(d, 2, 2));
  try {
    merge_shards(d);
    FAIL() << "a foreign shard was merged";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shard-2-of-2.csv: 1 rows of another sweep"),
              std::string::npos)
        << e.what();
  }
}

// A directory holding another sweep is refused before anything is written, naming its manifest
// and what to do; a sweep that extends the one in the directory resumes and reuses its runs.
TEST(SweepStore, AnotherSweepsDirectoryIsRefusedAndAnExtensionResumes) {
  const SweepPlan p = parse(kTiny);
  const auto d = fresh_dir("another");
  run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
  const std::string manifest = *read_text_file(d / "manifest.txt");
  const std::string shard = *read_text_file(shard_path(d, 1, 1));
  const SweepPlan other = parse(
      "[base]\n\"sim.cycles\" = 1\n\"sim.measure_cycle\" = 1\n\"task.period_s\" = 0.5\n"
      "scheme = \"uncompensated\"\n\"gains.set\" = \"low\"\n");
  try {
    run_sweep(other, d, {1, 1}, 1, nullptr, nullptr);
    FAIL() << "a sweep ran into another sweep's directory";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("manifest.txt: the manifest of another sweep"), std::string::npos) << m;
    EXPECT_NE(m.find("3 of its 3 runs are not in"), std::string::npos) << m;
    EXPECT_NE(m.find("sweep into a new directory"), std::string::npos) << m;
  }
  EXPECT_EQ(*read_text_file(d / "manifest.txt"), manifest);
  EXPECT_EQ(*read_text_file(shard_path(d, 1, 1)), shard);

  // One more seed: the three runs done are reused, the two new ones run.
  const SweepPlan more = parse(
      "[base]\n\"sim.cycles\" = 1\n\"sim.measure_cycle\" = 1\n\"task.period_s\" = 0.5\n"
      "[axes]\nscheme = [\"B\", \"uncompensated\"]\n\"network.seed\" = [1, 2, 3]\n");
  const SweepSummary s = run_sweep(more, d, {1, 1}, 1, nullptr, nullptr);
  EXPECT_EQ(s.skipped, 3);
  EXPECT_EQ(s.ran, 1);
  EXPECT_TRUE(merge_shards(d).missing.empty());
}

TEST(SweepStore, ATornLastLineIsDroppedAndRerun) {
  const SweepPlan p = parse(kTiny);
  const auto d = fresh_dir("torn");
  run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
  const std::string whole = merge_shards(d).csv;
  // Cut the shard file in the middle of its last row, as a SIGKILL during write(2) could.
  const auto shard = shard_path(d, 1, 1);
  const auto size = std::filesystem::file_size(shard);
  std::filesystem::resize_file(shard, size - 40);
  EXPECT_EQ(merge_shards(d).missing.size(), 1u);
  const SweepSummary s = run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
  EXPECT_EQ(s.ran, 1);
  EXPECT_EQ(merge_shards(d).csv, whole);
}

// A sweep directory written before a parameter key was added (at a default that changes nothing)
// resumes: its rows are read with the key at its default, their ids are this version's, and the
// shard is rewritten in this version's columns before rows are added.
TEST(SweepStore, AShardWrittenBeforeAKeyWasAddedResumesWithTheKeyAtItsDefault) {
  const SweepPlan p = parse(kTiny);
  const auto d = fresh_dir("older");
  run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
  const std::string whole = merge_shards(d).csv;
  const auto shard = shard_path(d, 1, 1);
  const auto rows = parse_csv(*read_text_file(shard), "shard");
  const auto drop = std::find(rows[0].begin(), rows[0].end(), "ilc.q_wrap") - rows[0].begin();
  ASSERT_LT(std::size_t(drop), rows[0].size());
  std::string older;
  for (const auto& row : rows) {
    for (std::size_t i = 0, n = 0; i < row.size(); ++i)
      if (long(i) != drop) older += (n++ ? "," : "") + csv_cell(row[i]);
    older += "\n";
  }
  write_file_atomically(shard, older);
  EXPECT_EQ(merge_shards(d).csv, whole);
  const SweepSummary s = run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
  EXPECT_EQ(s.ran, 0);
  EXPECT_EQ(s.skipped, 3);
  EXPECT_EQ(read_text_file(shard)->rfind(sweep_csv_header(), 0), 0u);
  EXPECT_EQ(merge_shards(d).csv, whole);
}

// A shard whose header spells the learning-gain column as an older rct did (eta_tuned) resumes
// and merges as this version's.
TEST(SweepStore, AShardWithAnOlderColumnSpellingResumes) {
  const SweepPlan p = parse(kTiny);
  const auto d = fresh_dir("spelling");
  run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
  const std::string whole = merge_shards(d).csv;
  const auto shard = shard_path(d, 1, 1);
  std::string text = *read_text_file(shard);
  ASSERT_EQ(text.rfind("id,gain_tuned,", 0), 0u);
  text.replace(0, std::string("id,gain_tuned,").size(), "id,eta_tuned,");
  write_file_atomically(shard, text);
  EXPECT_EQ(merge_shards(d).csv, whole);
  const SweepSummary s = run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
  EXPECT_EQ(s.ran, 0);
  EXPECT_EQ(s.skipped, 3);
  EXPECT_EQ(merge_shards(d).csv, whole);
}

TEST(SweepStore, ADirectoryOfRunIdsV1IsRefusedWithAClearMessage) {
  const SweepPlan p = parse(kTiny);
  const auto d = fresh_dir("ids-v1");
  run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
  std::string m = *read_text_file(d / "manifest.txt");
  m.replace(0, m.find('\n'), "rct-sweep-manifest 1");
  write_file_atomically(d / "manifest.txt", m);
  for (const bool resume : {true, false}) {
    try {
      if (resume)
        run_sweep(p, d, {1, 1}, 1, nullptr, nullptr);
      else
        merge_shards(d);
      ADD_FAILURE() << "a v1 directory was " << (resume ? "resumed" : "merged");
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("manifest.txt: written by an rct before run ids v2"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(SweepStore, AStopRequestEndsTheShardEarly) {
  const SweepPlan p = parse(kTiny);
  const auto d = fresh_dir("stop");
  const std::atomic<bool> stop{true};
  const SweepSummary s = run_sweep(p, d, {1, 1}, 1, &stop, nullptr);
  EXPECT_TRUE(s.interrupted);
  EXPECT_EQ(s.ran, 0);
}

// --- malformed sweep files --------------------------------------------------------------------

struct BadSweep {
  const char* name;
  const char* text;
  const char* message;
};

class SweepValidation : public ::testing::TestWithParam<BadSweep> {};

// An empty [base] is a deliberate single run at the defaults; a file with nothing is refused.
TEST(SweepPlan, AnEmptyBaseIsOneDefaultRun) { EXPECT_EQ(parse("[base]\n").runs.size(), 1u); }

TEST_P(SweepValidation, RejectsWithFileLineAndKey) {
  try {
    parse(GetParam().text);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, SweepValidation,
    ::testing::Values(
        BadSweep{"unknown_top", "grid = 1\n", "t.toml:1: unknown key 'grid'"},
        BadSweep{"unknown_axis_key", "[axes]\n\"sim.speed\" = [1, 2]\n",
                 "t.toml:2: axes.sim.speed: unknown parameter key"},
        BadSweep{"empty_axis", "[axes]\nscheme = []\n", "t.toml:2: axes.scheme: empty axis"},
        BadSweep{"wrong_type", "[axes]\n\"gains.kp\" = [\"fast\"]\n", "gains.kp"},
        BadSweep{"unknown_scheme", "[axes]\nscheme = [\"A\", \"Z\"]\n", "run scheme=Z"},
        BadSweep{"negative_gain", "[axes]\n\"gains.kp\" = [625, -1]\n",
                 "gains.kp: must be positive"},
        BadSweep{"zip_lengths", "[[zip]]\n\"gains.kp\" = [625, 25]\n\"gains.kd\" = [50]\n",
                 "t.toml:2: zip.gains.kp: 2 values, but zip.gains.kd has 1"},
        BadSweep{"swept_twice", "[axes]\n\"gains.kp\" = [1]\n[[zip]]\n\"gains.kp\" = [2]\n",
                 "t.toml:4: zip.gains.kp: the key is swept twice"},
        BadSweep{"log_range_nonpositive",
                 "[axes]\n\"learning.eta\" = { from = 0, to = 1, count = 3, scale = \"log\" }\n",
                 "t.toml:2: axes.learning.eta: a log range needs from, to > 0"},
        BadSweep{"range_unknown_key", "[axes]\n\"learning.eta\" = { from = 1, to = 2, by = 3 }\n",
                 "t.toml:2: unknown key 'axes.learning.eta.by' (from, to, count, step, scale)"},
        BadSweep{"range_count_and_step",
                 "[axes]\n\"network.seed\" = { from = 1, to = 5, count = 2, step = 1 }\n",
                 "give count or step, not both"},
        BadSweep{"bad_tuner", "[tuner]\nglobal_evals = -2\n", "t.toml:2: tuner.global_evals"},
        BadSweep{"bad_sweep_table", "[sweep]\nname = 3\n",
                 "t.toml:2: unknown key 'sweep.name' (description)"},
        BadSweep{"bad_base_value", "[base]\n\"sim.cycles\" = \"many\"\n", "t.toml:2: sim.cycles"},
        BadSweep{"syntax", "[axes\n", "t.toml:1: "},
        BadSweep{"nothing_to_sweep", "# only a comment\n", "t.toml: nothing to sweep"},
        BadSweep{"only_a_tuner", "[tuner]\nglobal_evals = 2\n", "t.toml: nothing to sweep"}),
    [](const ::testing::TestParamInfo<BadSweep>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace rct

namespace rct {
namespace {

// The emitter's site options reach sweep.sbatch as #SBATCH lines (the array throttled with %M,
// SIGTERM asked ahead of the limit for the batch shell rct replaces); values Slurm would misread
// are refused, naming the option.
TEST(SlurmScripts, CarryTheSiteOptionsAndRefuseWhatSlurmWouldMisread) {
  SlurmOptions o;
  o.rct = "/opt/rct";
  o.sweep_file = "/s.toml";
  o.out_dir = "/out";
  o.shards = 8;
  o.jobs_per_task = 4;
  o.account = "proj42";
  o.qos = "long";
  o.mem = "2G";
  o.array_parallelism = 3;
  o.signal_before_s = 90;
  o.sbatch_lines = {"--exclusive", "--constraint=avx2"};
  const auto scripts = slurm_scripts(o);
  const std::string& array = scripts[0].second;
  for (const char* line :
       {"#SBATCH --array=1-8%3\n", "#SBATCH --cpus-per-task=4\n", "#SBATCH --account=proj42\n",
        "#SBATCH --qos=long\n", "#SBATCH --mem=2G\n", "#SBATCH --signal=B:TERM@90\n",
        "#SBATCH --exclusive\n", "#SBATCH --constraint=avx2\n"})
    EXPECT_NE(array.find(line), std::string::npos) << line;
  EXPECT_NE(array.find("exec '/opt/rct' sweep"), std::string::npos);  // SIGTERM reaches rct
  const std::string& merge = scripts[1].second;
  EXPECT_NE(merge.find("#SBATCH --account=proj42\n"), std::string::npos);
  EXPECT_EQ(merge.find("--signal"), std::string::npos);
  o.array_parallelism = 0;
  o.signal_before_s = 0;
  EXPECT_NE(slurm_scripts(o)[0].second.find("#SBATCH --array=1-8\n"), std::string::npos);
  EXPECT_EQ(slurm_scripts(o)[0].second.find("--signal"), std::string::npos);
  const auto refused = [&o](auto change, const std::string& message) {
    SlurmOptions bad = o;
    change(bad);
    try {
      slurm_scripts(bad);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  refused([](SlurmOptions& b) { b.mem = "2GB"; }, "--mem '2GB'");
  refused([](SlurmOptions& b) { b.mem = "G"; }, "--mem 'G'");
  refused([](SlurmOptions& b) { b.account = "a b"; }, "--account 'a b'");
  refused([](SlurmOptions& b) { b.sbatch_lines = {"exclusive"}; }, "--sbatch 'exclusive'");
  refused([](SlurmOptions& b) { b.sbatch_lines = {"--x\n#SBATCH --y"}; }, "--sbatch");
  refused([](SlurmOptions& b) { b.array_parallelism = -1; }, "--array-parallelism");
  refused([](SlurmOptions& b) { b.signal_before_s = -5; }, "--signal-before");
}

}  // namespace
}  // namespace rct

namespace rct {
namespace {

// --dry-run's estimate: each run's expected samples times its kind's cost per sample, asked once
// per kind; the runs longest first onto `jobs` workers.
TEST(SweepEstimate, SumsEachShardsRunsAndSchedulesThemLongestFirst) {
  const SweepPlan p = parse(
      "[base]\n\"sim.cycles\" = 1\n\"sim.measure_cycle\" = 1\n[axes]\nscheme = [\"B\", "
      "\"uncompensated\"]\n\"network.seed\" = [1, 2, 3]\n\"sim.sample_time_s\" = [1e-3, 2e-3]\n");
  ASSERT_EQ(p.runs.size(), 8u);  // B: 3 seeds x 2 T; uncompensated: 2 T
  int asked = 0;
  const auto cost = [&](const RunConfig& c) {
    ++asked;
    return c.scheme == "B" ? 2e-6 : 1e-6;
  };
  const SweepEstimate one = estimate_sweep(p, 1, 1, cost);
  EXPECT_EQ(asked, 4);  // B and uncompensated, at two sample times
  ASSERT_EQ(one.shards.size(), 1u);
  // Samples: 4000 per cycle at T = 1 ms, 2000 at 2 ms.
  const double b = 3 * (4000 + 2000) * 2e-6, u = (4000 + 2000) * 1e-6;
  EXPECT_NEAR(one.shards[0].core_s, b + u, 1e-12);
  EXPECT_DOUBLE_EQ(one.shards[0].wall_s, one.shards[0].core_s);  // one worker
  // Eight workers: the longest run alone (a B run at 1 ms, 8 ms of cost).
  EXPECT_NEAR(estimate_sweep(p, 1, 8, cost).shards[0].wall_s, 4000 * 2e-6, 1e-12);
  // Two workers, longest first: 8, 8, 8 (B at 1 ms), 4, 4, 4 (B at 2 ms), 4 (u at 1 ms), 2 (u at
  // 2 ms) onto the less loaded: 8+8+4+2 = 22 and 8+4+4+4 = 20.
  EXPECT_NEAR(estimate_sweep(p, 1, 2, cost).shards[0].wall_s, 22e-3, 1e-12);
  // Shards split the runs as run_sweep does.
  const SweepEstimate three = estimate_sweep(p, 3, 1, cost);
  long runs = 0;
  double core = 0;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(three.shards[std::size_t(k)].runs, long(runs_of_shard(p, {k + 1, 3}).size()));
    runs += three.shards[std::size_t(k)].runs;
    core += three.shards[std::size_t(k)].core_s;
  }
  EXPECT_EQ(runs, 8);
  EXPECT_NEAR(core, b + u, 1e-12);
}

}  // namespace
}  // namespace rct
