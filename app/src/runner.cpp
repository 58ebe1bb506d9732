// SPDX-License-Identifier: GPL-3.0-or-later
// A scenario's run and its report folder. The strategies are planned in
// turn (cheap) and simulated in parallel, one thread a strategy up to the
// cores there are: sim::run keeps no shared mutable state (no non-const
// statics in sim/ or removal/, CGAL built with CGAL_HAS_THREADS), so every
// result is bit-identical to a sequential run and is kept in strategy order.
// The report folder's tables are formatted and compressed one thread a run
// while the pages are drawn; report.json goes last, with what the tables
// turned out to hold.
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report_html.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/planner/dxf.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/render/report.hpp>

#include "parallel.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <fstream>
#include <future>
#include <limits>
#include <mutex>
#include <optional>
#include <sys/resource.h>

namespace glassgrind::app {

namespace fs = std::filesystem;

namespace {
std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}
}  // namespace

std::vector<fs::path> scenario_inputs(const Scenario& sc) {
  std::vector<fs::path> inputs{sc.file, sc.part_program};
  if (sc.blank_program) inputs.push_back(*sc.blank_program);
  inputs.insert(inputs.end(), sc.profiles.begin(), sc.profiles.end());
  return inputs;
}

std::string_view to_string(PartFormat f) {
  switch (f) {
    case PartFormat::by_extension: return "auto";
    case PartFormat::gcode: return "gcode";
    case PartFormat::dxf: return "dxf";
  }
  return "auto";
}

PartFormat parse_part_format(std::string_view text) {
  for (PartFormat f : {PartFormat::by_extension, PartFormat::gcode, PartFormat::dxf})
    if (to_string(f) == text) return f;
  throw Error(fmt::format("unknown part format '{}': expected auto, gcode or dxf", text));
}

namespace {

Part part_of(planner::GcodeProgram&& prog) {
  return {std::move(prog.contour), std::move(prog.contours), std::move(prog.notes)};
}
Part part_of(planner::DxfDrawing&& dxf) {
  return {std::move(dxf.contour), std::move(dxf.contours), std::move(dxf.notes)};
}

planner::DxfOptions dxf_options(const std::string& layer, int contour_index) {
  planner::DxfOptions o;
  o.layer = layer;
  o.contour_index = contour_index;
  return o;
}

}  // namespace

Part read_part(const fs::path& file, const std::string& layer, int contour_index,
               PartFormat format) {
  if (format == PartFormat::by_extension) {
    const std::string ext = lower_extension(file);
    if (std::find(std::begin(gcode_extensions), std::end(gcode_extensions), ext) !=
        std::end(gcode_extensions)) {
      format = PartFormat::gcode;
    } else if (ext == ".dxf") {
      format = PartFormat::dxf;
    } else {
      throw Error(fmt::format("cannot read '{}': part programs are .ngc, .nc, .cnc, .iso, .tap, "
                              ".gcode or .dxf files (any letter case); for another name give the "
                              "format (gcode or dxf)",
                              ext.empty() ? "(no extension)" : ext),
                  {file.string(), 0, 0});
    }
  }
  if (format == PartFormat::gcode) return part_of(planner::read_gcode_file(file));
  return part_of(planner::read_dxf_file(file, dxf_options(layer, contour_index)));
}

planner::ToolPath plan_part(const Part& part, const planner::PlanParams& params) {
  if (part.contours.size() > 1) return planner::plan_contours(part.contours, params);
  return planner::plan(part.contour, params);
}

Part read_part_text(std::string_view text, const std::string& name, PartFormat format) {
  if (format == PartFormat::by_extension)
    throw Error(fmt::format("{}: a part program read from memory needs its format (gcode or dxf)",
                            name));
  if (format == PartFormat::gcode) return part_of(planner::read_gcode(text, name));
  return part_of(planner::read_dxf(text, name, dxf_options({}, -1)));
}

