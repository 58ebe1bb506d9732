// SPDX-License-Identifier: GPL-3.0-or-later
#include "check_output.hpp"

#include <glassgrind/app/files.hpp>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace glassgrind::app {

namespace fs = std::filesystem;

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') o += ' ';
        else o += c;
    }
  }
  return o;
}

/// Text that is valid UTF-8 whatever the bytes (error messages may quote them).
std::string dump(const nlohmann::ordered_json& j) {
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string status_of(const ScenarioCheck& c) {
  if (c.resumed) return "skipped";
  if (c.timed_out) return "timeout";
  if (!c.error.empty()) return "error";
  return c.pass() ? "pass" : "fail";
}

const Replaceable junit_kind{junit_marker, "JUnit report of glassgrind check"};
const Replaceable json_kind{json_results_marker, "JSON results file of glassgrind check"};

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", tm);
}

}  // namespace

std::string junit_xml(const std::vector<const ScenarioCheck*>& checks) {
  int failures = 0, skipped = 0;
  double total = 0;
  for (const ScenarioCheck* c : checks) {
    failures += c->pass() ? 0 : 1;
    skipped += c->resumed ? 1 : 0;
    total += c->wall_time_s;
  }
  std::string x = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{} tests=\"{}\" failures=\"{}\" skipped=\"{}\" time=\"{:.3f}\">\n"
      "  <testsuite name=\"scenarios\" tests=\"{}\" failures=\"{}\" skipped=\"{}\" time=\"{:.3f}\">\n",
      junit_marker, checks.size(), failures, skipped, total, checks.size(), failures, skipped, total);
  for (const ScenarioCheck* c : checks) {
    x += fmt::format("    <testcase classname=\"scenarios\" name=\"{}\" file=\"{}\" time=\"{:.3f}\"",
                     xml_escape(c->name), xml_escape(c->file.string()), c->wall_time_s);
    if (c->resumed) {
      x += ">\n      <skipped message=\"passed before\"/>\n    </testcase>\n";
      continue;
    }
    if (c->pass()) {
      x += "/>\n";
      continue;
    }
    std::string msg = c->error;
    for (const auto& r : c->rows)
      if (!r.pass) msg += fmt::format("{}{}: expected {}, got {}", msg.empty() ? "" : "\n", r.metric, r.expected, r.actual);
    x += fmt::format(">\n      <failure message=\"{}\">{}</failure>\n    </testcase>\n",
                     xml_escape(c->error.empty() ? "expectations missed" : c->error), xml_escape(msg));
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

std::string result_json_line(const ScenarioCheck& c) {
  int missed = 0;
  for (const auto& r : c.rows) missed += r.pass ? 0 : 1;
  nlohmann::ordered_json j;
  j["name"] = c.name;
  j["file"] = c.file.string();
  j["path"] = cost_key(c.file);
  j["status"] = status_of(c);
  j["pass"] = c.pass();
  j["seconds"] = std::round(c.wall_time_s * 1e4) / 1e4;
  j["cpu_seconds"] = std::round(c.cpu_time_s * 1e4) / 1e4;
  j["rows"] = c.rows.size();
  j["missed"] = missed;
  j["message"] = c.message();
  return dump(j) + "\n";
}

std::map<std::string, std::string> passed_in_results(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) return {};
  const std::string text = read_file(file, max_input_file_bytes, "the JSON results");
  if (text.compare(0, json_results_marker.size(), json_results_marker) != 0)
    throw Error(fmt::format("--resume: {} is not a JSON results file of glassgrind check (it does not begin "
                            "with {})",
                            file.string(), json_results_marker));
  std::map<std::string, std::pair<bool, std::string>> latest;  // path -> pass, name
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) end = text.size();  // a last line cut short is not parsed
    const nlohmann::json j = nlohmann::json::parse(text.substr(at, end - at), nullptr, false);
    at = end + 1;
    if (!j.is_object() || j.contains("glassgrind") || !j.contains("path") || !j["path"].is_string() ||
        !j.contains("pass") || !j["pass"].is_boolean())
      continue;
    const std::string name = j.contains("name") && j["name"].is_string() ? j["name"].get<std::string>() : "";
    latest[j["path"].get<std::string>()] = {j["pass"].get<bool>(), name};
  }
  std::map<std::string, std::string> out;
  for (const auto& [path, record] : latest)
    if (record.first) out[path] = record.second;
  return out;
}

