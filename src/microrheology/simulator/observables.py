"""Observables accumulated during a run (no trajectories stored).

From the samples taken every SDT by the event loop (intruder unwrapped position, host kinetic
energy and its time integral, collision count):
* block series: intruder velocity and host temperature averaged over blocks of ``block``
  samples (exact time averages: displacement / time, integral of K / time);
* intruder MSD and self correlator phi_s(q, t) = <exp(i q . (r(t) - r(0)))> on log-spaced lags
  (integers in units of SDT), time origins every ``stride`` samples, from a ring buffer;
* hexatic order psi6 of the host from configurations.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .layout import S_X, S_Y


def log_lags(max_lag: int, per_decade: int = 10) -> np.ndarray:
    """Unique integer lags 1 .. max_lag, log-spaced."""
    if max_lag < 1:
        return np.array([1], dtype=np.int64)
    lags = np.unique(np.round(np.logspace(0, np.log10(max_lag), int(per_decade * np.log10(max_lag)) + 2)))
    return lags.astype(np.int64)


def q_vectors(parallel=(np.pi / 2, np.pi, 2 * np.pi)) -> np.ndarray:
    """Wave vectors (qx, qy): each |q| along F (x) and perpendicular (y); |q| = pi = 2 pi/(2 R_s)."""
    qs = []
    for q in parallel:
        qs.append((q, 0.0))
    for q in parallel:
        qs.append((0.0, q))
    return np.array(qs)


@njit(cache=True)
def accumulate(buf, ns, s0, hist, lags, stride, qv, cre, cim, ccount, msd):
    """Feed ns samples (global indices s0 .. s0+ns-1) into the correlator and MSD sums."""
    H = hist.shape[0]
    nq = qv.shape[0]
    for k in range(ns):
        s = s0 + k
        x = buf[k, S_X]
        y = buf[k, S_Y]
        hist[s % H, 0] = x
        hist[s % H, 1] = y
        for a in range(lags.shape[0]):
            lag = lags[a]
            o = s - lag
            if o < 0:
                break
            if o % stride != 0:
                continue
            dx = x - hist[o % H, 0]
            dy = y - hist[o % H, 1]
            for b in range(nq):
                ph = qv[b, 0] * dx + qv[b, 1] * dy
                cre[a, b] += math.cos(ph)
                cim[a, b] += math.sin(ph)
            ccount[a] += 1
            msd[a, 0] += dx
            msd[a, 1] += dx * dx
            msd[a, 2] += dy * dy


def batch_means(series: np.ndarray, nbatch: tuple[int, ...] = (10, 20, 40)) -> tuple[float, float]:
    """Mean and batch-means standard error of a (correlated) time series.

    Blocking analysis: the error is computed with 10, 20 and 40 equal batches and the largest is
    returned (batches shorter than the correlation time underestimate it; the intruder's velocity
    has slow components in a periodic box). NaN with fewer than 2 batches.
    """
    series = np.asarray(series, dtype=float)
    if series.size == 0:
        return math.nan, math.nan
    errs = []
    for nb in nbatch:
        m = series.size // nb
        if nb < 2 or m < 1:
            continue
        b = series[: nb * m].reshape(nb, m).mean(axis=1)
        errs.append(float(b.std(ddof=1) / math.sqrt(nb)))
    return float(series.mean()), (max(errs) if errs else math.nan)


#: a run is stationary if its two halves' mean velocities agree within this many standard errors
Z_STATIONARY = 3.0


def halves(series: np.ndarray) -> tuple[float, float, float, float, float]:
    """(mean, error) of the first and the second half of a block series (batch means) and the
    z-score of their difference, (m2 - m1) / sqrt(e1^2 + e2^2): the stationarity statistic (nan
    where a half has fewer than 2 blocks)."""
    series = np.asarray(series, dtype=float)
    h = series.size // 2
    m1, e1 = batch_means(series[:h])
    m2, e2 = batch_means(series[h:])
    z = (m2 - m1) / math.hypot(e1, e2) if h >= 2 and math.hypot(e1, e2) > 0 else math.nan
    return m1, e1, m2, e2, z


def trend(times: np.ndarray, series: np.ndarray, nbatch: int = 10) -> tuple[float, float]:
    """(slope, error) of a straight line through the ``nbatch`` batch means of a block series
    against their mean times (least squares; error from the scatter about the line, so the
    correlation inside a batch is absorbed as in ``batch_means``). nan with fewer than 3 batches."""
    t, y = np.asarray(times, dtype=float), np.asarray(series, dtype=float)
    m = t.size // nbatch
    if nbatch < 3 or m < 1:
        return math.nan, math.nan
    tb = t[: nbatch * m].reshape(nbatch, m).mean(axis=1)
    yb = y[: nbatch * m].reshape(nbatch, m).mean(axis=1)
    dt = tb - tb.mean()
    sxx = float(np.sum(dt * dt))
    slope = float(np.sum(dt * (yb - yb.mean())) / sxx)
    resid = yb - yb.mean() - slope * dt
    return slope, float(math.sqrt(np.sum(resid * resid) / (nbatch - 2) / sxx))


@njit(cache=True)
def local_psi6(pos, radii, L, skip, cutoff):
    """psi6_j = <exp(6 i theta_jk)> over the neighbours k of each disk j != skip (distance < cutoff
    (R_j + R_k)), as (real, imaginary) arrays; 0 for the disk ``skip`` and for disks without neighbours.

    The neighbours of a disk are first collected (their separations, in the order of the cell walk)
    without a branch on the distance test, then summed: the test passes for about one candidate in
    four, and a branch on it is mispredicted often enough to cost more than the collection."""
    n = pos.shape[0]
    rmax = radii.max() if skip < 0 else 0.0
    for i in range(n):
        if i != skip and radii[i] > rmax:
            rmax = radii[i]
    rc = cutoff * 2.0 * rmax
    nc = max(1, int(L / rc))
    cs = L / nc
    head = -np.ones(nc * nc, dtype=np.int64)
    nxt = -np.ones(n, dtype=np.int64)
    cell = np.zeros(n, dtype=np.int64)
    for i in range(n):
        if i == skip:
            continue
        x = pos[i, 0] - L * math.floor(pos[i, 0] / L)
        y = pos[i, 1] - L * math.floor(pos[i, 1] / L)
        c = min(int(y / cs), nc - 1) * nc + min(int(x / cs), nc - 1)
        cell[i] = c
        nxt[i] = head[c]
        head[c] = i
    out_re = np.zeros(n)
    out_im = np.zeros(n)
    w = min(3, nc)
    k0 = -1 if nc >= 3 else 0
    sep_x = np.empty(n)   # the separations of disk i's neighbours (each disk is a candidate once)
    sep_y = np.empty(n)
    for i in range(n):
        if i == skip:
            continue
        cx = cell[i] % nc
        cy = cell[i] // nc
        xi = pos[i, 0]
        yi = pos[i, 1]
        ri = radii[i]
        nn = 0
        for oy in range(w):
            for ox in range(w):
                j = head[((cy + k0 + oy) % nc) * nc + (cx + k0 + ox) % nc]
                while j >= 0:
                    dx = pos[j, 0] - xi
                    dy = pos[j, 1] - yi
                    dx -= L * np.rint(dx / L)
                    dy -= L * np.rint(dy / L)
                    sep_x[nn] = dx
                    sep_y[nn] = dy
                    nn += (j != i) & (dx * dx + dy * dy < (cutoff * (ri + radii[j])) ** 2)
                    j = nxt[j]
        re = 0.0
        im = 0.0
        for k in range(nn):
            th = math.atan2(sep_y[k], sep_x[k])
            re += math.cos(6.0 * th)
            im += math.sin(6.0 * th)
        if nn > 0:
            re /= nn
            im /= nn
        out_re[i] = re
        out_im[i] = im
    return out_re, out_im


@njit(cache=True)
def hexatic_order(pos, radii, L, skip, cutoff):
    """(|<psi6_j>|, <|psi6_j|>) over disks j != skip (``local_psi6``)."""
    re, im = local_psi6(pos, radii, L, skip, cutoff)
    sre = 0.0
    sim = 0.0
    sabs = 0.0
    cnt = 0
    for i in range(pos.shape[0]):
        if i == skip:
            continue
        sre += re[i]
        sim += im[i]
        sabs += math.sqrt(re[i] * re[i] + im[i] * im[i])
        cnt += 1
    if cnt == 0:
        return math.nan, math.nan
    return math.sqrt(sre * sre + sim * sim) / cnt, sabs / cnt
