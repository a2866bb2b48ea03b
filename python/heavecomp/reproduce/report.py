"""The self-contained HTML report: first a summary (the fidelity ledger's figure — ours/thesis for
every thesis number, calibration and validation marked — and the beyond-the-thesis targets), a table
of contents, then per experiment its table of ours vs the thesis and a figure (the thesis's traces
with the scored window shaded, bar charts, or the section's ratios), embedded as PNG data URIs — no
network needed to read it. Every colour has a legend."""

from __future__ import annotations

import base64
import html
import io
import json
import re
from typing import Any

from heavecomp.reproduce import orderings
from heavecomp.reproduce.assumptions import TESTBED_LATENCY_S
from heavecomp.reproduce.ledger import TOLERANCE, agrees
from heavecomp.units import M_PER_REV

#: the ledger's colours: a number fitted to (calibration) and one not (validation)
TAG_COLOURS = {"calibration": "tab:gray", "validation": "tab:blue"}

CSS = """
body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1100px;color:#222;line-height:1.4}
h1{font-size:1.6em} h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.6em 0} td,th{padding:.25em .7em;border-bottom:1px solid #eee;text-align:right}
td:first-child,th:first-child{text-align:left} .src{color:#666;font-size:.9em} img{max-width:100%}
.far{color:#b00} .near{color:#070} .note{color:#555;font-size:.9em}
.legend{background:#f6f6f6;padding:.4em .8em;font-size:.9em} .tag{color:#666;font-size:.85em}
nav ol{columns:2;font-size:.95em} .summary{font-size:1.05em}
td.why{text-align:left;font-size:.9em;color:#444;max-width:32em} td.rows{text-align:left;font-size:.9em}
th.rows{text-align:left} td.count{white-space:nowrap} span.why{color:#444}
table.orderings td:first-child{min-width:18em}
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
    """Set-point/position (top) and error (bottom) per run, side by side (thesis Figs. 4.11–4.15),
    the scored window shaded; each pair is (title, run output with its trace and metrics)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(pairs), figsize=(5.5 * len(pairs), 5.2), sharex="col", constrained_layout=True)
    if len(pairs) == 1:
        axes = [[axes[0]], [axes[1]]]
    for j, (title, run) in enumerate(pairs):
        tr, m = run["trace"], run["metrics"]
        top, bot = axes[0][j], axes[1][j]
        for ax in (top, bot):
            ax.axvspan(m["score_from_s"], m["score_to_s"], color="0.92", zorder=0, label="scored window")
        top.plot(tr["time_s"], tr["reference_rev"], color="0.3", lw=1, label="set-point")
        top.plot(tr["time_s"], tr["position_rev"], color="tab:blue", lw=0.8, label="motor")
        top.set_title(title, fontsize=10)
        top.set_ylabel("motor rotation [rev]")
        _axes_m(top, "heave [m]")
        bot.plot(tr["time_s"], tr["error_rev"], color="tab:red", lw=0.7, label="error")
        bot.set_ylabel("error [rev]")
        bot.set_xlabel("time [s]")
        _axes_m(bot, "error [m]")
    axes[0][0].legend(fontsize=8)
    axes[1][0].legend(fontsize=8)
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


