// SPDX-License-Identifier: GPL-3.0-or-later
// check at the scale of a catalogue: discovery at any depth, a filter that
// matches nothing, shards balanced by cost, the cost cache, results streamed
// to JUnit and JSON lines as each scenario finishes, --timeout, --resume.
#include "cli_harness.hpp"

#include <glassgrind/app/check.hpp>
#include <glassgrind/app/report.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <csignal>
#include <numeric>
#include <random>
#include <set>
#include <thread>

using namespace glassgrind::test;
using namespace glassgrind::app;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string rectangle = "G21 G90\nG0 X0 Y0\nG1 X200 Y0\nG1 Y100\nG1 X0\nG1 Y0\nM2\n";

/// A kinematics-only scenario (fast) around part.ngc, or with the reference
/// removal engine (seconds); `expect` adds [expect] rows.
std::string scenario_text(const std::string& name, const std::string& expect = "", bool slow = false) {
  return fmt::format("name = \"{}\"\n[part]\nprogram = \"part.ngc\"\n[wheel]\nradius_mm = 75.0\n[process]\n"
                     "depth_mm = 0.13\n[machine]\nv_max_mm_per_min = 3600.0\naccel_x_mm_per_s2 = 50.0\n"
                     "accel_y_mm_per_s2 = 50.0\n[simulation]\nremoval = {}\n{}{}",
                     name, slow ? "true" : "false", slow ? "engine = \"reference\"\n" : "",
                     expect.empty() ? "" : "[expect]\n" + expect);
}

const std::string passes = "\"runs.four-arc.summary.convex_corners\" = { value = 4, abs = 0.5 }\n";
const std::string misses = "\"runs.four-arc.summary.convex_corners\" = { value = 5, abs = 0.5 }\n";

void scenario_dir(const Scratch& s, const std::string& rel, const std::string& text) {
  s.write(rel + "/part.ngc", rectangle);
  s.write(rel + "/scenario.toml", text);
}

Outcome run(const Scratch& s, const std::vector<std::string>& args, const RunOptions& o = {}) {
  const fs::path capture = s.dir / ".capture";
  fs::create_directories(capture);
  return run_binary(s.dir, args, capture, o);
}

#define SHOW(r) INFO("exit " << (r).exit_code << "\nstderr: " << (r).err.substr(0, 2000) << "\nstdout: " << (r).out.substr(0, 2000))

std::vector<std::string> relative(const std::vector<fs::path>& files, const fs::path& root) {
  std::vector<std::string> out;
  for (const auto& f : files) out.push_back(f.lexically_relative(root).string());
  return out;
}

/// The JSON objects of a JSON-lines text.
std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    REQUIRE(end != std::string::npos);  // every line is whole
    out.push_back(nlohmann::json::parse(text.substr(at, end - at)));
    at = end + 1;
  }
  return out;
}

double max_load(const std::vector<double>& costs, const std::vector<int>& shard, int n) {
  std::vector<double> load(static_cast<std::size_t>(n), 0.0);
  for (std::size_t i = 0; i < costs.size(); ++i) load[static_cast<std::size_t>(shard[i])] += costs[i];
  return *std::max_element(load.begin(), load.end());
}

}  // namespace

TEST_CASE("check finds scenario.toml at any depth, sorted, past hidden and report folders and link loops",
          "[app][check][discovery]") {
  Scratch s("check");
  s.write("suite/b/scenario.toml", "");
  s.write("suite/a/deep/er/still/scenario.toml", "");
  s.write("suite/a/scenario.toml", "");
  s.write("suite/.hidden/scenario.toml", "");
  s.write("suite/.git/x/scenario.toml", "");
  s.write("suite/report/report.json", fmt::format("{{\"schema\": \"{}\"}}", report_schema_name));
  s.write("suite/report/scenario.toml", "");
  s.write("suite/not-a-report/report.json", "{\"schema\": \"someone else's\"}");
  s.write("suite/not-a-report/scenario.toml", "");
  fs::create_directory_symlink("..", s.dir / "suite/a/loop");       // back up to suite
  fs::create_directory_symlink("../b", s.dir / "suite/a/to-b");     // a second way to b
  fs::create_symlink("missing.toml", s.dir / "suite/c-dangling");  // passed over
  const auto found = relative(discover_scenarios({s.dir / "suite"}), s.dir / "suite");
  CHECK(found == std::vector<std::string>{"a/deep/er/still/scenario.toml", "a/scenario.toml", "b/scenario.toml",
                                          "not-a-report/scenario.toml"});
  SECTION("a file argument is taken as it is, and each file is listed once") {
    s.write("single.toml", "");
    const auto both = relative(discover_scenarios({s.dir / "single.toml", s.dir / "suite", s.dir / "suite/b"}),
                               s.dir);
    CHECK(both.front() == "single.toml");
    CHECK(both.size() == 5);
  }
}