namespace {

/// Memory a simulated cycle takes, all told (bytes): its samples and metrics
/// (~300 bytes; every strategy's are held at once, as they run in parallel)
/// and its compressed tables (~60 bytes; their text is streamed, never held).
/// Measured on the curtain wall: 258 MB peak for 367,566 cycles over three
/// strategies, pages included, of which ~70 MB is the program (278 MB when
/// the report text was held whole); rounded up.
constexpr double bytes_per_cycle = 1000.0;
/// Share of the available memory a run may plan to use.
constexpr double usable_memory_fraction = 0.8;

/// MemAvailable of /proc/meminfo (bytes), or infinity where it is unknown;
/// the address-space limit (ulimit -v) if that is lower.
double available_memory_bytes() {
  double avail = std::numeric_limits<double>::infinity();
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") avail = kib * 1024.0;
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    avail = std::min(avail, static_cast<double>(rl.rlim_cur));
  return avail;
}

}  // namespace

namespace {

/// Thrown by the progress hook of a run whose result will not be used
/// (a strategy before it failed); never reported.
struct Abandoned {};

/// Which runs have finished, for the threads that wait to encode their tables.
class RunsDone {
 public:
  explicit RunsDone(std::size_t n) : state_(n, State::running) {}
  /// Marks run i finished when it goes out of scope: done, or failed if an
  /// exception is leaving the scope.
  class Mark {
   public:
    Mark(RunsDone& d, std::size_t i) : d_(d), i_(i), exceptions_(std::uncaught_exceptions()) {}
    Mark(const Mark&) = delete;
    Mark& operator=(const Mark&) = delete;
    ~Mark() { d_.set(i_, std::uncaught_exceptions() > exceptions_ ? State::failed : State::done); }

   private:
    RunsDone& d_;
    std::size_t i_;
    int exceptions_;
  };
  /// Waits until run i has finished; true if it succeeded.
  bool wait(std::size_t i) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return state_[i] != State::running; });
    return state_[i] == State::done;
  }

 private:
  enum class State { running, done, failed };
  void set(std::size_t i, State s) {
    {
      const std::lock_guard lock(mutex_);
      state_[i] = s;
    }
    changed_.notify_all();
  }
  std::vector<State> state_;
  std::mutex mutex_;
  std::condition_variable changed_;
};

/// The progress of runs going on at once, as one bar: the mean of their
/// fractions, labelled with the strategies still running. Thread-safe; the
/// caller's callback is called under a lock, one call at a time, with a
/// fraction that never goes down.
class CombinedProgress {
 public:
  CombinedProgress(const std::vector<std::string>& names, const Progress& progress)
      : names_(names), fraction_(names.size(), 0.0), running_(names.size(), false), progress_(progress) {}
  /// Run i has done fraction f of its samples.
  void report(std::size_t i, double f) {
    if (!progress_) return;
    const std::lock_guard lock(mutex_);
    fraction_[i] = std::max(fraction_[i], f);
    running_[i] = true;
    call();
  }
  /// Run i is done.
  void finish(std::size_t i) {
    if (!progress_) return;
    const std::lock_guard lock(mutex_);
    fraction_[i] = 1.0;
    running_[i] = false;
    call();
  }

 private:
  void call() {
    double sum = 0.0;
    std::string what;
    for (std::size_t k = 0; k < names_.size(); ++k) {
      sum += fraction_[k];
      if (running_[k]) what += (what.empty() ? "" : ", ") + names_[k];
    }
    progress_(sum / static_cast<double>(names_.size()), what.empty() ? "done" : what);
  }

  std::vector<std::string> names_;
  std::vector<double> fraction_;
  std::vector<bool> running_;
  const Progress& progress_;
  std::mutex mutex_;
};

/// The tables of run i, formatted and compressed.
EncodedTables encode_run_tables(const std::vector<NamedRun>& runs, std::size_t i, const SampleSelection& samples) {
  EncodedTables t;
  t.selection = samples;
  t.samples = samples_file(runs, i, samples);
  t.deviation = deviation_file(runs, i);
  return t;
}

}  // namespace

