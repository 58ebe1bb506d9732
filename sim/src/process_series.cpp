// SPDX-License-Identifier: GPL-3.0-or-later
// Design note. Each cycle's inputs come from the sample and its move: the
// centre speed, the move's curvature signed towards the part (part_ccw: the
// part lies left of the travel), and, on a move of role edge, the work's
// curvature at the contact, κ/(1 − κ R_T) for a centre path offset by R_T
// from the part's element. On the corner transitions and the lead-in/out the
// wheel cuts raw stock whose edge is no offset of the path; the work is then
// taken as flat (d_e = d_s) for l_g and h_m, which docs/process.md states.
#include <glassgrind/sim/process.hpp>

#include <algorithm>
#include <cstddef>

namespace glassgrind::sim {

namespace {

bool on_pass(planner::Phase p) { return p != planner::Phase::lead_in && p != planner::Phase::lead_out; }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

bool is_pass_cycle(const Samples& s, std::size_t i) {
  return i < s.phase.size() && on_pass(s.phase[i]) && (i == 0 || on_pass(s.phase[i - 1]));
}

bool is_edge_cycle(const RunResult& run, std::size_t i) {
  const Samples& s = run.samples;
  if (!is_pass_cycle(s, i) || i >= run.metrics.size() || !(run.metrics[i].removed_area_mm2 > 0)) return false;
  const auto move = static_cast<std::size_t>(s.move[i]);
  return move < run.path.moves.size() && run.path.moves[move].role == planner::MoveRole::edge &&
         (i == 0 || s.move[i - 1] == s.move[i]);
}

ProcessSeries process_series(const RunResult& run) {
  ProcessSeries out;
  const planner::PlanParams& p = run.path.params;
  out.model = p.grinding.enabled();
  out.wheel_speed_m_per_s = p.grinding.wheel_speed_for(p.wheel.radius_mm);
  const Samples& s = run.samples;
  if (run.metrics.size() != s.size()) return out;
  process::ProcessSetup setup{p.wheel.radius_mm, p.process.glass_thickness_mm, p.grinding};
  const double side = run.path.part_ccw ? 1.0 : -1.0;
  out.cycles.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    process::CycleInput in;
    in.centre_speed_mm_per_s = s.speed_mm_per_s[i];
    in.a_e_mm = run.metrics[i].a_e_mm;
    in.removed_area_mm2 = i == 0 ? 0.0 : run.metrics[i].removed_area_mm2;  // the first call places the wheel
    in.period_s = i > 0 ? s.t_s[i] - s.t_s[i - 1] : p.machine.period_s;
    const auto move = static_cast<std::size_t>(s.move[i]);
    if (move < run.path.moves.size()) {
      const planner::Move& m = run.path.moves[move];
      const double kappa = side * m.seg.curvature_per_mm();
      in.centre_curvature_toward_work_per_mm = kappa;
      const double denominator = 1.0 - kappa * p.wheel.radius_mm;
      if (m.role == planner::MoveRole::edge && denominator > 0.0) in.work_curvature_per_mm = kappa / denominator;
    }
    out.cycles.push_back(process::cycle_quantities(in, setup));
  }
  return out;
}

std::vector<CornerLoad> corner_loads(const RunResult& run, const ProcessSeries& series) {
  std::vector<CornerLoad> out;
  const Samples& s = run.samples;
  if (series.cycles.size() != s.size()) return out;
  std::vector<double> f_n(s.size()), h_m(s.size()), q_w(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    f_n[i] = series.cycles[i].normal_force_n;
    h_m[i] = series.cycles[i].chip_thickness_max_um;
    q_w[i] = series.cycles[i].q_w_mm2_per_s;
  }
  const double period = run.path.params.machine.period_s;
  // the median of values over the edge cycles of move m (0 if none)
  auto steady_on = [&](const std::vector<double>& values, int m) {
    std::vector<double> v;
    if (m < 0 || m >= static_cast<int>(run.path.moves.size())) return 0.0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.move[i] == m && is_edge_cycle(run, i)) v.push_back(values[i]);
    return median(std::move(v));
  };
  for (std::size_t c = 0; c < run.path.corners.size(); ++c) {
    std::size_t first = s.size(), last = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.corner[i] == static_cast<int>(c)) first = std::min(first, i), last = std::max(last, i);
    if (first > last) continue;
    const planner::CornerRecord& rec = run.path.corners[c];
    auto steady = [&](const std::vector<double>& values) {
      return std::max(steady_on(values, rec.first_move - 1), steady_on(values, rec.last_move + 1));
    };
    CornerLoad l;
    l.corner = static_cast<int>(c);
    l.first_sample = first;
    l.last_sample = last;
    l.normal_force_n = process::window_stats(f_n, first, last, period, steady(f_n));
    l.chip_thickness_max_um = process::window_stats(h_m, first, last, period, steady(h_m));
    l.q_w_mm2_per_s = process::window_stats(q_w, first, last, period, steady(q_w));
    for (std::size_t i = first; i <= last; ++i) {
      l.peak_power_w = std::max(l.peak_power_w, series.cycles[i].power_w);
      l.chipping_cycles += series.cycles[i].chipping ? 1 : 0;
    }
    out.push_back(l);
  }
  return out;
}

