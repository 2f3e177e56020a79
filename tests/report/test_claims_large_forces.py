"""Verdict rules of the large-forces part on small synthetic tables with known answers."""
import math


from microrheology.report.claims import large_forces as lf
from microrheology.report.claims import track as track_claims
from microrheology.report.references import cold_host_frictions
from microrheology.simulator import SimulationParameters
from microrheology.track import GOLDEN_SLOPE

FORCES = (250.0, 1000.0, 2000.0, 5000.0, 10000.0, 20000.0)
SIZES = (1000, 4000, 16000)


def row(f, n, z, phi=0.8, z0=1.0, stationary=True, rel=0.002):
    return dict(packing_fraction=phi, restitution=0.9, bare_friction=z0, force=f, particles=n, friction=z,
                friction_error=rel * z, temperature=1.0 + 1e-3 * f / (z0 * n), stationary=stationary,
                stationarity_z=0.0 if stationary else 4.0, pull_slope=0.0)


def both(table):
    """The table and a tilted copy: the tilted rows set the crossover every row shares (track.paper_crossover)."""
    return table + [dict(r, pull_slope=GOLDEN_SLOPE) for r in table]


def sqrt_table(kappa=0.6, phi=0.8, z0=1.0, scale=1.0):
    """zeta(N) = scale sqrt(kappa F) + 3e3/(z0 N): a justified square-root limit, heating ~ F/N."""
    return [row(f, n, scale * math.sqrt(kappa * f) + 3e3 / (z0 * n), phi, z0) for f in FORCES for n in SIZES]


def drifting_table(exponents):
    """zeta = K(N) F^a(N), falling with N like ln N: no justified limit; a(N) per box size."""
    return [row(f, n, (40.0 - 2.0 * math.log(n)) * (f / 250.0) ** exponents[n]) for f in FORCES for n in SIZES]


def test_crossover_end_is_where_the_largest_box_reaches_one_half():
    assert track_claims.crossover_end(lf.limits(sqrt_table())) == (250.0, 16000)
    bent = [dict(r, friction=r["friction"] + 10.0) for r in sqrt_table()]  # a constant: exponent < 1/2 at small F
    assert track_claims.crossover_end(lf.limits(bent)) == (2000.0, 16000)  # 1000 -> 2000: 0.37, then 0.41, 0.43, 0.45
    assert track_claims.crossover_end(lf.limits([dict(r, friction=r["friction"] + 30.0) for r in sqrt_table()])) is None


def test_sqrt_law_on_justified_limits_and_on_the_largest_box():
    law, onset = lf.sqrt_law_claims(both(sqrt_table()))
    assert law.verdict == "yes" and onset.verdict == "note" and "$F\\gtrsim250$" in onset.number
    rising = lf.sqrt_law_claims(both(drifting_table({1000: 0.40, 4000: 0.46, 16000: 0.49})))[0]
    assert rising.verdict == "partly" and "0.40, 0.46, 0.49 for $N=1000, 4000, 16000$" in rising.number
    flat = lf.sqrt_law_claims(both(drifting_table({1000: 0.3, 4000: 0.3, 16000: 0.3})))[0]
    assert flat.verdict == "no"
    falling = lf.sqrt_law_claims(both(drifting_table({1000: 0.49, 4000: 0.46, 16000: 0.40})))[0]
    assert falling.verdict == "no"  # far from 1/2 in the largest box, and moving away as N grows


def test_an_unstationary_box_is_left_out_of_the_limits():
    table = sqrt_table() + [row(f, 64000, 2 * math.sqrt(0.6 * f), stationary=False) for f in FORCES]
    law = lf.sqrt_law_claims(both(table))[0]
    assert law.verdict == "yes" and "not stationary: $N=64000$" in law.number
    assert lf.sqrt_law_claims(both([dict(r, stationary=True) for r in table]))[0].verdict != "yes"


def test_exponent_bound_only_from_a_limit_above_the_crossover():
    assert lf.exponent_bound_claims(both(sqrt_table())) == []  # every limit justified: nothing to bound
    # beyond F = 2000 the friction grows as F^0.44 and falls like ln N: bounds 0.44 < 0.45
    table = [r if r["force"] < 5000 else dict(r, friction=math.sqrt(1200.0) * (r["force"] / 2000) ** 0.44
                                                 * (1 + 0.1 * math.log(16000 / r["particles"]))) for r in sqrt_table()]
    (bound,) = lf.exponent_bound_claims(both(table))
    assert bound.verdict == "no" and "$F=2000\\to5000$" in bound.number
    inside = [dict(r, friction=r["friction"] + 30.0) if r["force"] < 5000 else r for r in table]
    assert lf.exponent_bound_claims(both(inside)) == []  # justified limits only inside the crossover


