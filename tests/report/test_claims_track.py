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


def test_sqrt_law_on_two_justified_limits():
    assert tc.sqrt_claim(tilted(0.5))[0].verdict == "yes"
    assert tc.sqrt_claim(tilted(0.42))[0].verdict == "no"


def test_sqrt_law_on_the_largest_box_where_it_is_the_limit():
    # only F = 5000 has three sizes; N = 16000 has the window's forces and equals the limit at 5000
    rows = [r for r in tilted(0.5, finite=1.0) if r["force"] == 5000.0 or r["particles"] == 16000]
    law = tc.sqrt_claim(rows)[0]
    assert law.verdict == "partly" and "is the justified limit" in law.number
    # a box still 10 % above the limit decides nothing
    rows = [r for r in tilted(0.5, finite=2e3) if r["force"] == 5000.0 or r["particles"] == 16000]
    assert tc.sqrt_claim(rows)[0].verdict == "open"
    # non-stationary rows are left out
    assert tc.sqrt_claim([dict(r, stationary=False) for r in tilted()])[0].verdict == "open"


def test_zeta0_independence_in_the_box_that_is_the_limit():
    base = tilted(0.5, forces=(5000.0,), finite=1.0)
    same = base + [row(5000.0, 16000, base[1]["friction"] * 1.02, z0=z0) for z0 in (0.5, 2.0)]
    assert tc.zeta0_claim(same)[0].verdict == "yes"
    off = base + [row(5000.0, 16000, base[1]["friction"] * 1.3, z0=2.0)]
    assert tc.zeta0_claim(off)[0].verdict == "no"
    assert tc.zeta0_claim(base) == []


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
    assert claim.number.endswith("; left out, not stationary: $\\varphi=0.2$, $\\varepsilon=0.9$, $F=5000$ ($z=4.0$)")
    (clean,) = tc.density_claim([r for r in table if r["packing_fraction"] != 0.2], records=[])
    assert "not stationary" not in clean.number
