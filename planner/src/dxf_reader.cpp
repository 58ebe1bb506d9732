// SPDX-License-Identifier: GPL-3.0-or-later
// ASCII DXF reader: a structural check of the whole file, dxflib for the
// entities, then chaining into closed loops.
#include <glassgrind/geometry/file.hpp>
#include <glassgrind/planner/dxf.hpp>

#include <dxflib/dl_creationadapter.h>
#include <dxflib/dl_dxf.h>

#include <fmt/format.h>

#include <Eigen/Core>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <unordered_map>

namespace glassgrind::planner {

using geometry::Segment;
using geometry::Vec2;

namespace {

/// Entity lengths below this are zero (mm): such entities are dropped.
constexpr double zero_length_mm = 1e-9;
/// A bulge below this is a straight polyline segment.
constexpr double straight_bulge = 1e-12;
/// An extrusion direction within this of ±Z is in the XY plane.
constexpr double planar_extrusion_tolerance = 1e-9;
/// Highest spline degree accepted.
constexpr int max_spline_degree = 25;
/// Layers named in the message when the requested layer has no geometry.
constexpr std::size_t max_layers_listed = 10;
/// Breakpoints used for a full ELLIPSE so its fit never starts with a zero chord.
constexpr int ellipse_quarters = 4;
/// DXF flag bits (group 70): POLYLINE closed; polygon mesh or polyface mesh;
/// VERTEX that is a spline frame control point (not on the curve).
constexpr int polyline_closed_flag = 1;
constexpr int polyline_mesh_flags = 16 | 64;
constexpr int vertex_frame_flag = 16;

struct Group {
  int code = 0;
  std::string_view value;
  int line = 0;  ///< line of the group code
};

/// One entity of the ENTITIES section with its sub-entities (POLYLINE:
/// VERTEX ... SEQEND; INSERT: ATTRIB ... SEQEND). subs[0] is the entity.
struct RawEntity {
  std::string type;
  int line = 0;
  std::string handle;
  std::string layer = "0";
  bool paper_space = false;
  std::vector<std::vector<Group>> subs;
};

struct Scan {
  std::vector<RawEntity> entities;
  std::optional<int> insunits;
  int insunits_line = 0;
  std::optional<int> measurement;
};

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\f\v");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\f\v");
  return s.substr(b, e - b + 1);
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return out;
}

std::string printable(std::string_view s, std::size_t max_chars = 24) {
  std::string out;
  for (char c : s.substr(0, max_chars)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u >= 0x7f) ? '?' : c;
  }
  if (s.size() > max_chars) out += "...";
  return out;
}

std::optional<long> parse_int(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  long v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
  return v;
}

