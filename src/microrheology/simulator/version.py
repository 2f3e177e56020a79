"""The simulator's results version.

``SIMULATOR_VERSION`` is part of every campaign content key (``campaign.tasks``): bump it when a
change to the simulator changes what a state point produces beyond round-off (a collision rule, a
flight, the kicks, the RNG stream), so that the cached runs are redone. What the engine computes,
bit for bit, is known by its golden runs (``golden``: the engine fingerprint, ``fingerprint.engine_fingerprint``);
a change that moves a golden output rewrites golden.json, and bumps this version only if it
changes the results, not their round-off.
"""
from __future__ import annotations

#: "1" first campaign; "2" resting-contact floor (``min_bounce``) for pushed intruder contacts
SIMULATOR_VERSION = "2"
