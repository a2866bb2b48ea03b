"""A landing on the HIL rig, as the runtime's telemetry shows it (docs/runtime.md, "A landing").

Runs ``cargo run --release -p heavecomp-hil --example landing`` (the runtime running best from
``examples/scenarios/landing.toml`` against the HIL plant in simulated time: the plant relays the
operator's joystick and mode selector and has the seabed), reads the telemetry it writes, prints the
touchdown and the tension constant tension holds, and draws ``docs/img/hil-landing.png``: the ship's
heave, the drum's set-point and position, the cable tension and the operating mode.

Run: ``python docs/analysis/hil_landing.py``  (a few seconds once the example is built)
"""

import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np
from heavecomp.units import M_PER_REV

REPO = Path(__file__).resolve().parents[2]


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        telemetry = Path(tmp) / "landing.jsonl"
        cmd = ["cargo", "run", "-q", "--release", "-p", "heavecomp-hil", "--example", "landing", "--", str(telemetry)]
        result = json.loads(subprocess.run(cmd, cwd=REPO, check=True, capture_output=True, text=True).stdout)
        ticks = [r for r in map(json.loads, telemetry.read_text().splitlines()) if "operating" in r]
    td, offline = result["touchdown"], result["offline_touchdown"]
    print(f"touchdown on the rig {td['speed_mps']:.3f} m/s at {td['time_s']:.2f} s")
    print(f"offline              {offline['speed_mps']:.3f} m/s at {offline['time_s']:.2f} s")
    t = np.array([r["t_s"] for r in ticks])
    keys = ("heave_m", "setpoint_rev", "position_rev", "tension_n")
    col = {k: np.array([np.nan if r[k] is None else r[k] for r in ticks], float) for k in keys}
    ct = np.array([r["operating"] == "constant_tension" for r in ticks])
    held = col["tension_n"][ct & (t > 80.0)]
    print(f"constant tension from 80 s: mean {held.mean():.0f} N, {held.min():.0f}–{held.max():.0f} N")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, mid, bot) = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True, constrained_layout=True)
    for ax in (top, mid, bot):
        ax.axvspan(t[ct][0], t[-1], color="tab:orange", alpha=0.08, label="constant tension")
        ax.axvline(td["time_s"], color="0.3", ls=":", lw=1, label="touchdown")
    top.plot(t, col["heave_m"], color="0.4", lw=0.8, label="ship's heave (TSS1)")
    top.set_ylabel("heave [m]")
    mid.plot(t, col["setpoint_rev"] * M_PER_REV, color="0.3", lw=0.8, label="set-point")
    mid.plot(t, col["position_rev"] * M_PER_REV, color="tab:blue", lw=0.8, label="drum")
    mid.set_ylabel("line paid out [m]")
    bot.plot(t, col["tension_n"] / 1e3, color="tab:red", lw=0.8, label="cable tension")
    bot.set_ylabel("tension [kN]")
    bot.set_xlabel("time [s]")
    top.set_title(
        f"best on the HIL rig: lowered at 0.2 m/s, touchdown at {td['speed_mps']:.2f} m/s, then constant tension "
        "(3 kN)",
        fontsize=10,
    )
    for ax in (top, mid, bot):
        ax.legend(fontsize=8, loc="upper left")
    out = REPO / "docs" / "img" / "hil-landing.png"
    fig.savefig(out, dpi=90)
    print(f"wrote {out.relative_to(REPO)}")


if __name__ == "__main__":
    main()
