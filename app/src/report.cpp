// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/geometry/vec.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace glassgrind::app {

using nlohmann::json;
using geometry::mm_per_s_to_mm_per_min;
using geometry::rad_to_deg;
using geometry::Vec2;
namespace fs = std::filesystem;

namespace {

/// NaN and infinities have no JSON form: they become null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json point(const Vec2& p) { return json::array({p.x(), p.y()}); }
json polygon(const std::vector<Vec2>& pts) {
  json a = json::array();
  for (const auto& p : pts) a.push_back(point(p));
  return a;
}

// ---- reading report.json ----------------------------------------------------

/// One value of report.json being read, with its place in the document for
/// messages ("runs.four-arc.corners.1.removal.max_h_eq_mm"). Every accessor
/// checks the type (and, for indexes, the range) and throws Error naming
/// report.json and that place: no nlohmann::json exception leaves the reader,
/// and no index read from the file can point outside what the file holds.
class Field {
 public:
  Field(const json& j, std::string path, const fs::path& file) : j_(&j), path_(std::move(path)), file_(&file) {}

  const json& raw() const { return *j_; }

  /// Throws Error "<path>: <what>" located in report.json.
  [[noreturn]] void fail(std::string_view what) const {
    throw Error(fmt::format("{}: {}", path_.empty() ? std::string("(top level)") : path_, what),
                {file_->string(), 0, 0});
  }

  bool has(const std::string& key) const { return j_->is_object() && j_->contains(key); }

  /// The member key of an object.
  Field at(const std::string& key) const {
    if (!j_->is_object()) fail(fmt::format("expected an object, found {}", type()));
    const auto it = j_->find(key);
    if (it == j_->end()) Field(*j_, child(key), *file_).fail("missing");
    return {*it, child(key), *file_};
  }

  /// A number; null (the writer's form of NaN and the infinities) reads as NaN.
  double number() const {
    if (j_->is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!j_->is_number()) fail(fmt::format("expected a number, found {}", type()));
    return j_->get<double>();
  }
  /// An integer in [lo, hi]; `what` says what it counts or indexes, for the message.
  int integer(long long lo, long long hi, std::string_view what) const {
    if (!j_->is_number()) fail(fmt::format("expected an integer, found {}", type()));
    const double v = j_->get<double>();
    if (std::floor(v) != v) fail(fmt::format("expected an integer, found {}", j_->dump()));
    if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)))
      fail(fmt::format("{} is out of range: {} must lie in [{}, {}]", j_->dump(), what, lo, hi));
    return static_cast<int>(v);
  }
  bool boolean() const {
    if (!j_->is_boolean()) fail(fmt::format("expected true or false, found {}", type()));
    return j_->get<bool>();
  }
  std::string string() const {
    if (!j_->is_string()) fail(fmt::format("expected a string, found {}", type()));
    return j_->get<std::string>();
  }
  /// The elements of an array, each with its index in its path.
  std::vector<Field> elements() const {
    if (!j_->is_array()) fail(fmt::format("expected an array, found {}", type()));
    std::vector<Field> out;
    out.reserve(j_->size());
    for (std::size_t i = 0; i < j_->size(); ++i) out.emplace_back((*j_)[i], child(std::to_string(i)), *file_);
    return out;
  }
  /// The members of an object, in key order.
  std::vector<std::pair<std::string, Field>> members() const {
    if (!j_->is_object()) fail(fmt::format("expected an object, found {}", type()));
    std::vector<std::pair<std::string, Field>> out;
    for (auto it = j_->begin(); it != j_->end(); ++it) out.emplace_back(it.key(), Field(*it, child(it.key()), *file_));
    return out;
  }

 private:
  std::string type() const {
    const std::string t = j_->type_name();
    return (t == "array" || t == "object") ? "an " + t : t == "null" ? t : "a " + t;
  }
  std::string child(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const json* j_;
  std::string path_;
  const fs::path* file_;
};

/// A count of elements as an int (the indexes into them are ints).
int count_of(const Field& f, std::size_t n) {
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max())) f.fail("too many elements");
  return static_cast<int>(n);
}

Vec2 to_point(const Field& f) {
  const std::vector<Field> xy = f.elements();
  if (xy.size() != 2) f.fail(fmt::format("expected a point [x, y], found {} numbers", xy.size()));
  return {xy[0].number(), xy[1].number()};
}
std::vector<Vec2> to_polygon(const Field& f) {
  std::vector<Vec2> pts;
  for (const Field& p : f.elements()) pts.push_back(to_point(p));
  return pts;
}
/// An optional number: NaN if absent or null.
double get_num(const Field& f, const char* key) {
  return f.has(key) ? f.at(key).number() : std::numeric_limits<double>::quiet_NaN();
}

bool is_edge_phase(planner::Phase p) {
  return p != planner::Phase::lead_in && p != planner::Phase::lead_out;
}

json segment_json(const geometry::Segment& s) {
  json j{{"kind", s.is_arc() ? "arc" : "line"}, {"start", point(s.start)}, {"end", point(s.end)}};
  if (s.is_arc()) {
    j["center"] = point(s.center);
    j["radius_mm"] = s.radius_mm;
    j["start_angle_rad"] = s.start_angle_rad;
    j["sweep_rad"] = s.sweep_rad;
  }
  return j;
}

geometry::Segment to_segment(const Field& j) {
  geometry::Segment s;
  const Field kind = j.at("kind");
  const std::string k = kind.string();
  if (k == "arc") {
    s = geometry::Segment::arc(to_point(j.at("center")), j.at("radius_mm").number(),
                               j.at("start_angle_rad").number(), j.at("sweep_rad").number());
  } else if (k != "line") {
    kind.fail(fmt::format("unknown segment kind '{}' (expected line or arc)", k));
  }
  s.start = to_point(j.at("start"));
  s.end = to_point(j.at("end"));
  return s;
}

