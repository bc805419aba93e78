// `resbed sweep`'s pure parts: seeds and grid parsing, the expansion of the
// plan, resumption, progress, the statistics of aggregate.csv, against
// hand-derived values, and the Slurm array's script and sbatch command.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "resbed/errors.hpp"
#include "sweep_plan.hpp"
#include "sweep_slurm.hpp"
#include "sweep_table.hpp"

namespace resbed::sweep {
namespace {

// ---------------------------------------------------------------- seeds, grid

TEST(SweepSeeds, RangesListsAndSingles) {
  EXPECT_EQ(parse_seeds("1-3,7"), (std::vector<uint64_t>{1, 2, 3, 7}));
  EXPECT_EQ(parse_seeds("5"), (std::vector<uint64_t>{5}));
  EXPECT_EQ(parse_seeds(" 10 - 12 , 2"), (std::vector<uint64_t>{10, 11, 12, 2}));
  EXPECT_EQ(parse_seeds("1-20").size(), 20u);
}

TEST(SweepSeeds, BadInputIsAnErrorNamingTheToken) {
  for (const char* bad : {"", "3-1", "a", "1,1", "1-3,2", "-4", "1.5", "1,,2"}) {
    try {
      parse_seeds(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--seeds"), std::string::npos) << e.what();
    }
  }
}

TEST(SweepSeeds, ARangeMayEndAtTheLargestSeed) {
  const uint64_t max = std::numeric_limits<uint64_t>::max();
  EXPECT_EQ(parse_seeds("18446744073709551615-18446744073709551615"), (std::vector<uint64_t>{max}));
  EXPECT_EQ(parse_seeds("18446744073709551613-18446744073709551615"), (std::vector<uint64_t>{max - 2, max - 1, max}));
  EXPECT_THROW(parse_seeds("18446744073709551616"), Error);
}

TEST(SweepSeeds, TheCountIsBoundedBeforeAnySeedIsExpanded) {
  EXPECT_EQ(parse_seeds("1-10000").size(), kMaxRuns);
  for (const char* big : {"1-10001", "0-18446744073709551615", "1-5000,10001-15001", "5-18446744073709551615"}) {
    try {
      parse_seeds(big);
      ADD_FAILURE() << "accepted " << big;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("seeds, more than the limit of 10000 runs of a sweep"), std::string::npos)
          << e.what();
    }
  }
}

TEST(SweepGrid, ValuesSplitOutsideBracketsBracesAndQuotes) {
  const GridAxis links =
      parse_grid_axis(R"(attacks[0].links=["measurement:plant->1"],["measurement:plant->2","measurement:plant->3"])");
  EXPECT_EQ(links.key, "attacks[0].links");
  EXPECT_EQ(links.values, (std::vector<std::string>{R"(["measurement:plant->1"])",
                                                    R"(["measurement:plant->2","measurement:plant->3"])"}));
  EXPECT_EQ(parse_grid_axis("x={a: 1, b: [2, 3]},{a: 4}").values,
            (std::vector<std::string>{"{a: 1, b: [2, 3]}", "{a: 4}"}));
  EXPECT_EQ(parse_grid_axis(R"(name="a,b",'c,d',e)").values, (std::vector<std::string>{R"("a,b")", "'c,d'", "e"}));
  EXPECT_EQ(parse_grid_axis("attacks[0].bias = 2, 5 ,10").values, (std::vector<std::string>{"2", "5", "10"}));
}

TEST(SweepGrid, MalformedAxesAreErrorsNamingTheAxis) {
  for (const std::string bad : {"x", "=1", "x=", "x=1,,2", "x=[1,2", "x=1]", "x={a: [1}", "x=\"a", "x='a,b", "x=1,1"}) {
    try {
      parse_grid_axis(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--grid " + bad + ": ", 0), 0u) << e.what();
    }
  }
}

TEST(SweepPlan, TheSizeIsCheckedBeforeTheGridIsExpanded) {
  SweepSpec spec;
  spec.scenario_paths = {"/s/a.yaml"};
  spec.scenario_names = {"a"};
  spec.seeds = {1};
  auto axis = [](const std::string& key, int n) {
    GridAxis a{key, {}};
    for (int i = 0; i < n; ++i) a.values.push_back(std::to_string(i));
    return a;
  };
  spec.axes = {axis("x", 100), axis("y", 100)};
  EXPECT_EQ(count_runs(spec), 10000u);
  spec.axes = {axis("x", 1000), axis("y", 1000)};
  try {
    expand_sweep(spec);
    ADD_FAILURE() << "expanded a million cells";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "--grid: 1000 x 1000 = 1000000 cells; x 1 seed x 1 scenario = 1000000 runs, more "
                                     "than the limit of 10000 runs of a sweep (split the study into several sweeps)");
  }
  // Products beyond 64 bits saturate instead of wrapping to a small count.
  spec.axes.assign(7, axis("z", 1000));
  for (std::size_t i = 0; i < spec.axes.size(); ++i) spec.axes[i].key = "k" + std::to_string(i);
  try {
    count_runs(spec);
    ADD_FAILURE() << "1000^7 cells passed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("= more than 2^64 cells"), std::string::npos) << e.what();
  }
  spec.axes.clear();
  spec.seeds.assign(5000, 0);
  spec.scenario_paths = {"/s/a.yaml", "/s/b.yaml", "/s/c.yaml"};
  EXPECT_THROW(count_runs(spec), Error);
}

TEST(SweepGrid, CrossProductFirstAxisSlowestWithUniqueLabels) {
  const std::vector<GridCell> cells =
      expand_grid({parse_grid_axis("duration=5,6"), parse_grid_axis("attacks[0].bias=1,2,3")});
  ASSERT_EQ(cells.size(), 6u);
  const std::vector<std::pair<std::string, std::string>> third = {{"duration", "5"}, {"attacks[0].bias", "3"}};
  EXPECT_EQ(cells[2].assignments, third);
  EXPECT_EQ(cells[3].assignments.front().second, "6");
  std::set<std::string> labels;
  for (const GridCell& c : cells) labels.insert(c.label);
  EXPECT_EQ(labels.size(), 6u);
  // A plain assignment is its own label; anything shortened or replaced gets a hash.
  EXPECT_EQ(expand_grid({parse_grid_axis("duration=5")})[0].label, "duration=5");
  const std::string bias = expand_grid({parse_grid_axis("attacks[0].bias=5")})[0].label;
  EXPECT_EQ(bias.substr(0, 7), "bias=5-");
  EXPECT_EQ(bias.size(), 7u + 8u);
  // Two values that sanitise alike still get different directories.
  const std::vector<GridCell> alike = expand_grid({parse_grid_axis("x=[1_2],[1,2]")});
  EXPECT_NE(alike[0].label, alike[1].label);
  // No axis: one empty cell.
  const std::vector<GridCell> none = expand_grid({});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(none[0].assignments.empty());
  EXPECT_EQ(none[0].label, "");
}

// ---------------------------------------------------------------- the plan

SweepSpec two_by_two_by_three() {
  SweepSpec spec;
  spec.scenario_paths = {"/s/a.yaml", "/s/b.yaml"};
  spec.scenario_names = {"a", "b"};
  spec.seeds = {1, 2, 3};
  spec.axes = {parse_grid_axis("duration=5,6")};
  spec.overrides = {"recording.every=10"};
  spec.transport = "cyclone";
  spec.out_dir = "/out";
  spec.domain_first = 10;
  spec.domain_last = 14;
  spec.resbed_path = "/bin/resbed";
  spec.wrapper = {"/src/tools/netns-run.sh"};
  return spec;
}

TEST(SweepPlan, ScenarioThenCellThenSeedWithDomainsByIndex) {
  const std::vector<PlannedRun> runs = expand_sweep(two_by_two_by_three());
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].id, "a/duration=5/seed-1");
  EXPECT_EQ(runs[4].id, "a/duration=6/seed-2");
  EXPECT_EQ(runs[11].id, "b/duration=6/seed-3");
  EXPECT_EQ(runs[11].out_dir, "/out/runs/b/duration=6/seed-3");
  for (const PlannedRun& r : runs) {
    EXPECT_EQ(r.index, static_cast<std::size_t>(&r - runs.data()));
    EXPECT_EQ(r.domain, 10 + static_cast<int>(r.index % 5));  // 10..14 handed out in turn
  }
  const std::vector<std::string> argv = {"/src/tools/netns-run.sh", "/bin/resbed", "run", "/s/a.yaml",
                                         "--transport", "cyclone", "--out", "/out/runs/a/duration=6/seed-2",
                                         "--set", "seed=2", "--set", "recording.every=10", "--set", "duration=6",
                                         "--domain", "14", "--quiet"};
  EXPECT_EQ(runs[4].argv, argv);
  EXPECT_EQ(runs[4].overrides, (std::vector<std::string>{"seed=2", "recording.every=10", "duration=6"}));
}

