#pragma once
// Flip-bucket correlations (implemented once; used by verification/flip_bucket and documented in
// README.md here). Notation: x horizontal from the lip (x = 0) upstream (x < 0), X_p = x / (R sin beta),
// h_p the pressure head on the invert, h_PM its maximum at x_PM, h0 the approach depth,
// F0 = V0 / sqrt(g h0) the approach Froude number, beta the deflection angle (deg), R the radius.
#include <cmath>
#include <numbers>

namespace flip_bucket {

// Juon & Hager (2000), J. Hydraul. Eng. 126(11):837-845 (the seed's eq. 15):
// H_p = (h_p - h0) / (h_PM - h0) = [-2 X_p exp(1 + 2 X_p)]^(2/3), for -1 <= X_p <= 0.
inline double juon_hager_profile(double Xp) {
  if (Xp > 0.0 || Xp < -1.0) return std::nan("");
  return std::pow(-2.0 * Xp * std::exp(1.0 + 2.0 * Xp), 2.0 / 3.0);
}

// Heller, Hager & Minor (2005), J. Hydraul. Eng. 131(5):347-355, as the seed prints them.
// Eq. 12, read as x_PM / (R sin beta) = -(1.5 deg / beta)^(1/5), for beta >= 15 deg (the seed's
// "1.5 deg" is kept as printed; the exponent 1/5 makes X_PM = -0.55 at beta = 30 deg).
inline double heller_x_pm_over_r_sin_beta(double beta_deg) { return -std::pow(1.5 / beta_deg, 0.2); }
// Eq. 13: h_PM / h0 = (1/5)(beta / 40 deg) F0^2, valid where (h0 / R)(40 deg / beta) >= 0.20.
inline double heller_h_pm_over_h0(double beta_deg, double F0) { return 0.2 * (beta_deg / 40.0) * F0 * F0; }
inline bool heller_h_pm_valid(double h0, double R, double beta_deg) { return (h0 / R) * (40.0 / beta_deg) >= 0.20; }
// Eq. 14: h_p / h_PM = [X_PM exp(1 - X_PM)]^1.5 with X_PM = x / x_PM (the seed's reading).
inline double heller_profile(double x_over_x_pm) {
  if (x_over_x_pm < 0.0) return std::nan("");
  return std::pow(x_over_x_pm * std::exp(1.0 - x_over_x_pm), 1.5);
}

// An independent physical estimate: flow of depth h0 and speed V0 turned on a radius R adds a
// centripetal pressure of about rho V0^2 h0 / R, so h_PM / h0 ~ 1 + F0^2 h0 / R.
inline double centripetal_h_pm_over_h0(double F0, double h0, double R) { return 1.0 + F0 * F0 * h0 / R; }

// The friction an approach stream feels, from its depth h (m) and speed V (m/s) measured at two
// distances x1 < x2 (m) from the inflow of a 2D (infinitely wide) channel, where the hydraulic
// radius is the depth: the friction slope S_f = -dE/dx with the specific energy E = h + V^2 / (2 g)
// (a horizontal bed), and Manning's n = h^(2/3) S_f^(1/2) / V (SI, s m^-1/3) at the two sections'
// mean h and V (Chow 1959, Open-Channel Hydraulics, ch. 5 and 9). A smooth flume has n of about
// 0.009-0.010. A stream that gains energy has no n: NaN.
inline double friction_slope(double h1, double V1, double h2, double V2, double x1, double x2, double g) {
  return -((h2 + V2 * V2 / (2.0 * g)) - (h1 + V1 * V1 / (2.0 * g))) / (x2 - x1);
}
inline double manning_n(double friction_slope, double h, double V) {
  return friction_slope > 0.0 ? std::pow(h, 2.0 / 3.0) * std::sqrt(friction_slope) / V : std::nan("");
}

// A ballistic nappe from (x0, y0) with take-off speed V and angle theta (rad) under gravity g.
inline double ballistic_y(double x, double x0, double y0, double V, double theta, double g) {
  const double dx = x - x0;
  const double c = std::cos(theta);
  return y0 + std::tan(theta) * dx - g * dx * dx / (2.0 * V * V * c * c);
}

}  // namespace flip_bucket
