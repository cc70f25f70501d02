"""The report section of an optimum (``actuopt optimize``), read from its folder:
``optimum.json`` and ``figures/optimum.png``. ``optimum_section`` gives the HTML
fragment (answer first); ``write_optimum_report`` wraps it in a page of its own."""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

from actuopt.report import REPORT_NAME


def _fmt(pair) -> str:
    return "none" if pair is None else f"{pair[0]:.2f} to {pair[1]:.2f}"


def optimum_section(folder: Path, lines: list[str] | None = None) -> str:
    """An HTML section: the answer's lines (or a sentence built from optimum.json), the
    table of optimum.json and the figure, embedded."""
    folder = Path(folder)
    record = json.loads((folder / "optimum.json").read_text())
    if lines is None:
        knee = record["knee_ratio"]
        ratios = f"hip {record['hip_ratio']:.3f}" + (f", knee {knee:.3f}" if knee else "")
        check = "passed its check" if record["checked"] else "FAILED its check"
        lines = [f"optimum: {ratios}: height {record['height_m']:.4f} m, {check}"]
    region = record["one_percent_region"]
    rows = [("optimal hip ratio", f"{record['hip_ratio']:.3f}"),
            ("optimal knee ratio", "-" if record["knee_ratio"] is None
             else f"{record['knee_ratio']:.3f}"),
            ("height", f"{record['height_m']:.4f} m"),
            ("check", ("passed" if record["checked"] else "FAILED")
             + f", error {100 * (record['check_error'] or 0):.3f}%"),
            ("1% region, hip", _fmt(region["hip"])),
            ("1% region, knee", _fmt(region.get("knee"))),
            ("gradient of the optimal objective", ", ".join(f"{g:.3g}" for g in record["gradient"])),
            ("starts, solves, time", f"{record['starts']}, {record['solves']}, "
                                     f"{record['elapsed_s']:.1f} s")]
    parts = ["<section class='optimum'><h2>Optimal gear ratios</h2>"]
    parts += [f"<p><b>{html.escape(line)}</b></p>" if i == 0 else f"<p>{html.escape(line)}</p>"
              for i, line in enumerate(lines)]
    parts.append("<table>" + "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>"
                                     for k, v in rows) + "</table>")
    for name, title in (("optimum.png", "optimum and its 1% region"),
                        ("landing.png", "the optimum's touchdown: the pad, then the landing "
                                        "stance to rest")):
        figure = folder / "figures" / name
        if figure.is_file():
            data = base64.b64encode(figure.read_bytes()).decode("ascii")
            parts.append(f"<figure><img alt='{title}' src='data:image/png;base64,{data}'>"
                         f"<figcaption>{html.escape(title)}</figcaption></figure>")
    parts.append("</section>")
    return "\n".join(parts)


def write_optimum_report(folder: Path, lines: list[str] | None = None) -> Path:
    """``folder/report.html``: the optimum's section as a page of its own (one file)."""
    path = Path(folder) / REPORT_NAME
    body = optimum_section(folder, lines)
    path.write_text("<!doctype html><html><head><meta charset='utf-8'>"
                    "<title>actuopt optimize</title><style>body{font-family:sans-serif;"
                    "max-width:60em;margin:2em auto}th{text-align:left;padding-right:1em}"
                    "img{max-width:100%}</style></head><body>" + body + "</body></html>\n",
                    encoding="utf-8")
    return path
