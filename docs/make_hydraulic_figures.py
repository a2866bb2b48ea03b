"""Draws the calibration figures of docs/hydraulic.md from the simulator itself.

.venv/bin/python docs/make_hydraulic_figures.py      # writes docs/img/hydraulic-*.png
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from heavecomp import identify as ident
from heavecomp.api import run
from heavecomp.plots import tracking_figure

OUT = Path(__file__).parent / "img"
D_M3_PER_RAD = 0.8e-3 / (2 * np.pi)
EDGES = (5.286, 7.145)  # the hydraulic plant's valve overlap (thesis simulator data, §5.4)


def static_curve_and_friction() -> None:
    r = run(plant="hydraulic", reference="voltage-ramp")
    t = r.trace
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    ident_plant = run(plant="identified", reference="voltage-ramp").trace
    a.plot(ident_plant.valve_v, ident_plant.velocity_rps, color="0.6", lw=1, label="identified plant (ch. 3)")
    a.plot(t.valve_v, t.velocity_rps, color="tab:blue", lw=1, label="hydraulic plant (ch. 5)")
    for e in EDGES:
        a.axvline(e, color="tab:red", lw=0.6, ls="--")
    a.set_xlabel("valve signal [V]")
    a.set_ylabel("motor speed [rps]")
    a.set_title("3 → 9 → 3 V ramp, 60 s each way (Fig. 3.9)")
    a.legend(fontsize=8)
    # unloaded friction from the line pressures, as the thesis did (eq. 5.1): T = D (p_A − p_B)
    torque = D_M3_PER_RAD * (t.pressure_a_bar - t.pressure_b_bar) * 1e5
    moving = np.abs(t.velocity_rps) > 0.02
    b.plot(
        np.abs(t.velocity_rps[moving]), np.abs(torque[moving]), ".", ms=1.5, color="tab:blue", label="hydraulic plant"
    )
    b.plot([4.2], [600], "s", color="tab:red", label="thesis: ≈ 600 N·m at 4.2 rps (Fig. 5.6)")
    b.set_xlabel("|motor speed| [rps]")
    b.set_ylabel("friction torque D·(p_A − p_B) [N·m]")
    b.set_title("Friction seen in the line pressures (eq. 5.1)")
    b.legend(fontsize=8)
    fig.savefig(OUT / "hydraulic-static.png", dpi=110)


def step_and_frequency() -> None:
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    rec = ident.plant_experiment("step", "hydraulic", EDGES)
    fit = ident.identify_steps(rec, EDGES)
    k = (rec.t_s >= 0.0) & (rec.t_s < 3.0)
    a.plot(rec.t_s[k], rec.velocity_rps[k], color="tab:blue", lw=1, label="hydraulic plant")
    # the thesis's first-order model (eq. 3.3) on the same steps past the edge
    u = np.where(
        rec.voltage_v > EDGES[1],
        rec.voltage_v - EDGES[1],
        np.where(rec.voltage_v < EDGES[0], rec.voltage_v - EDGES[0], 0.0),
    )
    w, dt = np.zeros_like(u), np.diff(rec.t_s, prepend=0.0)
    for i in range(1, len(u)):
        w[i] = w[i - 1] + dt[i] * (26.6167 * u[i - 1] - 23.78 * w[i - 1])
    a.plot(rec.t_s[k], w[k], color="0.4", ls="--", lw=1, label="thesis TF 26.6167/(s + 23.78)")
    a.set_xlabel("time [s]")
    a.set_ylabel("motor speed [rps]")
    a.set_title(
        f"Steps from neutral; first-order fit: {fit['gain_rps_per_v']:.2f} rps/V, pole {fit['pole_rad_s']:.1f} rad/s"
    )
    a.legend(fontsize=8)
    for plant, colour in (("hydraulic", "tab:blue"), ("identified", "0.6")):
        edges = EDGES if plant == "hydraulic" else (5.37, 7.125)
        fr = ident.identify_frequency(ident.plant_experiment("frequency", plant, edges))
        g = np.array(fr["gain_rps_per_v"])
        lbl = f"{plant} plant, −3 dB at {fr['corner_rad_s']:.0f} rad/s" if fr["corner_rad_s"] else plant
        b.semilogx(2 * np.pi * np.array(fr["freqs_hz"]), 20 * np.log10(g / g[0]), "o-", ms=3, color=colour, label=lbl)
    b.axhline(-3, color="k", lw=0.5)
    b.axvline(50.27, color="tab:red", lw=0.6, ls="--", label="testbed measured 50.27 rad/s (§3.5)")
    b.set_xlabel("frequency [rad/s]")
    b.set_ylabel("gain re low frequency [dB]")
    b.set_title("0.275 V stepped sine past the upper edge (Fig. 3.14)")
    b.legend(fontsize=8)
    fig.savefig(OUT / "hydraulic-dynamics.png", dpi=110)


def loaded() -> None:
    for name, kw in (("hydraulic-loaded-no-cbv", {"cbv": False}), ("hydraulic-loaded-cbv", {"cbv": True})):
        r = run(plant="hydraulic", load_nm=1800, reference="sine", freq_hz=0.1, amplitude_rev=2, duration_s=20, **kw)
        title = f"MPC, 0.1 Hz, 1800 N·m, {'with' if kw['cbv'] else 'no'} counter-balance valve"
        tracking_figure(r, title=title).savefig(OUT / f"{name}.png", dpi=100)


if __name__ == "__main__":
    static_curve_and_friction()
    step_and_frequency()
    loaded()
    print(f"wrote {OUT}/hydraulic-*.png")