json params_json(const planner::PlanParams& p) {
  return {{"wheel", {{"radius_mm", p.wheel.radius_mm}}},
          {"process", {{"depth_mm", p.process.depth_mm}, {"glass_thickness_mm", p.process.glass_thickness_mm}}},
          {"machine",
           {{"v_max_mm_per_min", mm_per_s_to_mm_per_min(p.machine.v_max_mm_per_s)},
            {"accel_x_mm_per_s2", p.machine.accel_x_mm_per_s2},
            {"accel_y_mm_per_s2", p.machine.accel_y_mm_per_s2},
            {"jerk_limit_mm_per_s3", p.machine.jerk_limit_mm_per_s3},
            {"period_s", p.machine.period_s}}},
          {"planner",
           {{"strategy", planner::to_string(p.planner.strategy)},
            {"accel_model", planner::to_string(p.planner.accel_model)},
            {"path_accel_mm_per_s2", p.path_accel_mm_per_s2()},
            {"aux_line_mm", p.planner.aux_line_mm},
            {"tangent_tolerance_rad", p.planner.tangent_tolerance_rad},
            {"pivot_min_turn_rad", p.planner.pivot_min_turn_rad},
            {"lead_in_mm", p.planner.lead_in_mm},
            {"fallback_theta1_fraction", p.planner.fallback_theta1_fraction}}}};
}

template <class Enum, std::size_t N>
bool find_enum(std::string_view text, const Enum (&values)[N], Enum& out) {
  using planner::to_string;
  using sim::to_string;
  for (Enum e : values)
    if (to_string(e) == text) {
      out = e;
      return true;
    }
  return false;
}

template <class Enum, std::size_t N>
Enum parse_enum(const Field& f, const Enum (&values)[N], const char* what) {
  const std::string text = f.string();
  Enum e{};
  if (!find_enum(text, values, e)) f.fail(fmt::format("unknown {} '{}'", what, text));
  return e;
}

constexpr planner::MoveRole all_roles[] = {
    planner::MoveRole::lead_in, planner::MoveRole::edge, planner::MoveRole::ab, planner::MoveRole::bc,
    planner::MoveRole::cd, planner::MoveRole::de, planner::MoveRole::pivot, planner::MoveRole::extend_in,
    planner::MoveRole::extend_out, planner::MoveRole::lead_out};
constexpr planner::Phase all_phases[] = {planner::Phase::lead_in, planner::Phase::approach,
                                         planner::Phase::decelerate, planner::Phase::constant,
                                         planner::Phase::accelerate, planner::Phase::leave,
                                         planner::Phase::lead_out};
constexpr planner::Convexity all_convexities[] = {planner::Convexity::tangent, planner::Convexity::convex,
                                                  planner::Convexity::concave};
constexpr planner::JointKind all_kinds[] = {planner::JointKind::line_line, planner::JointKind::line_arc,
                                            planner::JointKind::arc_line, planner::JointKind::arc_arc};
constexpr planner::Strategy all_strategies[] = {planner::Strategy::four_arc, planner::Strategy::pivot,
                                                planner::Strategy::extend};
constexpr planner::AccelModel all_accel_models[] = {planner::AccelModel::paper, planner::AccelModel::axis};
constexpr sim::Quantity all_quantities[] = {sim::Quantity::speed, sim::Quantity::accel, sim::Quantity::jerk};

planner::PlanParams to_params(const Field& j) {
  planner::PlanParams p;
  p.wheel.radius_mm = j.at("wheel").at("radius_mm").number();
  const Field pr = j.at("process");
  p.process.depth_mm = pr.at("depth_mm").number();
  p.process.glass_thickness_mm = pr.at("glass_thickness_mm").number();
  const Field m = j.at("machine");
  p.machine.v_max_mm_per_s = geometry::mm_per_min_to_mm_per_s(m.at("v_max_mm_per_min").number());
  p.machine.accel_x_mm_per_s2 = m.at("accel_x_mm_per_s2").number();
  p.machine.accel_y_mm_per_s2 = m.at("accel_y_mm_per_s2").number();
  p.machine.jerk_limit_mm_per_s3 = m.at("jerk_limit_mm_per_s3").number();
  p.machine.period_s = m.at("period_s").number();
  const Field pl = j.at("planner");
  p.planner.strategy = parse_enum(pl.at("strategy"), all_strategies, "strategy");
  p.planner.accel_model = parse_enum(pl.at("accel_model"), all_accel_models, "acceleration model");
  p.planner.aux_line_mm = pl.at("aux_line_mm").number();
  p.planner.tangent_tolerance_rad = pl.at("tangent_tolerance_rad").number();
  p.planner.pivot_min_turn_rad = pl.at("pivot_min_turn_rad").number();
  p.planner.lead_in_mm = pl.at("lead_in_mm").number();
  p.planner.fallback_theta1_fraction = pl.at("fallback_theta1_fraction").number();
  // the pages divide by the period, scale by the wheel radius, ...: the same
  // ranges as the planner's
  try {
    p.validate();
  } catch (const Error& e) {
    j.fail(e.message());
  }
  return p;
}

json move_json(const planner::Move& m) {
  const auto& f = m.profile;
  return {{"segment", segment_json(m.seg)},
          {"role", planner::to_string(m.role)},
          {"corner", m.corner},
          {"source_segment", m.source_segment},
          {"v_limit_mm_per_s", num(m.v_limit_mm_per_s)},
          {"stop_at_end", m.stop_at_end},
          {"profile",
           {{"v_entry_mm_per_s", f.v_entry_mm_per_s}, {"v_peak_mm_per_s", f.v_peak_mm_per_s},
            {"v_exit_mm_per_s", f.v_exit_mm_per_s}, {"accel_mm_per_s2", f.accel_mm_per_s2},
            {"s_accel_mm", f.s_accel_mm}, {"s_cruise_mm", f.s_cruise_mm}, {"s_decel_mm", f.s_decel_mm},
            {"t_accel_s", f.t_accel_s}, {"t_cruise_s", f.t_cruise_s}, {"t_decel_s", f.t_decel_s}}}};
}

