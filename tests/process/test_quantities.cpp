// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/process/quantities.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::process;
using Catch::Matchers::Contains;

namespace {

/// The straight edge: v = 60 mm/s, a_e = 0.13 mm, v_s = 30 m/s,
/// b = 12 mm, u = 40 J/mm³, F_n/F_t = 2, one 1 ms cycle.
ProcessSetup straight_setup() {
  ProcessSetup s;
  s.wheel_radius_mm = 75.0;
  s.glass_thickness_mm = 12.0;
  s.grinding.wheel_speed_m_per_s = 30.0;
  s.grinding.specific_energy_j_per_mm3 = 40.0;
  s.grinding.force_ratio = 2.0;
  return s;
}

CycleInput straight_cycle() {
  CycleInput in;
  in.centre_speed_mm_per_s = 60.0;
  in.a_e_mm = 0.13;
  in.removed_area_mm2 = 0.13 * 60.0 * 0.001;  // a_e · v · T_s on a straight edge
  in.period_s = 0.001;
  return in;
}

}  // namespace

TEST_CASE("a straight edge gives the closed forms of Q'w, h_eq, l_g, P, F_t and F_n", "[process][closed-form]") {
  const CycleQuantities q = cycle_quantities(straight_cycle(), straight_setup());
  CHECK(q.v_w_mm_per_s == Approx(60.0).epsilon(1e-12));
  CHECK(q.q_w_mm2_per_s == Approx(7.8).epsilon(1e-12));
  CHECK(q.volume_rate_mm3_per_s == Approx(93.6).epsilon(1e-12));
  CHECK(q.chip_thickness_eq_um == Approx(0.26).epsilon(1e-12));
  CHECK(q.contact_length_mm == Approx(std::sqrt(0.13 * 150.0)).epsilon(1e-12));
  CHECK(q.contact_length_mm == Approx(4.416).epsilon(5e-4));
  CHECK(q.power_w == Approx(3744.0).epsilon(1e-12));
  CHECK(q.tangential_force_n == Approx(124.8).epsilon(1e-12));
  CHECK(q.normal_force_n == Approx(249.6).epsilon(1e-12));
  CHECK(q.specific_energy_j_per_mm3 == 40.0);
  CHECK_FALSE(q.chipping);
}

TEST_CASE("Malkin's h_m is sqrt of 4 (v_w / v_s) sqrt(a_e / d_e) over C r", "[process][closed-form]") {
  ProcessSetup setup = straight_setup();
  setup.grinding.grit_density_per_mm2 = 5.0;
  setup.grinding.chip_shape_ratio = 15.0;
  const CycleQuantities q = cycle_quantities(straight_cycle(), setup);
  // Malkin & Guo's form, with v_w / v_s = 60 / 30000 and d_e = d_s = 150 mm
  const double h_m_mm = std::sqrt(4.0 / (5.0 * 15.0) * (60.0 / 30000.0) * std::sqrt(0.13 / 150.0));
  CHECK(q.chip_thickness_max_um == Approx(h_m_mm * 1000.0).epsilon(1e-12));
}

TEST_CASE("the contact point moves at v rho over (rho + R_T) on a convex arc and over (rho - R_T) on a concave one",
          "[process][closed-form]") {
  const ProcessSetup setup = straight_setup();
  const double rho = 700.0, r_t = 75.0, v = 60.0;
  SECTION("convex: the centre path has radius rho + R_T and turns towards the work") {
    CycleInput in = straight_cycle();
    in.centre_curvature_toward_work_per_mm = 1.0 / (rho + r_t);
    in.work_curvature_per_mm = 1.0 / rho;
    const CycleQuantities q = cycle_quantities(in, setup);
    CHECK(q.v_w_mm_per_s == Approx(v * rho / (rho + r_t)).epsilon(1e-12));
    // d_e = d_s / (1 + d_s / d_w) for an outer surface
    CHECK(equivalent_diameter_mm(150.0, 1.0 / rho) == Approx(150.0 / (1.0 + 150.0 / 1400.0)).epsilon(1e-12));
  }
  SECTION("concave: the centre path has radius rho - R_T and turns away from the work") {
    CycleInput in = straight_cycle();
    in.centre_curvature_toward_work_per_mm = -1.0 / (rho - r_t);
    in.work_curvature_per_mm = -1.0 / rho;
    const CycleQuantities q = cycle_quantities(in, setup);
    CHECK(q.v_w_mm_per_s == Approx(v * rho / (rho - r_t)).epsilon(1e-12));
    CHECK(equivalent_diameter_mm(150.0, -1.0 / rho) == Approx(150.0 / (1.0 - 150.0 / 1400.0)).epsilon(1e-12));
  }
}