TEST(SweepPlan, WithoutGridTheIdHasNoCell) {
  SweepSpec spec = two_by_two_by_three();
  spec.axes.clear();
  spec.wrapper.clear();
  const std::vector<PlannedRun> runs = expand_sweep(spec);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].id, "a/seed-1");
  EXPECT_EQ(runs[0].argv.front(), "/bin/resbed");
}

TEST(SweepPlan, RejectsCollidingNamesRepeatedKeysSeedAxisAndBadDomains) {
  SweepSpec same = two_by_two_by_three();
  same.scenario_names = {"a", "a"};
  EXPECT_THROW(expand_sweep(same), Error);
  SweepSpec twice = two_by_two_by_three();
  twice.axes.push_back(parse_grid_axis("duration=7"));
  EXPECT_THROW(expand_sweep(twice), Error);
  SweepSpec seed_axis = two_by_two_by_three();
  seed_axis.axes = {parse_grid_axis("seed=1,2")};
  EXPECT_THROW(expand_sweep(seed_axis), Error);
  SweepSpec domains = two_by_two_by_three();
  domains.domain_last = 233;
  EXPECT_THROW(expand_sweep(domains), Error);
  domains.domain_first = 20;
  domains.domain_last = 19;
  EXPECT_THROW(expand_sweep(domains), Error);
  SweepSpec no_seeds = two_by_two_by_three();
  no_seeds.seeds.clear();
  EXPECT_THROW(expand_sweep(no_seeds), Error);
}