TEST_CASE("discovery refuses a folder without scenarios and folders nested too deep", "[app][check][discovery]") {
  Scratch s("check");
  fs::create_directories(s.dir / "empty/sub");
  CHECK_THROWS_WITH(discover_scenarios({s.dir / "empty"}), Contains("no scenario.toml found under") &&
                                                               Contains("empty"));
  std::string deep = "deep";
  for (int i = 0; i <= max_discovery_depth; ++i) deep += "/d";
  s.write(deep + "/scenario.toml", "");
  CHECK_THROWS_WITH(discover_scenarios({s.dir / "deep"}),
                    Contains(fmt::format("folders nest more than {} deep", max_discovery_depth)) && Contains("/d/d"));
  // one level less is found
  CHECK(discover_scenarios({s.dir / "deep/d"}).size() == 1);
}

TEST_CASE("every scenario lands in exactly one shard, the same one for the same costs", "[app][check][shard]") {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> cost(0.01, 3.0);
  for (int n = 1; n <= 7; ++n) {
    std::vector<double> costs(static_cast<std::size_t>(50 + n));
    for (auto& c : costs) c = cost(rng);
    const std::vector<int> shard = assign_shards(costs, n);
    REQUIRE(shard.size() == costs.size());
    // the shards' union is the suite and they are disjoint: each item has
    // one shard in range, and every shard gets work
    std::set<int> used;
    for (const int sh : shard) {
      CHECK(sh >= 0);
      CHECK(sh < n);
      used.insert(sh);
    }
    CHECK(static_cast<int>(used.size()) == n);
    CHECK(assign_shards(costs, n) == shard);
  }
  // no cost known (all zero): the items still spread over the shards
  const std::vector<int> zero = assign_shards(std::vector<double>(8, 0.0), 4);
  CHECK(std::count(zero.begin(), zero.end(), 3) == 2);
  CHECK_THROWS_WITH(assign_shards({1.0}, 0), Contains("at least one shard"));
}

TEST_CASE("longest-first shards balance a skewed suite better than round robin", "[app][check][shard]") {
  // one slow part every fourth place, as a catalogue sorted by family is
  std::vector<double> costs;
  for (int i = 0; i < 40; ++i) costs.push_back(i % 4 == 0 ? 2.8 : 0.06);
  const int n = 4;
  std::vector<int> round_robin(costs.size());
  for (std::size_t i = 0; i < costs.size(); ++i) round_robin[i] = static_cast<int>(i % n);
  const double total = std::accumulate(costs.begin(), costs.end(), 0.0);
  const double rr = max_load(costs, round_robin, n), lpt = max_load(costs, assign_shards(costs, n), n);
  CHECK(rr == Approx(28.0));  // every slow part on shard 1
  CHECK(lpt < 0.3 * rr);
  // Graham's bound for longest-first: at most 4/3 - 1/(3n) of the best
  // split, which is at least the mean and at least the largest item
  CHECK(lpt <= (4.0 / 3 - 1.0 / (3 * n)) * std::max(total / n, 2.8) + 1e-9);
}

TEST_CASE("the cost cache merges runs, survives concurrent shards and replaces only its own kind",
          "[app][check][shard]") {
  Scratch s("check");
  const fs::path cache = s.dir / "costs.json";
  CHECK(CostCache::load(cache).seconds.empty());  // none yet
  CostCache::merge_into(cache, {{"/a", 1.5}, {"/b", 2.0}});
  CostCache::merge_into(cache, {{"/b", 3.0}});
  const CostCache c = CostCache::load(cache);
  CHECK(c.seconds == std::map<std::string, double>{{"/a", 1.5}, {"/b", 3.0}});
  CHECK(slurp(cache).rfind(std::string(cost_cache_marker), 0) == 0);
  // shards finishing at once: each one's entries survive the others' merges
  std::vector<std::thread> shards;
  for (int t = 0; t < 8; ++t)
    shards.emplace_back([&, t] {
      for (int k = 0; k < 10; ++k) CostCache::merge_into(cache, {{fmt::format("/s{}-{}", t, k), 0.1}});
    });
  for (auto& t : shards) t.join();
  CHECK(CostCache::load(cache).seconds.size() == 2 + 80);
  // a user's file is neither read as costs nor replaced
  const fs::path mine = s.write("notes.json", "{\"mine\": true}\n");
  CHECK_THROWS_WITH(CostCache::load(mine), Contains("is not a cost cache"));
  CHECK_THROWS_WITH(CostCache::merge_into(mine, {{"/a", 1.0}}), Contains("is not a cost cache"));
  CHECK(slurp(mine) == "{\"mine\": true}\n");
}