void refuse_if_too_large(const std::vector<planner::ToolPath>& paths, const Scenario& sc) {
  double cycles = 0.0;
  for (const auto& p : paths) cycles += p.duration_s() / p.params.machine.period_s + 2.0;
  const double need = cycles * bytes_per_cycle;
  const double have = usable_memory_fraction * available_memory_bytes();
  if (need > have)
    throw Error(fmt::format("this run would need about {:.1f} GB of memory ({:.0f} interpolation cycles over {} "
                            "strategies at ~{:.0f} bytes each), more than the {:.1f} GB available: lengthen "
                            "machine.period_s or simulate fewer strategies",
                            need / 1e9, cycles, paths.size(), bytes_per_cycle, have / 1e9),
                {sc.file.string(), 0, 0});
}

ScenarioResult run_scenario(const Scenario& sc, const Progress& progress,
                            const std::optional<SampleSelection>& encode_tables) {
  if (encode_tables) encode_tables->validate();
  const auto t0 = std::chrono::steady_clock::now();
  ScenarioResult out;
  out.scenario = sc;
  Part part = read_part(sc.part_program, sc.dxf_layer, sc.dxf_contour_index, sc.part_format);
  out.notes = part.notes;
  sim::RunOptions ro;
  ro.engine = sc.engine;
  ro.with_removal = sc.with_removal;
  ro.servo = sc.servo;
  if (sc.blank_program) ro.blank = read_part(*sc.blank_program).contour;
  std::vector<planner::ToolPath> paths;
  for (const planner::Strategy strategy : sc.strategies) {
    planner::PlanParams params = sc.params;
    params.planner.strategy = strategy;
    paths.push_back(plan_part(part, params));
  }
  refuse_if_too_large(paths, sc);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const planner::ToolPath& path = paths[i];
    const double period_s = path.params.machine.period_s;
    const std::string name(planner::to_string(sc.strategies[i]));
    names.push_back(name);
    // moves shorter than one interpolation cycle are stepped over: say so
    std::size_t short_moves = 0;
    double shortest_s = std::numeric_limits<double>::infinity();
    for (const auto& m : path.moves) {
      const double t = m.profile.duration_s();
      if (t < period_s) {
        ++short_moves;
        shortest_s = std::min(shortest_s, t);
      }
    }
    if (short_moves > 0)
      out.notes.push_back(fmt::format(
          "{}: {} of {} moves take less than one interpolation period T_s = {} s (shortest {:.4f} s): the "
          "interpolator steps over them, so the sampled kinematics and removal miss their detail",
          name, short_moves, path.moves.size(), period_s, shortest_s));
  }
  // each thread fills its own run (and tables); the vectors are not resized meanwhile
  const std::size_t n = paths.size();
  out.runs.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.runs[i].name = names[i];
  if (encode_tables) out.tables.resize(n);
  CombinedProgress combined(names, progress);
  // Tasks 0..n-1 simulate, tasks n..2n-1 encode the tables of run k - n: they
  // are handed out in order, so every simulation has started before the first
  // encoding, and whichever thread is free encodes a finished run while the
  // longest simulation still goes on.
  RunsDone done(n);
  detail::parallel_for(encode_tables ? 2 * n : n, [&](std::size_t k, const detail::ParallelStop& stop) {
    if (k >= n) {
      const std::size_t i = k - n;
      if (done.wait(i)) out.tables[i] = encode_run_tables(out.runs, i, *encode_tables);
      return;  // else the run failed, and its error is the one thrown
    }
    const RunsDone::Mark mark(done, k);
    sim::RunOptions o = ro;
    // also the way to stop a run whose result a failed one makes useless
    o.progress = [&, k](double f) {
      if (stop()) throw Abandoned{};
      combined.report(k, f);
    };
    combined.report(k, 0.0);
    out.runs[k].result = sim::run(paths[k], o);
    combined.finish(k);
  });
  if (progress) progress(1.0, "done");
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ReportMeta meta;
  meta.scenario = sc.name;
  meta.part_program = sc.part_program.filename().string();
  meta.notes = out.notes;
  meta.wall_time_s = out.wall_time_s;
  out.report = report_json(meta, out.runs);
  return out;
}