def _weights_figure(rows: list[dict]):
    """Table 4.1: the error against R/Q on log axes, the thesis's beside heavecomp's two readings of
    eq. 4.1 (rows 'Q = q, R = r' and 'Q = q, R = r, eq. 4.1 as written')."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def ratio(label: str) -> float:
        q, r = (float(v) for v in re.findall(r"[QR] = ([\d.]+)", label))
        return r / q

    tables = sorted((ratio(r["label"]), r) for r in rows if r["thesis"] is not None)
    written = sorted((ratio(r["label"]), r["ours"]) for r in rows if r["label"].endswith("as written"))
    fig, ax = plt.subplots(figsize=(6, 3.8), constrained_layout=True)
    ax.loglog([x for x, _ in tables], [r["thesis"] for _, r in tables], "ko-", label="thesis (testbed)")
    ax.loglog([x for x, _ in tables], [r["ours"] for _, r in tables], "s-", label="heavecomp, R on u ×¼")
    ax.loglog([x for x, _ in written], [y for _, y in written], "^--", label="heavecomp, eq. 4.1 as written")
    ax.set_xlabel("R / Q")
    ax.set_ylabel("error std [rev]")
    ax.set_title("Table 4.1: 0.1 Hz, 2 rev sine, Np = 10, Nc = 1", fontsize=10)
    ax.legend(fontsize=8)
    return fig


def _best_bars(rows: list[dict]):
    """Per load, per case: best's error as a fraction of the thesis MPC's and of the thesis PID's on
    a linear axis, with the targets drawn; a bar is green where best meets its target, red where
    it misses (rows labelled '<load>, <case>: best vs thesis MPC|PID'; the noisy cases' other rows
    — against the true heave, the noisy-sensor profile — are left to the table, so that every bar
    is the default best scored as the thesis scored it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Patch

    table: dict[str, dict[str, dict[str, dict]]] = {}
    for r in rows:
        match = re.fullmatch(r"(.+?), (.+): best vs thesis (MPC|PID)", r["label"])
        if match is None:
            continue
        load, case, vs = match.groups()
        table.setdefault(load, {}).setdefault(case, {})[vs] = r
    fig, axes = plt.subplots(len(table), 1, figsize=(12, 3.4 * len(table)), constrained_layout=True, squeeze=False)
    for ax, (load, cases) in zip(axes[:, 0], table.items()):
        x = np.arange(len(cases))
        for i, vs in enumerate(("MPC", "PID")):
            cells = [c.get(vs) for c in cases.values()]
            ratio = [np.nan if c is None else c["ours"] / c["thesis"] for c in cells]
            met = [c is not None and c["ours"] / c["thesis"] <= c["target"] for c in cells]
            ax.bar(
                x + (i - 0.5) * 0.38,
                ratio,
                0.38,
                color=["tab:green" if m else "tab:red" for m in met],
                hatch="" if vs == "MPC" else "//",
                edgecolor="white",
            )
            target = next((c["target"] for c in cells if c is not None), None)
            if target is not None:
                ax.axhline(target, color="0.2", ls="--" if vs == "MPC" else ":", lw=1)
        ax.set_xticks(x, list(cases), rotation=25, ha="right", fontsize=8)
        ax.set_ylabel("best / thesis controller")
        ax.set_title(f"hydraulic plant, {load}", fontsize=10)
        ax.legend(
            handles=[
                Patch(facecolor="tab:green", label="target met"),
                Patch(facecolor="tab:red", label="target missed"),
                Patch(facecolor="white", edgecolor="0.3", label="vs thesis MPC (target ≤ 0.5, dashed)"),
                Patch(facecolor="white", edgecolor="0.3", hatch="//", label="vs thesis PID (target ≤ 0.33, dotted)"),
            ],
            fontsize=8,
            loc="upper left",
        )
    return fig


def _baseline_bars(rows: list[dict]):
    """Each row's value beside its baseline (the 'thesis' column), as horizontal bars on a log axis,
    in the rows' unit (a beyond-the-thesis experiment's: metres of line, a touchdown's m/s); a row's
    bar is green where it meets its target, red where it misses it, dark grey where it has none."""
    import textwrap

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.ticker import LogFormatter

    rows = [r for r in rows if r["thesis"] is not None]
    y = np.arange(len(rows))[::-1]
    fig, ax = plt.subplots(figsize=(10, 0.42 * len(rows) + 1.4), constrained_layout=True)
    ax.barh(y + 0.2, [r["thesis"] for r in rows], 0.4, color="0.75", label="baseline ('thesis' column)")
    colour = ["0.35" if r.get("target") is None else _MET[r["ratio"] <= r["target"]] for r in rows]
    ax.barh(y - 0.2, [r["ours"] for r in rows], 0.4, color=colour, label="this row (green: target met)")
    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.5)))
    unit = rows[0]["unit"] if rows else "m"
    ax.set_xlabel("error std [m]" if unit == "m" else f"[{unit}]")
    ax.set_yticks(y, [textwrap.fill(r["label"], 60) for r in rows], fontsize=7)
    ax.legend(fontsize=8, loc="lower right")
    return fig


