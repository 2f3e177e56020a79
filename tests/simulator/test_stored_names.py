"""The force is ``force`` in the API, the command line and the tables, and ``pulling_force`` in
what is stored (``simulator.stored.STORED_NAMES``): every content key, checkpoint key, golden.json and
record on disk was written under that name, so what is stored reads back, and writes, as before."""
import dataclasses

import pytest

from microrheology.simulator import SimulationParameters
from microrheology.simulator.stored import STORED_NAMES, from_stored, stored_value, to_stored


def test_to_dict_writes_the_stored_name_and_from_dict_reads_it_back():
    p = SimulationParameters(force=-5.0, particles=250, pull_slope=0.5, measure=("maps",))
    d = p.to_dict()
    assert d["pulling_force"] == -5.0 and "force" not in d
    assert list(d) == [STORED_NAMES.get(f.name, f.name) for f in dataclasses.fields(p)]  # the order of before
    assert SimulationParameters.from_dict(d) == p
    assert SimulationParameters.from_dict(d, seed=7) == dataclasses.replace(p, seed=7)


def test_a_record_of_before_reads_back():
    """A record's parameters as an engine of before wrote them (no pull_slope, no measure)."""
    old = {"packing_fraction": 0.8, "restitution": 0.7, "bare_friction": 1.0, "driving_temperature": "auto",
           "pulling_force": 2.0, "particles": 1000, "duration": 4000.0, "equilibration": 50.0}
    p = SimulationParameters.from_dict(old)
    assert p.force == 2.0 and p.restitution == 0.7 and p.pull_slope == 0.0
    assert {k: v for k, v in p.to_dict().items() if k in old} == old
    assert stored_value(old, "force") == 2.0 and stored_value(old, "pull_slope", 0.0) == 0.0
    with pytest.raises(KeyError):
        stored_value(old, "pull_slope")
    with pytest.raises(ValueError, match="call 'force' 'pulling_force'"):
        SimulationParameters.from_dict({"force": 2.0})  # the API's name is not a stored one


def test_the_stored_names_are_a_renaming_both_ways():
    fields = {f.name for f in dataclasses.fields(SimulationParameters)}
    assert set(STORED_NAMES) <= fields and not set(STORED_NAMES.values()) & fields
    some = {"force": 1.0, "particles": 3}
    assert to_stored(some) == {"pulling_force": 1.0, "particles": 3} and from_stored(to_stored(some)) == some