// ---------------------------------------------------------------- resumption

TEST(SweepResume, CompleteOnlyWithSuccessTheSameTransportAndTheSameResolvedScenario) {
  const std::string ok = R"({"success": true, "transport": "cyclone"})";
  EXPECT_TRUE(completed_from_texts(ok, "name: a\nseed: 2\n", "name: a\nseed: 2\n", "cyclone"));
  EXPECT_FALSE(completed_from_texts(ok, "name: a\nseed: 2\n", "name: a\nseed: 3\n", "cyclone"));  // other run
  EXPECT_FALSE(completed_from_texts(ok, "name: a\n", "name: a\n", "fastdds"));                     // other transport
  EXPECT_FALSE(completed_from_texts(R"({"success": false, "transport": "cyclone"})", "x", "x", "cyclone"));
  EXPECT_FALSE(completed_from_texts(R"({"success": "yes", "transport": "cyclone"})", "x", "x", "cyclone"));
  EXPECT_FALSE(completed_from_texts("{truncated", "x", "x", "cyclone"));
  EXPECT_FALSE(completed_from_texts("", "x", "x", "cyclone"));  // no summary: never ran or died
  EXPECT_FALSE(completed_from_texts("[1]", "x", "x", "cyclone"));
}

TEST(SweepResume, ReadsTheRunDirectory) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "resbed-test-sweep-resume";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  PlannedRun run;
  run.out_dir = dir.string();
  EXPECT_FALSE(run_is_complete(run, "name: a\n", "inproc"));
  std::ofstream(dir / "scenario.yaml") << "name: a\n";
  EXPECT_FALSE(run_is_complete(run, "name: a\n", "inproc"));  // no summary yet
  std::ofstream(dir / "summary.json") << R"({"success": true, "transport": "inproc"})";
  EXPECT_TRUE(run_is_complete(run, "name: a\n", "inproc"));
  std::ofstream(dir / "scenario.yaml") << "name: a\nduration: 5\n";  // the scenario changed since
  EXPECT_FALSE(run_is_complete(run, "name: a\n", "inproc"));
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- progress