/// A move; n_corners and n_segments bound its indexes (corner, source_segment).
planner::Move to_move(const Field& j, int n_corners, int n_segments) {
  planner::Move m;
  m.seg = to_segment(j.at("segment"));
  m.role = parse_enum(j.at("role"), all_roles, "move role");
  m.corner = j.at("corner").integer(-1, n_corners - 1, "a corner index (-1: none)");
  m.source_segment = j.at("source_segment").integer(-1, n_segments - 1, "an index into part.segments (-1: none)");
  m.v_limit_mm_per_s = get_num(j, "v_limit_mm_per_s");
  m.stop_at_end = j.at("stop_at_end").boolean();
  const Field f = j.at("profile");
  auto& p = m.profile;
  p.v_entry_mm_per_s = f.at("v_entry_mm_per_s").number();
  p.v_peak_mm_per_s = f.at("v_peak_mm_per_s").number();
  p.v_exit_mm_per_s = f.at("v_exit_mm_per_s").number();
  p.accel_mm_per_s2 = f.at("accel_mm_per_s2").number();
  p.s_accel_mm = f.at("s_accel_mm").number();
  p.s_cruise_mm = f.at("s_cruise_mm").number();
  p.s_decel_mm = f.at("s_decel_mm").number();
  p.t_accel_s = f.at("t_accel_s").number();
  p.t_cruise_s = f.at("t_cruise_s").number();
  p.t_decel_s = f.at("t_decel_s").number();
  return m;
}

json corner_json(const planner::CornerRecord& c, const sim::CornerKinematics* k,
                 const sim::CornerRemoval* r, const removal::CornerShape* shape) {
  json j{{"id", c.id},
         {"convexity", planner::to_string(c.convexity)},
         {"kind", planner::to_string(c.kind)},
         {"strategy", planner::to_string(c.strategy)},
         {"phi_deg", rad_to_deg(c.phi_rad)},
         {"turn_deg", rad_to_deg(c.turn_rad)},
         {"d_mm", c.d_mm},
         {"theta1_deg", rad_to_deg(c.theta1_rad)},
         {"theta2_deg", rad_to_deg(c.theta2_rad)},
         {"R_mm", c.big_r_mm},
         {"r_mm", c.small_r_mm},
         {"v_c1_mm_per_min", mm_per_s_to_mm_per_min(c.v_c1_mm_per_s)},
         {"v_c2_mm_per_min", mm_per_s_to_mm_per_min(c.v_c2_mm_per_s)},
         {"v_trans_mm_per_min", mm_per_s_to_mm_per_min(c.v_trans_mm_per_s)},
         {"v_approach_mm_per_min", mm_per_s_to_mm_per_min(c.v_approach_mm_per_s)},
         {"length_ab_mm", c.length_ab_mm},
         {"length_bc_mm", c.length_bc_mm},
         {"length_cd_mm", c.length_cd_mm},
         {"length_de_mm", c.length_de_mm},
         {"fallback", c.fallback},
         {"note", c.note},
         {"first_move", c.first_move},
         {"last_move", c.last_move},
         {"joint_move", c.joint_move},
         {"points",
          {{"Q", point(c.q)}, {"Q2", point(c.q2)}, {"A", point(c.a)}, {"B", point(c.b)}, {"C", point(c.c)},
           {"D", point(c.d)}, {"E", point(c.e)}, {"bisector", point(c.bisector)}, {"t_in", point(c.t_in)},
           {"t_out", point(c.t_out)}}}};
  if (k) {
    j["kinematics"] = {{"t_start_s", k->t_start_s},
                       {"t_end_s", k->t_end_s},
                       {"duration_s", k->duration_s},
                       {"min_speed_mm_per_min", mm_per_s_to_mm_per_min(k->min_speed_mm_per_s)},
                       {"peak_accel_x_mm_per_s2", k->peak_accel_x_mm_per_s2},
                       {"peak_accel_y_mm_per_s2", k->peak_accel_y_mm_per_s2},
                       {"peak_jerk_x_mm_per_s3", k->peak_jerk_x_mm_per_s3},
                       {"peak_jerk_y_mm_per_s3", k->peak_jerk_y_mm_per_s3}};
  }
  if (r) {
    j["removal"] = {{"max_h_eq_mm", r->max_h_eq_mm},
                    {"max_a_e_mm", r->max_a_e_mm},
                    {"min_tip_clearance_mm", num(r->min_tip_clearance_mm)},
                    {"tip_clearance_at_a_mm", r->tip_clearance_at_a_mm},
                    {"tip_clearance_at_c_mm", r->tip_clearance_at_c_mm},
                    {"tip_clearance_at_e_mm", r->tip_clearance_at_e_mm},
                    {"tip_contact_length_mm", r->tip_contact_length_mm},
                    {"removed_mm2", r->removed_mm2}};
  }
  if (shape) {
    j["shape"] = {{"stock_near_tip_mm2", shape->stock_near_tip_mm2},
                  {"angle_deg", num(rad_to_deg(shape->angle_rad))},
                  {"design_angle_deg", rad_to_deg(shape->design_angle_rad)},
                  {"angle_error_deg", num(rad_to_deg(shape->angle_error_rad))},
                  {"max_undercut_mm", shape->max_undercut_mm}};
  }
  return j;
}

