// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/geometry/vec.hpp>

#include "parallel.hpp"
#include "process_report.hpp"
#include "samples_io.hpp"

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
  return p != planner::Phase::lead_in && p != planner::Phase::lead_out && p != planner::Phase::rapid;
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
            {"feed_profile", planner::to_string(p.machine.feed_profile)},
            {"jerk_x_mm_per_s3", p.machine.jerk_x_mm_per_s3},
            {"jerk_y_mm_per_s3", p.machine.jerk_y_mm_per_s3},
            {"period_s", p.machine.period_s}}},
          {"planner",
           {{"strategy", planner::to_string(p.planner.strategy)},
            {"accel_model", planner::to_string(p.planner.accel_model)},
            {"path_accel_mm_per_s2", p.path_accel_mm_per_s2()},
            {"aux_line_mm", p.planner.aux_line_mm},
            {"tangent_tolerance_rad", p.planner.tangent_tolerance_rad},
            {"pivot_min_turn_rad", p.planner.pivot_min_turn_rad},
            {"lead_in_mm", p.planner.lead_in_mm},
            {"fallback_theta1_fraction", p.planner.fallback_theta1_fraction}}},
          {"grinding", detail::grinding_params_json(p)}};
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
    planner::MoveRole::extend_out, planner::MoveRole::lead_out, planner::MoveRole::rapid};
constexpr planner::Phase all_phases[] = {planner::Phase::lead_in, planner::Phase::approach,
                                         planner::Phase::decelerate, planner::Phase::constant,
                                         planner::Phase::accelerate, planner::Phase::leave,
                                         planner::Phase::lead_out, planner::Phase::rapid};
constexpr planner::ContourKind all_contour_kinds[] = {planner::ContourKind::part, planner::ContourKind::hole};
constexpr planner::Convexity all_convexities[] = {planner::Convexity::tangent, planner::Convexity::convex,
                                                  planner::Convexity::concave};
constexpr planner::JointKind all_kinds[] = {planner::JointKind::line_line, planner::JointKind::line_arc,
                                            planner::JointKind::arc_line, planner::JointKind::arc_arc};
constexpr planner::Strategy all_strategies[] = {planner::Strategy::four_arc, planner::Strategy::pivot,
                                                planner::Strategy::extend};
constexpr planner::AccelModel all_accel_models[] = {planner::AccelModel::paper, planner::AccelModel::axis};
constexpr planner::FeedProfile all_feed_profiles[] = {planner::FeedProfile::trapezoid, planner::FeedProfile::s_curve};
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
  // written since the s-curve profile; older reports are trapezoid plans
  if (m.has("feed_profile")) {
    p.machine.feed_profile = parse_enum(m.at("feed_profile"), all_feed_profiles, "feed profile");
    p.machine.jerk_x_mm_per_s3 = m.at("jerk_x_mm_per_s3").number();
    p.machine.jerk_y_mm_per_s3 = m.at("jerk_y_mm_per_s3").number();
  }
  const Field pl = j.at("planner");
  p.planner.strategy = parse_enum(pl.at("strategy"), all_strategies, "strategy");
  p.planner.accel_model = parse_enum(pl.at("accel_model"), all_accel_models, "acceleration model");
  p.planner.aux_line_mm = pl.at("aux_line_mm").number();
  p.planner.tangent_tolerance_rad = pl.at("tangent_tolerance_rad").number();
  p.planner.pivot_min_turn_rad = pl.at("pivot_min_turn_rad").number();
  p.planner.lead_in_mm = pl.at("lead_in_mm").number();
  p.planner.fallback_theta1_fraction = pl.at("fallback_theta1_fraction").number();
  // written since the process model (schema version 2 reports without it: off)
  if (j.has("grinding")) {
    const Field g = j.at("grinding");
    detail::read_grinding_params([&g](const char* key) { return g.at(key).number(); }, p.grinding);
    try {
      p.grinding.validate();
    } catch (const Error& e) {
      g.fail(e.message());
    }
  }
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

