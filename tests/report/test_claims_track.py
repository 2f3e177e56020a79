"""Verdict rules of the track-sweep rows (claims.track) on small synthetic tables with known answers."""
import math

from microrheology.report.claims import track as tc
from microrheology.track import GOLDEN_SLOPE


def row(f, n, z, slope=GOLDEN_SLOPE, phi=0.8, z0=1.0, stationary=True, rel=0.002):
    return dict(packing_fraction=phi, restitution=0.9, bare_friction=z0, force=f, particles=n, friction=z,
                friction_error=rel * z, temperature=1.0 + f / n, stationary=stationary,
                stationarity_z=0.0 if stationary else 4.0, pull_slope=slope, ahead_temperature=math.nan,
                collision_partner_temperature=math.nan, fresh_partner_temperature=math.nan)


def tilted(exponent=0.5, forces=(1000.0, 5000.0, 10000.0, 20000.0), sizes=(4000, 16000, 64000), finite=2e3):
    """zeta = 1.5 F^a (1 + finite / N): justified limits wherever three sizes are cached."""
    return [row(f, n, 1.5 * f ** exponent * (1 + finite / n)) for f in forces for n in sizes]


def test_sqrt_law_on_two_justified_limits_with_its_margin():
    assert tc.sqrt_claim(tilted(0.5))[0].verdict == "yes"  # a = 0: 0.1 from the threshold, far beyond the error
    assert tc.sqrt_claim(tilted(0.42))[0].verdict == "no"  # a = 0.16
    edge = tc.sqrt_claim(tilted(0.45))[0]  # a = 0.1: on the threshold
    assert edge.verdict == "open (at the threshold)" and "(sys)" in edge.number  # the forms' spread included
    # without two justified limits above the crossover, or with the rows not stationary: open
    thin = [r for r in tilted(0.5) if r["force"] == 5000.0 or r["particles"] == 16000]
    assert tc.sqrt_claim(thin)[0].verdict == "open"
    assert tc.sqrt_claim([dict(r, stationary=False) for r in tilted()])[0].verdict == "open"


def test_sqrt_and_zeta0_rows_are_one_measurement():
    """zeta = sqrt(F) Phi(zeta0/sqrt(F)) with Phi ~ x^-a: both rows judged on the same a, whatever
    the direct zeta0 ratio in one box says; the direct ratio is its check (a of the box, x window)."""
    for a in (0.0, 0.2):
        rows = [row(f, n, 1.5 * f ** (0.5 - a / 2) * (1 + 1.0 / n)) for f in (1000.0, 5000.0, 10000.0, 20000.0)
                for n in (4000, 16000, 64000)]
        rows += [row(5000.0, 16000, 1.5 * 5000.0 ** (0.5 - a / 2) * z0 ** a * (1 + 1.0 / 16000), z0=z0)
                 for z0 in (0.5, 2.0)]
        (s,), (z,) = tc.sqrt_claim(rows), tc.zeta0_claim(rows)
        assert s.verdict == z.verdict == ("yes" if a == 0 else "no")
        m = tc.ballistic_measurement(rows)
        assert abs(m.a.value - a) < 1e-6 and [round(c[3].value, 6) for c in m.zeta0_checks] == [round(a, 6)] * 2
        assert "$\\zeta_0=0.5\\to1$, $N=16000$" in z.number
    assert tc.zeta0_claim(tilted(0.5, forces=(5000.0,))) == []


def test_one_crossover_for_every_row():
    bent = [dict(r, friction=r["friction"] + 30.0 * (r["force"] < 5000))
            for r in tilted(0.5, forces=(1000.0, 2000.0, 5000.0, 10000.0, 20000.0))]
    assert tc.paper_crossover(bent)[0] == 5000.0  # local exponent within 0.1 of 1/2 from 5000 on
    assert tc.paper_crossover([dict(r, pull_slope=0.0) for r in bent]) is None  # the pull along x sets nothing