/// A corner; its id is 1..n_corners, its move indexes are below n_moves.
planner::CornerRecord to_corner(const Field& j, int n_corners, int n_moves) {
  planner::CornerRecord c;
  c.id = j.at("id").integer(1, n_corners, "a corner number (1 to the number of corners)");
  c.convexity = parse_enum(j.at("convexity"), all_convexities, "convexity");
  c.kind = parse_enum(j.at("kind"), all_kinds, "joint kind");
  c.strategy = parse_enum(j.at("strategy"), all_strategies, "strategy");
  c.phi_rad = geometry::deg_to_rad(j.at("phi_deg").number());
  c.turn_rad = geometry::deg_to_rad(j.at("turn_deg").number());
  c.d_mm = j.at("d_mm").number();
  c.theta1_rad = geometry::deg_to_rad(j.at("theta1_deg").number());
  c.theta2_rad = geometry::deg_to_rad(j.at("theta2_deg").number());
  c.big_r_mm = j.at("R_mm").number();
  c.small_r_mm = j.at("r_mm").number();
  c.v_c1_mm_per_s = geometry::mm_per_min_to_mm_per_s(j.at("v_c1_mm_per_min").number());
  c.v_c2_mm_per_s = geometry::mm_per_min_to_mm_per_s(j.at("v_c2_mm_per_min").number());
  c.v_trans_mm_per_s = geometry::mm_per_min_to_mm_per_s(j.at("v_trans_mm_per_min").number());
  c.v_approach_mm_per_s = geometry::mm_per_min_to_mm_per_s(j.at("v_approach_mm_per_min").number());
  c.length_ab_mm = j.at("length_ab_mm").number();
  c.length_bc_mm = j.at("length_bc_mm").number();
  c.length_cd_mm = j.at("length_cd_mm").number();
  c.length_de_mm = j.at("length_de_mm").number();
  c.fallback = j.at("fallback").boolean();
  c.note = j.at("note").string();
  const char* move_index = "a move index (-1: none)";
  c.first_move = j.at("first_move").integer(-1, n_moves - 1, move_index);
  c.last_move = j.at("last_move").integer(-1, n_moves - 1, move_index);
  c.joint_move = j.at("joint_move").integer(-1, n_moves - 1, move_index);
  // the transition is moves first_move..last_move, or none (concave corners)
  if ((c.first_move < 0) != (c.last_move < 0) || c.last_move < c.first_move)
    j.fail(fmt::format("first_move {} and last_move {} are no range of moves (both -1, or first_move <= last_move)",
                       c.first_move, c.last_move));
  const Field p = j.at("points");
  c.q = to_point(p.at("Q"));
  c.q2 = to_point(p.at("Q2"));
  c.a = to_point(p.at("A"));
  c.b = to_point(p.at("B"));
  c.c = to_point(p.at("C"));
  c.d = to_point(p.at("D"));
  c.e = to_point(p.at("E"));
  c.bisector = to_point(p.at("bisector"));
  c.t_in = to_point(p.at("t_in"));
  c.t_out = to_point(p.at("t_out"));
  return c;
}

json violation_json(const sim::Violation& v) {
  return {{"quantity", sim::to_string(v.quantity)},
          {"axis", std::string(1, v.axis)},
          {"finite_difference", v.finite_difference},
          {"t_start_s", v.t_start_s},
          {"t_end_s", v.t_end_s},
          {"t_peak_s", v.t_peak_s},
          {"peak", v.peak_value},
          {"limit", v.limit},
          {"corner", v.corner >= 0 ? json(v.corner + 1) : json(nullptr)},
          {"phase", planner::to_string(v.phase)},
          {"role", planner::to_string(v.role)}};
}

}  // namespace