TEST(SweepProgress, EtaFromThisCallsThroughput) {
  EXPECT_DOUBLE_EQ(eta_seconds(100.0, 4, 6), 150.0);  // 25 s per finished run, 6 to go
  EXPECT_DOUBLE_EQ(eta_seconds(10.0, 5, 0), 0.0);
  EXPECT_LT(eta_seconds(10.0, 0, 6), 0.0);  // unknown before the first run ends
  EXPECT_EQ(format_duration(42.4), "42s");
  EXPECT_EQ(format_duration(430), "7m10s");
  EXPECT_EQ(format_duration(3720), "1h02m");
  EXPECT_EQ(format_duration(-1), "?");
  EXPECT_EQ(progress_line(12, 40, 1, 2, 182, 430, 20),
            "[######..............] 12/40 runs, 1 failed, 2 running, 3m02s elapsed, ETA 7m10s");
  EXPECT_EQ(progress_line(0, 4, 0, 2, 3, -1, 4), "[....] 0/4 runs, 0 failed, 2 running, 3s elapsed, ETA ?");
}

// ---------------------------------------------------------------- statistics

TEST(SweepStats, KnownSampleKnownMeanStdMedianAndInterval) {
  // x = {2, 4, 4, 4, 5, 5, 7, 9}: sum 40, mean 5; squared deviations
  // 9+1+1+1+0+0+4+16 = 32, sample std sqrt(32/7) = 2.138089935299395;
  // median (4 + 5)/2 = 4.5; t_{0.975,7} = 2.3646242510 (tables: 2.3646);
  // half width 2.3646242510 * 2.1380899353 / sqrt(8) = 1.7874879...
  const SampleStats s = describe({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7.0), 1e-15);
  EXPECT_NEAR(s.std, 2.138089935299395, 1e-12);
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  const double half = 2.3646242510102993 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0);
  EXPECT_NEAR(half, 1.7874879, 1e-7);
  EXPECT_NEAR(s.ci95_low, 5.0 - half, 1e-9);
  EXPECT_NEAR(s.ci95_high, 5.0 + half, 1e-9);
}

TEST(SweepStats, StudentTQuantilesMatchTheTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.706204736, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 7), 2.364624252, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 19), 2.093024054, 1e-8);
  EXPECT_NEAR(student_t_quantile(0.975, 1e9), 1.959963987, 1e-6);  // the normal quantile
}

TEST(SweepStats, OddCountsNonFiniteSamplesAndTinySamples) {
  const SampleStats odd = describe({3, 1, 2});
  EXPECT_DOUBLE_EQ(odd.median, 2.0);
  EXPECT_DOUBLE_EQ(odd.std, 1.0);  // deviations 1, 1, 0: sqrt(2/2)
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  const SampleStats finite = describe({nan, 1.0, inf, 3.0});
  EXPECT_EQ(finite.n, 2u);
  EXPECT_DOUBLE_EQ(finite.mean, 2.0);
  // n = 2: t_{0.975,1} = 12.7062; std sqrt(2); half = 12.7062 * sqrt(2)/sqrt(2)
  EXPECT_NEAR(finite.ci95_high, 2.0 + 12.706204736, 1e-8);
  const SampleStats one = describe({7.0});
  EXPECT_EQ(one.n, 1u);
  EXPECT_DOUBLE_EQ(one.median, 7.0);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_TRUE(std::isnan(one.ci95_low));
  const SampleStats none = describe({nan});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
}

// ---------------------------------------------------------------- tables

