"""Pair collision times against brute force, and the collision rule's conservation laws."""
import math

import numpy as np
import pytest

from microrheology.simulator.collisions import collision_impulse, quadratic_time, quartic_time


def brute_first_contact(dr, dv, a, sigma, tmax, growth=(None, 0.0), n=200001):
    t = np.linspace(0.0, tmax, n)
    x = dr[0] + dv[0] * t + 0.5 * a * t**2
    y = dr[1] + dv[1] * t
    A, B = growth
    s = sigma if A is None else A + B * t
    f = x * x + y * y - s * s
    idx = np.nonzero(f <= 0)[0]
    if idx.size == 0:
        return math.inf
    k = idx[0]
    if k == 0:
        return 0.0
    # linear interpolation between the two grid points
    return t[k - 1] + (t[k] - t[k - 1]) * f[k - 1] / (f[k - 1] - f[k])


def separated_pairs(rng, count=300, box=8.0, closest=3.3):
    """Random pairs of an intruder and a host disk (dr, dv) that do not overlap at t = 0."""
    for _ in range(count):
        dr = rng.uniform(-box, box, 2)
        if np.hypot(*dr) < closest:
            continue
        yield dr, rng.normal(size=2) * 3


def test_quadratic_head_on_exact():
    # two disks 10 apart approaching at relative speed 2: contact distance 2 reached at t = 4
    assert quadratic_time(10.0, 0.0, -2.0, 0.0, 2.0, 0.0) == pytest.approx(4.0, rel=1e-15)
    assert quadratic_time(10.0, 0.0, 2.0, 0.0, 2.0, 0.0) == math.inf       # receding
    assert quadratic_time(10.0, 3.0, -2.0, 0.0, 2.0, 0.0) == math.inf      # misses (impact parameter 3 > 2)


def test_quadratic_with_growth_matches_brute_force():
    rng = np.random.default_rng(3)
    for _ in range(200):
        dr = rng.uniform(-6, 6, 2)
        if np.hypot(*dr) < 2.5:
            continue
        dv = rng.normal(size=2)
        A, B = 2.0, rng.uniform(0, 0.3)
        t = quadratic_time(dr[0], dr[1], dv[0], dv[1], A, B)
        tb = brute_first_contact(dr, dv, 0.0, None, 40.0, growth=(A, B))
        if math.isinf(tb):
            assert t > 40.0 - 1e-3
        else:
            assert t == pytest.approx(tb, abs=1e-6)


@pytest.mark.parametrize("a", [0.5, 10.0, 1250.0, -250.0])
def test_quartic_matches_brute_force(a):
    """Intruder pairs (relative acceleration a along x): smallest positive root of the quartic."""
    rng = np.random.default_rng(abs(int(a * 10)))
    tmax = 2.0 if abs(a) < 100 else 0.2
    found = 0
    for dr, dv in separated_pairs(rng):
        t = quartic_time(dr[0], dr[1], dv[0], dv[1], a, 0.0, 3.25, tmax)
        tb = brute_first_contact(dr, dv, a, 3.25, tmax)
        if math.isinf(tb):
            assert math.isinf(t)
        else:
            found += 1
            assert t == pytest.approx(tb, abs=1e-6 * max(1.0, tmax))
    assert found > 10


def test_quartic_recollision_after_bounce():
    """Intruder just bounced back off a disk in front of it: the force brings it back."""
    sigma = 3.25
    # touching, intruder (i) behind host j: dr = r_i - r_j = (-sigma, 0), receding dv_x = -1
    t = quartic_time(-sigma, 0.0, -1.0, 0.0, 4.0, 0.0, sigma, 10.0)
    # x_rel(t) = -sigma - t + 2 t^2 returns to -sigma at t = 0.5
    assert t == pytest.approx(0.5, rel=1e-12)


def test_quartic_pressed_contact_at_rest_collides_now():
    """Pair at contact (overlap at round-off) with normal velocity exactly 0 that the force presses
    together (c1 = 0, c2 < 0): collides now. It used to be taken for a receding pair (inf), and with
    min_bounce = 0 the intruder then passed into the host disk unseen."""
    sigma = 3.25
    for overlap in (1e-15, 0.0):
        assert quartic_time(-sigma + overlap, 0.0, 0.0, 0.0, 0.25, 0.0, sigma, 10.0) == 0.0
    # the same contact that the force pulls apart, or at rest without force: no collision
    assert math.isinf(quartic_time(-sigma + 1e-15, 0.0, 0.0, 0.0, -0.25, 0.0, sigma, 10.0))
    assert math.isinf(quadratic_time(-sigma + 1e-15, 0.0, 0.0, 0.0, sigma, 0.0, 10.0))


