// SPDX-License-Identifier: GPL-3.0-or-later
// The parts of a workpiece laid out as polygons: outer contours, holes,
// blanks and blank holes, checked for nesting, and the stock rings.
//
// Design note. The stock of a part with holes is several rings: the band
// between the blank and the outer contour, and one band per hole, between
// the hole and its blank hole. Each band is an outer ring (CCW) followed by
// its hole (CW), so the stock rings are the same kind of list as before (a
// part without holes gives exactly the two rings it always gave) and
// everything downstream that works by edge parity (StockIndex, the front
// solver, the tiles at finish) sees only more edges. What has to hold for
// parity to mean "in the stock" is that no two boundaries cross or touch:
// every hole strictly inside its part and apart from the other holes, every
// blank hole strictly inside its hole, every part's blank apart from the
// others'. Those are checked here on the polygons the engines use, by
// rings_apart (no edge within ~1e-9 of the coordinates' scale of another)
// and one point-in-ring test for the nesting, so a refusal is about the
// geometry the engines would have ground. Only the blank of a part may
// touch or cross its outer contour (zero stock somewhere): that case keeps
// the exact Booleans it always had.
#include "common.hpp"


#include <fmt/format.h>

namespace glassgrind::removal::detail {

namespace {
/// "part 2" or "hole 1 of part 2", for messages; "the part" when there is one part without holes.
std::string part_name(std::size_t part, std::size_t parts) {
  return parts == 1 ? std::string("the part") : fmt::format("part {}", part + 1);
}
std::string hole_name(std::size_t hole, std::size_t part, std::size_t parts) {
  return parts == 1 ? fmt::format("hole {}", hole + 1) : fmt::format("hole {} of part {}", hole + 1, part + 1);
}

Box ring_box(const Ring& r) {
  Box b;
  for (const Vec2& p : r) b.add(p);
  return b;
}

/// Ring b lies strictly inside ring a: apart, and a vertex of b inside a.
bool strictly_inside(const Ring& b, const Ring& a) { return rings_apart(a, b) && point_in_ring(a, b.front()); }

/// Rings a and b keep apart and neither holds the other.
bool disjoint(const Ring& a, const Box& ba, const Ring& b, const Box& bb) {
  if (!ba.inflated(1e-6).intersects(bb.inflated(1e-6))) return true;
  return rings_apart(a, b) && !point_in_ring(a, b.front()) && !point_in_ring(b, a.front());
}

/// The contour closed and oriented: CCW if ccw, else CW.
geometry::Contour oriented(const geometry::Contour& c, bool ccw) {
  geometry::Contour o = c;
  geometry::validate_closed(o);
  if (o.is_ccw() != ccw) o = o.reversed();
  return o;
}
}  // namespace

Layout lay_out(const WorkpieceSpec& spec) {
  Layout out;
  const double chord = spec.chord_tolerance_mm;
  const std::vector<PartRegion> regions = spec.regions();
  const std::size_t np = regions.size();
  std::vector<Box> blank_boxes;
  std::vector<std::size_t> blank_ring_of;  // index into out.blank_rings of each part's outer blank
  for (std::size_t pi = 0; pi < np; ++pi) {
    const PartRegion& reg = regions[pi];
    if (reg.part.segments.empty())
      throw Error(fmt::format("workpiece: {} has no segments: no contour to grind", part_name(pi, np)));
    if (reg.blank && reg.blank->segments.empty())
      throw Error(fmt::format("workpiece: the blank of {} has no segments", part_name(pi, np)));
    if (reg.blank_holes && reg.blank_holes->size() != reg.holes.size())
      throw Error(fmt::format("workpiece: {} has {} holes but {} blank holes: give one blank hole per hole, "
                              "or none for the default (each hole shrunk by the stock)",
                              part_name(pi, np), reg.holes.size(), reg.blank_holes->size()),
                  {reg.part.source, 0, 0});
    const geometry::Contour part = oriented(reg.part, true);
    const geometry::Contour blank = reg.blank ? oriented(*reg.blank, true) : dilate_mitred(part, spec.stock_mm);
    const Ring part_ring = geometry::polygonize_outside(part, chord);
    const Ring blank_ring = geometry::polygonize_outside(blank, chord);
    const std::string blank_source = reg.blank ? reg.blank->source : std::string();
    std::vector<Ring> stock;
    double area = 0.0;
    if (rings_apart(part_ring, blank_ring)) {
      // the usual case: the boundaries keep apart, so the stock is the blank
      // with the part as its hole, and no Boolean operation is needed (the
      // exact region is built from these rings only if an engine asks for it)
      const double a_part = ring_area(part_ring), a_blank = ring_area(blank_ring);
      if (!point_in_ring(blank_ring, part_ring.front()))
        throw Error(fmt::format("workpiece: the blank does not contain {}: {:.6f} mm² of the "
                                "part lies outside it",
                                part_name(pi, np),
                                point_in_ring(part_ring, blank_ring.front()) ? a_part - a_blank : a_part),
                    {blank_source, 0, 0});
      Ring hole(part_ring.rbegin(), part_ring.rend());
      stock = {blank_ring, std::move(hole)};
      area = a_blank - a_part;
    } else {
      // the boundaries touch or cross: exact Booleans decide
      try {
        ExactRegion part_r = ExactRegion::polygon(part_ring);
        ExactRegion blank_r = ExactRegion::polygon(blank_ring);
        ExactRegion outside = part_r;
        outside.difference(blank_r);
        if (!outside.empty())
          throw Error(fmt::format("workpiece: the blank does not contain {}: {:.6f} mm² of the "
                                  "part lies outside it",
                                  part_name(pi, np), outside.area()),
                      {blank_source, 0, 0});
        blank_r.difference(part_r);
        stock = blank_r.rings();
        area = blank_r.area();
        if (np == 1 && reg.holes.empty()) out.stock_exact = std::make_shared<const ExactRegion>(std::move(blank_r));
      } catch (const Error&) {
        throw;
      } catch (const std::exception& e) {
        throw Error(std::string("workpiece: ") + e.what());
      }
    }
    blank_ring_of.push_back(out.blank_rings.size());
    blank_boxes.push_back(ring_box(blank_ring));
    out.contours.push_back(part);
    out.part_rings.push_back(part_ring);
    out.blank_rings.push_back(blank_ring);
    // the holes: part on the left, so CW
    std::vector<Ring> hole_rings;
    std::vector<Box> hole_boxes;
    for (std::size_t hi = 0; hi < reg.holes.size(); ++hi) {
      const geometry::Contour& given = reg.holes[hi];
      const std::string name = hole_name(hi, pi, np);
      if (given.segments.empty())
        throw Error(fmt::format("workpiece: {} has no segments", name), {given.source, 0, 0});
      const geometry::Contour hole = oriented(given, false);
      Ring hole_ring = geometry::polygonize_outside(hole, chord);
      const Box hb = ring_box(hole_ring);
      if (!strictly_inside(hole_ring, part_ring))
        throw Error(fmt::format("workpiece: {} is not strictly inside {}: it crosses or touches the part's "
                                "outer contour, or lies outside it",
                                name, part_name(pi, np)),
                    given.location_of(0));
      for (std::size_t k = 0; k < hole_rings.size(); ++k)
        if (!disjoint(hole_rings[k], hole_boxes[k], hole_ring, hb))
          throw Error(fmt::format("workpiece: {} and {} cross, touch or lie one inside the other: "
                                  "the holes of a part must keep apart",
                                  hole_name(k, pi, np), name),
                      given.location_of(0));
      geometry::Contour bh;
      if (reg.blank_holes) {
        const geometry::Contour& gb = (*reg.blank_holes)[hi];
        if (gb.segments.empty())
          throw Error(fmt::format("workpiece: the blank hole of {} has no segments", name), {gb.source, 0, 0});
        bh = oriented(gb, false);
      } else {
        try {
          bh = dilate_mitred(hole, spec.stock_mm);  // CW: dilate_mitred's outward is into the hole
        } catch (const Error& e) {
          throw Error(fmt::format("workpiece: {} is too small to leave {:.4f} mm of stock inside it: {}", name,
                                  spec.stock_mm, e.message()),
                      given.location_of(0));
        }
        if (bh.is_ccw())
          throw Error(fmt::format("workpiece: {} is too small to leave {:.4f} mm of stock inside it (it is "
                                  "narrower than twice the stock)",
                                  name, spec.stock_mm),
                      given.location_of(0));
      }
      const Ring bh_ring = geometry::polygonize_outside(bh, chord);
      // the blank hole, CW, lies inside the hole: reversed, both are CCW
      const Ring hole_ccw(hole_ring.rbegin(), hole_ring.rend());
      const Ring bh_ccw(bh_ring.rbegin(), bh_ring.rend());
      if (!strictly_inside(bh_ccw, hole_ccw))
        throw Error(fmt::format("workpiece: the blank hole of {} is not strictly inside the hole: the raw "
                                "glass must cover the hole's edge with stock all round",
                                name),
                    reg.blank_holes ? (*reg.blank_holes)[hi].location_of(0) : given.location_of(0));
      // the band inside the hole: the hole (CCW) with the blank hole (CW) as its hole
      stock.push_back(hole_ccw);
      stock.push_back(bh_ring);
      area += ring_area(hole_ccw) + ring_area(bh_ring);
      out.contours.push_back(hole);
      out.part_rings.push_back(hole_ring);
      out.blank_rings.push_back(bh_ring);
      hole_rings.push_back(std::move(hole_ring));
      hole_boxes.push_back(hb);
    }
    for (std::size_t k = 0; k < pi; ++k)
      if (!disjoint(out.blank_rings[blank_ring_of[k]], blank_boxes[k], blank_ring, blank_boxes.back()))
        throw Error(fmt::format("workpiece: the blanks of part {} and part {} cross, touch or lie one inside "
                                "the other: the parts on a sheet must keep apart",
                                k + 1, pi + 1),
                    {reg.part.source, 0, 0});
    for (Ring& r : stock) out.stock_rings.push_back(std::move(r));
    out.stock_area += area;
  }
  return out;
}

}  // namespace glassgrind::removal::detail