TEST(SweepTable, FlattensScalarsMetricsAgentsAndAttacks) {
  const nlohmann::json summary = nlohmann::json::parse(R"({
    "scenario": "s", "seed": 3, "transport": "inproc", "success": true, "trace_digest": "ab",
    "wall_time_s": 1.5, "links": [{"dropped": 3}], "derived_seeds": {"plant.noise": 9},
    "metrics": {"mse_tail": 0.25, "mse_windows": {"pre": 0.5}, "per": [1, 2]},
    "agents": [{"id": 2, "transmissions": 10, "detection_times_s": [25.0, 26.5], "nested": {"x": 1}}],
    "attacks": [{"name": "dos", "kind": "dos", "dropped": 4, "active_windows": [[1.0, 1.5], [2.0, 3.0]]}]
  })");
  const Row row = flatten_summary(summary);
  std::map<std::string, nlohmann::json> by_key(row.begin(), row.end());
  EXPECT_EQ(row.size(), by_key.size());  // no column twice
  EXPECT_FALSE(by_key.count("scenario"));  // the sweep writes these itself
  EXPECT_FALSE(by_key.count("seed"));
  EXPECT_FALSE(by_key.count("links"));
  EXPECT_EQ(by_key.at("success"), true);
  EXPECT_EQ(by_key.at("trace_digest"), "ab");
  EXPECT_EQ(by_key.at("metrics.mse_tail"), 0.25);
  EXPECT_EQ(by_key.at("metrics.mse_windows.pre"), 0.5);
  EXPECT_EQ(by_key.at("metrics.per.n"), 2);
  EXPECT_EQ(by_key.at("metrics.per[1]"), 2);
  EXPECT_EQ(by_key.at("agent2.transmissions"), 10);
  EXPECT_EQ(by_key.at("agent2.detection_times_s.n"), 2);
  EXPECT_EQ(by_key.at("agent2.detection_times_s[1]"), 26.5);
  EXPECT_FALSE(by_key.count("agent2.nested.x"));
  EXPECT_EQ(by_key.at("attack.dos.dropped"), 4);
  EXPECT_EQ(by_key.at("attack.dos.windows"), 2);
  EXPECT_DOUBLE_EQ(by_key.at("attack.dos.active_s").get<double>(), 1.5);
  EXPECT_TRUE(flatten_summary(nlohmann::json::array()).empty());
}

Row run_row(const std::string& cell, uint64_t seed, bool success, double mse) {
  Row r = {{"scenario", "s"}, {"cell", cell}, {"seed", seed}, {"success", success}};
  if (success) r.emplace_back("metrics.mse_tail", mse);
  return r;
}

TEST(SweepTable, AggregatesPerCellSuccessOverAllRunsMetricsOverSuccessfulOnes) {
  const std::vector<Row> rows = {run_row("x=1", 1, true, 1.0), run_row("x=1", 2, true, 3.0),
                                 run_row("x=1", 3, false, 0.0), run_row("x=2", 1, true, 10.0)};
  const std::vector<std::string> metrics = metric_columns(rows, {"seed"});
  EXPECT_EQ(metrics, (std::vector<std::string>{"success", "metrics.mse_tail"}));
  const std::vector<Row> agg = aggregate(rows, {"scenario", "cell"}, metrics);
  ASSERT_EQ(agg.size(), 4u);
  auto get = [](const Row& r, const std::string& k) { return numeric(r, k); };
  // cell x=1, success: {1, 1, 0}: mean 2/3
  EXPECT_EQ(agg[0][1].second, "x=1");
  EXPECT_EQ(agg[0][2].second, "success");
  EXPECT_EQ(get(agg[0], "n"), 3.0);
  EXPECT_NEAR(get(agg[0], "mean"), 2.0 / 3.0, 1e-15);
  // cell x=1, mse_tail over the two successful runs {1, 3}: mean 2, std sqrt(2)
  EXPECT_EQ(get(agg[1], "n"), 2.0);
  EXPECT_DOUBLE_EQ(get(agg[1], "mean"), 2.0);
  EXPECT_NEAR(get(agg[1], "std"), std::sqrt(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(get(agg[1], "median"), 2.0);
  EXPECT_NEAR(get(agg[1], "ci95_low"), 2.0 - 12.706204736, 1e-8);
  // cell x=2: one run
  EXPECT_EQ(agg[3][1].second, "x=2");
  EXPECT_DOUBLE_EQ(get(agg[3], "mean"), 10.0);
  EXPECT_TRUE(std::isnan(get(agg[3], "std")));
}

TEST(SweepTable, CsvQuotesAndLeavesUnknownsEmpty) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field(nlohmann::json()), "");
  EXPECT_EQ(csv_field(std::nan("")), "");
  EXPECT_EQ(csv_field(true), "true");
  EXPECT_EQ(csv_field(0.1), "0.1");  // shortest round trip
  EXPECT_EQ(csv_field(3), "3");
  const std::vector<Row> rows = {{{"a", 1}, {"b", "x,y"}}, {{"c", 2.5}, {"a", 2}}};
  const std::vector<std::string> columns = columns_of(rows, {"b"});
  EXPECT_EQ(columns, (std::vector<std::string>{"b", "a", "c"}));
  EXPECT_EQ(to_csv(rows, columns), "b,a,c\n\"x,y\",1,\n,2,2.5\n");
}


