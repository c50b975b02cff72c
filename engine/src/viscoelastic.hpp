// The normal restitution of viscoelastic spheres, which depends on the
// impact speed (Brilliantov, Spahn, Hertzsch & Poeschel, Phys. Rev. E 53,
// 5382 (1996); Ramirez, Poeschel, Brilliantov & Schwager, Phys. Rev. E 60,
// 4465 (1999)).
//
// Two viscoelastic spheres pressed together by xi feel the Hertz force plus
// its dissipative part, F = rho (xi^(3/2) + (3/2) A sqrt(xi) dxi/dt), with
// rho = 2 Y sqrt(R_eff) / (3 (1 - nu^2)) (Young modulus Y, Poisson ratio nu,
// R_eff = R_i R_j / (R_i + R_j)) and A the dissipative constant. With
// m_eff = m_i m_j / (m_i + m_j), the compression obeys
//   xi'' + (rho / m_eff) (xi^(3/2) + (3/2) A sqrt(xi) xi') = 0,  xi(0) = 0, xi'(0) = g,
// and the collision ends when xi returns to 0 with xi' = -e g. Scaling
// xi and t leaves one number, x = delta g^(1/5) with
//   delta = A kappa^(2/5),  kappa = (3/2)^(3/2) Y sqrt(R_eff) / (m_eff (1 - nu^2)),
// so that e = e(x): in the scaled variables u(s) the equation is
//   u'' = -sqrt(u) (u + x u'),  u(0) = 0, u'(0) = 1,  e = -u'(s_end).
// For small x, e = 1 - C1 x + C2 x^2 - ... with (Ramirez et al. 1999)
//   C1 = sqrt(pi) Gamma(3/5) / (2^(1/5) 5^(2/5) Gamma(21/10)) = 1.15345,  C2 = 3 C1^2 / 5 = 0.79827.
// That series, cut after x^2, is what restitution() uses for x <= kSeriesLimit,
// where the next term is below 1e-5. Beyond it the truncated series grows
// wrong (at x = 0.1, e = 0.892, it is off by 5e-4; it has a minimum at
// x = C1 / (2 C2) = 0.72 and exceeds 1 beyond x = 1.44), so restitution()
// switches there to the exact e(x), tabulated once by integrating the
// equation above, up to x = kTableLimit (e = 1.6e-6); beyond that, for
// impact speeds that a run never reaches, it holds e at its value there.
#pragma once

namespace granmix::viscoelastic {

// The first two coefficients of the series (Ramirez et al. 1999).
double c1();
double c2();

inline constexpr double kSeriesLimit = 0.025;  // x up to which the x^2 series is used
inline constexpr double kTableLimit = 20.0;    // x up to which the exact e(x) is tabulated

// e(x) to second order: 1 - C1 x + C2 x^2.
double series(double x);
// e(x) by integrating the scaled equation of motion (slow: for the table and tests).
double exact(double x);
// What the engine uses: the series for x <= kSeriesLimit, the tabulated exact
// value up to kTableLimit, e(kTableLimit) beyond. x >= 0.
double restitution(double x);

// x = delta g^(1/5) for an impact speed g >= 0.
double scaled_speed(double delta, double g);

}  // namespace granmix::viscoelastic