def test_collision_rule_conserves_momentum_and_dissipates_exactly():
    mi, mj, eps = 1.0, 25 / 16, 0.7
    n = np.array([0.6, 0.8])
    vi = np.array([-1.0, 0.3])
    vj = np.array([0.5, 1.2])
    un = (vi - vj) @ n
    du, lost, floored = collision_impulse(n[0], n[1], un, 0.0, eps, mi, mj)
    assert not floored
    mu = mi * mj / (mi + mj)
    vi2 = vi + mu / mi * du * n
    vj2 = vj - mu / mj * du * n
    assert np.allclose(mi * vi + mj * vj, mi * vi2 + mj * vj2, atol=1e-15)
    assert (vi2 - vj2) @ n == pytest.approx(-eps * un, rel=1e-14)
    k0 = 0.5 * mi * vi @ vi + 0.5 * mj * vj @ vj
    k1 = 0.5 * mi * vi2 @ vi2 + 0.5 * mj * vj2 @ vj2
    assert k0 - k1 == pytest.approx(lost, rel=1e-12)
    assert collision_impulse(n[0], n[1], 0.1, 0.0, eps, mi, mj) == (0.0, 0.0, False)  # not approaching


def test_resting_contact_floor_rule():
    """The floor raises slow departures to w_min, leaves fast ones alone, and books the energy."""
    mi, mj, eps, w_min = 4.0, 25 / 16, 0.1, 1e-3
    mu = mi * mj / (mi + mj)
    for un, expected in [(-1.0, 0.1), (-1e-3, 1e-3), (0.0, 1e-3), (2e-17, 1e-3), (5e-4, 1e-3)]:
        du, lost, floored = collision_impulse(1.0, 0.0, un, 0.0, eps, mi, mj, w_min)
        assert un + du == pytest.approx(expected, rel=1e-12)
        assert floored == (expected == w_min)  # only the fast departure keeps its restitution
        assert lost == pytest.approx(0.5 * mu * (un**2 - expected**2), rel=1e-9, abs=1e-18)
    assert collision_impulse(1.0, 0.0, 2e-3, 0.0, eps, mi, mj, w_min) == (0.0, 0.0, False)  # leaving faster


def _pushed_pair(force, eps, min_bounce, gap, t_end):
    """Intruder (R 2, m 4) pulled along +x into a host disk (R 5/4, m 25/16) at rest, NVE, big box."""
    from microrheology.simulator import layout as S
    from microrheology.simulator.events import advance, synchronise

    st = S.allocate(2, 1)
    P, I, par, ipar = st["P"], st["I"], st["par"], st["ipar"]
    L = 200.0
    P[0, [S.X, S.Y, S.R, S.M, S.AX]] = [50.0, 100.0, 2.0, 4.0, force / 4.0]
    P[1, [S.X, S.Y, S.R, S.M]] = [50.0 + 3.25 + gap, 100.0, 1.25, 25 / 16]
    par[S.L_], par[S.CS], par[S.SREF], par[S.EPS], par[S.TC], par[S.MINB] = L, L, 1.0, eps, 1e-5, min_bounce
    par[S.NEXTS], par[S.SDT] = math.inf, 1.0
    ipar[S.NCELL], ipar[S.INTR], ipar[S.KINTR], ipar[S.KHOSTN] = 1, 0, 1, 1
    synchronise(0.0, P, I, st["NB"], st["head"], par, ipar, st["H"], st["HK"])
    code = advance(t_end, 1 << 22, P, I, st["NB"], st["head"], par, ipar, st["rng"], np.zeros((4, 8)), st["H"],
                   st["HK"])
    assert code == 0
    for i in range(2):  # bring both to t_end
        dt = t_end - P[i, S.PT]
        P[i, S.X] += (P[i, S.VX] + 0.5 * P[i, S.AX] * dt) * dt
        P[i, S.VX] += P[i, S.AX] * dt
    return P, ipar, par


