"""The intruder's self correlator phi_s(q, t) = <exp(i q . (r(t) - r(0)))> and its MSD (Fig. 2), on
log-spaced lags, time origins every ``origin_stride`` samples, from a ring buffer of its unwrapped
positions (``observables.accumulate``). q along x and y (along and across the pull when it is
along x); lags up to ``max_lag`` (default: a fifth of the run, at most 1000 time units)."""
from __future__ import annotations

import numpy as np

from ..observables import accumulate, log_lags, q_vectors
from .base import Measurement


class Correlator(Measurement):
    keys = ("lags", "qv", "hist", "cre", "cim", "ccount", "msd")

    def begin(self, run, t0, pos, vel):
        p = run.p
        nl = max(1, int(round((p.max_lag if p.max_lag else min(p.duration / 5, 1000.0)) / p.sample_interval)))
        lags = log_lags(nl)
        qv = q_vectors()
        return {"lags": lags, "qv": qv, "hist": np.zeros((nl + 1, 2)), "cre": np.zeros((lags.size, qv.shape[0])),
                "cim": np.zeros((lags.size, qv.shape[0])), "ccount": np.zeros(lags.size),
                "msd": np.zeros((lags.size, 3))}

    def samples(self, run, buf, ns):
        o = run.obs
        accumulate(buf, ns, int(o["nsamples"]), o["hist"], o["lags"], run.p.origin_stride, o["qv"], o["cre"],
                   o["cim"], o["ccount"], o["msd"])

    def reduce(self, run):
        o = run.obs
        cnt = np.maximum(o["ccount"], 1)
        msd = o["msd"] / cnt[:, None]
        return {"q_vectors": o["qv"].tolist()}, {
            "lag_times": o["lags"] * run.p.sample_interval, "q_vectors": o["qv"],
            "phi_s": (o["cre"] + 1j * o["cim"]) / cnt[:, None],
            "msd_mean_dx": msd[:, 0], "msd_dx2": msd[:, 1], "msd_dy2": msd[:, 2]}