// ---------------------------------------------------------------- --slurm

TEST(SweepSlurm, ArrayArgumentsPutTheUsersSbatchArgumentsLastBeforeTheScript) {
  SlurmOptions options;
  options.max_running = 3;
  options.sbatch_args = {"--time=00:30:00", "--partition=long"};
  const std::vector<std::string> args = sbatch_arguments(12, options, "/shared/sweeps/ch4", 2, "/shared/sweeps/ch4/slurm/array-2.sh");
  EXPECT_EQ(args, (std::vector<std::string>{"--array=1-12%3", "--job-name=resbed-sweep-ch4", "--chdir=/shared/sweeps/ch4",
                                            "--output=/shared/sweeps/ch4/slurm/task-2-%a.out", "--time=00:30:00",
                                            "--partition=long", "/shared/sweeps/ch4/slurm/array-2.sh"}));
  options = {};
  options.wait = true;
  const std::vector<std::string> waiting = sbatch_arguments(1, options, "/s", 1, "/s/slurm/array-1.sh");
  EXPECT_EQ(waiting.front(), "--array=1-1");  // no %P: Slurm's own limit
  EXPECT_EQ(waiting[waiting.size() - 2], "--wait");
}

TEST(SweepSlurm, TheJobIdIsTheOneSbatchReports) {
  EXPECT_EQ(submitted_job_id({"Submitted batch job 4242"}), "4242");
  EXPECT_EQ(submitted_job_id({"sbatch: warning: x", "Submitted batch job 7 on cluster c"}), "7");
  EXPECT_EQ(submitted_job_id({"sbatch: error: Batch job submission failed: Invalid partition name specified"}), "");
  EXPECT_EQ(submitted_job_id({}), "");
  // --sbatch-arg=--parsable: the id alone, or with its cluster.
  EXPECT_EQ(submitted_job_id({"4243"}), "4243");
  EXPECT_EQ(submitted_job_id({"sbatch: warning: x", "4244;cluster1"}), "4244");
  EXPECT_EQ(submitted_job_id({"exit 4245 tasks"}), "");
}

/// Runs the array script as array task `task` would; its output and exit code.
std::pair<std::string, int> run_slurm_task(const std::string& script, int task) {
  const std::string command = "SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " /bin/sh '" + script + "' 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  const int status = ::pclose(pipe);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

TEST(SweepSlurm, ArrayTaskIRunsLineIAndATaskWithoutALineFails) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("resbed-slurm-script-" + std::to_string(::getpid()));
  fs::create_directories(dir / "with space");
  const std::string commands = (dir / "with space" / "commands-1.txt").string();
  std::ofstream(commands) << "echo first 'a b'\n"
                             "echo second; exit 3\n";
  const std::string script = (dir / "array-1.sh").string();
  std::ofstream(script) << slurm_array_script(commands);
  EXPECT_EQ(run_slurm_task(script, 1), (std::pair<std::string, int>{"first a b\n", 0}));
  EXPECT_EQ(run_slurm_task(script, 2), (std::pair<std::string, int>{"second\n", 3}));
  const auto [out, code] = run_slurm_task(script, 3);
  EXPECT_EQ(code, 2);
  EXPECT_EQ(out, "resbed sweep: no line 3 in " + commands + "\n");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace resbed::sweep