/// A corner of report.json; servo: the run had a servo, and the corner gets
/// its tip overcut and the servo's errors over its transition (from r).
json corner_json(const planner::CornerRecord& c, const sim::CornerKinematics* k,
                 const sim::CornerRemoval* r, const removal::CornerShape* shape, bool servo = false) {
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
    // max_h_eq_mm: deprecated name of max_removed_area_per_path_mm, kept for
    // schema version 2 (docs/report-schema.md)
    j["removal"] = {{"max_removed_area_per_path_mm", r->max_h_eq_mm},
                    {"max_h_eq_mm", r->max_h_eq_mm},
                    {"max_a_e_mm", r->max_a_e_mm},
                    {"min_tip_clearance_mm", num(r->min_tip_clearance_mm)},
                    {"tip_clearance_at_a_mm", r->tip_clearance_at_a_mm},
                    {"tip_clearance_at_c_mm", r->tip_clearance_at_c_mm},
                    {"tip_clearance_at_e_mm", r->tip_clearance_at_e_mm},
                    {"tip_contact_length_mm", r->tip_contact_length_mm},
                    {"removed_mm2", r->removed_mm2}};
    if (servo) {
      j["overcut_mm"] = r->overcut_mm;
      j["max_contour_error_mm"] = r->max_contour_error_mm;
      j["max_following_error_mm"] = r->max_following_error_mm;
    }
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

/// report.json's contours: one entry per contour of a path with several,
/// in grinding order, with its figures.
json contours_json(const planner::ToolPath& path) {
  json list = json::object();  // filed under the 1-based id, as the corners are
  for (const planner::ContourRecord& c : path.contours) {
    double length = 0.0, time = 0.0;
    for (int i = c.first_move; i <= c.last_move; ++i) {
      const planner::Move& m = path.moves[static_cast<std::size_t>(i)];
      length += m.seg.length_mm();
      time += m.profile.duration_s();
    }
    json segments = json::array();
    for (const auto& seg : c.contour.segments) segments.push_back(segment_json(seg));
    json lines = json::array();
    for (const auto& o : c.contour.origins) lines.push_back(o.line);
    int convex = 0;
    for (int k = 0; k < c.corner_count; ++k)
      convex += path.corners[static_cast<std::size_t>(c.first_corner + k)].convexity ==
                        planner::Convexity::convex ? 1 : 0;
    list[std::to_string(c.id)] = json{{"id", c.id},
                    {"program_index", c.program_index},
                    {"kind", planner::to_string(c.kind)},
                    {"parent", c.parent},
                    {"ccw", c.ccw},
                    {"first_move", c.first_move},
                    {"last_move", c.last_move},
                    {"first_corner", c.first_corner},
                    {"corner_count", c.corner_count},
                    {"convex_corners", convex},
                    {"lead_in_mm", c.lead_in_mm},
                    {"path_length_mm", length},
                    {"time_s", time},
                    {"enclosed_area_mm2", std::abs(c.contour.signed_area_mm2())},
                    {"note", c.note},
                    {"source", c.contour.source},
                    {"lines", lines},
                    {"segments", segments}};
  }
  return {{"order", planner::to_string(path.params.planner.contour_order)},
          {"count", path.contours.size()},
          {"removal", "the first part's outer contour only (the engines do not grind holes yet)"},
          {"list", list}};
}

json plan_json(const planner::ToolPath& path) {
  json corners = json::array();
  for (const auto& c : path.corners) corners.push_back(corner_json(c, nullptr, nullptr, nullptr));
  if (!path.contours.empty())
    for (std::size_t k = 0; k < path.corners.size(); ++k) corners[k]["contour"] = path.corners[k].contour + 1;
  json out{{"params", params_json(path.params)},
           {"corners", std::move(corners)},
           {"length_mm", path.length_mm()},
           {"moves", path.moves.size()},
           {"cycle_time_s", path.duration_s()}};
  if (!path.contours.empty()) out["contours"] = contours_json(path);
  return out;
}

json run_json(const sim::RunResult& r) {
  const auto& s = r.samples;
  const auto& k = r.kinematics;
  json corners = json::object();
  // the servo's numbers only when the run had one (older reports have none)
  const bool servo = r.samples.has_servo() || r.max_following_error_mm > 0.0;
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
    corners[std::to_string(c.id)] = corner_json(c, ck, cr, cs, servo);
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
  const bool several = !r.path.contours.empty();
  for (const auto& m : r.path.moves) {
    moves.push_back(move_json(m));
    if (several) moves.back()["contour"] = m.contour;
  }
  if (several)
    for (const auto& c : r.path.corners) corners[std::to_string(c.id)]["contour"] = c.contour + 1;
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
        // *_h_eq_*: deprecated names of *_removed_area_per_path_*, kept
        // for schema version 2 (docs/report-schema.md)
        {"max_removed_area_per_path_mm", max_h},
        {"mean_removed_area_per_path_on_edges_mm", h_n ? h_sum / static_cast<double>(h_n) : 0.0},
        {"median_removed_area_per_path_on_edges_mm", median_h},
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
  if (several) out["contours"] = contours_json(r.path);
  if (servo) {
    out["summary"]["max_contour_error_mm"] = r.max_contour_error_mm;
    out["summary"]["max_following_error_mm"] = r.max_following_error_mm;
    double max_tip_overcut = 0.0;
    for (const auto& c : r.corner_removal) max_tip_overcut = std::max(max_tip_overcut, c.overcut_mm);
    out["summary"]["max_tip_overcut_mm"] = max_tip_overcut;
    out["summary"]["median_contour_error_on_edges_mm"] = r.median_contour_error_on_edges_mm;
    out["summary"]["median_following_error_on_edges_mm"] = r.median_following_error_on_edges_mm;
  }
  detail::add_process_json(r, out);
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
    doc["runs"][nr.name] = run_json(nr.result);
    const double machining = nr.result.kinematics.cycle_time_s;
    const double wall = nr.result.wall_time_removal_s;
    timing["runs"][nr.name] = {{"removal_wall_time_s", wall},
                               {"real_time_factor", wall > 0 ? json(machining / wall) : json(nullptr)}};
  }
  doc["timing"] = timing;
  return doc;
}