json run_json(const sim::RunResult& r) {
  const auto& s = r.samples;
  const auto& k = r.kinematics;
  json corners = json::object();
  double max_angle_error = 0.0;
  int fallbacks = 0, convex = 0;
  double tip_contact = 0.0;
  for (const auto& c : r.path.corners) {
    const sim::CornerKinematics* ck = nullptr;
    for (const auto& x : k.corners)
      if (x.corner == c.id - 1) ck = &x;
    const sim::CornerRemoval* cr = nullptr;
    for (const auto& x : r.corner_removal)
      if (x.corner == c.id - 1) cr = &x;
    const removal::CornerShape* cs = nullptr;
    for (const auto& x : r.shape.corners)
      if (x.id == c.id) cs = &x;
    if (cs && std::isfinite(cs->angle_error_rad))
      max_angle_error = std::max(max_angle_error, std::abs(rad_to_deg(cs->angle_error_rad)));
    if (cr) tip_contact += cr->tip_contact_length_mm;
    fallbacks += c.fallback ? 1 : 0;
    convex += c.convexity == planner::Convexity::convex ? 1 : 0;
    corners[std::to_string(c.id)] = corner_json(c, ck, cr, cs);
  }
  // Cycle k runs from sample k−1 to sample k: it counts as cutting only if
  // neither end lies in the lead-in or lead-out (the plunge removes a lens).
  double max_h = 0.0, max_ae = 0.0, max_over = 0.0, h_sum = 0.0;
  std::vector<double> edge_h;
  for (std::size_t i = 0; i < r.metrics.size(); ++i) {
    const auto& m = r.metrics[i];
    max_over = std::max(max_over, m.overcut_mm);
    if (!is_edge_phase(s.phase[i]) || (i > 0 && !is_edge_phase(s.phase[i - 1]))) continue;
    max_h = std::max(max_h, m.h_eq_mm);
    max_ae = std::max(max_ae, m.a_e_mm);
    const auto move = static_cast<std::size_t>(s.move[i]);
    if (r.path.moves[move].role == planner::MoveRole::edge && m.h_eq_mm > 0 &&
        (i == 0 || s.move[i - 1] == s.move[i])) {
      h_sum += m.h_eq_mm;
      edge_h.push_back(m.h_eq_mm);
    }
  }
  double median_h = 0.0;
  if (!edge_h.empty()) {
    auto mid = edge_h.begin() + static_cast<std::ptrdiff_t>(edge_h.size() / 2);
    std::nth_element(edge_h.begin(), mid, edge_h.end());
    median_h = *mid;
  }
  const std::size_t h_n = edge_h.size();
  auto count = [&](sim::Quantity q) {
    return std::count_if(k.violations.begin(), k.violations.end(),
                         [&](const sim::Violation& v) { return v.quantity == q && !v.finite_difference; });
  };
  json violations = json::array();
  for (const auto& v : k.violations) violations.push_back(violation_json(v));
  json moves = json::array();
  for (const auto& m : r.path.moves) moves.push_back(move_json(m));
  json part = json::array();
  for (const auto& seg : r.path.part.segments) part.push_back(segment_json(seg));

  json out{
      {"strategy", planner::to_string(r.path.params.planner.strategy)},
      {"summary",
       {{"cycle_time_s", k.cycle_time_s},
        {"path_length_mm", k.path_length_mm},
        {"samples", s.size()},
        {"convex_corners", convex},
        {"fallback_corners", fallbacks},
        {"violations_speed", count(sim::Quantity::speed)},
        {"violations_accel", count(sim::Quantity::accel)},
        {"violations_jerk", count(sim::Quantity::jerk)},
        {"max_h_eq_mm", max_h},
        {"mean_h_eq_on_edges_mm", h_n ? h_sum / static_cast<double>(h_n) : 0.0},
        {"median_h_eq_on_edges_mm", median_h},
        {"max_a_e_mm", max_ae},
        {"max_overcut_mm", max_over},
        {"tip_contact_length_mm", tip_contact},
        {"initial_stock_mm2", r.shape.initial_stock_mm2},
        {"removed_mm2", r.shape.removed_mm2},
        {"remaining_stock_mm2", r.shape.remaining_mm2},
        {"conservation_error_rel", r.shape.conservation_error_rel},
        {"max_undercut_mm", r.shape.max_undercut_mm},
        {"max_deviation_overcut_mm", r.shape.max_overcut_mm},
        {"max_angle_error_deg", max_angle_error},
        {"removal", !r.metrics.empty()}}},
      {"kinematics",
       {{"peak_speed_x_mm_per_s", k.peak_speed_x_mm_per_s},
        {"peak_speed_y_mm_per_s", k.peak_speed_y_mm_per_s},
        {"peak_accel_x_mm_per_s2", k.peak_accel_x_mm_per_s2},
        {"peak_accel_y_mm_per_s2", k.peak_accel_y_mm_per_s2},
        {"peak_accel_x_fd_mm_per_s2", k.peak_accel_x_fd_mm_per_s2},
        {"peak_accel_y_fd_mm_per_s2", k.peak_accel_y_fd_mm_per_s2},
        {"peak_jerk_x_mm_per_s3", k.peak_jerk_x_mm_per_s3},
        {"peak_jerk_y_mm_per_s3", k.peak_jerk_y_mm_per_s3},
        {"peak_jerk_x_fd_mm_per_s3", k.peak_jerk_x_fd_mm_per_s3},
        {"peak_jerk_y_fd_mm_per_s3", k.peak_jerk_y_fd_mm_per_s3},
        {"derivatives",
         "analytic: from the path geometry and the speed law; fd: backward differences of the "
         "sampled positions at the interpolation period (what the drives see)"},
        {"violations", violations}}},
      {"corners", corners},
      {"path", {{"params", params_json(r.path.params)}, {"part_ccw", r.path.part_ccw}, {"moves", moves}}},
      {"part", {{"source", r.path.part.source}, {"segments", part}}},
      {"shape",
       {{"part_polygon", polygon(r.shape.part_polygon)},
        {"blank_polygon", polygon(r.shape.blank_polygon)},
        {"remaining_rings", [&] {
           json rings = json::array();
           for (const auto& ring : r.shape.remaining_rings) rings.push_back(polygon(ring));
           return rings;
         }()}}}};
  return out;
}

json report_json(const ReportMeta& meta, const std::vector<NamedRun>& runs) {
  json doc{{"schema", report_schema_name},
           {"schema_version", report_schema_version},
           {"scenario", meta.scenario},
           {"part_program", meta.part_program},
           {"notes", meta.notes},
           {"strategies", json::array()},
           {"runs", json::object()}};
  json timing{{"wall_time_s", meta.wall_time_s}};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& nr = runs[i];
    doc["strategies"].push_back(nr.name);
    json run = run_json(nr.result);
    run["files"] = {{"samples", samples_file_name(runs, i)}, {"deviation", deviation_file_name(runs, i)}};
    doc["runs"][nr.name] = std::move(run);
    const double machining = nr.result.kinematics.cycle_time_s;
    const double wall = nr.result.wall_time_removal_s;
    timing["runs"][nr.name] = {{"removal_wall_time_s", wall},
                               {"real_time_factor", wall > 0 ? json(machining / wall) : json(nullptr)}};
  }
  doc["timing"] = timing;
  return doc;
}

std::string samples_file_name(const std::vector<NamedRun>& runs, std::size_t i) {
  return i == 0 ? "samples.csv" : fmt::format("samples-{}.csv", runs[i].name);
}
std::string deviation_file_name(const std::vector<NamedRun>& runs, std::size_t i) {
  return i == 0 ? "deviation.csv" : fmt::format("deviation-{}.csv", runs[i].name);
}

namespace {
constexpr const char* samples_header =
    "t_s,s_mm,x_mm,y_mm,speed_mm_per_s,vx_mm_per_s,vy_mm_per_s,ax_mm_per_s2,ay_mm_per_s2,"
    "jx_mm_per_s3,jy_mm_per_s3,vx_fd_mm_per_s,vy_fd_mm_per_s,ax_fd_mm_per_s2,ay_fd_mm_per_s2,"
    "jx_fd_mm_per_s3,jy_fd_mm_per_s3,move,corner,phase,removed_area_mm2,h_eq_mm,q_w_mm2_per_s,"
    "volume_rate_mm3_per_s,a_e_mm,contact_arc_mm,tip_distance_mm,tip_clearance_mm,nearest_tip,overcut_mm";
constexpr int samples_columns = 30;
constexpr const char* deviation_header = "s_mm,x_mm,y_mm,undercut_mm,overcut_mm";
}  // namespace