ResultStream::ResultStream(const CheckOptions& o, std::ostream* json_stdout, const ResultsHeader& h)
    : junit_(o.junit) {
  // refuse a user's file before any output is written
  auto refuse_foreign = [](const fs::path& f, const Replaceable& kind) {
    struct stat st {};
    if (::stat(f.c_str(), &st) == 0 && S_ISREG(st.st_mode) && !file_starts_with_marker(f, kind.marker))
      throw Error(fmt::format("refusing to replace {}: it exists and is not a {} that glassgrind wrote (remove it "
                              "or choose another name)",
                              f.string(), kind.what));
  };
  if (junit_) refuse_foreign(*junit_, junit_kind);
  if (o.json && *o.json != "-") refuse_foreign(*o.json, json_kind);
  if (junit_) write_file_atomic(*junit_, junit_xml({}), junit_kind);
  if (o.json) {
    nlohmann::ordered_json head;
    head["glassgrind"] = "check-results";
    head["version"] = 1;
    head["shard"] = fmt::format("{}/{}", h.shard_index, h.shard_count);
    head["scenarios"] = h.scenarios;
    head["suite"] = h.suite;
    head["partition"] = h.partition;
    head["balanced_by"] = h.balanced_by;
    head["resume"] = h.resume;
    head["started"] = utc_now();
    const std::string line = dump(head) + "\n";
    if (*o.json == "-") {
      if (!json_stdout) throw Error("--json -: no standard output to write to");
      json_out_ = json_stdout;
      *json_out_ << line << std::flush;
    } else {
      json_file_ = o.json;
      std::error_code ec;
      const bool append = o.resume && fs::exists(fs::symlink_status(*o.json, ec));
      if (append && !file_starts_with_marker(*o.json, json_results_marker))
        throw Error(fmt::format("refusing to append to {}: it is not a {} (remove it or choose another name)",
                                o.json->string(), json_kind.what));
      // a new file, or an earlier one of its kind replaced, holding the header
      if (!append) write_file_atomic(*o.json, line, json_kind);
      json_fd_ = ::open(o.json->c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
      if (json_fd_ < 0) throw Error(fmt::format("cannot write {}: {}", o.json->string(), std::strerror(errno)));
      struct stat st {};
      if (append && ::fstat(json_fd_, &st) == 0 && st.st_size > 0) {
        // a run killed in the middle of a line: start on a line of our own
        char last = '\n';
        const int rd = ::open(o.json->c_str(), O_RDONLY | O_CLOEXEC);
        if (rd >= 0) {
          if (::pread(rd, &last, 1, st.st_size - 1) != 1) last = '\n';
          ::close(rd);
        }
        if (last != '\n') write_json("\n");
      }
      if (append) write_json(line);
      if (!error_.empty()) throw Error(error_);
    }
  }
  if (junit_) writer_ = std::thread([this] { junit_loop(); });
}

ResultStream::~ResultStream() {
  {
    std::lock_guard lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();
  if (json_fd_ >= 0) ::close(json_fd_);
}

void ResultStream::write_json(const std::string& line) {
  if (json_out_) {
    *json_out_ << line << std::flush;
    return;
  }
  if (json_fd_ < 0) return;
  // one write() per line on an O_APPEND file: a reader, or a run killed now,
  // sees whole lines (a short write, on a full disk, ends the file's records)
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(json_fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (error_.empty()) error_ = fmt::format("cannot write {}: {}", json_file_->string(), std::strerror(errno));
      ::close(json_fd_);
      json_fd_ = -1;
      return;
    }
    done += static_cast<std::size_t>(n);
  }
}

void ResultStream::add(std::size_t index, const ScenarioCheck& c) {
  std::lock_guard lock(m_);
  // an output that is an input of this scenario (a part program, say) is
  // left alone from now on
  for (auto* out : {&junit_, &json_file_}) {
    if (!*out) continue;
    try {
      refuse_to_overwrite(**out, c.inputs);
    } catch (const Error& e) {
      if (error_.empty()) error_ = e.what();
      if (out == &json_file_ && json_fd_ >= 0) {
        ::close(json_fd_);
        json_fd_ = -1;
      }
      out->reset();
    }
  }
  done_[index] = c;
  write_json(result_json_line(c));
  ++version_;
  cv_.notify_one();
}

void ResultStream::junit_loop() {
  std::unique_lock lock(m_);
  for (;;) {
    cv_.wait(lock, [&] { return stop_ || version_ != written_; });
    if (version_ == written_ && stop_) return;
    if (!junit_) {
      written_ = version_;
      continue;
    }
    const std::uint64_t v = version_;
    const fs::path file = *junit_;
    std::vector<const ScenarioCheck*> checks;
    for (const auto& [i, c] : done_) checks.push_back(&c);
    // add() may insert while the file is written, never erase: the map's
    // nodes stay put, but formatting reads them, so it runs under the lock;
    // only the write to disk (the slow part) runs without it
    const std::string xml = junit_xml(checks);
    lock.unlock();
    std::string failed;
    try {
      write_file_atomic(file, xml, junit_kind);
    } catch (const Error& e) {
      failed = e.what();
    }
    lock.lock();
    if (!failed.empty()) {
      if (error_.empty()) error_ = failed;
      junit_.reset();
    }
    written_ = v;
  }
}

void ResultStream::finish() {
  {
    std::lock_guard lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  if (writer_.joinable()) writer_.join();
  if (json_fd_ >= 0) {
    ::close(json_fd_);
    json_fd_ = -1;
  }
  if (!error_.empty()) throw Error(error_);
}

}  // namespace glassgrind::app