_MET = {True: "tab:green", False: "tab:red"}


def _modes_figure(runs: dict[str, dict]):
    """The controller's command and the cable tension through one transfer (best, AHC → manual at
    the heave's worst phase), bumpless against abrupt."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, (top, bot) = plt.subplots(2, 1, figsize=(9, 5.2), sharex=True, constrained_layout=True)
    for how, colour in (("abrupt", "tab:red"), ("bumpless", "tab:blue")):
        tr = runs[f"ahc/manual/{how}/best"]["trace"]
        t = np.asarray(tr["time_s"])
        at = runs[f"ahc/manual/{how}/best"]["metrics"]["score_to_s"] - 12.0
        k = t >= at - 4.0
        top.plot(t[k], np.asarray(tr["model_v"])[k], color=colour, lw=0.9, label=how)
        bot.plot(t[k], np.asarray(tr["tension_n"])[k] / 1e3, color=colour, lw=0.9, label=how)
        for ax in (top, bot):
            ax.axvline(at, color="0.4", ls=":", lw=1)
    top.set_ylabel("controller command [V]")
    top.set_title("best, AHC → manual at the heave's fastest instant (dotted)", fontsize=10)
    bot.set_ylabel("cable tension [kN]")
    bot.set_xlabel("time [s]")
    top.legend(fontsize=8)
    return fig


def _ratio_figure(rows: list[dict], groups: list[tuple[str, int]] | None = None):
    """ours/thesis for every row with a thesis number, on a log axis, the ±25 % band shaded, each
    point coloured by its ledger tag; `groups` (experiment, number of rows) labels consecutive runs
    of rows, else each row is labelled."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    x = np.arange(len(rows))
    fig, ax = plt.subplots(figsize=(12 if groups else max(6, 0.45 * len(rows) + 2), 4.2), constrained_layout=True)
    ax.axhspan(1 - TOLERANCE, 1 + TOLERANCE, color="tab:green", alpha=0.15, zorder=0)
    ax.axhline(1.0, color="tab:green", lw=0.8)
    for tag, colour in TAG_COLOURS.items():
        idx = [i for i, r in enumerate(rows) if r.get("tag") == tag and (r["ratio"] or 0) > 0]
        ax.scatter(x[idx], [rows[i]["ratio"] for i in idx], s=22, color=colour, zorder=3)
    ax.set_yscale("log")
    ticks = [0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 2.0, 4.0, 10.0]
    ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
    ax.minorticks_off()
    ratios = [r["ratio"] for r in rows if (r["ratio"] or 0) > 0]
    if ratios:
        ax.set_ylim(min(min(ratios), 0.7) / 1.15, max(max(ratios), 1.3) * 1.15)
    ax.set_ylabel("heavecomp / thesis")
    if groups:
        edges = np.cumsum([0] + [n for _, n in groups])
        for e in edges[1:-1]:
            ax.axvline(e - 0.5, color="0.8", lw=0.8)
        ax.set_xticks((edges[:-1] + edges[1:] - 1) / 2, [g for g, _ in groups], rotation=30, ha="right", fontsize=8)
    else:
        ax.set_xticks(x, [r["label"] for r in rows], rotation=35, ha="right", fontsize=7)
    ax.legend(
        handles=[
            Patch(facecolor="tab:green", alpha=0.3, label=f"within ±{TOLERANCE:.0%} of the thesis"),
            *(
                Line2D([], [], ls="", marker="o", color=c, label=f"{tag}: {_TAG_MEANING[tag]}")
                for tag, c in TAG_COLOURS.items()
            ),
        ],
        fontsize=8,
        loc="best",
    )
    return fig


