"""Figures in the thesis's style: position and error against time, with motor revolutions on the
left axis and metres of heave (16 in drum) on the right (thesis Figs. 4.7, 4.11–4.15).

matplotlib is imported here only, and only when a figure is asked for.
"""

from __future__ import annotations

from heavecomp.units import M_PER_REV


def check_figure_path(path) -> None:
    """Refuses, before any work, a figure file whose extension matplotlib cannot write, and says
    which extra to install when matplotlib is missing."""
    from pathlib import Path

    from heavecomp.errors import ConfigError

    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        raise ConfigError("--plot needs matplotlib, a dependency of heavecomp: pip install matplotlib") from None
    kinds = FigureCanvasBase.get_supported_filetypes()
    suffix = Path(path).suffix.lstrip(".").lower()
    if suffix not in kinds:
        raise ConfigError(f"--plot {path}: cannot write a .{suffix} figure; use one of {', '.join(sorted(kinds))}")


def _metres_axis(ax, label: str):
    sec = ax.secondary_yaxis("right", functions=(lambda r: r * M_PER_REV, lambda m: m / M_PER_REV))
    sec.set_ylabel(label)
    return sec


def tracking_figure(res, title: str | None = None):
    """Set-point and motor position (top), tracking error (bottom), over the whole run."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tr = res.trace
    fig, (top, bot) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, constrained_layout=True)
    top.plot(tr.time_s, tr.reference_rev, color="0.3", lw=1.2, label="set-point")
    top.plot(tr.time_s, tr.position_rev, color="tab:blue", lw=1.0, label="motor position")
    top.set_ylabel("motor rotation [rev]")
    top.legend(loc="upper right")
    _metres_axis(top, "heave [m]")
    bot.plot(tr.time_s, tr.error_rev, color="tab:red", lw=0.9)
    m = res.metrics
    bot.axvspan(m.score_from_s, m.score_to_s, color="0.92", zorder=0, label="scored")
    bot.set_ylabel("error [rev]")
    bot.set_xlabel("time [s]")
    bot.set_title(f"error std {m.error_std_rev:.4f} rev ({m.error_std_m:.4f} m)", fontsize=10)
    _metres_axis(bot, "error [m]")
    if title:
        fig.suptitle(title)
    return fig


def series_figure(series: dict[str, dict], title: str | None = None):
    """Stacked set-point panels (rev on the left, metres on the right), one per named series of
    ``{"time_s", "reference_rev"}`` arrays (e.g. from :func:`heavecomp.reference_series`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(series), 1, figsize=(9, 1.8 * len(series) + 0.6), sharex=True, constrained_layout=True)
    axes = [axes] if len(series) == 1 else list(axes)
    for ax, (name, s) in zip(axes, series.items()):
        ax.plot(s["time_s"], s["reference_rev"], lw=0.8)
        ax.set_ylabel("[rev]")
        ax.set_title(name, fontsize=10, loc="left")
        _metres_axis(ax, "[m]")
    axes[-1].set_xlabel("time [s]")
    if title:
        fig.suptitle(title)
    return fig


def prediction_figure(record, results, rate_hz: float, at_s: float, heave_sign=None):
    """Left: each method's prediction made at ``at_s`` against the record (cf. thesis Fig. 4.9a).
    Right: NRMSE against horizon per method."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from heavecomp.motion import read_record, to_uniform

    rec = read_record(record, heave_sign)
    u, _ = to_uniform(rec, rate_hz)
    t = np.arange(len(u)) / rate_hz
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    k = int(round(at_s * rate_hz))
    sel = (t >= at_s - 20) & (t <= at_s + 12)
    left.plot(t[sel], u[sel], color="0.2", lw=1.2, label="measured")
    for r in results:
        if r.snapshot is not None:
            tt = t[k] + np.arange(1, len(r.snapshot) + 1) / rate_hz
            left.plot(tt, r.snapshot, lw=1.2, label=r.method)
    left.axvline(t[k], color="0.6", ls=":")
    left.set_xlabel("time [s]")
    left.set_ylabel("heave [m]")
    left.legend(fontsize=8)
    left.set_title(f"prediction made at t = {at_s:g} s", fontsize=10)
    for r in results:
        right.plot(r.horizons_s, r.nrmse, marker="o", label=r.method)
    right.set_xlabel("horizon [s]")
    right.set_ylabel("NRMSE")
    right.grid(alpha=0.3)
    right.legend(fontsize=8)
    return fig