namespace {

std::vector<render::Expectation> to_render(const std::vector<CheckRow>& rows) {
  std::vector<render::Expectation> out;
  // built in place: GCC 12 sees a copied local as maybe-uninitialized under -O3
  for (const auto& r : rows) out.push_back({r.metric, std::strtod(r.actual.c_str(), nullptr), r.expected, r.pass});
  return out;
}

/// The pages drawn from the per-cycle samples: a report without samples
/// (--samples none) cannot render them again.
constexpr render::PageKind pages_of_samples[] = {render::PageKind::corners, render::PageKind::kinematics,
                                                 render::PageKind::depth, render::PageKind::summary};

/// The options of the pages; with_samples false leaves out those drawn from
/// the samples.
render::ReportOptions page_options(const std::string& scenario, const std::vector<CheckRow>& rows,
                                   bool with_samples) {
  render::ReportOptions ro;
  ro.scenario_name = scenario;
  ro.expectations = to_render(rows);
  if (!with_samples)
    for (render::PageKind k : pages_of_samples) ro.pages.erase(std::remove(ro.pages.begin(), ro.pages.end(), k), ro.pages.end());
  return ro;
}

/// Writes the pages of the runs (compare.png too with several).
void write_pages(const std::vector<NamedRun>& runs, const std::string& scenario,
                 const std::vector<CheckRow>& rows, const fs::path& dir) {
  const render::ReportOptions ro = page_options(scenario, rows, true);
  // compare.png on its own thread while render_report draws the others
  std::vector<render::StrategyRun> sr;  // before the future, which waits for the thread in its destructor
  std::future<void> compare;
  if (runs.size() > 1) {
    for (const auto& r : runs) sr.push_back({r.name, &r.result});
    compare = std::async(std::launch::async, [&] { render::write_compare_page(sr, ro, dir); });
  }
  render::render_report(runs.front().result, ro, dir);
  if (compare.valid()) compare.get();
}

/// The expectation rows of a report load_report accepted (it checked their fields).
std::vector<CheckRow> rows_of(const nlohmann::json& doc) {
  return doc.contains("expectations") ? doc["expectations"].get<std::vector<CheckRow>>() : std::vector<CheckRow>{};
}

/// What report.json records of a table: all but its bytes.
DataFile record_of(const DataFile& f) { return {f.name, {}, f.rows, f.csv_bytes}; }

/// Writes the tables (result.tables[i] if they hold this selection, else
/// encoded now) and the wheel program of run i; returns the tables without
/// their bytes, for report.json.
EncodedTables write_run_files(const ScenarioResult& result, std::size_t i, const SampleSelection& samples,
                              const fs::path& out) {
  const auto& r = result.runs[i];
  const bool have = i < result.tables.size() && result.tables[i].selection.mode == samples.mode &&
                    result.tables[i].selection.stride() == samples.stride();
  std::optional<EncodedTables> fresh;
  if (!have) fresh = encode_run_tables(result.runs, i, samples);
  const EncodedTables& src = have ? result.tables[i] : *fresh;
  EncodedTables t;
  t.selection = src.selection;
  if (src.samples) {
    write_file_atomic(out / src.samples->name, src.samples->bytes);
    t.samples = record_of(*src.samples);
  }
  write_file_atomic(out / src.deviation.name, src.deviation.bytes);
  t.deviation = record_of(src.deviation);
  planner::WriteOptions wo;
  wo.source = result.scenario.part_program.filename().string();
  write_file_atomic(out / (i == 0 ? std::string("wheel.ngc") : fmt::format("wheel-{}.ngc", r.name)),
                    planner::write_gcode(r.result.path, wo));
  return t;
}

}  // namespace

nlohmann::json report_document(const ScenarioResult& result, const std::vector<CheckRow>& rows) {
  nlohmann::json doc = result.report;
  doc["expectations"] = rows;
  return doc;
}

