"""The names the parameters of a run are stored under (records, campaign tasks and their content
keys, checkpoint keys, golden.json) where they differ from the fields' (``SimulationParameters``):
``to_dict`` writes them, ``from_dict`` and ``stored_value`` read them back."""
from __future__ import annotations

from typing import Any, Mapping

#: field -> the name it is stored under, where the two differ: the campaign's content keys, the
#: checkpoints' keys, golden.json and every record on disk were written under that name
STORED_NAMES = {"force": "pulling_force"}
_FIELD_NAMES = {v: k for k, v in STORED_NAMES.items()}


def to_stored(fields: Mapping[str, Any]) -> dict[str, Any]:
    """Parameters (all or some fields) under their stored names (``STORED_NAMES``), in their order."""
    return {STORED_NAMES.get(k, k): v for k, v in fields.items()}


def from_stored(stored: Mapping[str, Any]) -> dict[str, Any]:
    """Stored parameters (all or some) under the fields' names: ``to_stored``'s inverse (a field
    named as in the API where it is stored under another name is no stored parameter: refused)."""
    clash = sorted(set(stored) & set(STORED_NAMES))
    if clash:
        raise ValueError(f"stored parameters call {clash[0]!r} {STORED_NAMES[clash[0]]!r} (STORED_NAMES), got "
                         f"{clash[0]!r}: fields under the API's names are SimulationParameters(**fields)")
    return {_FIELD_NAMES.get(k, k): v for k, v in stored.items()}


def stored_value(stored: Mapping[str, Any], name: str, *default):
    """The value of field ``name`` in stored parameters (a record's, a task's), read under its
    stored name; ``default`` where they lack it (without one, a KeyError)."""
    key = STORED_NAMES.get(name, name)
    return stored.get(key, default[0]) if default else stored[key]