namespace {

/// The name of a table file of the report: a plain file name in the report
/// folder (no folder part, no way out of the folder), ending in .csv.zst (a
/// plain .csv in schema version 1).
std::string table_file_name(const Field& f, bool compressed) {
  const std::string name = f.string();
  const std::string_view ext = compressed ? ".csv.zst" : ".csv";
  const bool plain = !name.empty() && name != "." && name != ".." &&
                     name.find_first_of(std::string_view("/\0", 2)) == std::string::npos;
  if (!plain || name.size() <= ext.size() || name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
    f.fail(fmt::format("'{}' is not the name of a {} file in the report folder", name, ext));
  return name;
}

/// Where the table files.<key> is and what report.json declares of it: its
/// decompressed size, bounded by read_file's limit on any input, and its
/// rows, bounded by what fits in that size.
detail::TableSource table_source(const Field& files, const std::string& key, const fs::path& dir, int version) {
  detail::TableSource src;
  src.compressed = version >= 2;
  src.file = dir / table_file_name(files.at(key), src.compressed);
  if (src.compressed) {
    src.max_csv_bytes = static_cast<std::size_t>(files.at(key + "_csv_bytes")
                                                     .integer(0, static_cast<long long>(max_input_file_bytes),
                                                              "the length of the decompressed text (bytes)"));
    const int columns = key == "samples" ? detail::samples_columns : detail::deviation_columns;
    src.rows = static_cast<std::size_t>(files.at(key + "_rows").integer(
        0, static_cast<long long>(src.max_csv_bytes / static_cast<std::size_t>(columns)),
        "a number of rows (each takes at least a byte per column)"));
  }
  return src;
}

/// report.json's contours (contours_json) back into path.contours.
void read_contours(const Field& cj, planner::ToolPath& path) {
  path.params.planner.contour_order = planner::parse_contour_order(cj.at("order").string());
  const auto list = cj.at("list").members();
  for (const auto& [key, c] : list) {
    planner::ContourRecord rec;
    rec.id = c.at("id").integer(1, static_cast<long long>(list.size()), "a contour number");
    if (key != std::to_string(rec.id)) c.at("id").fail(fmt::format("contour {} is filed under the key '{}'", rec.id, key));
    rec.program_index = c.at("program_index").integer(0, 1 << 30, "a contour index");
    rec.kind = parse_enum(c.at("kind"), all_contour_kinds, "contour kind");
    rec.parent = c.at("parent").integer(-1, 1 << 30, "a contour index (-1: none)");
    rec.ccw = c.at("ccw").boolean();
    rec.first_move = c.at("first_move").integer(0, 1 << 30, "a move index");
    rec.last_move = c.at("last_move").integer(rec.first_move, 1 << 30, "a move index");
    rec.first_corner = c.at("first_corner").integer(-1, 1 << 30, "a corner index (-1: none)");
    rec.corner_count = c.at("corner_count").integer(0, 1 << 30, "a corner count");
    rec.lead_in_mm = c.at("lead_in_mm").number();
    rec.note = c.at("note").string();
    rec.contour.source = c.at("source").string();
    for (const Field& seg : c.at("segments").elements()) rec.contour.segments.push_back(to_segment(seg));
    for (const Field& line : c.at("lines").elements())
      rec.contour.origins.push_back({line.integer(0, 1 << 30, "a line number"), 0});
    if (!rec.contour.origins.empty() && rec.contour.origins.size() != rec.contour.segments.size())
      c.at("lines").fail("one line per segment expected");
    path.contours.push_back(std::move(rec));
  }
  std::sort(path.contours.begin(), path.contours.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  for (std::size_t k = 0; k < path.contours.size(); ++k)
    if (path.contours[k].id != static_cast<int>(k) + 1)
      cj.at("list").fail(fmt::format("contour {} is listed twice or missing", k + 1));
}

/// One run of report.json (runs.<name>) as far as report.json holds it;
/// read_tables reads its tables.
sim::RunResult read_run(const Field& rj) {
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
  if (rj.has("contours")) read_contours(rj.at("contours"), r.path);
  for (const Field& m : moves) {
    if (r.path.contours.empty()) {
      r.path.moves.push_back(to_move(m, n_corners, n_segments));
      continue;
    }
    // a move's source segment is one of its own contour's
    const int c = m.at("contour").integer(0, static_cast<long>(r.path.contours.size()) - 1, "a contour index");
    const planner::ContourRecord& rec = r.path.contours[static_cast<std::size_t>(c)];
    r.path.moves.push_back(to_move(m, n_corners, static_cast<int>(rec.contour.segments.size())));
    r.path.moves.back().contour = c;
  }
  // Corners are filed under their number: ids 1..n, each once.
  for (const auto& [key, c] : corners) {
    planner::CornerRecord rec = to_corner(c, n_corners, n_moves);
    if (key != std::to_string(rec.id))
      c.at("id").fail(fmt::format("corner {} is filed under the key '{}'", rec.id, key));
    const int idx = rec.id - 1;
    if (!r.path.contours.empty())
      rec.contour = c.at("contour").integer(1, static_cast<long>(r.path.contours.size()), "a contour number") - 1;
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
      // with a servo only (schema-version-2 reports written before it have none)
      cr.overcut_mm = c.has("overcut_mm") ? c.at("overcut_mm").number() : std::max(0.0, -cr.min_tip_clearance_mm);
      if (c.has("max_contour_error_mm")) cr.max_contour_error_mm = c.at("max_contour_error_mm").number();
      if (c.has("max_following_error_mm")) cr.max_following_error_mm = c.at("max_following_error_mm").number();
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
  if (sm.has("max_contour_error_mm")) r.max_contour_error_mm = sm.at("max_contour_error_mm").number();
  if (sm.has("max_following_error_mm")) r.max_following_error_mm = sm.at("max_following_error_mm").number();
  if (sm.has("median_contour_error_on_edges_mm"))
    r.median_contour_error_on_edges_mm = sm.at("median_contour_error_on_edges_mm").number();
  if (sm.has("median_following_error_on_edges_mm"))
    r.median_following_error_on_edges_mm = sm.at("median_following_error_on_edges_mm").number();
  const Field shape = rj.at("shape");
  r.shape.part_polygon = to_polygon(shape.at("part_polygon"));
  r.shape.blank_polygon = to_polygon(shape.at("blank_polygon"));
  for (const Field& ring : shape.at("remaining_rings").elements()) r.shape.remaining_rings.push_back(to_polygon(ring));
  return r;
}

/// The tables of the run rj (its samples, unless none were written, and its
/// deviation) into r; returns which cycles the samples hold.
SampleSelection read_tables(const Field& rj, const fs::path& dir, int version, sim::RunResult& r) {
  const Field files = rj.at("files");
  detail::SampleBounds b;
  b.n_moves = static_cast<int>(r.path.moves.size());
  b.n_corners = static_cast<int>(r.path.corners.size());
  b.n_convex = static_cast<int>(std::count_if(r.path.corners.begin(), r.path.corners.end(), [](const auto& c) {
    return c.convexity == planner::Convexity::convex;
  }));
  b.with_removal = rj.at("summary").at("removal").boolean();
  SampleSelection sel;
  if (version >= 2) {
    const Field every = files.at("samples_every");
    const int n = every.integer(0, static_cast<long long>(max_sample_stride), "the stride of the samples (0: none)");
    const bool none = files.at("samples").raw().is_null();
    if (none != (n == 0))
      every.fail(fmt::format("is {} but files.samples is {}: a file is written exactly when the stride is not 0", n,
                             none ? "null" : "a file"));
    if (n == 0) sel.mode = SampleSelection::Mode::none;
    if (n >= 2) sel.mode = SampleSelection::Mode::every, sel.every = static_cast<std::size_t>(n);
  }
  if (sel.mode != SampleSelection::Mode::none)
    detail::read_samples_table(table_source(files, "samples", dir, version), b, r);
  detail::read_deviation_table(table_source(files, "deviation", dir, version), r.shape);
  return sel;
}

}  // namespace

LoadedReport load_report(const fs::path& dir, const RunRead& on_run_read) {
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
    if (version == j.end() || !version->is_number_integer() || *version < oldest_report_schema_version ||
        *version > report_schema_version)
      throw Error(fmt::format("report schema version {} is not supported (this build reads versions {} to {})",
                              version == j.end() ? std::string("(none)") : version->dump(),
                              oldest_report_schema_version, report_schema_version),
                  where);
    const int v = version->get<int>();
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
    std::vector<Field> run_fields;
    for (const Field& name_f : doc.at("strategies").elements()) {
      NamedRun nr;
      nr.name = name_f.string();
      run_fields.push_back(runs.at(nr.name));
      nr.result = read_run(run_fields.back());
      out.runs.push_back(std::move(nr));
    }
    // The tables are most of the work and independent: one thread a run, up
    // to the cores there are (report.json is only read, which is safe from
    // several threads). The first failing run's Error is the one thrown.
    out.samples.resize(out.runs.size());
    detail::parallel_for(out.runs.size(), [&](std::size_t i, const detail::ParallelStop&) {
      out.samples[i] = read_tables(run_fields[i], dir, v, out.runs[i].result);
      if (on_run_read) on_run_read(out, i);
    });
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