void write_report(const ScenarioResult& result, const fs::path& dir, bool pages, const std::vector<CheckRow>& rows,
                  const SampleSelection& samples) {
  samples.validate();
  refuse_to_overwrite(dir, scenario_inputs(result.scenario));
  StagedDir staged(dir, report_folder_kind());
  const fs::path& out = staged.path();
  const std::size_t n = result.runs.size();
  std::vector<EncodedTables> tables(n);
  {
    // the tables on their own threads while this one draws the pages (the
    // future waits in its destructor should the pages throw)
    auto written = std::async(std::launch::async, [&] {
      detail::parallel_for(n, [&](std::size_t i, const detail::ParallelStop&) {
        tables[i] = write_run_files(result, i, samples, out);
      });
    });
    if (pages && n > 0) write_pages(result.runs, result.scenario.name, rows, out);
    written.get();
  }
  nlohmann::json doc = report_document(result, rows);
  for (std::size_t i = 0; i < n; ++i)
    doc["runs"][result.runs[i].name]["files"] = files_json(tables[i].samples, tables[i].deviation, samples);
  write_report_html(doc, out, out);
  write_file_atomic(out / "report.json", doc.dump(2) + "\n");
  staged.commit();
}

bool is_report_folder(const fs::path& dir) {
  try {
    const nlohmann::json doc = nlohmann::json::parse(read_file(dir / "report.json"), nullptr, false);
    return doc.is_object() && doc.value("schema", std::string()) == report_schema_name;
  } catch (const std::exception&) {
    return false;
  }
}

FolderKind report_folder_kind() { return {"glassgrind report folder", is_report_folder}; }

namespace {
/// A folder holding only pages that render writes (and its report.html).
bool is_pages_folder(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const bool own = is_page_file_name(name) ||
                     (name == render::report_html_file_name && file_starts_with_marker(e.path(), render::report_html_marker));
    if (!e.is_regular_file(ec) || e.is_symlink(ec) || !own) return false;
  }
  return !ec;
}
}  // namespace

std::vector<std::string> render_report_dir(const fs::path& report_dir, const fs::path& out_dir) {
  // The primary run's pages are drawn (into memory) as soon as its tables are
  // read, while the other runs' are still being read; nothing is written
  // before the whole report has been read and the folder checked.
  auto has_samples = [](const SampleSelection& s) { return s.mode != SampleSelection::Mode::none; };
  std::vector<render::EncodedPage> pages;
  const LoadedReport rep = load_report(report_dir, [&](const LoadedReport& partial, std::size_t i) {
    if (i != 0) return;
    pages = render::encode_report(partial.runs[0].result,
                                  page_options(partial.json.value("scenario", std::string()), rows_of(partial.json),
                                               has_samples(partial.samples[0])));
  });
  if (rep.runs.empty()) throw Error("the report holds no runs", {(report_dir / "report.json").string(), 0, 0});
  check_replaceable_folder(out_dir, {"folder of glassgrind pages",
                                     [](const fs::path& d) { return is_report_folder(d) || is_pages_folder(d); }});
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", out_dir.string(), ec.message()));
  const bool with_samples = std::all_of(rep.samples.begin(), rep.samples.end(), has_samples);
  std::vector<std::string> notes;
  if (!has_samples(rep.samples[0]))
    notes.push_back(fmt::format("{} holds no samples (written with --samples none): corner-NN.png, kinematics.png, "
                                "depth.png, servo.png, summary.png and compare.png are drawn from them and were not "
                                "rendered",
                                (report_dir / "report.json").string()));
  else if (!with_samples)
    notes.push_back("a strategy's samples were not written: compare.png is drawn from them and was not rendered");
  for (std::size_t i = 0; i < rep.samples.size(); ++i)
    if (rep.samples[i].mode == SampleSelection::Mode::every)
      notes.push_back(fmt::format("{}: the samples hold one cycle in {} (and the last); the pages are drawn from those",
                                  rep.runs[i].name, rep.samples[i].every));
  if (rep.runs.size() > 1 && with_samples) {
    std::vector<render::StrategyRun> sr;
    for (const auto& r : rep.runs) sr.push_back({r.name, &r.result});
    pages.push_back(render::encode_compare_page(
        sr, page_options(rep.json.value("scenario", std::string()), rows_of(rep.json), true)));
  }
  render::write_pages(pages, out_dir);
  std::vector<std::string> redrawn;
  for (const auto& p : pages) redrawn.push_back(p.file_name);
  write_report_html(rep.json, out_dir, report_dir, redrawn);
  return notes;
}

}  // namespace glassgrind::app