std::optional<double> parse_real(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || s.empty() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

bool is_real_code(int c) {
  return (c >= 10 && c <= 59) || (c >= 110 && c <= 149) || (c >= 210 && c <= 239) ||
         (c >= 460 && c <= 469) || (c >= 1010 && c <= 1059);
}
bool is_int_code(int c) {
  return (c >= 60 && c <= 79) || (c >= 90 && c <= 99) || (c >= 170 && c <= 179) ||
         (c >= 270 && c <= 289) || (c >= 370 && c <= 389) || (c >= 400 && c <= 409) ||
         (c >= 1060 && c <= 1071);
}

/// The whole-file check: group pairs, sections, EOF; collects the ENTITIES
/// section and the unit variables.
Scan scan(std::string_view text, const std::string& file) {
  if (text.empty()) throw Error("the file is empty (0 bytes)", {file, 1, 0});
  // a UTF-8 byte order mark (some editors and Windows tools write one) is
  // not part of the first group code; the line count is unchanged
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  if (text.substr(0, 18) == "AutoCAD Binary DXF")
    throw Error("binary DXF is not supported: save the drawing as ASCII DXF", {file, 1, 0});
  Scan out;
  std::size_t pos = 0;
  int line_no = 0;
  auto next_line = [&]() -> std::optional<std::string_view> {
    if (pos >= text.size()) return std::nullopt;
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    std::string_view l = text.substr(pos, end - pos);
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    ++line_no;
    if (l.find('\0') != std::string_view::npos)
      throw Error("binary data (a NUL byte): this is not an ASCII DXF file", {file, line_no, 0});
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    return l;
  };

  enum class Section { none, header, entities, other };
  Section section = Section::none;
  bool in_section = false, want_name = false, saw_eof = false, saw_entities = false;
  std::string section_name;
  std::string header_var;
  RawEntity* current = nullptr;
  bool in_sub = false;  // groups go to a sub-entity of current
  for (;;) {
    const auto code_line = next_line();
    if (!code_line) break;
    const int code_at = line_no;
    const std::string_view code_text = trim(*code_line);
    if (code_text.empty() && trim(text.substr(pos)).empty()) break;  // trailing blank lines
    const auto code = parse_int(code_text);
    if (!code || *code < -5 || *code > 1071)
      throw Error(fmt::format("bad DXF group code '{}': this is not an ASCII DXF file, or it is "
                              "damaged",
                              printable(code_text)),
                  {file, code_at, 0});
    const auto value_line = next_line();
    if (!value_line)
      throw Error(fmt::format("truncated DXF file: group code {} has no value", *code),
                  {file, code_at, 0});
    const Group g{static_cast<int>(*code), *value_line, code_at};
    if (g.code == 999) continue;  // comment
    if (g.code == 0) {
      const std::string v = upper(trim(g.value));
      if (v == "EOF") {
        if (in_section)
          throw Error(fmt::format("damaged DXF file: EOF inside section {} (no ENDSEC)",
                                  section_name),
                      {file, code_at, 0});
        saw_eof = true;
        break;
      }
      if (v == "SECTION") {
        if (in_section)
          throw Error(fmt::format("damaged DXF file: SECTION inside section {} (no ENDSEC)",
                                  section_name),
                      {file, code_at, 0});
        in_section = true;
        want_name = true;
        section = Section::other;
        current = nullptr;
        continue;
      }
      if (v == "ENDSEC") {
        if (!in_section)
          throw Error("damaged DXF file: ENDSEC without SECTION", {file, code_at, 0});
        in_section = false;
        section = Section::none;
        current = nullptr;
        continue;
      }
      if (!in_section)
        throw Error(fmt::format("damaged DXF file: '{}' outside any section", printable(v)),
                    {file, code_at, 0});
      if (section == Section::entities) {
        const bool polyline = current && current->type == "POLYLINE";
        const bool insert = current && current->type == "INSERT";
        if ((v == "VERTEX" && polyline) || (v == "ATTRIB" && insert) ||
            (v == "SEQEND" && (polyline || insert))) {
          current->subs.push_back({g});
          in_sub = true;
        } else if (v == "VERTEX" || v == "SEQEND") {
          throw Error(fmt::format("damaged DXF file: {} without a POLYLINE", v), {file, code_at, 0});
        } else {
          // the entity's line is that of its type name, after the 0 group code
          out.entities.push_back(RawEntity{v, code_at + 1, "", "0", false, {{g}}});
          current = &out.entities.back();
          in_sub = false;
        }
      }
      continue;
    }
    if (want_name) {
      want_name = false;
      if (g.code != 2)
        throw Error("damaged DXF file: SECTION without a name (group 2)", {file, code_at, 0});
      section_name = upper(trim(g.value));
      if (section_name == "HEADER") section = Section::header;
      else if (section_name == "ENTITIES") section = Section::entities, saw_entities = true;
      continue;
    }
    if (section == Section::header) {
      if (g.code == 9) {
        header_var = upper(trim(g.value));
      } else if (g.code == 70 && (header_var == "$INSUNITS" || header_var == "$MEASUREMENT")) {
        const auto v = parse_int(g.value);
        if (!v)
          throw Error(fmt::format("bad number '{}' for {}", printable(g.value), header_var),
                      {file, code_at + 1, 0});
        if (header_var == "$INSUNITS") {
          out.insunits = static_cast<int>(*v);
          out.insunits_line = code_at + 1;
        } else {
          out.measurement = static_cast<int>(*v);
        }
      }
    } else if (section == Section::entities && current) {
      current->subs.back().push_back(g);
      if (!in_sub) {
        if (g.code == 5) current->handle = std::string(trim(g.value));
        if (g.code == 8) current->layer = std::string(trim(g.value));
        if (g.code == 67) current->paper_space = parse_int(g.value).value_or(0) == 1;
      }
    }
  }
  if (!saw_eof)
    throw Error(fmt::format("truncated DXF file: no EOF marker (the file ends at line {}{})",
                            line_no,
                            in_section ? fmt::format(", inside section {}", section_name) : ""),
                {file, std::max(line_no, 1), 0});
  if (!saw_entities)
    throw Error("the drawing has no ENTITIES section: no geometry", {file, line_no, 0});
  return out;
}

std::string describe(const RawEntity& e) {
  return e.handle.empty() ? e.type : fmt::format("{} (handle {})", e.type, e.handle);
}

/// Whether a polyline segment with this chord (mm) and bulge is a line.
bool straight_bulge_segment(double chord_mm, double bulge) {
  return std::abs(bulge) <= straight_bulge || 0.5 * std::abs(bulge) * chord_mm <= dxf_straight_sagitta_mm;
}

/// Radius (mm) of the arc a bulge makes over a chord (mm).
double bulge_radius_mm(double chord_mm, double bulge) {
  return chord_mm * (1.0 + bulge * bulge) / (4.0 * std::abs(bulge));
}

/// Range checks of a supported entity's coordinates, radius and bulges
/// against max_dxf_coordinate_mm, max_dxf_radius_mm and max_dxf_bulge (unit:
/// mm per drawing unit), each at the line of its group code. The numbers have
/// been parsed already (check_entity).
void check_ranges(const RawEntity& e, const std::string& file, double unit) {
  auto fail = [&](const std::string& msg, int line) {
    throw Error(fmt::format("{}: {}", describe(e), msg), {file, line, 0});
  };
  auto real = [](const Group& g) { return *parse_real(g.value); };
  const bool circular = e.type == "ARC" || e.type == "CIRCLE";
  // polyline vertices (x, y, bulge and the bulge's line) in order
  struct Vertex {
    Vec2 p = Vec2::Zero();
    double bulge = 0.0;
    int bulge_line = 0;
  };
  std::vector<Vertex> vertices;
  const bool lw = e.type == "LWPOLYLINE";
  for (std::size_t s = 0; s < e.subs.size(); ++s) {
    const auto& sub = e.subs[s];
    // a POLYLINE's VERTEX on the curve (spline frame points are skipped, as
    // for dxflib below)
    bool vertex = s > 0 && upper(trim(sub.front().value)) == "VERTEX";
    if (vertex) {
      for (const Group& g : sub)
        if (g.code == 70 && (parse_int(g.value).value_or(0) & vertex_frame_flag)) vertex = false;
      if (vertex) vertices.emplace_back();
    }
    for (const Group& g : sub) {
      if (g.code >= 10 && g.code <= 37) {
        const double v = real(g) * unit;
        if (!(std::abs(v) <= max_dxf_coordinate_mm))
          fail(fmt::format("coordinate {:g} mm (group {}) is out of range: coordinates beyond "
                           "+/-{:g} mm are refused",
                           v, g.code, max_dxf_coordinate_mm),
               g.line);
      }
      if (circular && s == 0 && g.code == 40 && !(std::abs(real(g) * unit) <= max_dxf_radius_mm))
        fail(fmt::format("radius {:g} mm is out of range: radii beyond {:g} mm (1 km) are refused, "
                         "no glass is that large",
                         real(g) * unit, max_dxf_radius_mm),
             g.line);
      if (!((lw && s == 0) || vertex)) continue;
      if (lw && g.code == 10) vertices.emplace_back();
      if (vertices.empty()) continue;
      Vertex& v = vertices.back();
      if (g.code == 10) v.p.x() = real(g) * unit;
      if (g.code == 20) v.p.y() = real(g) * unit;
      if (g.code == 42) {
        v.bulge = real(g);
        v.bulge_line = g.line;
        if (!(std::abs(v.bulge) <= max_dxf_bulge))
          fail(fmt::format("bulge {:g} (group 42) is out of range: beyond +/-{:g}, a near-full "
                           "circle no drawing means",
                           v.bulge, max_dxf_bulge),
               g.line);
      }
    }
  }
  if (vertices.size() < 2) return;
  int flags = 0;
  for (const Group& g : e.subs.front())
    if (g.code == 70) flags = static_cast<int>(parse_int(g.value).value_or(0));
  const std::size_t n = vertices.size(), count = (flags & polyline_closed_flag) ? n : n - 1;
  for (std::size_t i = 0; i < count; ++i) {
    const Vertex& a = vertices[i];
    const double chord = (vertices[(i + 1) % n].p - a.p).norm();
    if (chord <= zero_length_mm || straight_bulge_segment(chord, a.bulge)) continue;
    const double r = bulge_radius_mm(chord, a.bulge);
    if (!(r <= max_dxf_radius_mm))
      fail(fmt::format("bulge {:g} over a chord of {:.4f} mm makes an arc of radius {:g} mm, out "
                       "of range: radii beyond {:g} mm (1 km) are refused",
                       a.bulge, chord, r, max_dxf_radius_mm),
           a.bulge_line);
  }
}

/// Checks numbers and declared counts of a supported entity, so that dxflib
/// (which sizes its arrays from the declared counts) only sees sound data.
void check_entity(const RawEntity& e, const std::string& file) {
  auto fail = [&](const std::string& msg, int line) {
    throw Error(fmt::format("{}: {}", describe(e), msg), {file, line, 0});
  };
  for (const auto& sub : e.subs)
    for (const Group& g : sub) {
      // value errors point at the value's line, after its group code
      if (is_real_code(g.code) && !parse_real(g.value))
        fail(fmt::format("bad number '{}' for group code {}", printable(g.value), g.code),
             g.line + 1);
      if (is_int_code(g.code) && !parse_int(g.value))
        fail(fmt::format("bad integer '{}' for group code {}", printable(g.value), g.code),
             g.line + 1);
    }
  const auto& main = e.subs.front();
  auto declared = [&](int code) -> std::optional<long> {
    for (const Group& g : main)
      if (g.code == code) return parse_int(g.value);
    return std::nullopt;
  };
  auto count_of = [&](int code) {
    return static_cast<long>(std::count_if(main.begin(), main.end(),
                                           [&](const Group& g) { return g.code == code; }));
  };
  // each coordinate group must follow its x group (dxflib indexes by the x)
  auto check_order = [&](int x_code, std::initializer_list<int> followers) {
    long xs = 0;
    std::map<int, long> seen;
    for (const Group& g : main) {
      if (g.code == x_code) ++xs;
      for (int f : followers)
        if (g.code == f && ++seen[f] > xs)
          fail(fmt::format("damaged entity: group {} before its group {}", f, x_code), g.line);
    }
  };
  // dxflib sizes its arrays from a count group and resets its index there:
  // each count must be given once, before the items it counts
  auto count_before = [&](int count_code, std::initializer_list<int> items) {
    int seen = 0;
    for (const Group& g : main) {
      if (g.code == count_code && ++seen > 1)
        fail(fmt::format("damaged entity: group {} given twice", count_code), g.line);
      for (int item : items)
        if (g.code == item && seen == 0)
          fail(fmt::format("damaged entity: group {} before the count (group {})", item, count_code),
               g.line);
    }
  };
  if (e.type == "LWPOLYLINE") {
    count_before(90, {10, 20, 30, 42});
    const long n = count_of(10);
    const auto d = declared(90);
    if (!d || *d != n)
      fail(fmt::format("damaged entity: it declares {} vertices (group 90) but has {}",
                       d ? fmt::format("{}", *d) : std::string("no"), n),
           e.line);
    if (n > max_dxf_entity_points) fail("too many vertices", e.line);
    if (n < 2) fail("a polyline needs at least 2 vertices", e.line);
    check_order(10, {20, 30, 40, 41, 42, 91});
  } else if (e.type == "SPLINE") {
    count_before(71, {});
    count_before(72, {40});
    count_before(73, {10, 20, 30, 41});
    count_before(74, {11, 21, 31});
    const long nk = count_of(40), nc = count_of(10), nf = count_of(11), nw = count_of(41);
    const auto dk = declared(72), dc = declared(73), df = declared(74);
    if (dk.value_or(0) != nk || dc.value_or(0) != nc || df.value_or(0) != nf)
      fail(fmt::format("damaged entity: it declares {} knots, {} control points and {} fit "
                       "points (groups 72-74) but has {}, {} and {}",
                       dk.value_or(0), dc.value_or(0), df.value_or(0), nk, nc, nf),
           e.line);
    if (nw != 0 && nw != nc)
      fail(fmt::format("damaged entity: {} weights for {} control points", nw, nc), e.line);
    if (nk > max_dxf_entity_points || nc > max_dxf_entity_points || nf > max_dxf_entity_points)
      fail("too many knots or points", e.line);
    check_order(10, {20, 30});
    check_order(11, {21, 31});
    const long degree = declared(71).value_or(0);
    if (degree < 1 || degree > max_spline_degree)
      fail(fmt::format("unsupported spline degree {} (group 71)", degree), e.line);
  }
}

// ---------------------------------------------------------------------------
// dxflib callbacks

struct Decoded {
  enum class Kind { line, arc, circle, ellipse, polyline, spline } kind = Kind::line;
  Vec2 p0 = Vec2::Zero(), p1 = Vec2::Zero();  ///< line ends; arc/circle/ellipse centre in p0
  double radius = 0.0, a1 = 0.0, a2 = 0.0;    ///< arc (degrees), ellipse (parameters, rad)
  Vec2 major = Vec2::Zero();                  ///< ellipse major axis end (relative)
  double ratio = 1.0;
  int flags = 0;
  double extrusion[3] = {0.0, 0.0, 1.0};
  std::vector<Eigen::Vector3d> vertices;      ///< polyline: x, y, bulge
  int degree = 0;
  std::vector<double> knots;
  std::vector<Eigen::Vector3d> controls;      ///< spline: x, y, weight
};

class Collector : public DL_CreationAdapter {
 public:
  std::vector<Decoded> out;

  void addLine(const DL_LineData& d) override {
    Decoded& e = push(Decoded::Kind::line);
    e.p0 = {d.x1, d.y1};
    e.p1 = {d.x2, d.y2};
  }
  void addArc(const DL_ArcData& d) override {
    Decoded& e = push(Decoded::Kind::arc);
    e.p0 = {d.cx, d.cy};
    e.radius = d.radius;
    e.a1 = d.angle1;
    e.a2 = d.angle2;
  }
  void addCircle(const DL_CircleData& d) override {
    Decoded& e = push(Decoded::Kind::circle);
    e.p0 = {d.cx, d.cy};
    e.radius = d.radius;
  }
  void addEllipse(const DL_EllipseData& d) override {
    Decoded& e = push(Decoded::Kind::ellipse);
    e.p0 = {d.cx, d.cy};
    e.major = {d.mx, d.my};
    e.ratio = d.ratio;
    e.a1 = d.angle1;
    e.a2 = d.angle2;
  }
  void addPolyline(const DL_PolylineData& d) override {
    Decoded& e = push(Decoded::Kind::polyline);
    e.flags = d.flags;
    in_polyline_ = true;
  }
  void addVertex(const DL_VertexData& d) override {
    if (in_polyline_ && !out.empty()) out.back().vertices.emplace_back(d.x, d.y, d.bulge);
  }
  void endSequence() override { in_polyline_ = false; }
  void addSpline(const DL_SplineData& d) override {
    Decoded& e = push(Decoded::Kind::spline);
    e.degree = static_cast<int>(d.degree);
    e.flags = d.flags;
    in_spline_ = true;
  }
  void addControlPoint(const DL_ControlPointData& d) override {
    if (in_spline_ && !out.empty()) out.back().controls.emplace_back(d.x, d.y, d.w);
  }
  void addKnot(const DL_KnotData& d) override {
    if (in_spline_ && !out.empty()) out.back().knots.push_back(d.k);
  }

 private:
  Decoded& push(Decoded::Kind kind) {
    in_polyline_ = in_spline_ = false;
    out.emplace_back();
    Decoded& e = out.back();
    e.kind = kind;
    const double* dir = getExtrusion()->getDirection();
    std::copy(dir, dir + 3, e.extrusion);
    return e;
  }
  bool in_polyline_ = false, in_spline_ = false;
};

// ---------------------------------------------------------------------------
// entities to segments

/// A B-spline or NURBS curve mapped to t ∈ [0, 1].
class Nurbs {
 public:
  Nurbs(int degree, std::vector<double> knots, std::vector<Eigen::Vector3d> homog)
      : p_(degree), knots_(std::move(knots)), h_(std::move(homog)) {
    const int n = static_cast<int>(h_.size());
    lo_ = knots_[static_cast<std::size_t>(p_)];
    hi_ = knots_[static_cast<std::size_t>(n)];
    for (double k : knots_) t_.push_back((k - lo_) / (hi_ - lo_));
    for (int i = 0; i + 1 < n; ++i) {
      const double den = knots_[static_cast<std::size_t>(i + p_ + 1)] - knots_[static_cast<std::size_t>(i + 1)];
      dh_.push_back(den > 0.0 ? Eigen::Vector3d(p_ * (h_[static_cast<std::size_t>(i + 1)] - h_[static_cast<std::size_t>(i)]) / den)
                              : Eigen::Vector3d::Zero());
    }
  }
  /// The distinct interior knots, in t.
  std::vector<double> breakpoints() const {
    std::vector<double> b;
    for (double t : t_)
      if (t > 0.0 && t < 1.0 && (b.empty() || t > b.back())) b.push_back(t);
    return b;
  }
  Vec2 point(double t) const {
    const int s = span(t);
    const Eigen::Vector3d h = de_boor(h_, p_, 0, s, u_of(t));
    return {h.x() / h.z(), h.y() / h.z()};
  }
  Vec2 derivative(double t) const {
    const int s = span(t);
    const double u = u_of(t);
    const Eigen::Vector3d h = de_boor(h_, p_, 0, s, u);
    const Eigen::Vector3d dh = p_ >= 1 ? de_boor(dh_, p_ - 1, 1, s - 1, u) : Eigen::Vector3d::Zero();
    const Vec2 c(h.x() / h.z(), h.y() / h.z());
    const Vec2 dc = (Vec2(dh.x(), dh.y()) - dh.z() * c) / h.z();
    return dc * (hi_ - lo_);
  }

 private:
  double u_of(double t) const { return lo_ + t * (hi_ - lo_); }
  /// Largest non-empty span [knot s, knot s+1) with t_[s] <= t, s in [p, n-1].
  int span(double t) const {
    const int n = static_cast<int>(h_.size());
    auto first = t_.begin() + p_, last = t_.begin() + n + 1;
    int s = static_cast<int>(std::upper_bound(first, last, t) - t_.begin()) - 1;
    s = std::clamp(s, p_, n - 1);
    while (s > p_ && !(t_[static_cast<std::size_t>(s)] < t_[static_cast<std::size_t>(s + 1)])) --s;
    return s;
  }
  /// de Boor's algorithm for control points c of degree p over knots
  /// starting at knots_[offset], in span s.
  Eigen::Vector3d de_boor(const std::vector<Eigen::Vector3d>& c, int p, int offset, int s,
                          double u) const {
    std::vector<Eigen::Vector3d> d(static_cast<std::size_t>(p + 1));
    for (int j = 0; j <= p; ++j) d[static_cast<std::size_t>(j)] = c[static_cast<std::size_t>(j + s - p)];
    auto k = [&](int i) { return knots_[static_cast<std::size_t>(i + offset)]; };
    for (int r = 1; r <= p; ++r)
      for (int j = p; j >= r; --j) {
        const double den = k(j + 1 + s - r) - k(j + s - p);
        const double alpha = den > 0.0 ? (u - k(j + s - p)) / den : 0.0;
        d[static_cast<std::size_t>(j)] = (1.0 - alpha) * d[static_cast<std::size_t>(j - 1)] + alpha * d[static_cast<std::size_t>(j)];
      }
    return d[static_cast<std::size_t>(p)];
  }

  int p_;
  std::vector<double> knots_;
  std::vector<Eigen::Vector3d> h_, dh_;
  std::vector<double> t_;
  double lo_ = 0.0, hi_ = 1.0;
};

/// A run of segments from one entity, to be chained.
struct Piece {
  std::vector<Segment> segs;
  std::size_t entity = 0;  ///< index into the kept entities
  bool curve = false;      ///< fitted SPLINE or ELLIPSE
  Vec2 start() const { return segs.front().start; }
  Vec2 end() const { return segs.back().end; }
};

struct Builder {
  const std::string& file;
  const DxfOptions& options;
  double unit = 1.0;
  std::vector<const RawEntity*> kept;
  std::vector<Piece> pieces;
  std::size_t zero_length = 0;
  std::size_t fitted_curves = 0, fitted_segments = 0;
  long evaluations = 0;  ///< curve points evaluated by the fits so far

  [[noreturn]] void fail(std::size_t entity, const std::string& msg) const {
    const RawEntity& e = *kept[entity];
    throw Error(fmt::format("{}: {}", describe(e), msg), {file, e.line, 0});
  }

  Vec2 scaled(std::size_t entity, const Vec2& p) const {
    const Vec2 q = p * unit;
    if (!(std::abs(q.x()) <= max_dxf_coordinate_mm && std::abs(q.y()) <= max_dxf_coordinate_mm))
      fail(entity, fmt::format("coordinate ({}, {}) mm is out of range (beyond {:g} mm)", q.x(),
                               q.y(), max_dxf_coordinate_mm));
    return q;
  }

  /// Whether an OCS entity is mirrored (extrusion −Z); throws if not planar.
  bool mirrored(std::size_t entity, const Decoded& d) const {
    const double x = d.extrusion[0], y = d.extrusion[1], z = d.extrusion[2];
    const double n = std::sqrt(x * x + y * y + z * z);
    if (!(n > 0.0) || std::abs(x) > planar_extrusion_tolerance * n ||
        std::abs(y) > planar_extrusion_tolerance * n)
      fail(entity, fmt::format("not in the XY plane (extrusion direction ({}, {}, {}))", x, y, z));
    return z < 0.0;
  }

  void add(std::size_t entity, std::vector<Segment> segs, bool curve) {
    std::vector<Segment> keep;
    for (Segment& s : segs) {
      if (s.length_mm() <= zero_length_mm) continue;
      if (!keep.empty()) s.start = keep.back().end;
      keep.push_back(s);
    }
    if (keep.empty()) {
      ++zero_length;
      return;
    }
    pieces.push_back({std::move(keep), entity, curve});
  }

  Segment bulge_segment(const Vec2& a, const Vec2& b, double bulge) const {
    const double chord = (b - a).norm();
    if (straight_bulge_segment(chord, bulge)) return Segment::line(a, b);
    const Vec2 u = (b - a) / chord, m = 0.5 * (a + b);
    const double theta = 4.0 * std::atan(bulge);  // signed included angle
    const Vec2 c = m + geometry::perp_left(u) * (0.5 * chord * (1.0 - bulge * bulge) / (2.0 * bulge));
    Segment s = Segment::arc(c, (a - c).norm(), geometry::angle_of(a - c), theta);
    s.start = a;
    s.end = b;
    return s;
  }

  void build(std::size_t k, const Decoded& d) {
    using K = Decoded::Kind;
    switch (d.kind) {
      case K::line:
        add(k, {Segment::line(scaled(k, d.p0), scaled(k, d.p1))}, false);
        break;
      case K::arc:
      case K::circle: {
        const bool mirror = mirrored(k, d);
        if (!(d.radius > 0.0) || !std::isfinite(d.radius))
          fail(k, fmt::format("radius {} is not positive", d.radius));
        Vec2 c = d.p0;
        double a0 = 0.0, sweep = geometry::two_pi;
        if (d.kind == K::arc) {
          a0 = geometry::deg_to_rad(d.a1);
          sweep = geometry::wrap_two_pi(geometry::deg_to_rad(d.a2) - a0);
          if (sweep <= geometry::angle_tolerance_rad) sweep = geometry::two_pi;
        }
        if (mirror) {
          c.x() = -c.x();
          a0 = geometry::pi - a0;
          sweep = -sweep;
        }
        const Vec2 centre = scaled(k, c);
        Segment s = Segment::arc(centre, d.radius * unit, a0, sweep);
        if (std::abs(sweep) >= geometry::two_pi) s.end = s.start;
        add(k, {s}, false);
        break;
      }
      case K::ellipse: {
        if (!(d.ratio > 0.0 && d.ratio <= 1.0))
          fail(k, fmt::format("axis ratio {} is outside (0, 1]", d.ratio));
        const bool mirror = mirrored(k, d);
        const Vec2 c = scaled(k, d.p0), major = scaled(k, d.major);
        if (major.norm() <= zero_length_mm) fail(k, "zero major axis");
        const Vec2 minor = d.ratio * (mirror ? geometry::perp_right(major) : geometry::perp_left(major));
        const double t0 = d.a1;
        double sweep = geometry::wrap_two_pi(d.a2 - d.a1);
        if (sweep <= geometry::angle_tolerance_rad) sweep = geometry::two_pi;
        const geometry::ParametricCurve curve{
            [=](double t) {
              const double th = t0 + t * sweep;
              return Vec2(c + std::cos(th) * major + std::sin(th) * minor);
            },
            [=](double t) {
              const double th = t0 + t * sweep;
              return Vec2(sweep * (-std::sin(th) * major + std::cos(th) * minor));
            }};
        std::vector<double> breaks;
        for (int q = 1; q < ellipse_quarters; ++q) breaks.push_back(double(q) / ellipse_quarters);
        fit(k, curve, breaks);
        break;
      }
      case K::polyline: {
        if (d.flags & polyline_mesh_flags) return;  // meshes: counted as ignored by the caller
        const bool mirror = mirrored(k, d);
        const bool closed = d.flags & polyline_closed_flag;
        std::vector<Eigen::Vector3d> v = d.vertices;
        if (v.size() < 2) fail(k, "a polyline needs at least 2 vertices");
        std::vector<Segment> segs;
        const std::size_t n = v.size(), count = closed ? n : n - 1;
        for (std::size_t i = 0; i < count; ++i) {
          const auto& a = v[i];
          const auto& b = v[(i + 1) % n];
          Vec2 pa(a.x(), a.y()), pb(b.x(), b.y());
          double bulge = a.z();
          if (mirror) {
            pa.x() = -pa.x();
            pb.x() = -pb.x();
            bulge = -bulge;
          }
          pa = scaled(k, pa);
          pb = scaled(k, pb);
          if ((pb - pa).norm() <= zero_length_mm) continue;
          segs.push_back(bulge_segment(pa, pb, bulge));
        }
        add(k, std::move(segs), false);
        break;
      }
      case K::spline: {
        const int p = d.degree;
        if (p < 1 || p > max_spline_degree)
          fail(k, fmt::format("unsupported spline degree {} (group 71)", p));
        const std::size_t nc = d.controls.size();
        if (nc == 0)
          fail(k, "a SPLINE given by fit points only is not supported: export it with control "
                  "points");
        if (d.knots.size() != nc + static_cast<std::size_t>(p) + 1)
          fail(k, fmt::format("{} knots do not fit {} control points of degree {} (expected {})",
                              d.knots.size(), nc, p, nc + static_cast<std::size_t>(p) + 1));
        for (std::size_t i = 0; i + 1 < d.knots.size(); ++i)
          if (!(d.knots[i] <= d.knots[i + 1])) fail(k, "the knots decrease");
        if (!(d.knots[static_cast<std::size_t>(p)] < d.knots[nc]))
          fail(k, "the knot vector spans no parameter range");
        std::vector<Eigen::Vector3d> h;
        for (const auto& cp : d.controls) {
          const double w = cp.z();  // dxflib gives 1 where the file has no weights
          if (!(w > 0.0)) fail(k, fmt::format("control point weight {} is not positive", w));
          const Vec2 q = scaled(k, Vec2(cp.x(), cp.y()));
          h.emplace_back(q.x() * w, q.y() * w, w);
        }
        const Nurbs nurbs(p, d.knots, std::move(h));
        const geometry::ParametricCurve curve{[nurbs](double t) { return nurbs.point(t); },
                                              [nurbs](double t) { return nurbs.derivative(t); }};
        fit(k, curve, nurbs.breakpoints());
        break;
      }
    }
  }

  /// Counts one curve evaluation against options.max_curve_evaluations.
  void spend() {
    if (++evaluations > options.max_curve_evaluations)
      throw Error(fmt::format("fitting the curve with arcs to {} mm needs more than {} curve "
                              "evaluations (the drawing's curves are too large or too wild for "
                              "the tolerance): loosen the curve tolerance or simplify the curve",
                              options.curve_tolerance_mm, options.max_curve_evaluations));
  }

  void fit(std::size_t k, const geometry::ParametricCurve& raw, const std::vector<double>& breaks) {
    const geometry::ParametricCurve curve{[&](double t) {
                                            spend();
                                            return raw.point(t);
                                          },
                                          [&](double t) {
                                            spend();
                                            return raw.derivative(t);
                                          }};
    std::vector<Segment> segs;
    try {
      segs = geometry::fit_biarcs(curve, options.curve_tolerance_mm, breaks);
    } catch (const Error& e) {
      fail(k, e.message());
    }
    if (segs.empty()) {
      ++zero_length;
      return;
    }
    ++fitted_curves;
    fitted_segments += segs.size();
    add(k, std::move(segs), true);
  }
};

// ---------------------------------------------------------------------------
// chaining

struct Link {
  std::size_t piece = 0;
  bool reversed = false;
};

struct Chainer {
  const std::vector<Piece>& pieces;
  double tol;
  double cell;
  std::unordered_map<long long, std::vector<std::pair<std::size_t, bool>>> grid;  // piece, at_end
  std::vector<bool> used;

  Chainer(const std::vector<Piece>& p, double tolerance)
      : pieces(p), tol(tolerance), cell(2.0 * tolerance), used(p.size(), false) {}

  std::pair<long long, long long> cell_of(const Vec2& q) const {
    return {static_cast<long long>(std::floor(q.x() / cell)),
            static_cast<long long>(std::floor(q.y() / cell))};
  }
  static long long key(long long i, long long j) {
    // unsigned: wraps instead of overflowing
    return static_cast<long long>(static_cast<unsigned long long>(i) * 73856093ULL ^
                                  static_cast<unsigned long long>(j) * 19349663ULL);
  }

  void insert(std::size_t i) {
    for (bool at_end : {false, true}) {
      const auto [cx, cy] = cell_of(at_end ? pieces[i].end() : pieces[i].start());
      grid[key(cx, cy)].push_back({i, at_end});
    }
  }

  /// Unused piece ends within tol of q.
  std::vector<std::pair<std::size_t, bool>> near(const Vec2& q) const {
    std::vector<std::pair<std::size_t, bool>> out;
    const auto [cx, cy] = cell_of(q);
    for (long long i = cx - 1; i <= cx + 1; ++i)
      for (long long j = cy - 1; j <= cy + 1; ++j) {
        const auto it = grid.find(key(i, j));
        if (it == grid.end()) continue;
        for (const auto& [piece, at_end] : it->second) {
          if (used[piece]) continue;
          const Vec2 p = at_end ? pieces[piece].end() : pieces[piece].start();
          if ((p - q).norm() <= tol &&
              std::find(out.begin(), out.end(), std::make_pair(piece, at_end)) == out.end())
            out.push_back({piece, at_end});
        }
      }
    return out;
  }

  Vec2 start_of(const std::deque<Link>& c) const {
    const Piece& p = pieces[c.front().piece];
    return c.front().reversed ? p.end() : p.start();
  }
  Vec2 end_of(const std::deque<Link>& c) const {
    const Piece& p = pieces[c.back().piece];
    return c.back().reversed ? p.start() : p.end();
  }
};

std::string fmt_point(const Vec2& p) { return fmt::format("({:.4f}, {:.4f})", p.x(), p.y()); }

}  // namespace