std::string samples_csv(const sim::RunResult& r) {
  const auto& s = r.samples;
  const bool rm = r.metrics.size() == s.size();
  const double period = r.path.params.machine.period_s;
  const double thickness = r.path.params.process.glass_thickness_mm;
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", samples_header);
  for (std::size_t i = 0; i < s.size(); ++i) {
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                   s.t_s[i], s.s_mm[i], s.x_mm[i], s.y_mm[i], s.speed_mm_per_s[i], s.vx_mm_per_s[i],
                   s.vy_mm_per_s[i], s.ax_mm_per_s2[i], s.ay_mm_per_s2[i], s.jx_mm_per_s3[i], s.jy_mm_per_s3[i],
                   s.vx_fd_mm_per_s[i], s.vy_fd_mm_per_s[i], s.ax_fd_mm_per_s2[i], s.ay_fd_mm_per_s2[i],
                   s.jx_fd_mm_per_s3[i], s.jy_fd_mm_per_s3[i], s.move[i], s.corner[i] >= 0 ? s.corner[i] + 1 : 0,
                   planner::to_string(s.phase[i]));
    if (rm) {
      const auto& m = r.metrics[i];
      const double q_w = m.removed_area_mm2 / period;
      fmt::format_to(std::back_inserter(out), ",{},{},{},{},{},{},{},{},{},{}\n", m.removed_area_mm2, m.h_eq_mm,
                     q_w, q_w * thickness, m.a_e_mm, m.contact_arc_mm, m.tip_distance_mm, m.tip_clearance_mm,
                     m.nearest_tip, m.overcut_mm);
    } else {
      fmt::format_to(std::back_inserter(out), ",,,,,,,,,,\n");
    }
  }
  return fmt::to_string(out);
}

std::string deviation_csv(const sim::RunResult& r) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", deviation_header);
  for (const auto& d : r.shape.deviation)
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{}\n", d.s_mm, d.p.x(), d.p.y(), d.undercut_mm,
                   d.overcut_mm);
  return fmt::to_string(out);
}

namespace {

/// Splits one CSV line into fields (no quoting: the files hold numbers and names).
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
}

double parse_double(std::string_view f, const fs::path& file, int line, int col) {
  if (f.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::string t(f);
  if (t == "nan" || t == "-nan") return std::numeric_limits<double>::quiet_NaN();
  if (t == "inf") return std::numeric_limits<double>::infinity();
  if (t == "-inf") return -std::numeric_limits<double>::infinity();
  double v = 0.0;
  const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || p != f.data() + f.size())
    throw Error(fmt::format("not a number: '{}'", t), {file.string(), line, col});
  return v;
}

/// An integer field in [lo, hi]; `what` names it for the message.
int parse_int(std::string_view f, const fs::path& file, int line, int col, long long lo, long long hi,
              std::string_view what) {
  long long v = 0;
  const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || p != f.data() + f.size())
    throw Error(fmt::format("{}: not an integer: '{}'", what, f), {file.string(), line, col});
  if (v < lo || v > hi)
    throw Error(fmt::format("{} {} is out of range: it must lie in [{}, {}] for this report", what, v, lo, hi),
                {file.string(), line, col});
  return static_cast<int>(v);
}

template <class Row>
void read_csv(const fs::path& file, const char* header, int columns, Row row) {
  const std::string text = read_file(file);
  std::vector<std::string_view> f;
  int line_no = 0;
  std::size_t pos = 0;
  if (text.empty()) throw Error("empty file: expected the CSV header", {file.string(), 1, 1});
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    if (line_no == std::numeric_limits<int>::max()) throw Error("too many lines", {file.string(), line_no, 1});
    ++line_no;
    if (line_no == 1) {
      if (line != header) throw Error("unexpected CSV header", {file.string(), 1, 1});
      continue;
    }
    if (line.empty()) continue;
    split(line, f);
    if (static_cast<int>(f.size()) != columns)
      throw Error(fmt::format("expected {} fields, found {}", columns, f.size()), {file.string(), line_no, 1});
    row(f, line_no);
  }
}

/// The name of a CSV file of the report: a plain file name in the report
/// folder (no folder part, no way out of the folder), ending in .csv.
std::string csv_file_name(const Field& f) {
  const std::string name = f.string();
  const bool plain = !name.empty() && name != "." && name != ".." &&
                     name.find_first_of(std::string_view("/\0", 2)) == std::string::npos;
  if (!plain || name.size() < 5 || name.compare(name.size() - 4, 4, ".csv") != 0)
    f.fail(fmt::format("'{}' is not the name of a .csv file in the report folder", name));
  return name;
}