_TAG_MEANING = {
    "calibration": "used to fit a parameter (cannot validate it)",
    "validation": "nothing was fitted to it",
}


def _figure(kind: str | None, exp_result: dict, runs: dict[str, dict]) -> str | None:
    if kind == "steps":
        return _png(_trace_figure([(f"{k}, step (Fig. 4.10)", runs[k]) for k in ("P", "PD", "PID")]))
    if kind == "sines":
        pairs = [(f"{k.split('@')[0].upper()}, 0.1 Hz", runs[k]) for k in ("mpc@0.1", "pid@0.1")]
        return _png(_trace_figure(pairs))
    if kind == "cases":
        pairs = [(f"{k.split('/')[0].upper()} {k.split('/')[1]}", runs[k]) for k in sorted(runs) if "trace" in runs[k]]
        # MPC and PID on Test Case B, the case where they differ most
        pick = [p for p in pairs if p[0].endswith(" b")] or pairs[:2]
        return _png(_trace_figure(pick))
    if kind == "loaded":
        pairs = [
            ("MPC, 1800 N·m, no CBV (Fig. 5.27)", runs["mpc/free"]),
            ("MPC, 1800 N·m, CBV (Fig. 5.29)", runs["mpc/cbv"]),
        ]
        return _png(_trace_figure(pairs))
    if kind == "bars":
        return _png(_bars(exp_result["rows"]))
    if kind == "weights":
        return _png(_weights_figure(exp_result["rows"]))
    if kind == "best":
        return _png(_best_bars(exp_result["rows"]))
    if kind == "baseline":
        return _png(_baseline_bars(exp_result["rows"]))
    if kind == "modes":
        return _png(_modes_figure(runs))
    compared = [r for r in exp_result["rows"] if r.get("tag") in TAG_COLOURS and (r["ratio"] or 0) > 0]
    return _png(_ratio_figure(compared)) if compared else None


def _fmt(v) -> str:
    return "—" if v is None else f"{v:.4g}"


def _ratio_class(row: dict) -> str:
    """Green or red: within tolerance (a reproduction), or target met (beyond the thesis)."""
    if row["ratio"] is None or row.get("tag") is None:
        return ""
    ok = row["ratio"] <= row["target"] if row["tag"] == "beyond" else agrees(row["ratio"])
    return "near" if ok else "far"


def _summary(results: dict[str, Any], exps) -> list[str]:
    """The summary: the ledger's counts and figure, then the beyond-the-thesis targets."""
    led = results["ledger"]
    cal, val = led["by_tag"]["calibration"], led["by_tag"]["validation"]
    out = ["<h2 id='summary'>Summary</h2>"]
    out.append(
        f"<p class='summary'>Of the thesis's numbers reproduced here, <b>{val['rows']} are validation</b> "
        f"(nothing was fitted to them): <b>{val['within_25_percent']} within ±{TOLERANCE:.0%}</b>. "
        f"{cal['rows']} are calibration (heavecomp used them to fit or build a parameter, so they cannot "
        f"validate it): {cal['within_25_percent']} within ±{TOLERANCE:.0%}.</p>"
    )
    order = [e.name for e in exps if e.name in led["by_experiment"]]
    ordered = sorted(led["rows"], key=lambda r: order.index(r["experiment"]))
    rows = [r for r in ordered if (r["ratio"] or 0) > 0]  # the log axis
    groups = [(name, sum(r["experiment"] == name for r in rows)) for name in order]
    groups = [g for g in groups if g[1]]
    if rows:
        out.append(f"<img alt='ours/thesis for every thesis number' src='{_png(_ratio_figure(rows, groups))}'>")
    out.append(
        "<table><tr><th>experiment</th><th>validation: within ±25 % / rows</th>"
        "<th>calibration: within ±25 % / rows</th><th>median ours/thesis</th></tr>"
    )
    for name in order:
        c = led["by_experiment"][name]
        cells = "".join(
            f"<td>{c[t]['within_25_percent']} / {c[t]['rows']}</td>" if c[t]["rows"] else "<td>—</td>"
            for t in ("validation", "calibration")
        )
        link = f"<a href='#{html.escape(name)}'>{html.escape(name)}</a>"
        out.append(f"<tr><td>{link}</td>{cells}<td>{_fmt(c['all']['median_ratio'])}</td></tr>")
    out.append("</table>")
    out += _misses(ordered)
    out += _orderings(results.get("orderings") or [])
    b = led["beyond"]
    if b["total"]:
        per: dict[str, tuple[int, int]] = {}
        for r in b["rows"]:
            met, total = per.get(r["experiment"], (0, 0))
            per[r["experiment"]] = (met + (r["ratio"] is not None and r["ratio"] <= r["target"]), total + 1)
        parts = ", ".join(
            f"<a href='#{html.escape(name)}'>{html.escape(name)}</a> {met} of {total}"
            for name, (met, total) in per.items()
        )
        out.append(
            "<p class='summary'><b>Beyond the thesis</b> (heavecomp against its own baselines: best against its runs "
            "of the thesis's MPC and PID on the same case, plant and preview; the operation experiments against "
            f"their own targets): the target is met on <b>{b['met']} of {b['total']}</b> comparisons ({parts}).</p>"
        )
    return out