TEST_CASE("resuming reads the latest record of each scenario and passes over cut-short lines",
          "[app][check][resume]") {
  Scratch s("check");
  const fs::path f = s.write(
      "results.jsonl",
      std::string(json_results_marker) + ",\"version\":1}\n"
      "{\"name\":\"a\",\"path\":\"/a\",\"pass\":true}\n"
      "{\"name\":\"b\",\"path\":\"/b\",\"pass\":true}\n"
      "{\"name\":\"b\",\"path\":\"/b\",\"pass\":false}\n"
      "{\"name\":\"c\",\"path\":\"/c\",\"pass\":false}\n"
      "{\"name\":\"c\",\"path\":\"/c\",\"pass\":true}\n"
      "{\"name\":\"d\",\"path\":\"/d\",\"pa");  // killed while writing
  CHECK(passed_in_results(f) == std::map<std::string, std::string>{{"/a", "a"}, {"/c", "c"}});
  CHECK(passed_in_results(s.dir / "none.jsonl").empty());
  const fs::path other = s.write("other.jsonl", "{\"name\":\"a\",\"path\":\"/a\",\"pass\":true}\n");
  CHECK_THROWS_WITH(passed_in_results(other), Contains("is not a JSON results file"));
}

TEST_CASE("check fails when nothing is found or the filter matches nothing", "[app][check][cli]") {
  Scratch s("check");
  scenario_dir(s, "suite/x/one", scenario_text("one", passes));
  scenario_dir(s, "suite/y/two", scenario_text("two", passes));
  fs::create_directories(s.dir / "empty");
  const Outcome none = run(s, {"check", "suite", "--filter", "^three$"});
  SHOW(none);
  CHECK(none.exit_code == 1);
  CHECK_THAT(none.err, Contains("--filter '^three$' matches none of the 2 scenarios found under suite"));
  const Outcome empty = run(s, {"check", "empty"});
  SHOW(empty);
  CHECK(empty.exit_code == 1);
  CHECK_THAT(empty.err, Contains("no scenario.toml found under empty"));
  // the filter selects by the name in the file, at any depth
  const Outcome two = run(s, {"check", "suite", "--filter", "^two$"});
  SHOW(two);
  CHECK(two.exit_code == 0);
  CHECK_THAT(two.out, Contains("1 scenarios") && Contains("check: 1 passed, 0 failed"));
}

TEST_CASE("the shards of a suite run every scenario once, and --json - prints only JSON lines",
          "[app][check][shard][cli]") {
  Scratch s("check");
  for (int i = 0; i < 7; ++i) scenario_dir(s, fmt::format("suite/g{}/p{}", i % 2, i), scenario_text(fmt::format("p{}", i), passes));
  std::multiset<std::string> seen;
  std::set<std::string> partitions;
  for (int i = 1; i <= 3; ++i) {
    const Outcome r = run(s, {"check", "suite", "--shard", fmt::format("{}/3", i), "--json", "-", "-j", "2"});
    SHOW(r);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.err, Contains(fmt::format("shard {}/3:", i)));  // the table
    const auto lines = json_lines(r.out);
    REQUIRE(!lines.empty());
    CHECK(lines[0]["glassgrind"] == "check-results");
    CHECK(lines[0]["suite"] == 7);
    partitions.insert(lines[0]["partition"].get<std::string>());
    CHECK(lines[0]["scenarios"] == lines.size() - 1);
    for (std::size_t k = 1; k < lines.size(); ++k) {
      CHECK(lines[k]["pass"] == true);
      CHECK(lines[k]["rows"] == 1);
      CHECK(lines[k]["missed"] == 0);
      seen.insert(lines[k]["name"].get<std::string>());
    }
  }
  CHECK(partitions.size() == 1);  // the three split the suite alike
  CHECK(seen == std::multiset<std::string>{"p0", "p1", "p2", "p3", "p4", "p5", "p6"});
}