def test_the_axial_fall_is_the_track_when_the_tilted_friction_does_not_move():
    axial = [row(5000.0, 16000, 100.0, slope=0.0), row(5000.0, 64000, 86.0, slope=0.0)]
    flat = [row(5000.0, 16000, 107.5), row(5000.0, 64000, 107.3)]
    (c,) = tc.track_fall_claim(axial + flat)
    assert c.verdict == "yes" and c.kind == "own"
    falling = [row(5000.0, 16000, 107.5), row(5000.0, 64000, 95.0)]
    assert tc.track_fall_claim(axial + falling)[0].verdict == "no"
    assert tc.track_fall_claim(flat) == []


def test_the_density_row_names_the_tilted_points_it_leaves_out_as_not_stationary():
    table = [row(f, 16000, 1.5 * f ** 0.45, phi=phi) for phi in (0.05, 0.8) for f in (1000.0, 5000.0)]
    table += [row(1000.0, 16000, 20.0, phi=0.2), row(5000.0, 16000, 35.0, phi=0.2, stationary=False)]
    (claim,) = tc.density_claim(table, records=[])
    assert "$\\varphi=0.2$: " not in claim.number  # not judged on the failing point
    assert claim.verdict == "open"  # no crossover resolved in this table
    assert claim.number.endswith("; left out, not stationary: $\\varphi=0.2$, $\\varepsilon=0.9$, $F=5000$ ($z=4.0$)")
    (clean,) = tc.density_claim([r for r in table if r["packing_fraction"] != 0.2], records=[])
    assert "not stationary" not in clean.number


def test_the_density_row_is_judged_above_the_crossover_only():
    dense = tilted(0.5, forces=(500.0, 1000.0, 2000.0, 5000.0, 10000.0), finite=1.0)  # crossover passed from 500 on
    same = dense + [row(f, 16000, 0.7 * f ** 0.5, phi=0.05) for f in (1000.0, 5000.0)]
    assert tc.density_claim(same, records=[])[0].verdict == "yes"
    apart = dense + [row(f, 16000, 0.7 * f ** 0.35, phi=0.05) for f in (1000.0, 5000.0)]
    assert tc.density_claim(apart, records=[])[0].verdict == "no"
    inside = [dict(r, friction=r["friction"] + 30.0 * (r["force"] < 2000)) for r in same]
    assert tc.density_claim(inside, records=[])[0].verdict == "open"


def test_a_finite_asymptote_decides_the_sqrt_and_zeta0_rows_whatever_the_window_says():
    """Phi(x) = Phi0 + c x through the limits: zeta ~ sqrt(F) as F -> infinity although the local
    exponent of the measured window is far from 1/2; a power law in x (no finite Phi(0)) leaves the
    window's rule in charge."""
    phi0, c = 1.3, 20.0  # a = c x / Phi ~ 0.1-0.3 over the forces: the window alone says "no"
    rows = [row(f, n, math.sqrt(f) * (phi0 + c / math.sqrt(f)) * (1 + 1.0 / n))
            for f in (1000.0, 5000.0, 10000.0, 20000.0) for n in (4000, 16000, 64000)]
    window = tc.ballistic_measurement(rows)
    assert tc.margins.within(window.a, 0.0, tc.A_TOL).verdict == "no"
    (s,), (z,) = tc.sqrt_claim(rows), tc.zeta0_claim(rows)
    assert s.verdict == z.verdict == "yes"
    assert "$\\Phi(0)$ = 1.300" in s.number and "inside the crossover" in s.number
    power = [row(f, n, 1.5 * f ** 0.4 * (1 + 1.0 / n)) for f in (1000.0, 5000.0, 10000.0, 20000.0)
             for n in (4000, 16000, 64000)]
    assert tc.asymptote_estimate(power) is None  # Phi ~ x^0.2: the straight line fails its chi^2 test
    assert tc.sqrt_claim(power)[0].verdict == "no"