def _misses(rows: list[dict[str, Any]]) -> list[str]:
    """The validation rows outside ±25 %, grouped by what is known of why they miss."""
    missed = [r for r in rows if r["tag"] == "validation" and not agrees(r["ratio"])]
    if not missed:
        return []
    groups: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in missed:
        groups.setdefault((r["experiment"], r.get("miss_why") or "not known"), []).append(r)
    out = [
        f"<details><summary class='summary'><b>The {len(missed)} validation rows outside ±25 %, and why</b> "
        "(what heavecomp knows of each; the analysis named is in its documentation)</summary>",
        "<table><tr><th>experiment</th><th>rows: ours/thesis</th><th>why</th></tr>",
    ]
    for (name, why), rs in groups.items():
        cells = "<br>".join(f"{html.escape(r['label'])}: {_fmt(r['ratio'])}" for r in rs)
        link = f"<a href='#{html.escape(name)}'>{html.escape(name)}</a>"
        out.append(f"<tr><td>{link}</td><td class='rows'>{cells}</td><td class='why'>{html.escape(why)}</td></tr>")
    out.append("</table></details>")
    return out


def _orderings(claims: list[dict[str, Any]]) -> list[str]:
    """The published orderings, folded: each claim, whether the thesis's numbers and heavecomp's keep
    it, and the pairs heavecomp's do not."""
    if not claims:
        return []
    out = [
        f"<details><summary class='summary'><b>Published orderings: {orderings.kept(claims)} of {len(claims)} "
        "hold</b> on heavecomp's "
        "numbers (which controller, horizon or preview does better; the thesis's own numbers keep every one "
        "they are published for)</summary>",
        "<table class='orderings'><tr><th>the thesis says</th><th>thesis</th><th>heavecomp</th>"
        "<th class='rows'>where heavecomp's do not, and why</th></tr>",
    ]
    for c in claims:
        thesis = "in words" if c["thesis_holds"] is None else f"{c['thesis_holds']} of {c['of']}"
        fails = "<br>".join(
            f"{html.escape(p['smaller'])} {_fmt(p['ours'][0])} ≥ {html.escape(p['larger'])} {_fmt(p['ours'][1])}"
            + _apart(*p["ours"])
            for p in c["pairs"]
            if not p["holds"]
        )
        if c.get("why_not"):
            fails += f"<br><span class='why'>Why: {html.escape(c['why_not'])}</span>"
        cls = "near" if c["holds"] == c["of"] else "far"
        out.append(
            f"<tr><td>{html.escape(c['claim'])} <span class='src'>({html.escape(c['source'])})</span></td>"
            f"<td class='count'>{thesis}</td><td class='count {cls}'>{c['holds']} of {c['of']}</td>"
            f"<td class='rows'>{fails}</td></tr>"
        )
    out.append("</table></details>")
    return out