def zeta0_table(scale_limit, scale_box=None):
    """zeta0 = 1 with a crossover below F = 2000; zeta0 = 0.5, 2 with limits scale_limit times zeta0 = 1's
    where justified (F < 5000) and, where scale_box is given, the same as zeta0 = 1's largest box at F >= 5000."""
    base = [dict(r, friction=r["friction"] + 30.0 * (r["force"] < 2000)) for r in sqrt_table()]
    out = list(base)
    for z0 in (0.5, 2.0):
        out += [dict(r, bare_friction=z0, friction=r["friction"] * scale_limit) for r in base]
    if scale_box is not None:
        out = [dict(r, friction=(40 - 2 * math.log(r["particles"])) * r["force"] ** 0.5 * (1 if r["bare_friction"] == 1
               else scale_box)) if r["force"] >= 5000 else r for r in out]
    return out


def test_zeta0_independence_for_n_to_infinity():
    assert lf.zeta0_infinite_claim(both(zeta0_table(1.0)))[0].verdict == "yes"
    assert lf.zeta0_infinite_claim(both(zeta0_table(1.2)))[0].verdict == "no"
    partly = lf.zeta0_infinite_claim(both(zeta0_table(1.16, scale_box=1.001)))[0]  # limits apart in the crossover only
    assert partly.verdict in ("partly", "no")
    assert "crossover" in partly.number


def test_density_independence_at_n_1000():
    table = [row(f, 1000, math.sqrt(k * f), phi) for phi, k in ((0.8, 2.0), (0.2, 0.4), (0.05, 0.1)) for f in FORCES]
    assert lf.density_small_box_claim(table)[0].verdict == "yes"
    table = [dict(r, friction=r["friction"] * (r["force"] / 250) ** -0.1) if r["packing_fraction"] == 0.8 else r
             for r in table]
    assert lf.density_small_box_claim(table)[0].verdict == "no"


def dilute_table(values):
    """Dense sqrt limits, dilute hosts whose friction is values(phi, F) in every box."""
    out = sqrt_table(2.0)
    for phi in lf.DILUTE:
        out += [row(f, n, values(phi, f) * (1 + 0.2 * 1000 / n), phi) for f in FORCES for n in SIZES]
    return out


def test_density_and_dilute_law_need_an_undisturbed_host(monkeypatch):
    def boltzmann(phi, f):
        return cold_host_frictions(SimulationParameters(packing_fraction=phi, restitution=0.9, force=f,
                                                        particles=16000))["Boltzmann"]
    table = dilute_table(boltzmann)
    monkeypatch.setattr(lf, "rate_ratios", lambda records: {})  # no box meets an undisturbed host
    assert lf.density_infinite_claim(table, [])[0].verdict == "open" and lf.dilute_law_claim(table, []) == []
    monkeypatch.setattr(lf, "rate_ratios", lambda records: {(r["packing_fraction"], r["force"], r["particles"]): 1.0
                                                             for r in table})
    (law,) = lf.dilute_law_claim(table, [])
    assert law.verdict == "partly"  # the Boltzmann law holds, the paper's prefactor does not
    assert "(sys)" in law.number and "not yet included" not in law.number  # the limits' forms' spread is in
    sys = lf.undisturbed_sys(table, [], lf.DILUTE[0])
    assert set(sys) == set(lf.undisturbed_values(table, [], lf.DILUTE[0])) and all(v >= 0 for v in sys.values())
    kt = dilute_table(lambda phi, f: cold_host_frictions(SimulationParameters(
        packing_fraction=phi, restitution=0.9, force=f, particles=16000))["kinetic theory"])
    assert lf.dilute_law_claim(kt, [])[0].verdict == "yes"
    assert lf.density_infinite_claim(both(table), [])[0].verdict in ("yes", "no")  # decided once every phi has values


def test_the_sqrt_law_row_judges_every_restitution_of_the_large_force_sweep(monkeypatch):
    """The restitutions come from the sweep's settings (plan.LARGE_FORCE, as the report reads it:
    campaign.reader.LARGE_FORCE): a sweep with eps 0.7 gets its own part of the row, one without eps
    0.1 none."""
    import dataclasses

    from microrheology.campaign import reader as campaign_data

    table = both(sqrt_table()) + [dict(r, restitution=0.7) for r in sqrt_table()]
    assert "\\varepsilon=0.7" not in lf.sqrt_law_claims(table)[0].number
    monkeypatch.setattr(campaign_data, "LARGE_FORCE", dataclasses.replace(campaign_data.LARGE_FORCE,
                                                                          restitutions=(0.9, 0.7)))
    law = lf.sqrt_law_claims(table)[0]
    assert "$\\varepsilon=0.7$" in law.number and "\\varepsilon=0.1" not in law.number and law.verdict == "yes"