/// One run of report.json (runs.<name>) and its CSV files.
sim::RunResult read_run(const Field& rj, const fs::path& dir) {
  sim::RunResult r;
  const Field path = rj.at("path");
  r.path.params = to_params(path.at("params"));
  r.path.part_ccw = path.at("part_ccw").boolean();
  const Field part = rj.at("part");
  r.path.part.source = part.at("source").string();
  const std::vector<Field> segments = part.at("segments").elements();
  const std::vector<Field> moves = path.at("moves").elements();
  const auto corners = rj.at("corners").members();
  const int n_segments = count_of(part, segments.size());
  const int n_moves = count_of(path, moves.size());
  const int n_corners = count_of(rj, corners.size());
  for (const Field& seg : segments) r.path.part.segments.push_back(to_segment(seg));
  for (const Field& m : moves) r.path.moves.push_back(to_move(m, n_corners, n_segments));
  // Corners are filed under their number: ids 1..n, each once.
  int n_convex = 0;
  for (const auto& [key, c] : corners) {
    planner::CornerRecord rec = to_corner(c, n_corners, n_moves);
    if (key != std::to_string(rec.id))
      c.at("id").fail(fmt::format("corner {} is filed under the key '{}'", rec.id, key));
    const int idx = rec.id - 1;
    n_convex += rec.convexity == planner::Convexity::convex ? 1 : 0;
    r.path.corners.push_back(std::move(rec));
    // corner summaries back into their structs
    if (c.has("kinematics")) {
      const Field k = c.at("kinematics");
      sim::CornerKinematics ck;
      ck.corner = idx;
      ck.t_start_s = k.at("t_start_s").number();
      ck.t_end_s = k.at("t_end_s").number();
      ck.duration_s = k.at("duration_s").number();
      ck.min_speed_mm_per_s = geometry::mm_per_min_to_mm_per_s(k.at("min_speed_mm_per_min").number());
      ck.peak_accel_x_mm_per_s2 = k.at("peak_accel_x_mm_per_s2").number();
      ck.peak_accel_y_mm_per_s2 = k.at("peak_accel_y_mm_per_s2").number();
      ck.peak_jerk_x_mm_per_s3 = k.at("peak_jerk_x_mm_per_s3").number();
      ck.peak_jerk_y_mm_per_s3 = k.at("peak_jerk_y_mm_per_s3").number();
      r.kinematics.corners.push_back(ck);
    }
    if (c.has("removal")) {
      const Field m = c.at("removal");
      sim::CornerRemoval cr;
      cr.corner = idx;
      cr.max_h_eq_mm = m.at("max_h_eq_mm").number();
      cr.max_a_e_mm = m.at("max_a_e_mm").number();
      cr.min_tip_clearance_mm = get_num(m, "min_tip_clearance_mm");
      cr.tip_clearance_at_a_mm = m.at("tip_clearance_at_a_mm").number();
      cr.tip_clearance_at_c_mm = m.at("tip_clearance_at_c_mm").number();
      cr.tip_clearance_at_e_mm = m.at("tip_clearance_at_e_mm").number();
      cr.tip_contact_length_mm = m.at("tip_contact_length_mm").number();
      cr.removed_mm2 = m.at("removed_mm2").number();
      r.corner_removal.push_back(cr);
    }
    if (c.has("shape")) {
      const Field m = c.at("shape");
      removal::CornerShape cs;
      cs.id = idx + 1;
      cs.stock_near_tip_mm2 = m.at("stock_near_tip_mm2").number();
      cs.angle_rad = geometry::deg_to_rad(get_num(m, "angle_deg"));
      cs.design_angle_rad = geometry::deg_to_rad(m.at("design_angle_deg").number());
      cs.angle_error_rad = geometry::deg_to_rad(get_num(m, "angle_error_deg"));
      cs.max_undercut_mm = m.at("max_undercut_mm").number();
      r.shape.corners.push_back(cs);
    }
  }
  std::sort(r.path.corners.begin(), r.path.corners.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  auto by_corner = [](const auto& a, const auto& b) { return a.corner < b.corner; };
  std::sort(r.kinematics.corners.begin(), r.kinematics.corners.end(), by_corner);
  std::sort(r.corner_removal.begin(), r.corner_removal.end(), by_corner);
  std::sort(r.shape.corners.begin(), r.shape.corners.end(), [](const auto& a, const auto& b) { return a.id < b.id; });

  const Field sm = rj.at("summary");
  const Field kj = rj.at("kinematics");
  r.kinematics.cycle_time_s = sm.at("cycle_time_s").number();
  r.kinematics.path_length_mm = sm.at("path_length_mm").number();
  r.kinematics.peak_speed_x_mm_per_s = kj.at("peak_speed_x_mm_per_s").number();
  r.kinematics.peak_speed_y_mm_per_s = kj.at("peak_speed_y_mm_per_s").number();
  r.kinematics.peak_accel_x_mm_per_s2 = kj.at("peak_accel_x_mm_per_s2").number();
  r.kinematics.peak_accel_y_mm_per_s2 = kj.at("peak_accel_y_mm_per_s2").number();
  r.kinematics.peak_accel_x_fd_mm_per_s2 = kj.at("peak_accel_x_fd_mm_per_s2").number();
  r.kinematics.peak_accel_y_fd_mm_per_s2 = kj.at("peak_accel_y_fd_mm_per_s2").number();
  r.kinematics.peak_jerk_x_mm_per_s3 = kj.at("peak_jerk_x_mm_per_s3").number();
  r.kinematics.peak_jerk_y_mm_per_s3 = kj.at("peak_jerk_y_mm_per_s3").number();
  r.kinematics.peak_jerk_x_fd_mm_per_s3 = kj.at("peak_jerk_x_fd_mm_per_s3").number();
  r.kinematics.peak_jerk_y_fd_mm_per_s3 = kj.at("peak_jerk_y_fd_mm_per_s3").number();
  for (const Field& v : kj.at("violations").elements()) {
    sim::Violation x;
    x.quantity = parse_enum(v.at("quantity"), all_quantities, "quantity");
    const Field axis = v.at("axis");
    const std::string a = axis.string();
    if (a != "x" && a != "y") axis.fail(fmt::format("unknown axis '{}' (expected x or y)", a));
    x.axis = a[0];
    x.finite_difference = v.at("finite_difference").boolean();
    x.t_start_s = v.at("t_start_s").number();
    x.t_end_s = v.at("t_end_s").number();
    x.t_peak_s = v.at("t_peak_s").number();
    x.peak_value = v.at("peak").number();
    x.limit = v.at("limit").number();
    const Field corner = v.at("corner");
    x.corner = corner.raw().is_null() ? -1 : corner.integer(1, n_corners, "a corner number (or null)") - 1;
    x.phase = parse_enum(v.at("phase"), all_phases, "phase");
    x.role = parse_enum(v.at("role"), all_roles, "move role");
    r.kinematics.violations.push_back(x);
  }
  r.shape.initial_stock_mm2 = sm.at("initial_stock_mm2").number();
  r.shape.removed_mm2 = sm.at("removed_mm2").number();
  r.shape.remaining_mm2 = sm.at("remaining_stock_mm2").number();
  r.shape.conservation_error_rel = sm.at("conservation_error_rel").number();
  r.shape.max_undercut_mm = sm.at("max_undercut_mm").number();
  r.shape.max_overcut_mm = sm.at("max_deviation_overcut_mm").number();
  const Field shape = rj.at("shape");
  r.shape.part_polygon = to_polygon(shape.at("part_polygon"));
  r.shape.blank_polygon = to_polygon(shape.at("blank_polygon"));
  for (const Field& ring : shape.at("remaining_rings").elements()) r.shape.remaining_rings.push_back(to_polygon(ring));
  const bool with_removal = sm.at("removal").boolean();

  const Field files = rj.at("files");
  const fs::path sf = dir / csv_file_name(files.at("samples"));
  const fs::path df = dir / csv_file_name(files.at("deviation"));
  auto& s = r.samples;
  read_csv(sf, samples_header, samples_columns, [&](const std::vector<std::string_view>& f, int ln) {
    auto d = [&](int c) { return parse_double(f[static_cast<std::size_t>(c)], sf, ln, c + 1); };
    s.t_s.push_back(d(0));
    s.s_mm.push_back(d(1));
    s.x_mm.push_back(d(2));
    s.y_mm.push_back(d(3));
    s.speed_mm_per_s.push_back(d(4));
    s.vx_mm_per_s.push_back(d(5));
    s.vy_mm_per_s.push_back(d(6));
    s.ax_mm_per_s2.push_back(d(7));
    s.ay_mm_per_s2.push_back(d(8));
    s.jx_mm_per_s3.push_back(d(9));
    s.jy_mm_per_s3.push_back(d(10));
    s.vx_fd_mm_per_s.push_back(d(11));
    s.vy_fd_mm_per_s.push_back(d(12));
    s.ax_fd_mm_per_s2.push_back(d(13));
    s.ay_fd_mm_per_s2.push_back(d(14));
    s.jx_fd_mm_per_s3.push_back(d(15));
    s.jy_fd_mm_per_s3.push_back(d(16));
    s.move.push_back(parse_int(f[17], sf, ln, 18, 0, n_moves - 1, "move"));
    s.corner.push_back(parse_int(f[18], sf, ln, 19, 0, n_corners, "corner (1-based, 0 = none)") - 1);
    planner::Phase phase{};
    if (!find_enum(f[19], all_phases, phase))
      throw Error(fmt::format("unknown phase '{}'", f[19]), {sf.string(), ln, 20});
    s.phase.push_back(phase);
    if (with_removal) {
      removal::CycleMetrics m;
      m.removed_area_mm2 = d(20);
      m.h_eq_mm = d(21);
      m.a_e_mm = d(24);
      m.contact_arc_mm = d(25);
      m.tip_distance_mm = d(26);
      m.tip_clearance_mm = d(27);
      // an index into the convex corner tips; empty with the other metrics
      m.nearest_tip = f[28].empty() ? -1 : parse_int(f[28], sf, ln, 29, -1, n_convex - 1, "nearest_tip");
      m.overcut_mm = d(29);
      r.metrics.push_back(m);
    }
  });
  read_csv(df, deviation_header, 5, [&](const std::vector<std::string_view>& f, int ln) {
    auto d = [&](int c) { return parse_double(f[static_cast<std::size_t>(c)], df, ln, c + 1); };
    removal::DeviationSample x;
    x.s_mm = d(0);
    x.p = Vec2(d(1), d(2));
    x.undercut_mm = d(3);
    x.overcut_mm = d(4);
    r.shape.deviation.push_back(x);
  });
  return r;
}

}  // namespace