TEST_CASE("a cost cache is written after the run and balances the next", "[app][check][shard][cli]") {
  Scratch s("check");
  for (int i = 0; i < 4; ++i) scenario_dir(s, fmt::format("suite/p{}", i), scenario_text(fmt::format("p{}", i), passes));
  const Outcome first = run(s, {"check", "suite", "--cost-cache", "costs.json", "--shard", "1/2"});
  SHOW(first);
  REQUIRE(first.exit_code == 0);
  CHECK_THAT(first.out, Contains("balanced by cost cache costs.json (0 of 4 known)"));
  // only the shard's own scenarios were timed
  const auto after_first = CostCache::load(s.dir / "costs.json").seconds.size();
  CHECK(after_first == 2);
  const Outcome second = run(s, {"check", "suite", "--cost-cache", "costs.json", "--cost-out", "next.json"});
  SHOW(second);
  REQUIRE(second.exit_code == 0);
  CHECK_THAT(second.out, Contains("check: 4 passed"));
  CHECK(CostCache::load(s.dir / "costs.json").seconds.size() == 2);  // read only
  CHECK(CostCache::load(s.dir / "next.json").seconds.size() == 4);   // the read entries and this run's
  s.write("mine.json", "{}\n");
  const Outcome refused = run(s, {"check", "suite", "--cost-cache", "mine.json"});
  SHOW(refused);
  CHECK(refused.exit_code == 1);
  CHECK_THAT(refused.err, Contains("mine.json is not a cost cache"));
  CHECK(slurp(s.dir / "mine.json") == "{}\n");
}

TEST_CASE("JUnit and JSON lines are written as each scenario finishes: a killed run leaves both valid",
          "[app][check][outputs][cli]") {
  Scratch s("check");
  scenario_dir(s, "suite/a-quick", scenario_text("quick", passes));
  scenario_dir(s, "suite/b-slow", scenario_text("slow", passes, true));  // the reference engine: many seconds
  RunOptions o;
  bool killed = false;
  o.while_running = [&](pid_t pid) {
    // wait for the quick one's line, then kill check and its child at once
    for (int i = 0; i < 6000 && !killed; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      const std::string jsonl = slurp(s.dir / "r.jsonl");
      if (std::count(jsonl.begin(), jsonl.end(), '\n') < 2) continue;
      if (slurp(s.dir / "r.xml").find("tests=\"1\"") == std::string::npos) continue;
      ::kill(-pid, SIGKILL);
      killed = true;
    }
  };
  const Outcome r = run(s, {"check", "suite", "-j", "2", "--junit", "r.xml", "--json", "r.jsonl"}, o);
  SHOW(r);
  REQUIRE(killed);
  CHECK(r.signal == SIGKILL);
  const auto lines = json_lines(slurp(s.dir / "r.jsonl"));
  REQUIRE(lines.size() == 2);
  CHECK(lines[1]["name"] == "quick");
  CHECK(lines[1]["status"] == "pass");
  const std::string xml = slurp(s.dir / "r.xml");
  CHECK_THAT(xml, Contains("tests=\"1\" failures=\"0\"") && Contains("name=\"quick\""));
  CHECK(xml.size() > 20);
  CHECK(xml.substr(xml.size() - 14) == "</testsuites>\n");  // a whole document
}

TEST_CASE("a scenario over --timeout fails with the limit in the table, the JUnit and the JSON",
          "[app][check][timeout][cli]") {
  // the slow one alone: on a loaded machine a quick one could take 1.5 s too
  // (test_hostile shows that the others still run)
  Scratch s("check");
  scenario_dir(s, "suite/slow", scenario_text("slow", passes, true));
  const Outcome r = run(s, {"check", "suite", "--timeout", "1.5", "--junit", "r.xml", "--json", "r.jsonl"});
  SHOW(r);
  CHECK(r.exit_code == 3);
  CHECK(r.seconds < 30);
  CHECK_THAT(r.out, Contains("timed out after 1.5 s") && Contains("check: 0 passed, 1 failed"));
  CHECK_THAT(slurp(s.dir / "r.xml"), Contains("failures=\"1\"") && Contains("timed out after 1.5 s"));
  const auto lines = json_lines(slurp(s.dir / "r.jsonl"));
  REQUIRE(lines.size() == 2);
  const auto& slow = lines[1];
  CHECK(slow["name"] == "slow");
  CHECK(slow["status"] == "timeout");
  CHECK(slow["pass"] == false);
  CHECK_THAT(slow["message"].get<std::string>(), Contains("timed out after 1.5 s"));
  CHECK(slow["seconds"].get<double>() >= 1.5);
}

