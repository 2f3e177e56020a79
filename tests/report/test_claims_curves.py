"""Verdict rules of the simulated-curves part on small synthetic tables."""
import numpy as np

from microrheology.report.claims import curves

FORCES = (1.0, 2.0, 5.0, 10.0, 50.0, 250.0, 500.0, 1000.0, 5000.0)


def row(force, z, zh=None, rel=0.03, stationary=True, share=0.0):
    zh = z if zh is None else zh
    return dict(force=force, friction=z, friction_error=rel * z, friction_host_frame=zh,
                friction_host_frame_error=rel * zh, stationary=stationary, particles=1000,
                stationarity_z=0.0 if stationary else 4.0, intruder_velocity=force / z, host_velocity=share * force / z)


def flat(force):  # a plateau up to F ~ 10, then thinning to a minimum at 250, then the rise
    return 100.0 / (1 + (force / 30.0) ** 2) + 2.0 * np.sqrt(force) + 5.0


def falling(force):  # still thinning at the smallest forces
    return 1000.0 * force ** -0.4 + 2.0 * np.sqrt(force)


def test_plateau_states():
    assert curves.plateau_state([row(f, flat(f)) for f in FORCES], "lab")[0] == "visible"
    assert curves.plateau_state([row(f, falling(f)) for f in FORCES], "lab")[0] == "falls"
    noisy = [row(f, flat(f), rel=0.19) for f in FORCES]  # slope resolved to ~0.16 only
    assert curves.plateau_state(noisy, "lab")[0] == "unresolved"


def test_plateau_claim_is_judged_in_the_lab_frame_and_open_where_the_box_drifts():
    """The paper: visible at eps = 0.1 only, in the lab frame. Where the host drifts at less than
    DRIFT_SHARE_MAX of the intruder's speed, the lab states decide; where it drifts faster the
    small-force friction is the box's: open, whatever the host frame says."""
    def sweep(lab, share=0.0):
        return [row(f, lab(f), flat(f), share=share) for f in FORCES]
    main = {0.9: sweep(falling), 0.7: sweep(falling), 0.1: sweep(flat)}
    assert curves.plateau_claim(main).verdict == "yes"
    main[0.7] = sweep(flat)
    assert curves.plateau_claim(main).verdict == "partly"
    main[0.1] = sweep(falling)
    assert curves.plateau_claim(main).verdict == "no"
    drifting = {e: sweep(flat, share=0.5) for e in (0.9, 0.7, 0.1)}  # the N = 1000 box: host drift u/v 0.5
    c = curves.plateau_claim(drifting)
    assert c.verdict == "open" and "up to 0.50" in c.number


def test_an_unstationary_point_does_not_enter():
    """A falling small-force point that is not stationary is left out: the plateau stays visible."""
    rows = [row(f, flat(f)) for f in FORCES] + [row(0.5, 5 * flat(0.5), stationary=False)]
    rows.sort(key=lambda r: r["force"])
    assert curves.plateau_state(rows, "host")[0] == "visible"
    assert curves.plateau_state([dict(r, stationary=True) for r in rows], "host")[0] != "visible"


def test_collapse_and_minimum():
    main = {e: [row(f, flat(f)) for f in FORCES] for e in (0.9, 0.7, 0.1)}
    assert curves.collapse_claim(main).verdict == "yes"
    assert curves.minimum_claim(main).verdict == "yes" and "$F_{min}=250$" in curves.minimum_claim(main).number
    main[0.1] = [row(f, flat(f) * (1.3 if f >= 500 else 1.0)) for f in FORCES]
    assert curves.collapse_claim(main).verdict == "no"
    main[0.1] = [row(f, flat(f) * (0.2 if f == 5000 else 1.0)) for f in FORCES]  # minimum moves to 5000
    assert curves.minimum_claim(main).verdict == "no"


