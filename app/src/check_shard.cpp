// SPDX-License-Identifier: GPL-3.0-or-later
// check's shards: the cost of each scenario (its seconds in the last run, kept
// in a small cache file, else an estimate from its files' size) and the
// longest-processing-time-first split of the suite by those costs.
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/files.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <numeric>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace glassgrind::app {

namespace fs = std::filesystem;

namespace {

/// Entries of a scenario's folder looked at for its estimated cost.
constexpr int max_estimate_entries = 256;

CostCache parse_cache(const std::string& text, const fs::path& file) {
  CostCache c;
  if (text.empty()) return c;  // created by a concurrent merge_into a moment ago
  const std::string what = "a cost cache of glassgrind check";
  if (text.compare(0, cost_cache_marker.size(), cost_cache_marker) != 0)
    throw Error(fmt::format("{} is not {} (it does not begin with {}): choose another --cost-cache file",
                            file.string(), what, cost_cache_marker));
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("seconds") || !j["seconds"].is_object())
    throw Error(fmt::format("{}: a cost cache must be a JSON object with a \"seconds\" object (remove the file "
                            "and a run writes a new one)",
                            file.string()));
  for (const auto& [key, v] : j["seconds"].items())
    if (v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() >= 0) c.seconds[key] = v.get<double>();
  return c;
}

std::string cache_text(const std::map<std::string, double>& seconds) {
  std::string t = std::string(cost_cache_marker) + ",\"version\":1,\"seconds\":{";
  bool first = true;
  for (const auto& [key, s] : seconds) {
    t += fmt::format("{}\n  {}: {}", first ? "" : ",", nlohmann::json(key).dump(), s);
    first = false;
  }
  return t + "\n}}\n";
}

/// An exclusive flock on the cache file that is at `file` now (a merge by
/// another process renames a new file into place: the lock is then retaken
/// on that one). Creates an empty file if there is none.
class CacheLock {
 public:
  explicit CacheLock(const fs::path& file) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd_ < 0) throw Error(fmt::format("cannot open the cost cache {}: {}", file.string(), std::strerror(errno)));
      while (::flock(fd_, LOCK_EX) != 0)
        if (errno != EINTR)
          throw Error(fmt::format("cannot lock the cost cache {}: {}", file.string(), std::strerror(errno)));
      struct stat held {}, now {};
      if (::fstat(fd_, &held) == 0 && ::stat(file.c_str(), &now) == 0 && held.st_dev == now.st_dev &&
          held.st_ino == now.st_ino)
        return;
      ::close(fd_);
      fd_ = -1;
    }
    throw Error(fmt::format("cannot lock the cost cache {}: it is replaced again and again", file.string()));
  }
  CacheLock(const CacheLock&) = delete;
  CacheLock& operator=(const CacheLock&) = delete;
  ~CacheLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }

 private:
  int fd_ = -1;
};

}  // namespace

CostCache CostCache::load(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) return {};
  return parse_cache(read_file(file, max_input_file_bytes, "the cost cache"), file);
}

void CostCache::merge_into(const fs::path& file, const std::map<std::string, double>& seconds) {
  if (file.empty()) throw Error("the cost cache needs a file name: an empty one was given");
  const CacheLock lock(file);
  CostCache merged = parse_cache(read_file(file, max_input_file_bytes, "the cost cache"), file);
  for (const auto& [key, s] : seconds) merged.seconds[key] = s;
  Replaceable ours;
  ours.any_regular_file = true;  // checked above to be a cost cache (or empty), under the lock
  write_file_atomic(file, cache_text(merged.seconds), ours);
}

std::string cost_key(const fs::path& scenario) {
  std::error_code ec;
  const fs::path a = fs::absolute(scenario, ec);
  return (ec ? scenario : a).lexically_normal().string();
}

double estimated_cost(const fs::path& scenario) {
  std::error_code ec;
  if (scenario.filename() != "scenario.toml") {  // a file given by itself: its own size
    const auto n = fs::file_size(scenario, ec);
    return ec ? 0.0 : static_cast<double>(n);
  }
  double bytes = 0;
  int seen = 0;
  const fs::path dir = scenario.has_parent_path() ? scenario.parent_path() : fs::path(".");
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end && seen < max_estimate_entries; it.increment(ec), ++seen) {
    std::error_code e;
    if (!it->is_regular_file(e)) continue;
    const auto n = it->file_size(e);
    if (!e) bytes += static_cast<double>(n);
  }
  return bytes;
}

std::vector<double> scenario_costs(const std::vector<std::string>& keys, const std::vector<fs::path>& files,
                                   const CostCache& cache, std::size_t& known) {
  std::vector<double> costs(files.size(), 0.0), bytes(files.size(), 0.0);
  std::vector<bool> have(files.size(), false);
  known = 0;
  for (std::size_t i = 0; i < files.size(); ++i)
    if (const auto it = cache.seconds.find(keys[i]); it != cache.seconds.end()) {
      costs[i] = it->second;
      have[i] = true;
      ++known;
    }
  if (known == files.size()) return costs;
  double known_s = 0, known_bytes = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    bytes[i] = estimated_cost(files[i]);
    if (have[i]) known_s += costs[i], known_bytes += bytes[i];
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (have[i]) continue;
    if (known == 0) costs[i] = bytes[i];
    else if (known_bytes > 0) costs[i] = bytes[i] * known_s / known_bytes;
    else costs[i] = known_s / static_cast<double>(known);
  }
  return costs;
}

std::vector<int> assign_shards(const std::vector<double>& costs, int shard_count) {
  if (shard_count < 1) throw Error(fmt::format("a suite needs at least one shard, got {}", shard_count));
  std::vector<std::size_t> order(costs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto cost = [&](std::size_t i) { return std::isfinite(costs[i]) && costs[i] > 0 ? costs[i] : 0.0; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  std::vector<double> load(static_cast<std::size_t>(shard_count), 0.0);
  std::vector<std::size_t> count(load.size(), 0);
  std::vector<int> shard(costs.size(), 0);
  for (const std::size_t i : order) {
    // the least loaded shard; among equal loads the one with fewer items (zero
    // costs spread out), then the lowest
    std::size_t best = 0;
    for (std::size_t s = 1; s < load.size(); ++s)
      if (load[s] < load[best] || (load[s] == load[best] && count[s] < count[best])) best = s;
    shard[i] = static_cast<int>(best);
    load[best] += cost(i);
    ++count[best];
  }
  return shard;
}

std::string partition_digest(const std::vector<std::string>& keys, const std::vector<int>& shards) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bit
  auto mix = [&](std::string_view s) {
    for (const char c : s) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ull;
    }
  };
  for (std::size_t i = 0; i < keys.size() && i < shards.size(); ++i) {
    mix(keys[i]);
    mix(fmt::format("\n{}\n", shards[i]));
  }
  return fmt::format("{:016x}", h);
}

}  // namespace glassgrind::app