ProcessSummary process_summary(const RunResult& run, const ProcessSeries& series,
                               const std::vector<CornerLoad>& corners) {
  ProcessSummary out;
  if (series.cycles.size() != run.samples.size()) return out;
  std::vector<double> v_w, q_w, l_g, h_eq, h_m, power, f_t, f_n;
  for (std::size_t i = 0; i < series.cycles.size(); ++i) {
    if (!is_pass_cycle(run.samples, i)) continue;
    const process::CycleQuantities& q = series.cycles[i];
    out.max_q_w_mm2_per_s = std::max(out.max_q_w_mm2_per_s, q.q_w_mm2_per_s);
    out.max_chip_thickness_eq_um = std::max(out.max_chip_thickness_eq_um, q.chip_thickness_eq_um);
    out.max_chip_thickness_max_um = std::max(out.max_chip_thickness_max_um, q.chip_thickness_max_um);
    out.max_power_w = std::max(out.max_power_w, q.power_w);
    out.max_tangential_force_n = std::max(out.max_tangential_force_n, q.tangential_force_n);
    out.max_normal_force_n = std::max(out.max_normal_force_n, q.normal_force_n);
    out.chipping_cycles += q.chipping ? 1 : 0;
    if (!is_edge_cycle(run, i)) continue;
    v_w.push_back(q.v_w_mm_per_s);
    q_w.push_back(q.q_w_mm2_per_s);
    l_g.push_back(q.contact_length_mm);
    h_eq.push_back(q.chip_thickness_eq_um);
    h_m.push_back(q.chip_thickness_max_um);
    power.push_back(q.power_w);
    f_t.push_back(q.tangential_force_n);
    f_n.push_back(q.normal_force_n);
  }
  out.median_v_w_on_edges_mm_per_s = median(std::move(v_w));
  out.median_q_w_on_edges_mm2_per_s = median(std::move(q_w));
  out.median_contact_length_on_edges_mm = median(std::move(l_g));
  out.median_chip_thickness_eq_on_edges_um = median(std::move(h_eq));
  out.median_chip_thickness_max_on_edges_um = median(std::move(h_m));
  out.median_power_on_edges_w = median(std::move(power));
  out.median_tangential_force_on_edges_n = median(std::move(f_t));
  out.median_normal_force_on_edges_n = median(std::move(f_n));
  for (const CornerLoad& c : corners) out.chipping_corners += c.chipping_cycles > 0 ? 1 : 0;
  return out;
}

}  // namespace glassgrind::sim