TEST_CASE("the size effect raises u at small h_eq and keeps P finite where nothing is cut", "[process][energy]") {
  ProcessSetup setup = straight_setup();
  setup.grinding.specific_energy_j_per_mm3 = 20.0;
  setup.grinding.size_effect_k_j_per_mm3 = 10.0;
  setup.grinding.size_effect_exponent = 0.5;
  const CycleQuantities q = cycle_quantities(straight_cycle(), setup);
  const double u = 20.0 + 10.0 / std::sqrt(0.26);
  CHECK(q.specific_energy_j_per_mm3 == Approx(u).epsilon(1e-12));
  CHECK(q.power_w == Approx(u * 93.6).epsilon(1e-12));
  CycleInput idle = straight_cycle();
  idle.removed_area_mm2 = 0.0;
  const CycleQuantities z = cycle_quantities(idle, setup);
  CHECK(z.power_w == 0.0);
  CHECK(z.normal_force_n == 0.0);
}

TEST_CASE("the wheel speed follows from rpm and the radius, and the model is off without either",
          "[process][params]") {
  GrindingParams g;
  CHECK_FALSE(g.enabled());
  CHECK(g.wheel_speed_for(75.0) == 0.0);
  g.wheel_rpm = 3000.0;
  CHECK(g.enabled());
  CHECK(g.wheel_speed_for(75.0) == Approx(std::numbers::pi * 0.15 * 50.0).epsilon(1e-12));
  ProcessSetup setup;
  const CycleQuantities q = cycle_quantities(straight_cycle(), setup);  // no wheel speed
  CHECK(q.q_w_mm2_per_s == Approx(7.8).epsilon(1e-12));
  CHECK(q.power_w == 0.0);
  CHECK(q.chip_thickness_eq_um == 0.0);
}

TEST_CASE("a cycle beyond a chipping threshold is marked", "[process][chipping]") {
  ProcessSetup setup = straight_setup();
  setup.grinding.chipping_normal_force_n = 200.0;
  CHECK(cycle_quantities(straight_cycle(), setup).chipping);
  setup.grinding.chipping_normal_force_n = 300.0;
  CHECK_FALSE(cycle_quantities(straight_cycle(), setup).chipping);
}

TEST_CASE("bad process parameters are refused naming the key", "[process][params]") {
  GrindingParams g;
  g.wheel_speed_m_per_s = 30.0;
  g.wheel_rpm = 3000.0;
  REQUIRE_THROWS_WITH(g.validate(), Contains("give one of them"));
  g = {};
  g.force_ratio = -1.0;
  REQUIRE_THROWS_WITH(g.validate(), Contains("process.force_ratio"));
  g = {};
  g.size_effect_k_j_per_mm3 = 5.0;
  REQUIRE_THROWS_WITH(g.validate(), Contains("size_effect_exponent"));
  g = {};
  g.chipping_normal_force_n = 100.0;
  REQUIRE_THROWS_WITH(g.validate(), Contains("needs the wheel speed"));
  g = {};
  g.specific_energy_j_per_mm3 = std::nan("");
  REQUIRE_THROWS_WITH(g.validate(), Contains("specific_energy_j_per_mm3"));
}

TEST_CASE("window statistics give the peak, the jump over the steady value and the largest rate",
          "[process][corner]") {
  const std::vector<double> v{5.0, 10.0, 10.0, 2.0, 30.0, 12.0, 99.0};
  const WindowStats w = window_stats(v, 1, 5, 0.001, 12.0);
  CHECK(w.at_entry == 10.0);
  CHECK(w.peak == 30.0);
  CHECK(w.steady == 12.0);
  CHECK(w.jump == 18.0);
  CHECK(w.max_rate_per_s == Approx(28.0 / 0.001));
}
