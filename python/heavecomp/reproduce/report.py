"""The self-contained HTML report: tables of ours vs the thesis, and the thesis's figures (position
and error traces with motor revolutions and metres, bar charts), embedded as PNG data URIs — no
network needed to read it."""

from __future__ import annotations

import base64
import html
import io
import re
from typing import Any

from heavecomp.units import M_PER_REV

CSS = """
body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1100px;color:#222;line-height:1.4}
h1{font-size:1.6em} h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.6em 0} td,th{padding:.25em .7em;border-bottom:1px solid #eee;text-align:right}
td:first-child,th:first-child{text-align:left} .src{color:#666;font-size:.9em} img{max-width:100%}
.far{color:#b00} .near{color:#070} .note{color:#555;font-size:.9em}
"""


def _png(fig) -> str:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode()


def _axes_m(ax, label: str):
    sec = ax.secondary_yaxis("right", functions=(lambda r: r * M_PER_REV, lambda m: m / M_PER_REV))
    sec.set_ylabel(label)


def _trace_figure(pairs: list[tuple[str, dict]]):
    """Set-point/position (top) and error (bottom) per run, side by side (thesis Figs. 4.11–4.15)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(pairs), figsize=(5.5 * len(pairs), 5.2), sharex="col", constrained_layout=True)
    if len(pairs) == 1:
        axes = [[axes[0]], [axes[1]]]
    for j, (title, tr) in enumerate(pairs):
        top, bot = axes[0][j], axes[1][j]
        top.plot(tr["time_s"], tr["reference_rev"], color="0.3", lw=1, label="set-point")
        top.plot(tr["time_s"], tr["position_rev"], color="tab:blue", lw=0.8, label="motor")
        top.set_title(title, fontsize=10)
        top.set_ylabel("motor rotation [rev]")
        _axes_m(top, "heave [m]")
        bot.plot(tr["time_s"], tr["error_rev"], color="tab:red", lw=0.7)
        bot.set_ylabel("error [rev]")
        bot.set_xlabel("time [s]")
        _axes_m(bot, "error [m]")
    axes[0][0].legend(fontsize=8)
    return fig


def _bars(rows: list[dict]):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    labels = [r["label"] for r in rows]
    x = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(max(6, 0.7 * len(rows)), 3.6), constrained_layout=True)
    ax.bar(x - 0.2, [r["ours"] for r in rows], 0.4, label="heavecomp")
    ax.bar(x + 0.2, [r["thesis"] or 0 for r in rows], 0.4, label="thesis")
    ax.set_xticks(x, labels, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("error std [rev]")
    _axes_m(ax, "[m]")
    ax.legend(fontsize=8)
    return fig


def _best_bars(rows: list[dict]):
    """Per load, per case: best, thesis MPC and thesis PID side by side (rows labelled
    '<load>, <case>: best vs thesis MPC|PID'; the noisy cases' other rows — against the true heave,
    the noisy-sensor profile — are left to the table, so that every bar is the default best scored as
    the thesis scored it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    table: dict[str, dict[str, dict[str, float]]] = {}
    for r in rows:
        match = re.fullmatch(r"(.+?), (.+): best vs thesis (MPC|PID)", r["label"])
        if match is None:
            continue
        load, case, vs = match.groups()
        cell = table.setdefault(load, {}).setdefault(case, {})
        cell["best"], cell[vs] = r["ours"], r["thesis"]
    fig, axes = plt.subplots(len(table), 1, figsize=(12, 3.4 * len(table)), constrained_layout=True, squeeze=False)
    for ax, (load, cases) in zip(axes[:, 0], table.items()):
        x = np.arange(len(cases))
        for i, (name, colour) in enumerate((("best", "tab:green"), ("MPC", "tab:blue"), ("PID", "tab:orange"))):
            ax.bar(
                x + (i - 1) * 0.27,
                [c.get(name, np.nan) for c in cases.values()],
                0.27,
                color=colour,
                label=name if name == "best" else f"thesis {name}",
            )
        ax.set_xticks(x, list(cases), rotation=25, ha="right", fontsize=8)
        ax.set_yscale("log")
        ax.set_ylabel("error std [rev]")
        _axes_m(ax, "[m]")
        ax.set_title(f"hydraulic plant, {load}", fontsize=10)
        ax.legend(fontsize=8)
    return fig


def _figure(kind: str | None, exp_result: dict, runs: dict[str, dict]) -> str | None:
    if kind == "sines":
        pairs = [(f"{k.split('@')[0].upper()}, 0.1 Hz", runs[k]["trace"]) for k in ("mpc@0.1", "pid@0.1")]
        return _png(_trace_figure(pairs))
    if kind == "cases":
        pairs = [
            (f"{k.split('/')[0].upper()} {k.split('/')[1]}", runs[k]["trace"])
            for k in sorted(runs)
            if "trace" in runs[k]
        ]
        # MPC and PID on Test Case B, the case where they differ most
        pick = [p for p in pairs if p[0].endswith(" b")] or pairs[:2]
        return _png(_trace_figure(pick))
    if kind == "loaded":
        pairs = [
            ("MPC, 1800 N·m, no CBV (Fig. 5.27)", runs["mpc/free"]["trace"]),
            ("MPC, 1800 N·m, CBV (Fig. 5.29)", runs["mpc/cbv"]["trace"]),
        ]
        return _png(_trace_figure(pairs))
    if kind == "bars":
        return _png(_bars(exp_result["rows"]))
    if kind == "best":
        return _png(_best_bars(exp_result["rows"]))
    return None


def _fmt(v) -> str:
    return "—" if v is None else f"{v:.4g}"


def render(results: dict[str, Any], exps, per_exp: dict[str, dict], wall_s: float) -> str:
    """The report as one HTML string."""
    parts = [
        "<!doctype html><html><head><meta charset='utf-8'><title>heavecomp reproduce</title>",
        f"<style>{CSS}</style></head><body>",
        "<h1>heavecomp: the thesis's experiments, reproduced</h1>",
        "<p class='src'>Woodacre (2015), <i>Model-predictive control of a hydraulic active heave compensation "
        "system with heave prediction</i>. heavecomp "
        f"{html.escape(str(results['heavecomp_version']))}, revision {html.escape(str(results['git_revision']))}"
        f"{' (quick subset)' if results['quick'] else ''}; {wall_s:.1f} s. Errors are the standard deviation of "
        "motor position − set-point in motor revolutions (× π·0.4064 m for metres of heave).</p>",
    ]
    for e in exps:
        r = results["experiments"][e.name]
        parts.append(f"<h2 id='{html.escape(e.name)}'>{html.escape(e.title)}</h2>")
        parts.append(f"<p class='src'>{html.escape(e.source)} — experiment <code>{html.escape(e.name)}</code></p>")
        parts.append("<table><tr><th></th><th>heavecomp</th><th>thesis</th><th>ratio</th></tr>")
        for row in r["rows"]:
            ratio = row["ratio"]
            cls = "" if ratio is None else ("near" if 0.75 <= ratio <= 1.33 else "far")
            parts.append(
                f"<tr><td>{html.escape(row['label'])}</td><td>{_fmt(row['ours'])}</td>"
                f"<td>{_fmt(row['thesis'])}</td><td class='{cls}'>{_fmt(ratio)}</td></tr>"
            )
        parts.append("</table>")
        img = _figure(e.figure, r, per_exp[e.name])
        if img:
            parts.append(f"<img alt='{html.escape(e.title)}' src='{img}'>")
        for n in r["notes"]:
            parts.append(f"<p class='note'>{html.escape(n)}</p>")
    parts.append("</body></html>")
    return "\n".join(parts)
