"""What a sweep report says: parameters, the answer in words, envelopes, power.

Everything here is read from the sweep folder alone (``results.csv``, ``summary.json``,
``series.npz``), so a report can be rebuilt from any folder that ``actuopt sweep``
wrote.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path

import pandas as pd

from actuopt.answers.sweep import sweep_lines, ranking_column, ratio_text
from actuopt.config import Config, build_config
from actuopt.errors import ActuoptError
from actuopt.motor import envelope_polygon
from actuopt.report.landing import landing_page_data
from actuopt.report.planar import planar_page_data
from actuopt.result import WARNING_FLAGS, Flag, flagged, report_columns, text_columns
from actuopt.config.planar import motors_per_joint
from actuopt.output.series import DesignSeries, read_series, series_index, series_joints

# A design is within reach of the best when it loses at most this share of height.
NEAR_BEST = 0.01
NEXT_BEST_COUNT = 5
TABLE_COLUMNS = tuple(report_columns())  # the columns the page carries
WARNING_NAMES = ", ".join(f.value for f in Flag if f in WARNING_FLAGS)


@dataclass
class SweepFolder:
    folder: Path
    table: pd.DataFrame  # results.csv plus `success`
    summary: dict
    config: Config
    series: DesignSeries | None

    @property
    def dof(self) -> int:
        return self.config.leg.dof

    @property
    def ranking_column(self) -> str:
        """The height the designs are ranked by (:func:`actuopt.answers.sweep.ranking_column`)."""
        return ranking_column(self.table, self.config)


def read_sweep_folder(folder: Path) -> SweepFolder:
    folder = Path(folder)
    if not (folder / "results.csv").is_file():
        raise ActuoptError(f"not a sweep folder: {folder} (no results.csv)")
    if not (folder / "summary.json").is_file():
        raise ActuoptError(f"not a sweep folder: {folder} (no summary.json)")
    header = pd.read_csv(folder / "results.csv", nrows=0).columns
    text = [c for c in text_columns() if c in header]
    # read_csv gives each column its own block; copied, the frame is consolidated, and
    # the columns added below do not trip pandas' fragmentation warning.
    table = pd.read_csv(folder / "results.csv", dtype={c: str for c in text}).copy()
    table = table.fillna({column: "" for column in text})
    table["success"] = ~table["status"].str.startswith("failed")
    missing = [c for c in TABLE_COLUMNS if c not in table]  # an older version's folder
    if missing:
        table = pd.concat([table, pd.DataFrame(float("nan"), index=table.index,
                                               columns=missing)], axis=1)
    summary = json.loads((folder / "summary.json").read_text())
    return SweepFolder(folder, table, summary, build_config(summary["config"]),
                       read_series(folder))


# ---------------------------------------------------------------- header

def parameter_tables(config: Config) -> dict[str, list[list[str]]]:
    """Motor, leg, task and solver parameters as (name, value) rows."""
    motor = config.motor.motor()
    motor_rows = [
        ["motor", motor.name],
        ["envelope", config.motor.envelope],
        ["saturation torque Ts", f"{motor.saturation_torque:.4g} N·m"],
        ["free speed S", f"{motor.free_speed:.4g} rad/s"],
        ["line intercept b", f"{motor.line_intercept:.4g} N·m"],
        ["line slope m", f"{motor.line_slope:.4g} N·m·s/rad"],
        ["rotor inertia Jr", f"{motor.rotor_inertia:.4g} kg·m²"],
    ]
    electrical = electrical_data(config)
    if electrical:
        motor_rows += [["torque constant Kt", f"{electrical['torque_constant']:.4g} N·m/A"],
                       ["phase resistance R", f"{electrical['phase_resistance']:.4g} Ω"]]
    motor_rows.append(["source", motor.source])
    sections = {"leg": config.leg, "task": config.task, "solver": config.solver}
    return {"motor (motor side)": motor_rows,
            **{name: [[key, _text(value)] for key, value in part.model_dump().items()]
               for name, part in sections.items()}}


def _text(value) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_text(v) for v in value) + "]"
    return str(value)


def run_facts(sweep: SweepFolder) -> dict:
    summary = sweep.summary
    finished = summary.get("finished_utc")
    if finished is None:  # folders written before the time was recorded
        stamp = (sweep.folder / "summary.json").stat().st_mtime
        finished = datetime.fromtimestamp(stamp, timezone.utc).isoformat(timespec="seconds") \
            + " (file time)"
    return {"preset": summary.get("preset", sweep.config.name),
            "description": sweep.config.description,
            "version": summary.get("version", "?"),
            "fingerprint": summary.get("fingerprint", ""),
            "finished": finished,
            "elapsed": _duration(summary.get("elapsed_s")),
            "designs": int(len(sweep.table)),
            "solved": int(sweep.table["success"].sum())}


def _duration(seconds) -> str:
    if seconds is None:
        return "?"
    minutes, rest = divmod(float(seconds), 60)
    hours, minutes = divmod(int(minutes), 60)
    if hours:
        return f"{hours} h {minutes} min"
    return f"{minutes} min {rest:.0f} s" if minutes else f"{rest:.1f} s"


# ---------------------------------------------------------------- the answer

def ranked(sweep: SweepFolder) -> pd.DataFrame:
    """Solved designs with a ranking height, best first."""
    column = sweep.ranking_column
    ok = sweep.table[sweep.table["success"] & sweep.table[column].notna()]
    return ok.sort_values(column, ascending=False, kind="stable")


def answer_sentences(sweep: SweepFolder) -> list[str]:
    """The answer first (in the words of :func:`actuopt.answers.sweep.sweep_lines`), then how
    far the next designs are, how many lie within 1% of the best, and failures."""
    table, dof, column = sweep.table, sweep.dof, sweep.ranking_column
    lines = sweep_lines(table, sweep.config)
    order = ranked(sweep)
    if len(order) > 1:
        best = order.iloc[0]
        height = best[column]
        kind = "checked heights" if column == "checked_height_m" else "the optimizer's heights"
        others = [f"{ratio_text(row, dof)} {row[column]:.3f} m "
                  f"({100 * (row[column] / height - 1):+.2f}%)"
                  for _, row in order.iloc[1:NEXT_BEST_COUNT].iterrows()]
        lines.append(f"Next best, by {kind}: " + "; ".join(others) + ".")
        near = order[order[column] >= (1 - NEAR_BEST) * height]
        lines.append(f"{len(near)} design{'s' if len(near) != 1 else ''} within "
                     f"{100 * NEAR_BEST:g}% of {ratio_text(best, dof)}: "
                     + span_text(near, dof) + ".")
    failed = int((~table["success"]).sum())
    warned = sum(flagged(table["flags"], WARNING_FLAGS))
    if failed or warned:
        lines.append(f"{failed} design{'s' if failed != 1 else ''} failed to solve; "
                     f"{int(warned)} flagged ({WARNING_NAMES}).")
    return lines


def span_text(rows: pd.DataFrame, dof: int) -> str:
    """Where ``rows`` lie: "ratio 9.5 to 11" (or "hip ..., knee ..." for 2DoF)."""
    def extent(column):
        low, high = rows[column].min(), rows[column].max()
        return f"{low:g}" if low == high else f"{low:g} to {high:g}"

    if dof == 1:
        return f"ratio {extent('hip_ratio')}"
    return f"hip {extent('hip_ratio')}, knee {extent('knee_ratio')}"


def ridge(sweep: SweepFolder) -> list[dict]:
    """For each hip ratio, the knee ratio with the highest ranking height (2DoF)."""
    column = sweep.ranking_column
    order = ranked(sweep)
    if sweep.dof == 1 or order.empty:
        return []
    best_per_hip = order.loc[order.groupby("hip_ratio")[column].idxmax()]
    return [{"hip_ratio": float(r["hip_ratio"]), "knee_ratio": float(r["knee_ratio"]),
             "height_m": float(r[column])} for _, r in best_per_hip.iterrows()]


# ---------------------------------------------------------------- envelopes, power

def motor_envelopes(config: Config) -> list[dict]:
    """Each joint's envelope at gear ratio 1 (motor side).

    Through a gear g the joint sees speed / g and torque * g, and the shape keeps its
    form, so the page scales these polygons for whichever design is shown.
    """
    motor = config.motor.motor()
    shapes = []
    for sides in config.line_sides:
        speed, torque = envelope_polygon(1.0, motor, "box")
        shape = {"box": {"speed": speed.tolist(), "torque": torque.tolist()}, "line": None,
                 "max_speed": motor.free_speed, "max_torque": motor.saturation_torque}
        if config.motor.envelope == "line":
            speed, torque = envelope_polygon(1.0, motor, "line", sides)
            shape["line"] = {"speed": speed.tolist(), "torque": torque.tolist()}
        shapes.append(shape)
    return shapes


def electrical_data(config: Config) -> dict | None:
    """Kt and R of the motor (motor side), when it has electrical data: the current is
    tau_motor/Kt whatever limits are set on the envelope."""
    motor = config.motor.motor()
    if not motor.electrical:
        return None
    return {"torque_constant": motor.torque_constant,
            "phase_resistance": motor.phase_resistance}


def copper_loss(config: Config) -> dict:
    """Coefficient c of the copper loss c * tau_motor**2 [W], and how it was obtained.

    The current is i = tau_motor / Kt, so the loss i**2 R = tau_motor**2 * R / Kt**2.
    From electrical data R / Kt**2 is known. From the limit line alone (b = Kt V / R,
    m = -Kt Ke / R) it follows for an ideal motor, whose power balance gives Kt = Ke in
    SI units: then -m = Kt**2 / R and R / Kt**2 = 1 / |m|.
    """
    electrical = electrical_data(config)
    if electrical:
        coefficient = electrical["phase_resistance"] / electrical["torque_constant"] ** 2
        how = (f"electrical power = mechanical power + copper loss i²R with i = τ_motor/Kt, "
               f"from the motor's electrical data (R/Kt² = {coefficient:.4g} W/(N·m)²)")
    else:
        coefficient = 1.0 / abs(config.motor.motor().line_slope)
        how = (f"electrical power = mechanical power + copper loss τ_motor²·R/Kt²; this motor "
               f"is given by its limits only, so R/Kt² = 1/|m| = {coefficient:.4g} W/(N·m)² "
               f"comes from the limit line's slope m = −Kt·Ke/R for an ideal motor (Kt = Ke). "
               f"It is an estimate: give the motor's electrical data for the real value")
    return {"coefficient": coefficient, "how": how, "estimate": electrical is None}


# ---------------------------------------------------------------- the page's data

def _column(values: pd.Series):
    if not pd.api.types.is_numeric_dtype(values):
        return [str(v) for v in values]
    return [None if not math.isfinite(v) else float(f"{v:.6g}") for v in values.astype(float)]


def leading_designs(sweep: SweepFolder) -> list[dict]:
    """The best designs, with their loss of height against the best in %."""
    column = sweep.ranking_column
    order = ranked(sweep).iloc[:NEXT_BEST_COUNT]
    return [{"ratio": ratio_text(row, sweep.dof), "height_m": float(row[column]),
             "loss_pct": float(100 * (1 - row[column] / order.iloc[0][column]))}
            for _, row in order.iterrows()]


def sweep_page_data(sweep: SweepFolder) -> dict:
    """Everything the sweep page draws, as JSON-ready data (series encoded apart)."""
    table = sweep.table
    order = ranked(sweep)
    best = int(order.index[0]) if len(order) else None
    columns = {c: _column(table[c]) for c in TABLE_COLUMNS}
    columns["success"] = table["success"].astype(bool).tolist()
    columns["warning"] = flagged(table["flags"], WARNING_FLAGS)
    index = (series_index(sweep.series, table["hip_ratio"], table["knee_ratio"])
             if sweep.series is not None else [None] * len(table))
    return {
        "kind": "sweep",
        "dof": sweep.dof,
        "facts": run_facts(sweep),
        "parameters": parameter_tables(sweep.config),
        "config_text": json.dumps(sweep.summary["config"], indent=1),
        "answer": answer_sentences(sweep),
        "top": leading_designs(sweep),
        "ridge": ridge(sweep),
        "ranking_column": sweep.ranking_column,
        "best": best,
        "table": columns,
        "series_index": index,
        "joints": list(series_joints(sweep.config)),
        "front_ratios": (list(sweep.config.leg.front_ratios)
                         if sweep.config.leg.front_ratios else None),
        "motors_per_joint": motors_per_joint(sweep.config),
        "envelopes": motor_envelopes(sweep.config),
        "power": copper_loss(sweep.config),
        "landing": landing_page_data(sweep),
        "planar": planar_page_data(sweep),
    }