def test_model_minimum_rule_is_judged_on_the_reconstruction(monkeypatch):
    fake = {"printed": {0.9: np.nan, 0.7: np.nan, 0.1: np.nan}}
    monkeypatch.setattr(curves, "model_minima", lambda form: fake.get(form, {0.9: 100.0, 0.7: 130.0, 0.1: 160.0}))
    c = curves.model_minimum_claim()
    assert c.verdict == "yes" and c.basis == "reconstructed"
    assert "printed Eq.~(2): diverges, diverges, diverges" in c.number
    monkeypatch.setattr(curves, "model_minima", lambda form: {0.9: 100.0, 0.7: 100.0, 0.1: 1000.0})
    assert curves.model_minimum_claim().verdict == "no"


def test_model_limits_apart_on_the_reconstruction():
    F = curves.MODEL_FORCES
    apart = {0.9: 10 + 0 * F, 0.7: 12 + 0 * F, 0.1: 15 + 0 * F}
    c = curves.model_limits_claim(apart)
    assert c.verdict == "yes" and c.basis == "reconstructed" and "spread 50\\%" in c.number
    assert curves.model_limits_claim({e: 10 + 0 * F for e in apart}).verdict == "no"
    assert curves.model_limits_claim({**apart, 0.1: np.where(F > 100, np.nan, 1.0)}).verdict == "no"
    # spread 0.11 against 0.1, the refined curves 0.13: within one numerical error of the threshold
    near = {0.9: 10 + 0 * F, 0.7: 10.5 + 0 * F, 0.1: 11.1 + 0 * F}
    c = curves.model_limits_claim(near, {**near, 0.1: 11.3 + 0 * F})
    assert c.verdict == "open (at the threshold)" and "yes if above, no if not" in c.number
    assert curves.model_limits_claim(apart, {**apart, 0.1: 15.1 + 0 * F}).verdict == "yes"


def test_small_force_error_bars_at_eps_one_tenth():
    def sweep(rel0):
        return [row(0.5, 100.0, rel=rel0)] + [row(f, flat(f)) for f in FORCES]
    main = {0.9: sweep(0.3), 0.7: sweep(0.4), 0.1: sweep(2.0)}
    (c,) = curves.small_force_errors_claim(main)
    assert c.verdict == "yes" and "$\\varepsilon=0.1$: 2" in c.number
    main[0.9] = sweep(3.0)  # as large at eps = 0.9: not a property of eps = 0.1
    assert curves.small_force_errors_claim(main)[0].verdict == "partly"
    main[0.1] = sweep(0.1)
    assert curves.small_force_errors_claim(main)[0].verdict == "no"


def test_the_model_fits_qualitatively_where_it_rises_and_falls_with_the_simulation():
    F = curves.MODEL_FORCES
    main = {e: [row(f, flat(f)) for f in FORCES] for e in (0.9, 0.7, 0.1)}
    same = {e: 2.0 * flat(F) for e in main}  # the shape, twice the value: qualitative, not quantitative
    c = curves.qualitative_fit_claim(main, same)
    assert c.verdict == "yes" and c.basis == "reconstructed" and "rms 0.69" in c.number  # ln 2
    flat_model = {e: 50.0 + 0 * F for e in main}  # no shape at all: no step in the simulation's direction
    assert curves.qualitative_fit_claim(main, flat_model).verdict == "no"
    inverted = {e: 1e4 / flat(F) for e in main}
    assert curves.qualitative_fit_claim(main, inverted).verdict == "no"
    assert curves.qualitative_fit_claim({0.9: main[0.9]}, same).verdict == "open"


def test_shape_agreement_counts_only_resolved_steps_inside_the_model_range():
    F = np.array([0.5, 1.0, 2.0, 4.0, 8.0])
    z = np.array([10.0, 9.0, 9.01, 12.0, 20.0])  # 1 -> 2 is not resolved; 0.5 lies outside the model
    mF = np.array([1.0, 10.0])
    a, b, rms = curves.shape_agreement(F, z, 0.01 * z, mF, np.array([9.0, 30.0]))
    assert (a, b) == (2, 2) and rms > 0