def _apart(smaller: float, larger: float) -> str:
    """How far a broken pair's errors are apart, when both are errors (not differences of them): a
    fraction of a per cent is a tie that the published ordering happens to fall on the wrong side of."""
    if smaller > 0 and larger > 0:
        return f" ({100 * (smaller / larger - 1):.1f} % apart)"
    return ""


LEGEND = (
    "<p class='legend'><b>Colours.</b> In a reproduction table the ratio is green when heavecomp is within ±25 % "
    "of the thesis and red when it is not. In the beyond-the-thesis tables (best and the operation experiments) "
    "green means the target is met and red that it is missed. The tag column says whether a thesis number was "
    "<i>calibration</i> (heavecomp fitted or built a parameter from it; hover for why) or <i>validation</i> "
    "(nothing was fitted to it). On the "
    "traces the scored window is shaded grey.</p>"
)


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
    assumed = results.get("assumptions") or {}
    latency = assumed.get("testbed_latency_s", TESTBED_LATENCY_S)
    if assumed.get("mpc") or assumed.get("predictor") or assumed.get("testbed") or latency != TESTBED_LATENCY_S:
        changed = "; ".join(
            [
                f"the thesis {what}: {html.escape(json.dumps(fields, sort_keys=True))}"
                for what, fields in (
                    ("MPC", assumed.get("mpc")),
                    ("predictor", assumed.get("predictor")),
                    ("testbed (identified plant)", assumed.get("testbed")),
                )
                if fields
            ]
            + (
                [f"the testbed's loop latency: {1e3 * latency:g} ms instead of {1e3 * TESTBED_LATENCY_S:g}"]
                if latency != TESTBED_LATENCY_S
                else []
            )
        )
        parts.append(
            "<p class='note'><b>Another reading.</b> This run changes what the thesis leaves unsaid — "
            f"{changed} — so its numbers are not the reproduction's; the tags are the default reading's.</p>"
        )
    parts += _summary(results, exps)
    parts.append(LEGEND)
    toc = "".join(f"<li><a href='#{html.escape(e.name)}'>{html.escape(e.title)}</a></li>" for e in exps)
    parts.append(f"<nav><b>Contents</b><ol><li><a href='#summary'>Summary</a></li>{toc}</ol></nav>")
    for e in exps:
        r = results["experiments"][e.name]
        parts.append(f"<h2 id='{html.escape(e.name)}'>{html.escape(e.title)}</h2>")
        parts.append(f"<p class='src'>{html.escape(e.source)} — experiment <code>{html.escape(e.name)}</code></p>")
        parts.append("<table><tr><th></th><th>heavecomp</th><th>thesis</th><th>ratio</th><th>tag</th></tr>")
        for row in r["rows"]:
            tag = row.get("tag") or ""
            why = f" title='{html.escape(row['why'])}'" if row.get("why") else ""
            miss = f" title='{html.escape(row['miss_why'])}'" if row.get("miss_why") else ""
            label = {"beyond": f"target ≤ {row.get('target')}"}.get(tag, tag)
            parts.append(
                f"<tr><td>{html.escape(row['label'])}</td><td>{_fmt(row['ours'])}</td>"
                f"<td>{_fmt(row['thesis'])}</td><td class='{_ratio_class(row)}'{miss}>{_fmt(row['ratio'])}</td>"
                f"<td class='tag'{why}>{html.escape(label)}</td></tr>"
            )
        parts.append("</table>")
        img = _figure(e.figure, r, per_exp[e.name])
        if img:
            parts.append(f"<img alt='{html.escape(e.title)}' src='{img}'>")
        for n in r["notes"]:
            parts.append(f"<p class='note'>{html.escape(n)}</p>")
    parts.append("</body></html>")
    return "\n".join(parts)
