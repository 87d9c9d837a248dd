"""granudiff.contact against independent numbers: the Hertz impact's energy balance (1e-12)
and its duration against the collision integral by quadrature (1e-6 relative: the time factor
is rounded to 2.943275, exact 2.94327518...)."""
import math

import pytest
from scipy.integrate import quad

import granudiff.contact as c


@pytest.mark.parametrize("kn, m_eff, v0", [(2e5, 0.5, 1.0), (2e7, 0.25, 40.0), (1e3, 1.0, 0.1)])
def test_hertz_impact_closed_forms(kn, m_eff, v0):
    dm = c.hertz_max_overlap(kn, m_eff, v0)
    assert 0.5 * m_eff * v0 ** 2 == pytest.approx(0.4 * kn * dm ** 2.5, rel=1e-12)
    # t_c = 2 int_0^dm dx / sqrt(v0^2 - (4 Kn / (5 m_eff)) x^{5/2}), by quadrature
    exact = 2 * quad(lambda x: 1 / math.sqrt(max(v0 ** 2 - 0.8 * kn / m_eff * x ** 2.5, 1e-300)),
                     0, dm, limit=400)[0]
    assert c.hertz_collision_time(kn, m_eff, v0) == pytest.approx(exact, rel=1e-6)
    # the stiffest point: omega^2 = (dF/dx) / m_eff with F = Kn x^{3/2} at x = dm
    assert c.hertz_impact_frequency(kn, m_eff, v0) ** 2 == pytest.approx(
        1.5 * kn * math.sqrt(dm) / m_eff, rel=1e-12)