TEST_CASE("a resumed check skips what passed in the recorded run and runs the rest again", "[app][check][resume][cli]") {
  Scratch s("check");
  scenario_dir(s, "suite/good", scenario_text("good", passes));
  scenario_dir(s, "suite/bad", scenario_text("bad", misses));
  const Outcome first = run(s, {"check", "suite", "--json", "r.jsonl"});
  SHOW(first);
  CHECK(first.exit_code == 3);
  CHECK_THAT(first.out, Contains("check: 1 passed, 1 failed"));
  s.write("suite/bad/scenario.toml", scenario_text("bad", passes));  // fixed
  const Outcome second = run(s, {"check", "suite", "--json", "r.jsonl", "--resume", "--junit", "r.xml"});
  SHOW(second);
  CHECK(second.exit_code == 0);
  CHECK_THAT(second.out, Contains("good") && Contains("skipped (passed before)"));
  CHECK_THAT(second.out, Contains("check: 1 passed, 0 failed, 1 skipped (passed before)"));
  CHECK_THAT(slurp(s.dir / "r.xml"), Contains("skipped=\"1\"") && Contains("<skipped message=\"passed before\"/>"));
  // the file was appended to: both runs' records, the latest deciding
  const auto lines = json_lines(slurp(s.dir / "r.jsonl"));
  CHECK(std::count_if(lines.begin(), lines.end(), [](const auto& j) { return j.contains("glassgrind"); }) == 2);
  CHECK(passed_in_results(s.dir / "r.jsonl").size() == 2);
  const Outcome third = run(s, {"check", "suite", "--json", "r.jsonl", "--resume"});
  SHOW(third);
  CHECK_THAT(third.out, Contains("check: 0 passed, 0 failed, 2 skipped (passed before)"));
  // without --json FILE there is nothing to resume from
  const Outcome bare = run(s, {"check", "suite", "--resume"});
  CHECK(bare.exit_code == 1);
  CHECK_THAT(bare.err, Contains("--resume needs --json FILE"));
}

TEST_CASE("the JSON results file replaces only its own earlier file, never a user's file or an input", "[app][check][outputs][cli]") {
  Scratch s("check");
  scenario_dir(s, "suite/good", scenario_text("good", passes));
  REQUIRE(run(s, {"check", "suite", "--json", "r.jsonl"}).exit_code == 0);
  REQUIRE(run(s, {"check", "suite", "--json", "r.jsonl"}).exit_code == 0);
  CHECK(json_lines(slurp(s.dir / "r.jsonl")).size() == 2);  // replaced, not appended
  s.write("notes.jsonl", "my notes\n");
  const Outcome user = run(s, {"check", "suite", "--json", "notes.jsonl"});
  SHOW(user);
  CHECK(user.exit_code == 1);
  CHECK_THAT(user.err, Contains("refusing to replace notes.jsonl"));
  CHECK(slurp(s.dir / "notes.jsonl") == "my notes\n");
  const Outcome input = run(s, {"check", "suite", "--json", "suite/good/part.ngc"});
  CHECK(input.exit_code == 1);
  CHECK(slurp(s.dir / "suite/good/part.ngc") == rectangle);
  const Outcome same = run(s, {"check", "suite", "--json", "x.out", "--junit", "x.out"});
  CHECK(same.exit_code == 1);
  CHECK_THAT(same.err, Contains("name the same file"));
}

TEST_CASE("a scenario the cost cache does not know is costed by its files' size, in the cache's seconds",
          "[app][check][shard]") {
  Scratch s("check");
  s.write("a/scenario.toml", std::string(100, 'a'));
  s.write("a/part.ngc", std::string(300, 'a'));  // 400 bytes
  s.write("b/scenario.toml", std::string(800, 'b'));  // 800 bytes
  const std::vector<fs::path> files{s.dir / "a/scenario.toml", s.dir / "b/scenario.toml"};
  const std::vector<std::string> keys{cost_key(files[0]), cost_key(files[1])};
  CHECK(estimated_cost(files[0]) == 400);
  std::size_t known = 99;
  CHECK(scenario_costs(keys, files, {}, known) == std::vector<double>{400, 800});  // bytes alone
  CHECK(known == 0);
  CostCache cache;
  cache.seconds[keys[0]] = 2.0;  // 400 bytes took 2 s: 800 bytes are costed 4 s
  const auto costs = scenario_costs(keys, files, cache, known);
  CHECK(known == 1);
  CHECK(costs[0] == 2.0);
  CHECK(costs[1] == Approx(4.0));
}