LoadedReport load_report(const fs::path& dir) {
  const fs::path jf = dir / "report.json";
  const SourceLocation where{jf.string(), 0, 0};
  LoadedReport out;
  try {
    out.json = json::parse(read_file(jf));
  } catch (const json::exception& e) {
    throw Error(fmt::format("report.json is not valid JSON: {}", e.what()), where);
  }
  try {
    const json& j = out.json;
    if (!j.is_object())
      throw Error(fmt::format("report.json must hold a JSON object, found {}", j.type_name()), where);
    const auto schema = j.find("schema");
    if (schema == j.end() || !schema->is_string() || schema->get<std::string>() != report_schema_name)
      throw Error(fmt::format("not a glassgrind report (schema is not '{}')", report_schema_name), where);
    const auto version = j.find("schema_version");
    if (version == j.end() || !version->is_number_integer() || *version != report_schema_version)
      throw Error(fmt::format("report schema version {} is not supported (this build reads version {})",
                              version == j.end() ? std::string("(none)") : version->dump(), report_schema_version),
                  where);
    const Field doc(j, "", jf);
    // what render takes from the document itself
    if (doc.has("scenario")) (void)doc.at("scenario").string();
    if (doc.has("expectations"))
      for (const Field& e : doc.at("expectations").elements()) {
        (void)e.at("metric").string();
        (void)e.at("expected").string();
        (void)e.at("actual").string();
        (void)e.at("pass").boolean();
      }
    const Field runs = doc.at("runs");
    for (const Field& name_f : doc.at("strategies").elements()) {
      NamedRun nr;
      nr.name = name_f.string();
      nr.result = read_run(runs.at(nr.name), dir);
      out.runs.push_back(std::move(nr));
    }
  } catch (const json::exception& e) {
    // not expected: every access above checks its type first
    throw Error(fmt::format("report.json does not follow schema version {}: {}", report_schema_version, e.what()),
                where);
  }
  return out;
}

std::optional<double> metric_at(const json& doc, const std::string& path) {
  const json* node = &doc;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t dot = path.find('.', start);
    if (dot == std::string::npos) dot = path.size();
    const std::string key = path.substr(start, dot - start);
    if (node->is_object()) {
      const auto it = node->find(key);
      if (it == node->end()) return std::nullopt;
      node = &*it;
    } else {
      return std::nullopt;
    }
    start = dot + 1;
  }
  if (node->is_number()) return node->get<double>();
  if (node->is_boolean()) return node->get<bool>() ? 1.0 : 0.0;
  return std::nullopt;
}

}  // namespace glassgrind::app