void DxfOptions::validate() const {
  if (!(chain_tolerance_mm >= min_dxf_chain_tolerance_mm &&
        chain_tolerance_mm <= max_dxf_chain_tolerance_mm))
    throw Error(fmt::format("chain_tolerance_mm = {} is out of range: it must be at least {} mm "
                            "and at most {} mm",
                            chain_tolerance_mm, min_dxf_chain_tolerance_mm,
                            max_dxf_chain_tolerance_mm));
  if (!std::isfinite(curve_tolerance_mm) || curve_tolerance_mm < geometry::min_biarc_tolerance_mm)
    throw Error(fmt::format("curve_tolerance_mm = {} is out of range: it must be at least {} mm",
                            curve_tolerance_mm, geometry::min_biarc_tolerance_mm));
  if (contour_index < -1)
    throw Error(fmt::format("contour_index = {} is out of range: -1 (the largest loop) or an "
                            "index from 0",
                            contour_index));
  if (max_curve_evaluations < 1)
    throw Error(fmt::format("max_curve_evaluations = {} is out of range: it must be at least 1",
                            max_curve_evaluations));
}

DxfDrawing read_dxf(std::string_view text, std::string filename, const DxfOptions& options) {
  options.validate();
  const std::string& file = filename;
  DxfDrawing out;
  Scan sc = scan(text, file);

  // units
  double unit = 1.0;
  if (!sc.insunits || *sc.insunits == 0) {
    out.notes.push_back(fmt::format("no drawing units ($INSUNITS {}): taken as mm{}",
                                    sc.insunits ? "= 0" : "not set",
                                    sc.measurement && *sc.measurement == 0
                                        ? " (although $MEASUREMENT says imperial)"
                                        : ""));
  } else {
    static const std::map<int, std::pair<double, const char*>> units = {
        {1, {25.4, "inches"}},        {2, {304.8, "feet"}},       {4, {1.0, "mm"}},
        {5, {10.0, "cm"}},            {6, {1000.0, "m"}},         {8, {25.4e-6, "microinches"}},
        {9, {0.0254, "mils"}},        {10, {914.4, "yards"}},     {13, {1e-3, "microns"}},
        {14, {100.0, "decimetres"}}};
    const auto it = units.find(*sc.insunits);
    if (it == units.end())
      throw Error(fmt::format("unsupported drawing units $INSUNITS = {}: use mm, cm, m, inches "
                              "or feet",
                              *sc.insunits),
                  {file, sc.insunits_line, 0});
    unit = it->second.first;
    if (*sc.insunits != 4)
      out.notes.push_back(fmt::format("drawing units: {} ($INSUNITS = {}), converted to mm (x {})",
                                      it->second.second, *sc.insunits, unit));
    // mixed units: $MEASUREMENT (0 imperial, 1 metric) disagrees with $INSUNITS
    const bool imperial_units = *sc.insunits == 1 || *sc.insunits == 2 || *sc.insunits == 8 ||
                                *sc.insunits == 9 || *sc.insunits == 10;
    if (sc.measurement && (*sc.measurement == 0 || *sc.measurement == 1) &&
        (*sc.measurement == 0) != imperial_units)
      out.notes.push_back(fmt::format("mixed units: $MEASUREMENT = {} says {} but $INSUNITS = {} "
                                      "says {}; the coordinates are read in {} ($INSUNITS)",
                                      *sc.measurement, *sc.measurement == 0 ? "imperial" : "metric",
                                      *sc.insunits, it->second.second, it->second.second));
  }
  out.mm_per_unit = unit;

  // which entities to decode
  static const std::vector<std::string> supported = {"LINE",       "ARC",      "CIRCLE", "ELLIPSE",
                                                     "LWPOLYLINE", "POLYLINE", "SPLINE"};
  const std::string layer = upper(options.layer);
  std::map<std::string, std::size_t> ignored, layers_seen, other_layers;
  std::size_t paper = 0;
  std::vector<const RawEntity*> kept;
  for (const RawEntity& e : sc.entities) {
    const bool known = std::find(supported.begin(), supported.end(), e.type) != supported.end();
    if (known) ++layers_seen[e.layer];
    if (e.paper_space) {
      ++paper;
      continue;
    }
    if (!layer.empty() && upper(e.layer) != layer) {
      if (known) ++other_layers[e.layer];
      continue;
    }
    if (!known) {
      ++ignored[e.type];
      continue;
    }
    if (e.type == "POLYLINE") {
      int flags = 0;
      for (const Group& g : e.subs.front())
        if (g.code == 70) flags = static_cast<int>(parse_int(g.value).value_or(0));
      if (flags & polyline_mesh_flags) {
        ++ignored["POLYLINE (mesh)"];
        continue;
      }
    }
    check_entity(e, file);
    check_ranges(e, file, unit);
    kept.push_back(&e);
  }
  if (!ignored.empty()) {
    std::string list;
    for (const auto& [type, n] : ignored) list += fmt::format("{}{} {}", list.empty() ? "" : ", ", n, type);
    out.notes.push_back(fmt::format("ignored entities: {}{}", list,
                                    ignored.count("INSERT") ? " (block references are not expanded)" : ""));
  }
  if (paper > 0) out.notes.push_back(fmt::format("{} entities in paper space ignored", paper));
  if (!other_layers.empty()) {
    std::size_t n = 0;
    for (const auto& [l, k] : other_layers) n += k;
    out.notes.push_back(fmt::format("{} entities on other layers than '{}' ignored", n, options.layer));
  }
  if (kept.empty()) {
    if (!layer.empty()) {
      std::string list;
      std::size_t listed = 0;
      for (const auto& [l, n] : layers_seen)
        if (listed++ < max_layers_listed) list += fmt::format("{}'{}' ({})", list.empty() ? "" : ", ", l, n);
      throw Error(fmt::format("no LINE, ARC, CIRCLE, ELLIPSE, POLYLINE or SPLINE on layer '{}'{}",
                              options.layer,
                              list.empty() ? std::string() : "; layers with geometry: " + list),
                  {file, 0, 0});
    }
    throw Error("no LINE, ARC, CIRCLE, ELLIPSE, POLYLINE or SPLINE in the drawing: no contour",
                {file, 0, 0});
  }

  // the filtered stream for dxflib: only what was checked above
  std::string stream = "0\nSECTION\n2\nENTITIES\n";
  for (const RawEntity* e : kept) {
    bool seqend = false;
    for (std::size_t s = 0; s < e->subs.size(); ++s) {
      const auto& sub = e->subs[s];
      if (s > 0) {
        const std::string type = upper(trim(sub.front().value));
        if (type == "SEQEND") seqend = true;
        if (type == "VERTEX") {
          // spline frame control points are not on the curve
          bool frame = false;
          for (const Group& g : sub)
            if (g.code == 70) frame = (parse_int(g.value).value_or(0) & vertex_frame_flag) != 0;
          if (frame) continue;
        }
      }
      for (const Group& g : sub) stream += fmt::format("{}\n{}\n", g.code, trim(g.value));
    }
    if (e->type == "POLYLINE" && !seqend) stream += "0\nSEQEND\n";
  }
  stream += "0\nENDSEC\n0\nEOF\n";
  Collector collector;
  {
    DL_Dxf dxf;
    std::istringstream in(stream);
    bool ok = false;
    try {
      ok = dxf.in(in, &collector);
    } catch (const std::exception& e) {
      throw Error(fmt::format("dxflib could not read the entities: {}", e.what()), {file, 0, 0});
    }
    if (!ok) throw Error("dxflib could not read the entities", {file, 0, 0});
  }
  if (collector.out.size() != kept.size())
    throw Error(fmt::format("dxflib decoded {} of the {} entities: the file is damaged",
                            collector.out.size(), kept.size()),
                {file, 0, 0});

  Builder b{file, options, unit, kept, {}, 0, 0, 0};
  for (std::size_t k = 0; k < kept.size(); ++k) b.build(k, collector.out[k]);
  if (b.zero_length > 0)
    out.notes.push_back(fmt::format("{} zero-length entities dropped", b.zero_length));
  if (b.fitted_curves > 0)
    out.notes.push_back(fmt::format("{} SPLINE/ELLIPSE entities fitted with {} arcs and lines "
                                    "within {} mm",
                                    b.fitted_curves, b.fitted_segments, options.curve_tolerance_mm));
  if (b.pieces.empty()) throw Error("every entity of the drawing has zero length: no contour", {file, 0, 0});

  // chain
  const double tol = options.chain_tolerance_mm;
  Chainer ch(b.pieces, tol);
  std::vector<std::deque<Link>> loops, open;
  for (std::size_t i = 0; i < b.pieces.size(); ++i) {
    if ((b.pieces[i].end() - b.pieces[i].start()).norm() <= tol) {
      ch.used[i] = true;
      loops.push_back({{i, false}});
    } else {
      ch.insert(i);
    }
  }
  auto entity_at = [&](std::size_t piece) -> const RawEntity& { return *kept[b.pieces[piece].entity]; };
  auto branch_error = [&](const Vec2& q, std::size_t ends, std::size_t piece) {
    throw Error(fmt::format("{} entity ends meet at {}: the drawing branches there, so the "
                            "contour is ambiguous",
                            ends, fmt_point(q)),
                {file, entity_at(piece).line, 0});
  };
  for (std::size_t i = 0; i < b.pieces.size(); ++i) {
    if (ch.used[i]) continue;
    ch.used[i] = true;
    std::deque<Link> chain{{i, false}};
    bool closed = false;
    for (;;) {
      const Vec2 end = ch.end_of(chain);
      const auto cands = ch.near(end);
      const bool meets = (end - ch.start_of(chain)).norm() <= tol;
      if (meets && cands.empty()) {
        closed = true;
        break;
      }
      if (cands.size() + (meets ? 1 : 0) > 1)
        branch_error(end, cands.size() + (meets ? 2 : 1), chain.back().piece);
      if (cands.empty()) break;
      ch.used[cands[0].first] = true;
      chain.push_back({cands[0].first, cands[0].second});
    }
    if (!closed) {
      for (;;) {
        const Vec2 start = ch.start_of(chain);
        const auto cands = ch.near(start);
        if (cands.size() > 1) branch_error(start, cands.size() + 1, chain.front().piece);
        if (cands.empty()) break;
        ch.used[cands[0].first] = true;
        chain.push_front({cands[0].first, !cands[0].second});
      }
      open.push_back(std::move(chain));
    } else {
      loops.push_back(std::move(chain));
    }
  }
  if (!open.empty()) {
    const auto& c = open.front();
    const Vec2 end = ch.end_of(c), start = ch.start_of(c);
    Vec2 nearest = start;
    double gap = (end - start).norm();
    for (std::size_t k = 0; k < open.size(); ++k)
      for (const Vec2& q : {ch.start_of(open[k]), ch.end_of(open[k])}) {
        if (k == 0 && q == end) continue;
        if ((q - end).norm() < gap) {
          gap = (q - end).norm();
          nearest = q;
        }
      }
    const RawEntity& last = entity_at(c.back().piece);
    const RawEntity& first = entity_at(c.front().piece);
    throw Error(fmt::format("open chain: the entities do not close into a loop. The chain of {} "
                            "entit{} from {} ({} at line {}) ends at {} ({}); the nearest free "
                            "end is {}, a gap of {:.4f} mm (chain tolerance {} mm){}",
                            c.size(), c.size() == 1 ? "y" : "ies", fmt_point(start),
                            describe(first), first.line, fmt_point(end), describe(last),
                            fmt_point(nearest), gap, tol,
                            open.size() > 1 ? fmt::format("; {} open chains in all", open.size())
                                            : std::string()),
                {file, last.line, 0});
  }

  // loops to contours, largest area first
  struct Loop {
    geometry::Contour contour;
    std::vector<geometry::CurveSpan> curves;
    double area = 0.0;
    double largest_gap = 0.0;
  };
  std::vector<Loop> built;
  for (const auto& chain : loops) {
    Loop l;
    l.contour.source = file;
    for (const Link& link : chain) {
      const Piece& p = b.pieces[link.piece];
      std::vector<Segment> segs = p.segs;
      if (link.reversed) {
        std::reverse(segs.begin(), segs.end());
        for (auto& s : segs) s = s.reversed();
      }
      if (!l.contour.segments.empty()) {
        l.largest_gap = std::max(l.largest_gap, (segs.front().start - l.contour.segments.back().end).norm());
        segs.front().start = l.contour.segments.back().end;
      }
      geometry::CurveSpan span;
      span.first_segment = l.contour.segments.size();
      for (const auto& s : segs) {
        l.contour.segments.push_back(s);
        l.contour.origins.push_back({kept[p.entity]->line, 0});
      }
      if (p.curve) {
        span.last_segment = l.contour.segments.size() - 1;
        span.start_tangent = segs.front().start_tangent();
        span.end_tangent = segs.back().end_tangent();
        span.tolerance_mm = options.curve_tolerance_mm;
        l.curves.push_back(span);
      }
    }
    auto& segs = l.contour.segments;
    l.largest_gap = std::max(l.largest_gap, (segs.back().end - segs.front().start).norm());
    segs.back().end = segs.front().start;
    l.area = std::abs(l.contour.signed_area_mm2());
    built.push_back(std::move(l));
  }
  std::stable_sort(built.begin(), built.end(), [](const Loop& a, const Loop& c) { return a.area > c.area; });
  out.loop_count = built.size();
  const std::size_t index = options.contour_index < 0 ? 0 : static_cast<std::size_t>(options.contour_index);
  if (index >= built.size())
    throw Error(fmt::format("contour_index = {} is out of range: the drawing has {} closed loop{}",
                            options.contour_index, built.size(), built.size() == 1 ? "" : "s"),
                {file, 0, 0});
  if (options.contour_index < 0 && built.size() > 1) {
    // every loop: a part and its holes, or several parts; in drawing order
    // (by the first line of their entities)
    std::vector<std::size_t> order(built.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    auto first_line = [&](std::size_t k) {
      int line = std::numeric_limits<int>::max();
      for (const auto& o : built[k].contour.origins) line = std::min(line, o.line);
      return line;
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t c) { return first_line(a) < first_line(c); });
    double largest_gap = 0.0;
    for (std::size_t k : order) {
      largest_gap = std::max(largest_gap, built[k].largest_gap);
      out.contours.push_back({built[k].contour, built[k].curves, ContourKind::part, -1});
    }
    if (largest_gap > 0.0)
      out.notes.push_back(fmt::format("joints closed up to {:.2g} mm apart (chain tolerance {} mm)",
                                      largest_gap, tol));
    classify_and_note(out.contours, "closed loops", out.notes);
    // `contour` is the largest loop, as with one loop
    const std::size_t largest = static_cast<std::size_t>(
        std::find(order.begin(), order.end(), std::size_t{0}) - order.begin());
    out.contour = out.contours[largest].contour;
    out.curves = out.contours[largest].curves;
    return out;
  }
  Loop& chosen = built[index];
  if (built.size() > 1)
    out.notes.push_back(fmt::format("{} closed loops found; using {} (area {:.1f} mm^2); {} other{} "
                                    "ignored",
                                    built.size(),
                                    options.contour_index < 0 ? std::string("the largest, the outer contour")
                                                              : fmt::format("loop {} by decreasing area", index),
                                    chosen.area, built.size() - 1, built.size() == 2 ? "" : "s"));
  if (chosen.largest_gap > 0.0)
    out.notes.push_back(fmt::format("joints closed up to {:.2g} mm apart (chain tolerance {} mm)",
                                    chosen.largest_gap, tol));
  geometry::validate_closed(chosen.contour);
  out.contour = std::move(chosen.contour);
  out.curves = std::move(chosen.curves);
  out.notes.push_back(fmt::format("contour: {}", contour_note(out.contour)));
  out.contours.push_back({out.contour, out.curves, ContourKind::part, -1});
  return out;
}

DxfDrawing read_dxf_file(const std::filesystem::path& path, const DxfOptions& options) {
  const std::string name = path.string();
  const std::string text = read_file(path, max_dxf_file_bytes, "the drawing");
  return read_dxf(text, name, options);
}

}  // namespace glassgrind::planner
