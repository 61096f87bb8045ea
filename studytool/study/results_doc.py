"""`docs/results.md`: the columns of the case table, written from the declarations."""

from __future__ import annotations

from studytool.study.params import PARAMS

RESULTS_HEAD = """# Results: the case table

`studytool validate` expands a study into a table of cases, one row per case;
the batch runner writes it with the results as `out/<study>/cases.csv` and
`cases.parquet`. The column names and their meaning are a stable interface.

Values are dimensionless, in the seed's vocabulary, whatever unit the sheet used.
Lists (the axle spacings) are written as `0.15; 0.3`; an infinite friction
coefficient as `inf`.

| column | symbol | meaning |
|---|---|---|
| `case_id` | | 16 hex digits: SHA-256 of the case's parameters and the solver version; the key of the result store |
| `case` | | the case's number in the study, 1, 2, … |
| `source` | | where the case comes from: `grid`, `Cases row N`, or `sheets` |
"""


def results_markdown() -> str:
    lines = [RESULTS_HEAD.rstrip("\n")]
    for p in PARAMS:
        if p.column:
            lines.append(f"| `{p.name}` | {p.symbol} | {p.note} |")
    return "\n".join(lines) + "\n"
