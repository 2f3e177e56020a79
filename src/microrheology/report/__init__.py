"""What the analysis notebooks compute for the report, kept here so it is tested.

``claims``: the claims table's checks against the simulation campaign; ``formulations``: the
probe-equation formulations compared (stability maps, verdicts, solver accuracy); ``latex``:
macro files and tables; ``references``: closed-form reference curves for tests and notebooks.
"""
