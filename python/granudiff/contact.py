"""The contact law's closed forms for the studies (README "Stability"; the same formulas as
models/normal_hertz.hpp and models/damping_linear.hpp, which the binary uses).

Hertz head-on impact at relative normal speed v0, reduced mass m_eff:
  delta_max = (5 m_eff v0^2 / (4 Kn))^(2/5),
  t_c = 2 sqrt(pi) Gamma(7/5) / Gamma(9/10) delta_max / v0 = 2.943275 delta_max / v0,
  omega_max = sqrt(1.5 Kn delta_max^(1/2) / m_eff)   (the stiffest point of the contact);
linear normal damping gamma_n has the ratio zeta = gamma_n / (2 m_eff omega_max) there, and
lowers the linear Verlet limit 2 / omega_max by sqrt(1 + zeta^2) - zeta.
"""
import math

# t_c / (delta_max / v0), rounded as models/normal_hertz.hpp has it (exact: 2.9432751843).
HERTZ_TIME_FACTOR = 2.943275


def hertz_max_overlap(kn, m_eff, v0):
    return (5 * m_eff * v0 * v0 / (4 * kn)) ** 0.4


def hertz_collision_time(kn, m_eff, v0):
    return HERTZ_TIME_FACTOR * hertz_max_overlap(kn, m_eff, v0) / v0


def hertz_impact_frequency(kn, m_eff, v0):
    return math.sqrt(1.5 * kn * math.sqrt(hertz_max_overlap(kn, m_eff, v0)) / m_eff)


def damping_ratio(gamma_n, kn, m_eff, v0):
    return gamma_n / (2 * m_eff * hertz_impact_frequency(kn, m_eff, v0))


def damping_factor(gamma_n, kn, m_eff, v0):
    zeta = damping_ratio(gamma_n, kn, m_eff, v0)
    return math.sqrt(1 + zeta * zeta) - zeta