@pytest.mark.parametrize("force", [1.0, 250.0])
def test_pushed_host_disk_moves_with_the_intruder(force):
    """Exact limit: after the inelastic collapse the pair moves as one body, acceleration F/(m0 + m1).

    With the floor the contact is a bounce of height min_bounce and period 2 w_min / a_n
    (a_n = F/m0, w_min = sqrt(2 a_n min_bounce)): the relative velocity stays within w_min, the
    host's velocity within m0 w_min / M of F t / M, and the collision count follows the period.
    """
    from microrheology.simulator import layout as S

    m0, m1, delta, gap = 4.0, 25 / 16, 1e-6, 0.01
    M = m0 + m1
    a_n = force / m0
    w_min = math.sqrt(2 * a_n * delta)
    t_hit = math.sqrt(2 * gap / a_n)
    t_end = t_hit + 400 * 2 * w_min / a_n
    P, ipar, par = _pushed_pair(force, 0.1, delta, gap, t_end)
    assert m0 * P[0, S.VX] + m1 * P[1, S.VX] == pytest.approx(force * t_end, rel=1e-12)  # momentum
    assert abs(P[0, S.VX] - P[1, S.VX]) <= w_min * (1 + 1e-9)
    assert P[1, S.VX] == pytest.approx(force * t_end / M, abs=m0 * w_min / M)
    gap_end = P[1, S.X] - P[0, S.X] - 3.25
    assert -1e-9 < gap_end <= delta * (1 + 1e-6)
    assert par[S.MAXOV] < 1e-9
    # the inelastic approach (eps = 0.1 takes ~log10(v_hit / w_min) collisions), then bouncing
    assert 390 <= ipar[S.NCOLL] <= 420
    assert ipar[S.NFLOOR] >= 390


def test_pair_time_horizon_pruning_never_drops_a_collision_before_the_horizon():
    """_pair_time skips pairs that cannot collide before the horizon; below it, it is quadratic_time exactly."""
    from microrheology.simulator import layout as S
    from microrheology.simulator.events import _pair_time

    rng = np.random.default_rng(11)
    P = np.zeros((2, S.NP))
    P[:, S.R] = [1.0, 1.25]
    L = 1000.0
    kept = 0
    for _ in range(20000):
        P[0, [S.X, S.Y]] = 500.0 + rng.uniform(-4, 4, 2)
        P[1, [S.X, S.Y]] = 500.0
        P[0, [S.VX, S.VY]] = rng.normal(size=2)
        P[1, [S.VX, S.VY]] = rng.normal(size=2)
        dr = P[0, [S.X, S.Y]] - P[1, [S.X, S.Y]]
        dv = P[0, [S.VX, S.VY]] - P[1, [S.VX, S.VY]]
        exact = quadratic_time(dr[0], dr[1], dv[0], dv[1], 2.25, 0.0)
        horizon = rng.uniform(0.0, 2.0)
        got = _pair_time(0, 1, 0.0, horizon, P, L, 1.0 / L, 1.0, 0.0, 0.0, -1)
        if exact <= horizon:
            assert got == exact
            kept += 1
        else:
            assert got > horizon
    assert kept > 1000


def test_quartic_time_compiles_inside_a_loop_without_the_nrt():
    """``events.advance`` is compiled with ``_nrt=False``; a callee compiled first from there must
    not allocate (quartic_time once built two Python lists per call: 'NRT required but not
    enabled' whenever the event loop was the first to compile it, e.g. a user calling it directly)."""
    from numba import njit

    from microrheology.simulator import collisions

    fresh = njit(collisions.quartic_time.py_func)  # a new dispatcher: nothing compiled yet

    @njit(_nrt=False)
    def first_use(a):
        return fresh(3.0, 0.1, -1.0, 0.0, a, 0.0, 2.0, 10.0)

    t = first_use(-0.5)
    assert 0.0 < t < 10.0
    assert t == collisions.quartic_time(3.0, 0.1, -1.0, 0.0, -0.5, 0.0, 2.0, 10.0)


@pytest.mark.parametrize("angle", [0.3, 1.2, 2.5, -0.8])
def test_quartic_with_a_tilted_acceleration_is_the_rotated_axial_one(angle):
    """A pair with relative acceleration a (cos t, sin t) meets when the same pair rotated by -t
    (acceleration a e_x) meets: the quartic's coefficients are rotation invariant."""
    rng = np.random.default_rng(5)
    c, s = math.cos(angle), math.sin(angle)
    found = 0
    for dr, dv in separated_pairs(rng):
        rot = lambda v: (c * v[0] + s * v[1], -s * v[0] + c * v[1])  # noqa: E731 - rotate by -angle
        t_axial = quartic_time(*rot(dr), *rot(dv), 25.0, 0.0, 3.25, 2.0)
        t_tilted = quartic_time(dr[0], dr[1], dv[0], dv[1], 25.0 * c, 25.0 * s, 3.25, 2.0)
        assert math.isinf(t_axial) == math.isinf(t_tilted)
        if not math.isinf(t_axial):
            found += 1
            assert t_tilted == pytest.approx(t_axial, rel=1e-9, abs=1e-12)
    assert found > 10
