"""Write the shipped study workbooks from the template: `python studies/make_studies.py` (`make studies`).

- huang_veletsos_1960.xlsx: every solution of the seed's Chapter V (and the
  settings studies of Art. 9.4 and 17), as explicit cases;
- quickstart.xlsx: a small speed × weight grid that runs in seconds.
"""

from __future__ import annotations

import sys
from pathlib import Path

from openpyxl.workbook import Workbook

from studytool.study import template as tpl

HERE = Path(__file__).resolve().parent


def set_param(wb: Workbook, sheet: str, name: str, value: object, unit: str | None = None) -> None:
    ws = wb[sheet]
    for row in range(tpl.FIRST_ROW, ws.max_row + 1):
        if ws.cell(row=row, column=1).value == name:
            ws.cell(row=row, column=2, value=value)
            if unit is not None:
                ws.cell(row=row, column=3, value=unit)
            return
    msg = f"{sheet} has no parameter {name}"
    raise KeyError(msg)


def set_cases(wb: Workbook, rows: list[dict[str, object]]) -> None:
    ws = wb["Cases"]
    header = {ws.cell(row=1, column=c).value: c for c in range(2, ws.max_column + 1)}
    for i, row in enumerate(rows, start=2):
        ws.cell(row=i, column=1, value=i - 1)
        for name, value in row.items():
            ws.cell(row=i, column=header[name], value=value)


def seed_study() -> Workbook:
    wb = tpl.build_template()
    set_param(wb, "Study", "study_name", "huang_veletsos_1960")
    set_param(wb, "Study", "title", "Dynamic response of three-span continuous highway bridges (Huang & Veletsos 1960)")
    set_param(wb, "Study", "description", "The solutions of the seed's Chapter V and its settings studies (Tables 1, 2, 6, 8-11)")
    set_param(wb, "Solver", "newmark_beta", "1/6")
    set_param(wb, "Solver", "friction_rule", "seed")
    set_param(wb, "Solver", "maxima_sampling", "every N/100 steps")
    alphas = [0.12, 0.13, 0.14, 0.15, 0.16, 0.17, 0.18]
    rows: list[dict[str, object]] = []
    # Art. 18 and 20: single axle, speed sweep at two weight ratios (Table 8)
    rows += [{"speed_parameter": a, "weight_ratio": w} for w in (0.175, 0.3) for a in alphas]
    # Art. 21: frequency ratio 0.5 to 1.5 at α = 0.18 (Figs. 23-25)
    rows += [{"speed_parameter": 0.18, "frequency_ratio": f / 10} for f in range(5, 16) if f != 10]
    # Art. 22: initially oscillating axle, P(0) = 0.70 P_st, α = 0.15 (Table 9)
    start = {"speed_parameter": 0.15, "initial_force_ratio": 0.7}
    rows += [
        {**start, "friction_coefficient": "inf", "frequency_ratio": 1.0},
        {**start, "friction_coefficient": 0, "frequency_ratio": 0.6, "tire_frequency_ratio": 1.0},
        {**start, "friction_coefficient": 0.15, "tire_frequency_ratio": 1.0, "series_frequency_ratio": 0.6},
    ]
    # Art. 23: the same with bridge damping 0.01, μ = ∞ (Table 9)
    rows.append({**start, "friction_coefficient": "inf", "damping_ratio": 0.01})
    # Art. 24.1: two-axle unit, s = 0.3, i = 1 (Table 10)
    rows += [{"axles": 2, "axle_spacing_ratios": 0.3, "speed_parameter": a} for a in alphas]
    # Art. 24.2: three-axle tractor-trailer, s = 0.15; 0.3, W/W_b = 0.2 (Table 11)
    rows.append({"axles": 3, "axle_spacing_ratios": "0.15; 0.3", "speed_parameter": 0.15, "weight_ratio": 0.2})
    # Art. 17: 4 masses (Table 6) and Table 1's 4-mass run with N = 400
    rows.append({"side_panels": 2, "center_panels": 3, "speed_parameter": 0.15})
    rows.append({"side_panels": 2, "center_panels": 3, "speed_parameter": 0.15, "steps": 400})
    # Art. 9.4: N = 400, 600, 800 at α = 0.075 and N = 800 at α = 0.15 (Table 2)
    rows += [{"speed_parameter": 0.075, "steps": n} for n in (400, 600, 800)]
    rows.append({"speed_parameter": 0.15, "steps": 800})
    set_cases(wb, rows)
    return wb


def quickstart() -> Workbook:
    wb = tpl.build_template()
    set_param(wb, "Study", "study_name", "quickstart")
    set_param(wb, "Study", "title", "Quick start: speed and weight of a single axle on a 4:5:4 three-span bridge")
    set_param(wb, "Bridge", "center_span", 80, "ft")
    set_param(wb, "Bridge", "center_span_weight", 383, "kips")
    set_param(wb, "Bridge", "fundamental_frequency", 3.7, "Hz")
    set_param(wb, "Vehicle", "speed_parameter", 60, "mph")
    grid = wb["Grid"]
    r = tpl.GRID_HEADER_ROW + 1
    grid.cell(row=r, column=1, value="speed_parameter")
    grid.cell(row=r, column=3, value=30)
    grid.cell(row=r, column=4, value=70)
    grid.cell(row=r, column=5, value=10)
    grid.cell(row=r + 1, column=1, value="weight_ratio")
    grid.cell(row=r + 1, column=2, value="0.1; 0.2")
    return wb


def railway_truss() -> Workbook:
    """The railway truss seed's runs: one car undamped and with 2 % damping and three cars at 60 mph,
    and its parametric studies of speed (40-80 mph), spring stiffness and sprung mass (Figs. 9-11)."""
    wb = tpl.build_template("truss")
    set_param(wb, "Study", "study_name", "railway_truss")
    set_param(wb, "Study", "title", "Impact on a single-track railway truss bridge (railway truss seed, geometry reconstructed)")
    set_param(wb, "Study", "description", "One and three four-axle cars at 60 mph, undamped and with 2 % damping; "
                                          "impact against speed, spring stiffness and sprung mass")  # fmt: skip
    set_param(wb, "Outputs", "keep_histories", "listed")
    set_param(wb, "Outputs", "history_cases", "1; 2; 3")
    rows: list[dict[str, object]] = [
        {"cars": 1}, {"cars": 1, "damping_ratio": 0.02}, {"cars": 3},
    ]
    rows += [{"speed_parameter": v} for v in (40, 50, 70, 80)]  # mph, the unit of the Vehicle sheet
    rows += [{"spring_stiffness": k} for k in (3500, 5250, 10500, 14000)]
    rows += [{"sprung_mass_ratio": f} for f in (0.6, 0.8, 1.2, 1.4)]
    set_cases(wb, rows)
    return wb


def main(out: Path = HERE) -> None:
    for name, build in (("huang_veletsos_1960.xlsx", seed_study), ("quickstart.xlsx", quickstart),
                        ("railway_truss.xlsx", railway_truss)):  # fmt: skip
        tpl.save_workbook(build(), out / name)
        print(f"wrote {out / name}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE)
