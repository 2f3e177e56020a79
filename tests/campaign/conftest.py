"""Fixtures shared by the campaign tests: ``full``, a full campaign of tiny runs in tmp_path (test_workflow)."""
from test_workflow import full  # noqa: F401
