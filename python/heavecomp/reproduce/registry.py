"""The experiment registry: each thesis table or figure is one named experiment that knows its
scenarios (plain dicts, so any executor can ship them) and how to turn their metrics into rows of
(ours, thesis, ratio).

Thesis values are from the thesis text (its tables and sections are named beside each); "testbed" is
the thesis's experimental value (ch. 4), "simulator" its Simulink value (ch. 5).

Each thesis number is either **calibration** — heavecomp used it to fit or build a parameter, so it
cannot validate that parameter — or **validation**, a number nothing was fitted to. The split is
decided here, per experiment (``Experiment.calibration``: which rows, and why), before any fit, and
:mod:`heavecomp.reproduce.ledger` counts both. Rows beyond the thesis compare heavecomp's controllers
with its own runs of the thesis's, against targets (``Experiment.targets``).
"""

from __future__ import annotations

import itertools
from typing import Any

from heavecomp import _core
from heavecomp.api import best_controller, reference_series
from heavecomp.identify import identify
from heavecomp.reproduce.assumptions import THESIS_PREDICTOR, Assumptions
from heavecomp.reproduce.experiment import MPC_AS_WRITTEN, THESIS_MPC, THESIS_PID, Experiment, Row, Run
from heavecomp.reproduce.operation import OPERATION
from heavecomp.tuned import RECORDED

MPC = THESIS_MPC
PID = THESIS_PID
#: the thesis's heave predictor (§4.2: FFT of the first 120 s, the observer of eq. 4.9; 3 modes,
#: `heavecomp.reproduce.assumptions`) as the MPC's preview, as the thesis ran its MPC rows;
#: heavecomp's AR predictor is its own, labelled so
THESIS_PREVIEW = {"predicted": THESIS_PREDICTOR}
AR_PREVIEW = {"predicted": "ar"}
AR_LABEL = "heavecomp's AR preview"


def _sine(f: float) -> dict[str, Any]:
    return {"reference": {"kind": "sine", "freq_hz": f, "amplitude_rev": 2.0}, "duration_s": 20.0, "score_from_s": 2.0}


#: every case's scored window starts 120 s in (§4.3.2); the thesis's figures count time from there
CASE_SCORED_FROM_S = 120.0


def _case(c: str, noise: bool = False, span_s: tuple[float, float] | None = None) -> dict[str, Any]:
    """A test case, scored over its own window, or over `span_s` (from, to) counted from the
    window's start as the thesis's figures count it."""
    s: dict[str, Any] = {"reference": {"kind": "case", "case": c, "noise": noise}}
    if span_s is not None:
        s.update(score_from_s=CASE_SCORED_FROM_S + span_s[0], score_to_s=CASE_SCORED_FROM_S + span_s[1])
    return s


# --- Table 4.4: sine tracking, MPC vs PID -----------------------------------------------------
SINES = {0.1: (0.0279, 0.0298), 0.125: (0.0242, 0.0457), 0.15: (0.0270, 0.0651), 0.2: (0.0360, 0.1076)}


def _t44_runs(quick: bool) -> list[Run]:
    return [
        Run(f"{name}@{f}", {**_sine(f), "controller": c}, keep_trace=(f == 0.1))
        for f in SINES
        for name, c in (("mpc", MPC), ("pid", PID), ("mpc-as-written", MPC_AS_WRITTEN))
    ]


def _t44_rows(m: dict[str, dict]) -> list[Row]:
    rows = []
    for f, (tm, tp) in SINES.items():
        rows.append(Row(f"MPC {f:g} Hz", m[f"mpc@{f}"]["error_std_rev"], tm))
        rows.append(Row(f"PID {f:g} Hz", m[f"pid@{f}"]["error_std_rev"], tp))
        rows.append(Row(f"MPC {f:g} Hz, eq. 4.1 as written", m[f"mpc-as-written@{f}"]["error_std_rev"], None))
    return rows


# --- §4.3.5, Fig. 4.10: the P, PD and PID step responses ---------------------------------------
#: controller: (Ti [min], Td [min], the overshoot §4.3.5 gives for it [rev]), Kp = 8 throughout
STEP_RESPONSES = {"P": (None, 0.0, 0.155), "PD": (None, 0.0005, 0.037), "PID": (0.005, 0.0005, 0.027)}
#: the step [rev]. Downwards: Table 4.3's integrals of the error e = SP − PV (eq. 4.15) are all negative
#: (−1.237, −1.176, −1.042), so the motor was behind a set-point that fell. Its height is **assumed**:
#: Fig. 4.10 shows it, the text does not give it. Over 0.5–2 rev, with the testbed's loop latency, the
#: P and PD overshoots barely move (0.121–0.125 and 0.037–0.039 rev), the PID's does (0.089 to 0.032)
#: (docs/analysis/step_response.py). Table 4.3's P integral would put it at 2.5 rev, but its span is not
#: given either, and there the PID overshoots 1.5 × the testbed's (docs/reproduce.md)
STEP_REV = -1.0
STEP_AT_S = 1.0


def _step_runs(quick: bool) -> list[Run]:
    return [
        Run(
            name,
            {
                "reference": {"kind": "step", "amplitude_rev": STEP_REV, "at_s": STEP_AT_S},
                "duration_s": STEP_AT_S + 5.0,
                "score_from_s": STEP_AT_S,
                "controller": {**PID, "ti_min": ti, "td_min": td},
            },
            keep_trace=True,
        )
        for name, (ti, td, _) in STEP_RESPONSES.items()
    ]


def step_overshoot(trace: dict[str, list[float]], height_rev: float = STEP_REV) -> float:
    """How far past a step of `height_rev` at STEP_AT_S (either sign) the motor goes [rev]: the furthest
    position after the step in the step's direction, less the step (negative when it never arrives)."""
    sign = 1.0 if height_rev > 0 else -1.0
    past = [sign * (p - height_rev) for t, p in zip(trace["time_s"], trace["position_rev"]) if t >= STEP_AT_S]
    return float(max(past))


def _step_rows(m: dict[str, dict]) -> list[Row]:
    return [Row(f"{name} overshoot", step_overshoot(m[name]["trace"]), t) for name, (*_, t) in STEP_RESPONSES.items()]


# --- Table 4.1: Q/R grid ----------------------------------------------------------------------
QR = [(10, 0.5, 0.0158), (10, 1, 0.0205), (10, 3, 0.0363), (10, 5, 0.0568), (10, 7, 0.0770), (10, 10, 0.100),
      (5, 10, 0.189), (3, 10, 0.283), (1, 10, 0.661), (0.5, 10, 0.939)]  # fmt: skip


def _t41_runs(quick: bool) -> list[Run]:
    return [
        Run(f"{name}/q{q}r{r}", {**_sine(0.1), "controller": {**c, "np": 10, "nc": 1, "q": q, "r": r}})
        for q, r, _ in QR
        for name, c in (("mpc", MPC), ("mpc-as-written", MPC_AS_WRITTEN))
    ]


def _t41_rows(m: dict[str, dict]) -> list[Row]:
    rows = []
    for q, r, t in QR:
        rows.append(Row(f"Q = {q:g}, R = {r:g}", m[f"mpc/q{q}r{r}"]["error_std_rev"], t))
        written = m[f"mpc-as-written/q{q}r{r}"]["error_std_rev"]
        rows.append(Row(f"Q = {q:g}, R = {r:g}, eq. 4.1 as written", written, None))
    return rows


# --- why validation rows miss: what is known, and where it is analysed (Experiment.misses) ----------
BENCHMARK_REALISATION = (
    "The thesis predictor's preview on the Benchmark, which is one realisation (seed 2011) of an assumed "
    "JONSWAP sea: among 21 seeds of that sea it is one of the least predictable (predicted- to exact-preview "
    "error 2.07 at Np 5, Nc 1, against a median of 1.49 over 20 others and the testbed's 1.22), and on 14 "
    "of the 20 others the MPC previewing it beats the PID. Its 9 s peak period is assumed too: with the same "
    "seed at 8, 10 or 11 s the MPC beats the PID (docs/analysis/benchmark_realisations.py [--tp 7,8,10,11])"
)
LATER_FREE_INPUTS = (
    "How the thesis's LabVIEW MPC weighed its free inputs after the first is not published, and Table 4.1 "
    "(Nc = 1) cannot fix it. Under the reproduction's reading (R on u) the held last input makes the plan "
    "lag, most with two or three free inputs (1.5 and 0.9 samples behind the Benchmark) and less with each "
    "one more (0.1 at Np 10, Nc 10): heavecomp's Nc = 3 rows are worse than the testbed's on A, its Nc ≥ 5 "
    "rows up to 4 × better (0.24–1.06 ×), where the testbed's Nc ≥ 3 rows are flat (run at Nc = Np − 1, as "
    "LabVIEW's MPC requires Nc < Np, the Nc = Np rows barely move); the reset-memory reading gives the "
    "table's shape but not its size (docs/analysis/mpc_weights.md, 'Table 4.2: what the later free inputs do')"
)
ASSUMED_ADDED_SINE = (
    "B's and C's added components are assumed (B: a 0.4 Hz sine; C: a chirp from 0.5 to 0.8 Hz over the "
    "record): the thesis gives neither frequency, so what the thesis predictor's modes make of them, and "
    "where in the record a span falls, are assumed with them (docs/scenarios.md)"
)
SIMULATOR_PEAKS = (
    "The thesis's Simulink MPC error on this case includes error peaks it puts down to its simulator "
    "(§5.4.4–5); heavecomp's has none. The rows over the thesis's peak-free spans are scored separately"
)
LOADED_CHANGE = (
    "A change of a few thousandths of a revolution or less, set by the motor's leakage, assumed 2e-12 m³/(s·Pa) "
    "(the design-guide curve of the thesis's Fig. 5.3 is not readable). Both controllers' changes grow with "
    "it, but the MPC's rows want 3–5e-12 and the PID's 1–2e-12, so no leakage fits both "
    "(docs/analysis/loaded_leakage.py; docs/analysis/sensitivity.md)"
)
STEP_HEIGHT = (
    "How far the PID overshoots depends on the step's height, which is assumed: with the testbed's 30 ms loop "
    "latency 0.089, 0.032 and 0.043 rev at 0.5, 1 and 2 rev down, where the P's and PD's barely move "
    "(docs/analysis/step_response.py)"
)
SINE_SPEED = (
    "A weight on the input u makes the MPC lag the set-point, so its error grows with the sine's speed: ×1.9 "
    "from 0.1 to 0.2 Hz, against the testbed's ×1.3 (docs/analysis/mpc_weights.md); the testbed's 30 ms loop "
    "latency adds to it (0.15 Hz: 1.18 × the testbed's without it)"
)
CORNER_LAG = (
    "Not known: heavecomp's MPC with the ×0.1 model lags the set-point, so its error grows with the case's "
    "speed, where the testbed's grew by about the same on every case; none of the other readings tried (the "
    "velocity estimate, eq. 4.1 as written, the predicted preview, the model's numerator held) brings all "
    "four into the band (docs/analysis/corner_scale.py)"
)


# --- Table 4.2: horizons × preview × cases ----------------------------------------------------
T42 = {  # (np, nc): {case: (optimal, heave)}
    (5, 1): {"benchmark": (0.0129, 0.0157), "a": (0.0131, 0.0137), "b": (0.0218, 0.0336)},
    (5, 3): {"benchmark": (0.0199, 0.0218), "a": (0.0107, 0.0138), "b": (0.0289, 0.0356)},
    (5, 5): {"benchmark": (0.0204, 0.0233), "a": (0.0107, 0.0133), "b": (0.0288, 0.0359)},
    (10, 1): {"benchmark": (0.0129, 0.0245), "a": (0.0182, 0.0342), "b": (0.0515, 0.0886)},
    (10, 3): {"benchmark": (0.0211, 0.0245), "a": (0.0117, 0.0141), "b": (0.0246, 0.0364)},
    (10, 5): {"a": (0.0119, 0.0137), "b": (0.0290, 0.0361)},  # the Benchmark not run ("N/A")
    (10, 10): {"benchmark": (0.0207, 0.0235), "a": (0.0112, 0.0135), "b": (0.0286, 0.0365)},
}
PREVIEWS = {"optimal": "exact", "heave": THESIS_PREVIEW, AR_LABEL: AR_PREVIEW}


def _t42_runs(quick: bool) -> list[Run]:
    return [
        Run(f"{np_},{nc}/{case}/{pv}", {**_case(case), "controller": {**MPC, "np": np_, "nc": nc}, "preview": prev})
        for (np_, nc), cases in T42.items()
        for case in cases
        for pv, prev in PREVIEWS.items()
    ]


def t42_label(np_: int, nc: int, case: str, preview: str) -> str:
    """A Table 4.2 row's label (`preview`: a key of PREVIEWS)."""
    return f"Np {np_}, Nc {nc}, {case}, {preview}"


def _t42_rows(m: dict[str, dict]) -> list[Row]:
    return [
        Row(t42_label(np_, nc, case, pv), m[f"{np_},{nc}/{case}/{pv}"]["error_std_rev"], (*vals, None)[i])
        for (np_, nc), cases in T42.items()
        for case, vals in cases.items()
        for i, pv in enumerate(PREVIEWS)
    ]


# --- Figs. 4.12-4.15 and 4.17-4.18: the test cases, MPC vs PID ---------------------------------
CASES = {  # case: (MPC testbed, PID testbed)
    "benchmark": (0.01600, 0.01911),
    "a": (0.01377, 0.01704),
    "b": (0.02908, 0.07235),
    "c": (0.08765, 0.1528),
}
NOISY = {"a": (0.01377 + 0.01873, 0.01704 + 0.01116), "b": (0.02908 + 0.01781, 0.07235 + 0.00825)}


def _mpc_vs_pid(
    cases, noise: bool, keep_trace: bool, plant: dict | None = None, spans: dict | None = None
) -> list[Run]:
    """On each case: the MPC previewing the thesis's predictor (as the thesis ran it), the PID, and
    the MPC previewing heavecomp's AR predictor (heavecomp's own row); scored over `spans[case]`
    where the thesis gives one."""
    on = {"plant": plant} if plant else {}
    runs = []
    for case in cases:
        base = {**_case(case, noise, (spans or {}).get(case)), **on}
        runs.append(Run(f"mpc/{case}", {**base, "controller": MPC, "preview": THESIS_PREVIEW}, keep_trace=keep_trace))
        runs.append(Run(f"pid/{case}", {**base, "controller": PID, "preview": "exact"}, keep_trace=keep_trace))
        runs.append(Run(f"mpc-ar/{case}", {**base, "controller": MPC, "preview": AR_PREVIEW}))
    return runs


def _mpc_vs_pid_rows(m: dict[str, dict], cases: dict, suffix: str = "") -> list[Row]:
    rows = []
    for case, (tm, tp) in cases.items():
        rows.append(Row(f"MPC {case}{suffix}", m[f"mpc/{case}"]["error_std_rev"], tm))
        rows.append(Row(f"PID {case}{suffix}", m[f"pid/{case}"]["error_std_rev"], tp))
        rows.append(Row(f"MPC {case}{suffix}, {AR_LABEL}", m[f"mpc-ar/{case}"]["error_std_rev"], None))
    return rows


def _cases_runs(quick: bool) -> list[Run]:
    return _mpc_vs_pid(CASES, noise=False, keep_trace=True)


def _cases_rows(m: dict[str, dict]) -> list[Row]:
    return _mpc_vs_pid_rows(m, CASES)


def _noise_runs(quick: bool) -> list[Run]:
    return _mpc_vs_pid(NOISY, noise=True, keep_trace=False)


def _noise_rows(m: dict[str, dict]) -> list[Row]:
    return _mpc_vs_pid_rows(m, NOISY, " + noise")


# --- Fig. 4.20: model corner frequency -----------------------------------------------------------
CORNERS = (0.1, 0.6, 0.8, 1.0, 1.2, 1.4, 10.0)
# the MPC model's corner that Fig. 4.20 scales (eq. 3.3; the Rust default)
_MODEL_CORNER = _core.resolve_scenario({})["controller"]["model"]["corner_rad_s"]


#: the error increase the ×0.1 model corner gave the testbed, per case (§4.5) [rev]
F420_INCREASE = {"benchmark": 0.05925, "a": 0.06915, "b": 0.06357, "c": 0.08909}


def _f420_runs(quick: bool) -> list[Run]:
    return [
        Run(f"{case}@{k}", {**_case(case), "controller": {**MPC, "model": {"corner_rad_s": _MODEL_CORNER * k}}})
        for case in CASES
        for k in CORNERS
    ]


def _f420_rows(m: dict[str, dict]) -> list[Row]:
    rows = []
    for case in CASES:
        base = m[f"{case}@1.0"]["error_std_rev"]
        rows.append(
            Row(f"{case}: error increase at ×0.1", m[f"{case}@0.1"]["error_std_rev"] - base, F420_INCREASE[case])
        )
        # §4.5 says only that ×0.1 "had the largest effect" (the ordering is checked on this row)
        rows.append(Row(f"{case}: error increase at ×10", m[f"{case}@10.0"]["error_std_rev"] - base, None))
    # §4.5 gives the range over ×0.6–1.4 once, for its "Test Case D": 4.234e-2 to 5.570e-2 rev, a 31 %
    # spread. That case is C: the "74 % error difference between MPC and PID" it quotes for it is C's
    # (0.1528 / 0.08765 = 1.74; A 1.24, B 2.49, the Benchmark 1.19). The other cases' spreads are only
    # said to be narrower, so they carry no thesis number.
    errors = {c: [m[f"{c}@{k}"]["error_std_rev"] for k in (0.6, 0.8, 1.0, 1.2, 1.4)] for c in CASES}
    rows.append(Row("c: lowest error over ×0.6–1.4", min(errors["c"]), 0.04234))
    rows.append(Row("c: highest error over ×0.6–1.4", max(errors["c"]), 0.05570))
    for case, e in errors.items():
        thesis = 0.31 if case == "c" else None
        rows.append(Row(f"{case}: spread ×0.6–1.4 (max/min − 1)", max(e) / min(e) - 1, thesis, "ratio"))
    return rows


# --- §5.5.1: the MPC with a parallel integral term ------------------------------------------------
def _mpci_runs(quick: bool) -> list[Run]:
    runs = []
    for f in SINES:
        for name, c in (("mpc", MPC), ("mpci", {**MPC, "integral": {}}), ("pid", PID)):
            runs.append(Run(f"{name}@{f}", {**_sine(f), "controller": c}))
    for case in ("a", "b"):
        for name, c in (("mpc", MPC), ("mpci", {**MPC, "integral": {}})):
            runs.append(Run(f"{name}/{case}", {**_case(case), "controller": c, "preview": THESIS_PREVIEW}))
    return runs


def _mpci_rows(m: dict[str, dict]) -> list[Row]:
    rows = []
    for f, (tm, tp) in SINES.items():
        rows.append(Row(f"MPC {f:g} Hz", m[f"mpc@{f}"]["error_std_rev"], tm))
        rows.append(Row(f"MPC + integral {f:g} Hz", m[f"mpci@{f}"]["error_std_rev"], None))
        rows.append(Row(f"PID {f:g} Hz", m[f"pid@{f}"]["error_std_rev"], tp))
    for case in ("a", "b"):
        rows.append(Row(f"MPC {case}", m[f"mpc/{case}"]["error_std_rev"], CASES[case][0]))
        rows.append(Row(f"MPC + integral {case}", m[f"mpci/{case}"]["error_std_rev"], None))
    return rows


# --- Figs. 4.9 and 4.19: heave prediction on Test Case A ------------------------------------------
#: the thesis's predictor errors on Test Case A, 0.25 s ahead: its "average error" (Fig. 4.9b) and
#: the increase the 20 Hz noise brings (§4.4.3, Fig. 4.19)
THESIS_PREDICTION_CLEAN, THESIS_PREDICTION_NOISE_INCREASE = 0.0120, 0.06417


def _prediction_rows(assumed: Assumptions) -> list[Row]:
    """The thesis's metric on the thesis's span: the mean |error| 0.25 s ahead, from 10 s after the
    predictor starts (the observer's convergence, §4.3.4) to the end of the scored 120 s (240 s)."""
    import numpy as np

    from heavecomp import _core
    from heavecomp.units import M_PER_REV

    h = reference_series(reference="case", case="a")["heave_m"][: int(240 * 20) + 6]
    clean = THESIS_PREDICTION_CLEAN
    noisy = clean + THESIS_PREDICTION_NOISE_INCREASE
    rows = []
    for method, spec in (("thesis", assumed.thesis_predictor()), ("ar", "ar")):
        mae = {}
        for noise in (None, 0.05):
            s = _core.score_prediction(spec, np.ascontiguousarray(h), 20.0, [0.25], 130.0, 120.0, noise, 0, None)
            mae[noise] = s["mean_abs_error_m"][0] / M_PER_REV
        ours = method == "thesis"
        rows.append(Row(f"{method}: mean |error| at 0.25 s, clean [rev]", mae[None], clean if ours else None))
        rows.append(Row(f"{method}: mean |error| at 0.25 s, + noise [rev]", mae[0.05], noisy if ours else None))
        rows.append(Row(f"{method}: growth with noise", mae[0.05] / mae[None], noisy / clean if ours else None, "×"))
    return rows


# --- Chapter 3: identification ---------------------------------------------------------------
def _identification_rows(plant: str | dict, edges: tuple[float, float], corner: float, corner_label: str) -> list[Row]:
    ramp = identify("ramp", plant)
    found = (ramp["deadband_low_v"], ramp["deadband_high_v"])
    step, freq = identify("step", plant, edges=found), identify("frequency", plant, edges=found)
    return [
        Row("deadband low edge [V]", ramp["deadband_low_v"], edges[0], "V"),
        Row("deadband high edge [V]", ramp["deadband_high_v"], edges[1], "V"),
        Row("velocity gain, first-order fit [rps/V]", step["gain_rps_per_v"], 26.6167 / 23.78, "rps/V"),
        Row("velocity pole, first-order fit [rad/s]", step["pole_rad_s"], 23.78, "rad/s"),
        Row(corner_label, freq["corner_rad_s"], corner, "rad/s"),
        # §3.5: "at 0.62 rad/s ... the frequency response gain is 10^(0.6335/20) = 1.08" (the TF's: 1.11)
        Row(
            "low-frequency gain, frequency response [rps/V] (testbed measured)",
            freq["low_frequency_gain_rps_per_v"],
            10 ** (0.6335 / 20),
            "rps/V",
        ),
    ]


def _ch3_rows(assumed: Assumptions) -> list[Row]:
    return _identification_rows(
        assumed.testbed_plant(), (5.37, 7.125), 29.47, "−3 dB corner [rad/s] (thesis TF; measured 50.27)"
    )


def _ch5_identification_rows(assumed: Assumptions) -> list[Row]:
    return _identification_rows("hydraulic", (5.286, 7.145), 50.27, "−3 dB corner [rad/s] (testbed measured)")


# --- Chapter 5: the hydraulic simulator, unloaded (§5.4) and loaded (§5.5) ----------------------
HYDRAULIC = {"kind": "hydraulic"}
LOADED = {"kind": "hydraulic", "load": {"kind": "torque", "torque_nm": 1800.0}}
LOADED_CBV = {**LOADED, "cbv": {"enabled": True}}
SIM_SINES = {0.1: (0.02847, 0.03011), 0.125: (0.03879, 0.04791), 0.15: (0.06317, 0.07126)}  # (MPC, PID)
#: the sines' scored spans where §5.4 gives one ("from t = 2 s to 19 s" at 0.1 Hz; else 2–20 s)
SIM_SINE_TO_S = {0.1: 19.0}
SIM_CASES = {"benchmark": (0.02835, 0.02009), "a": (0.02129, 0.01712), "b": (0.05181, 0.07134), "c": (0.08604, 0.1234)}
#: §5.4.2: the Benchmark's simulator error "is calculated based on data from time t = 5 s to 80 s"
SIM_SPANS = {"benchmark": (5.0, 80.0)}
#: §5.4.4–5: the simulator MPC's error over spans free of its error peaks, which the thesis puts down
#: to its Simulink MPC or pump model (case, span [s], MPC error)
SIM_PEAK_FREE = [("b", (3.5, 30.0), 0.03230), ("c", (20.0, 30.0), 0.05718), ("c", (55.0, 70.0), 0.03255)]


def _ch5_runs(quick: bool) -> list[Run]:
    runs = [
        Run(
            f"{c['kind']}@{f}",
            {**_sine(f), "controller": c, "plant": HYDRAULIC, "score_to_s": SIM_SINE_TO_S.get(f, 20.0)},
            keep_trace=(f == 0.1),
        )
        for f in SIM_SINES
        for c in (MPC, PID)
    ]
    if not quick:
        runs += _mpc_vs_pid(SIM_CASES, noise=False, keep_trace=False, plant=HYDRAULIC, spans=SIM_SPANS)
        runs += [
            Run(
                f"mpc/{case}@{a:g}-{b:g}",
                {**_case(case, span_s=(a, b)), "plant": HYDRAULIC, "controller": MPC, "preview": THESIS_PREVIEW},
            )
            for case, (a, b), _ in SIM_PEAK_FREE
        ]
    return runs


def _ch5_rows(m: dict[str, dict]) -> list[Row]:
    rows = []
    for f, (tm, tp) in SIM_SINES.items():
        rows.append(Row(f"MPC {f:g} Hz", m[f"mpc@{f}"]["error_std_rev"], tm))
        rows.append(Row(f"PID {f:g} Hz", m[f"pid@{f}"]["error_std_rev"], tp))
    if "mpc/a" in m:
        rows += _mpc_vs_pid_rows(m, SIM_CASES)
        rows += [
            Row(
                f"MPC {case}, t {a:g}–{b:g} s (no simulator error peaks)",
                m[f"mpc/{case}@{a:g}-{b:g}"]["error_std_rev"],
                t,
            )
            for case, (a, b), t in SIM_PEAK_FREE
        ]
    return rows


def _loaded_sine(controller, plant, score_from_s: float = 2.0) -> dict[str, Any]:
    """The 0.1 Hz sine of §5.5.1, scored to 19 s as §5.4 scores the unloaded run it is compared with."""
    s = {**_sine(0.1), "controller": controller, "plant": plant, "score_from_s": score_from_s}
    return {**s, "score_to_s": SIM_SINE_TO_S[0.1]}


def _loaded_runs(quick: bool) -> list[Run]:
    runs = [
        # Fig. 5.27 is scored from t = 0, the load released at rest
        Run("mpc/free", _loaded_sine(MPC, LOADED, score_from_s=0.0), keep_trace=True),
        Run("mpc/unloaded", _loaded_sine(MPC, HYDRAULIC)),
        Run("mpc/cbv", _loaded_sine(MPC, LOADED_CBV), keep_trace=True),
        Run("mpci/cbv", _loaded_sine({**MPC, "integral": {}}, LOADED_CBV)),
        Run("mpci/unloaded", _loaded_sine({**MPC, "integral": {}}, HYDRAULIC)),
        Run("pid/unloaded", _loaded_sine(PID, HYDRAULIC)),
        Run("pid/cbv", _loaded_sine(PID, LOADED_CBV)),
    ]
    if not quick:
        for case in ("benchmark", "a", "b", "c"):
            for name, plant in (("unloaded", HYDRAULIC), ("cbv", LOADED_CBV)):
                for c in (MPC, PID):
                    prev = THESIS_PREVIEW if c is MPC else "exact"
                    runs.append(
                        Run(
                            f"{c['kind']}/{case}/{name}",
                            {**_case(case), "controller": c, "plant": plant, "preview": prev},
                        )
                    )
    return runs


#: §5.5.2–5.5.5, the simulator loaded (CBV) on the test cases: the change from the unloaded error the
#: thesis gives per case, for the MPC and for the PID (C's MPC has none), and the MPC's loaded error:
#: A's is given, the Benchmark's and B's are §5.4's unloaded error plus their change
LOADED_CASES_MPC_DELTA: dict[str, float | None] = {"benchmark": 0.0022, "a": 0.0026, "b": 0.01056, "c": None}
LOADED_CASES_PID_DELTA = {"benchmark": 0.0003, "a": 0.00036, "b": 0.00229, "c": 0.0011}
LOADED_CASES_MPC = {
    **{c: SIM_CASES[c][0] + d for c in ("benchmark", "b") if (d := LOADED_CASES_MPC_DELTA[c]) is not None},
    "a": 0.02389,
    "c": None,
}


def _loaded_rows(m: dict[str, dict]) -> list[Row]:
    std = lambda k: m[k]["error_std_rev"]  # noqa: E731
    rows = [
        Row("no CBV: MPC max |error| (thesis: beyond 0.5)", m["mpc/free"]["error_max_abs_rev"], 0.5),
        Row("no CBV: a line cavitates (1 = yes)", float(m["mpc/free"]["cavitation"]), None, ""),
        Row("CBV: MPC loaded", std("mpc/cbv"), 0.03201),
        Row("CBV: MPC unloaded", std("mpc/unloaded"), 0.02847),
        Row("CBV: MPC loaded − unloaded", std("mpc/cbv") - std("mpc/unloaded"), 0.00354),
        Row(
            "CBV: MPC mean-error shift (lag from leakage)",
            m["mpc/cbv"]["error_mean_rev"] - m["mpc/unloaded"]["error_mean_rev"],
            None,
        ),
        Row("CBV: PID loaded − unloaded", std("pid/cbv") - std("pid/unloaded"), 0.0003),
        Row("CBV: MPC + integral loaded − unloaded (§5.5.1 proposal)", std("mpci/cbv") - std("mpci/unloaded"), None),
        Row("CBV: line B peak pressure [bar]", m["mpc/cbv"]["peak_pressure_b_bar"], None, "bar"),
    ]
    for case in ("benchmark", "a", "b", "c"):
        if f"mpc/{case}/cbv" in m:
            rows.append(Row(f"{case}: MPC loaded (CBV)", std(f"mpc/{case}/cbv"), LOADED_CASES_MPC[case]))
            for kind, thesis in (("mpc", LOADED_CASES_MPC_DELTA), ("pid", LOADED_CASES_PID_DELTA)):
                delta = std(f"{kind}/{case}/cbv") - std(f"{kind}/{case}/unloaded")
                rows.append(Row(f"{case}: {kind.upper()} loaded − unloaded", delta, thesis[case]))
    return rows


# --- beyond the thesis: best vs thesis MPC vs thesis PID ------------------------------------------
def _sea(hs: float, seed: int) -> dict[str, Any]:
    return {
        "reference": {"kind": "sea", "spectrum": {"kind": "jonswap", "hs_m": hs, "tp_s": 8.0}, "seed": seed},
        "duration_s": 450.0,
        "score_from_s": 120.0,
    }


BEST_CASES: dict[str, dict[str, Any]] = {
    **{f"sine {f:g} Hz": _sine(f) for f in (0.1, 0.15, 0.2)},
    **{c: _case(c) for c in ("benchmark", "a", "b", "c")},
    **{f"{c} + noise": _case(c, True) for c in ("a", "b")},
    **{f"sea Hs {hs:g} m, seed {seed}": _sea(hs, seed) for hs, seed in ((1.0, 11), (2.0, 12), (3.0, 13), (4.0, 14))},
}


# the ensemble `heavecomp tune` tunes `best` on (every other case of BEST_CASES is held out: the
# sines at 0.1 and 0.2 Hz, the noisy cases, the seas of seeds 11 and 13, and all loaded cases but A)
TUNING_CASES: dict[str, dict[str, Any]] = {
    "unloaded/sine 0.15 Hz": {**_sine(0.15), "plant": HYDRAULIC, "preview": "exact"},
    **{
        f"unloaded/{name}": {**BEST_CASES[name], "plant": HYDRAULIC, "preview": {"predicted": "ar-adaptive"}}
        for name in ("benchmark", "a", "b", "c", "sea Hs 2 m, seed 12", "sea Hs 4 m, seed 14")
    },
    "1800 N·m + CBV/a": {**_case("a"), "plant": LOADED_CBV, "preview": {"predicted": "ar-adaptive"}},
}

# the noisy-sensor profile's ensemble: the thesis's noisy test cases (held out: B + noise loaded)
NOISY_TUNING_CASES: dict[str, dict[str, Any]] = {
    f"{load}/{name} + noise": {**BEST_CASES[f"{name} + noise"], "plant": plant, "preview": {"predicted": "ar-adaptive"}}
    for load, plant, name in (
        ("unloaded", HYDRAULIC, "a"),
        ("unloaded", HYDRAULIC, "b"),
        ("1800 N·m + CBV", LOADED_CBV, "a"),
    )
}


def cable_plant(length_m: float) -> dict[str, Any]:
    """The hydraulic plant with the CBV and the default payload on an elastic cable."""
    return {"kind": "hydraulic", "load": {"kind": "cable", "length_m": length_m}, "cbv": {"enabled": True}}


def _cable_cases(cases: tuple[tuple[float, str], ...]) -> dict[str, dict[str, Any]]:
    preview = {"predicted": "ar-adaptive"}
    return {
        f"{length:g} m cable/{name}": {**BEST_CASES[name], "plant": cable_plant(length), "preview": preview}
        for length, name in cases
    }


# the cable profiles' ensembles, scored by the payload's motion: a short, stiff cable (bounce above
# 2.5 Hz) and a long one; held out: 3000 m and the cases not listed
SHORT_CABLE_TUNING_CASES = _cable_cases(((10, "a"), (10, "sea Hs 4 m, seed 14"), (30, "a")))
CABLE_TUNING_CASES = _cable_cases(((100, "a"), (100, "sea Hs 4 m, seed 14"), (300, "a"), (1000, "sea Hs 4 m, seed 14")))

# `heavecomp tune --profile NAME` tunes on TUNING_ENSEMBLES[NAME] (heavecomp.tuned.PROFILES)
TUNING_ENSEMBLES: dict[str, dict[str, dict[str, Any]]] = {
    "default": TUNING_CASES,
    "noisy-sensor": NOISY_TUNING_CASES,
    "cable": CABLE_TUNING_CASES,
    "short-cable": SHORT_CABLE_TUNING_CASES,
}


def _recorded_summary() -> str:
    t = RECORDED
    return (
        f"model corner ×{t['corner_scale']:.3g}, gain ×{t['gain_scale']:.3g}, R {t['r']:.2g}, Np {t['np']}, "
        f"Nc {t['nc']}, Ki {t['ki_v_per_rev_s']:.3g}"
    )


def _best_runs(quick: bool) -> list[Run]:
    runs = []
    for load, plant in (("unloaded", HYDRAULIC), ("1800 N·m + CBV", LOADED_CBV)):
        for name, sc in BEST_CASES.items():
            # one preview source for every controller: the project's best predictor, ar-adaptive (the
            # PID reads r(k) only); a 20 s sine is over before a predictor has its history, so it is
            # previewed exactly
            preview = "exact" if name.startswith("sine") else {"predicted": "ar-adaptive"}
            base = {**sc, "plant": plant, "preview": preview}
            runs.append(Run(f"{load}/{name}/mpc", {**base, "controller": MPC}))
            runs.append(Run(f"{load}/{name}/pid", {**base, "controller": PID}))
            runs.append(Run(f"{load}/{name}/best", best_controller(base)))
            if sc["reference"].get("noise"):
                # what a user with that sensor would run: best tuned for it (heavecomp tune --profile)
                runs.append(Run(f"{load}/{name}/best-noisy-sensor", best_controller(base, tuned="noisy-sensor")))
    # elastic cables, scored by the payload's motion
    for key, base in _cable_cases(_BEST_CABLE_CASES).items():
        runs.append(Run(f"{key}/mpc", {**base, "controller": MPC}))
        runs.append(Run(f"{key}/pid", {**base, "controller": PID}))
        runs.append(Run(f"{key}/best", best_controller(base)))
    return runs


# the best table's elastic cables: a short, a long and a held-out very long one
_BEST_CABLE_CASES = tuple(itertools.product((10, 300, 3000), ("a", "sea Hs 4 m, seed 14")))


def _best_rows(m: dict[str, dict]) -> list[Row]:
    rows = []
    for length, name in _BEST_CABLE_CASES:
        load = f"{length:g} m cable"
        e = {c: m[f"{load}/{name}/{c}"]["payload_error_std_rev"] for c in ("best", "mpc", "pid")}
        rows.append(Row(f"{load}, {name}: best vs thesis MPC", e["best"], e["mpc"]))
        if m[f"{load}/{name}/pid"].get("above_relief"):
            # the thesis PID rings the cable until it goes slack and snaps onto the relief valves: a
            # baseline that has failed, which any controller would beat
            failed = f"{load}, {name}: the thesis PID snaps the cable onto the relief valves (not compared)"
            rows.append(Row(failed, e["pid"], None))
        else:
            rows.append(Row(f"{load}, {name}: best vs thesis PID", e["best"], e["pid"]))
    for load in ("unloaded", "1800 N·m + CBV"):
        for name in BEST_CASES:
            e = {c: m[f"{load}/{name}/{c}"]["error_std_rev"] for c in ("best", "mpc", "pid")}
            rows.append(Row(f"{load}, {name}: best vs thesis MPC", e["best"], e["mpc"]))
            rows.append(Row(f"{load}, {name}: best vs thesis PID", e["best"], e["pid"]))
            if "true_error_std_rev" not in m[f"{load}/{name}/best"]:
                continue
            t = {c: m[f"{load}/{name}/{c}"]["true_error_std_rev"] for c in ("best", "mpc", "best-noisy-sensor")}
            rows.append(Row(f"{load}, {name}: best vs thesis MPC, against the true heave", t["best"], t["mpc"]))
            noisy = m[f"{load}/{name}/best-noisy-sensor"]["error_std_rev"]
            rows.append(Row(f"{load}, {name}: best, noisy-sensor profile, vs thesis MPC", noisy, e["mpc"]))
            rows.append(Row(f"{load}, {name}: best, noisy-sensor profile, vs thesis PID", noisy, e["pid"]))
            rows.append(
                Row(
                    f"{load}, {name}: best, noisy-sensor profile, vs thesis MPC, against the true heave",
                    t["best-noisy-sensor"],
                    t["mpc"],
                )
            )
    return rows


EXPERIMENTS: dict[str, Experiment] = {
    e.name: e
    for e in [
        Experiment(
            "ch3-identification",
            "Identification: ramp deadband, step transfer function, frequency response",
            "§3.4–3.5, Figs. 3.9–3.14, eqs. 3.2–3.3",
            lambda quick: [],
            lambda m: [],
            compute=_ch3_rows,
            quick=True,
            calibration={
                "deadband|velocity|−3 dB": "the identified plant is built from these thesis values (eqs. "
                "3.2–3.3, §3.4): the row checks that the identification recovers its input, not that the "
                "plant is right"
            },
            notes=[
                "Run on the identified plant, whose truth is the thesis's identified values: this checks that "
                "the identification recovers them. The thesis's −3 dB value is its TF's (29.47 rad/s; the "
                "testbed measured 50.27) — heavecomp's plant is first order, so its corner is its pole.",
                "The frequency response's gain at its lowest tone (0.1 Hz) against the testbed's measured "
                "1.08 rps/V (§3.5) was not used to build the plant, so it validates; but the plant's linear "
                "region has the TF's gain (1.12), 4 % above it, so the row checks little more than that.",
            ],
        ),
        Experiment(
            "ch5-identification",
            "Identification on the hydraulic simulator (the thesis's ch. 3 experiments on ch. 5's plant)",
            "§3.4–3.5 on §5.1–5.4; thesis simulator deadband 5.286–7.145 V (§5.4)",
            lambda quick: [],
            lambda m: [],
            compute=_ch5_identification_rows,
            calibration={
                "deadband": "the valve's spool overlap is set to give the thesis simulator's deadband (§5.4)",
                "velocity|−3 dB": "the spool servo's bandwidth was chosen so that the step fit and the frequency "
                "response bracket the thesis's pole (23.78 rad/s) and the testbed's corner (50.27 rad/s)",
            },
            notes=[
                "The deadband is what the plant's valve overlap puts in; the gain, pole and corner emerge from "
                "the spool servo, pump, lines and motor. The first-order fit sees the rate-limited spool "
                "crossing the deadband as lag, so its pole is below the thesis's 23.78 rad/s while the "
                "frequency response (measured in the linear region past the edge) reaches the testbed's 50 rad/s."
            ],
        ),
        Experiment(
            "ch5-simulator",
            "Hydraulic simulator, unloaded: sines and test cases, MPC vs PID",
            "§5.4, Figs. 5.13–5.26 (thesis simulator)",
            _ch5_runs,
            _ch5_rows,
            misses={
                r"MPC [bc]$": SIMULATOR_PEAKS,
                r"MPC c, t": ASSUMED_ADDED_SINE,
                r"PID c$": "the thesis's simulator PID error on C (0.1234 rev) is over a span of Fig. 5.26 that §5.4.5 "
                "does not state, over which the testbed's PID had 0.1191 (§5.4.5), 0.78 × its 0.1528 over chapter "
                "4's scored window (§4.4.2); this row is over that whole window, where heavecomp's hydraulic plant "
                "lands near the testbed's 0.1528. " + ASSUMED_ADDED_SINE,
            },
            figure="sines",
            quick=True,
            notes=[
                "The thesis attributes its simulator MPC's poorer numbers to a different MPC implementation "
                "than on the testbed (§5.4). heavecomp runs one MPC everywhere, with R on the input ×¼ (the "
                "thesis-tables weighting, fitted on Table 4.1), which is also what MATLAB's MPC conventions give "
                "the Simulink MPC at the thesis's weights: weights squared and the input's weight summed over "
                "the Np steps it is held, Np·R²/Q = 5 · 0.5² / 10 = R/4.",
                "Each row is scored over the span §5.4 states where it states one (0.1 Hz: 2–19 s; the "
                "Benchmark: 5–80 s of its scored window). Its B and C MPC errors (0.05181, 0.08604) include "
                "error peaks the thesis puts down to its Simulink MPC or pump model; it also gives the error "
                "over spans free of them (B 3.5–30 s, C 20–30 s and 55–70 s), the last three rows, scored over "
                "the same spans of heavecomp's reconstructed cases.",
            ],
        ),
        Experiment(
            "ch5-loaded",
            "Hydraulic simulator with 1800 N·m, without and with the counter-balance valve",
            "§5.5, Figs. 5.27–5.38",
            _loaded_runs,
            _loaded_rows,
            misses={
                r"b: MPC loaded": "The thesis's loaded B is its unloaded B plus its loaded change, and its unloaded B "
                "carries its simulator's error peaks (ch5-simulator; §5.5.4: the peaks \"maintain their shape\" under "
                "load). " + LOADED_CHANGE,
                r".*loaded − unloaded": LOADED_CHANGE,
            },
            figure="loaded",
            quick=True,
            notes=[
                "Without a CBV the load drives the motor as a pump through the unrestricted A→T path and the "
                "feeding line cavitates (Fig. 5.27). With it, the MPC lags while lifting: motor leakage at "
                "141 bar takes flow its model does not know about; the PID's integral and the parallel "
                "integral term remove it (§5.5.1). Leakage is an assumed 2e-12 m³/(s·Pa) (the design-guide "
                "curve of Fig. 5.3 is not readable), so the lag is smaller than the thesis's.",
                "The thesis's loaded B (its unloaded 0.05181 + 0.01056) carries the error peaks of its "
                "unloaded B, which it puts down to its simulator (§5.4.4; the peaks \"maintain their shape\" "
                "under load, §5.5.4), and it gives no peak-free loaded value.",
            ],
        ),
        Experiment(
            "best",
            "Beyond the thesis: best vs thesis MPC vs thesis PID on the hydraulic plant",
            "target: error std of best ≤ 0.5 × the thesis MPC's and ≤ 0.33 × the thesis PID's on every case",
            _best_runs,
            _best_rows,
            figure="best",
            targets={".*vs thesis MPC": 0.5, ".*vs thesis PID": 0.33},
            in_ledger=False,
            notes=[
                "The 'thesis' column here is heavecomp's run of the thesis controller on the same case, plant and "
                "preview (ar-adaptive predicted; the 20 s sines exactly); the ratio is best / that. 'best' is the "
                "thesis MPC with the plant's own identified model (deadband, per-side gain table, first-order TF; "
                "identify --model-out), the parallel integral term (§5.5.1), a Kalman velocity estimate, and the "
                "values `heavecomp tune` found "
                "on a tuning ensemble of 8 of these cases (recorded with their provenance in heavecomp-core's "
                "recorded/tuned_default.toml): "
                f"{_recorded_summary()}. Held out of the tuning: the 0.1 and 0.2 Hz sines, "
                "the noisy cases, the seas of seeds 11 and 13, and every loaded case but A. It meets the "
                "targets (≤ 0.5 × MPC, ≤ 0.33 × PID) on every case but the noisy ones (0.66–0.94 × MPC). There no "
                "controller can: the error is scored against the noisy set-point, so its variance is at least the "
                "noise's, (0.05 m)²/3 = (0.0226 rev)², which is 0.69 × (A) and 0.52 × (B) the thesis MPC's error. "
                "Against the true heave (the load's own motion; the 'against the true heave' rows) half the MPC's "
                "is out of reach too: no causal estimate of the heave from the noisy sensor is better than "
                "0.013 rev (docs/analysis/noisy_case_floor.py), which is 0.55 × the MPC's on A and 0.35 × on B. The "
                "'noisy-sensor profile' rows are best with the values tuned for such a sensor "
                "(heavecomp tune --profile noisy-sensor, on A and B + noise unloaded and A + noise loaded; "
                "run --controller best --tuned noisy-sensor). The 'm cable' rows hang the default 903 kg payload on "
                "an elastic cable (CBV on) and score the payload's motion in the earth's frame; best damps its "
                "bounce from the cable tension and takes the cable or short-cable profile (docs/tuning.md)."
            ],
        ),
        Experiment(
            "table-4.4",
            "Sine tracking, 2 rev peak: MPC vs PID",
            "Table 4.4 (testbed), Fig. 4.11",
            _t44_runs,
            _t44_rows,
            misses={r"MPC [\d.]+ Hz$": SINE_SPEED},
            figure="sines",
            quick=True,
        ),
        Experiment(
            "fig-4.10",
            f"Step responses: P, PD and PID (Kp = 8), overshoot of a {abs(STEP_REV):g} rev step "
            f"{'down' if STEP_REV < 0 else 'up'}wards",
            "§4.3.5, Fig. 4.10, Table 4.3 (testbed)",
            _step_runs,
            _step_rows,
            figure="steps",
            calibration={
                r"(P|PD) overshoot": "the testbed's loop latency (30 ms, TESTBED_LATENCY_S) is fitted on these two: "
                "without it heavecomp's P overshoots 0.34 × and its PD 0.03 × the testbed's. It is in the closed "
                "loop only: the same lag in the valve's path would have shown in ch. 3's open-loop step fit "
                "(docs/analysis/step_response.py)"
            },
            misses={r"PID overshoot": STEP_HEIGHT},
            notes=[
                "The testbed's runs (every closed-loop run on the identified plant) have a 30 ms loop latency "
                "between each sample and its valve command, identified from the P and PD overshoots here; the "
                "PID's overshoot, not fitted, validates it (1.38 × the testbed's without it). "
                "The PID's ±3 V is the output range of LabVIEW's PID VI, whose integral sum correction is its "
                "anti-windup (docs/theory.md): with the integral alone clamped the PID overshoots this step "
                "fifteen times as far as the testbed's did, where the testbed's PID overshot less than its PD "
                "(docs/analysis/step_response.py). Table 4.3's "
                "integrals of the error (−1.237, −1.176, −1.042) are not compared: they scale with the step and "
                "the span integrated, which the thesis does not give. Their sign, with e = SP − PV (eq. 4.15), "
                "says the step was downwards, as it is run here."
            ],
        ),
        Experiment(
            "table-4.1",
            "MPC weights Q, R (0.1 Hz sine, Np = 10, Nc = 1)",
            "Table 4.1 (testbed)",
            _t41_runs,
            _t41_rows,
            figure="weights",
            calibration={
                r"Q = [\d.]+, R = [\d.]+$": "two numbers are fitted on this table: the ¼ on R, when R weighs "
                "the input u (heavecomp's thesis-tables weighting), and the identified plant's negative-side "
                "speed ratio 0.92, which sets the floor the error falls to at small R"
            },
            notes=[
                "Eq. 4.1 as written (R on Δu; the 'as written' rows) is insensitive to R at Q = 10: the sine needs "
                "Δu ≤ 0.035 V per step, so R costs little beside tracking. The thesis's error grows in proportion "
                "to R/Q, the lag it describes (§4.3.3) and that only a weight on the input itself makes. With R "
                "on u, ×¼, the table's shape is reproduced. At small R the error falls to a floor set by the "
                "MPC's lag while the motor turns downwards, on the negative side the thesis found slower "
                "(§4.4.1): with the identified plant's speed ratio there at 0.85 the floor was 0.03 rev, twice "
                "the testbed's 0.0158, and the valve's play cannot lower it. The ¼ and the ratio (0.92) are "
                "fitted here, so these rows calibrate both, and every other MPC row of the ledger validates "
                "them (docs/analysis/mpc_weights.md)."
            ],
        ),
        Experiment(
            "table-4.2",
            "MPC horizons × preview (optimal = exact, heave = the thesis's predictor) × Benchmark/A/B",
            "Table 4.2 (testbed)",
            _t42_runs,
            _t42_rows,
            misses={
                r"Np \d+, Nc (3|5|10),": LATER_FREE_INPUTS,
                r"Np \d+, Nc 1, benchmark, heave": BENCHMARK_REALISATION,
                r"Np \d+, Nc 1, b, heave": ASSUMED_ADDED_SINE,
                r"Np \d+, Nc 1, a, optimal": "Not known, but A is where the testbed stands out: relative to the "
                "set-point's speed its exact-preview error at (5, 1) is 0.036 s of the speed's std on A, against "
                "0.029–0.032 s on the Benchmark, B and Table 4.4's 0.1 Hz sine, where heavecomp's is 0.026–0.027 s on "
                "all four (docs/analysis/error_per_speed.py). A's realisation moves these rows too (2–7 of A's 14 "
                "within ±25 % over 12 seeds that meet Table 3.1; docs/analysis/case_a_realisations.py); nothing was "
                "fitted to them",
            },
            notes=[
                "'heave' previews the thesis's predictor (§4.2: the FFT of the first 120 s, 3 modes, the observer "
                f"of eq. 4.9), as the thesis ran it; the '{AR_LABEL}' rows are heavecomp's own, with no thesis value."
            ],
        ),
        Experiment(
            "test-cases",
            "Test cases: MPC (the thesis's predictor as preview) vs PID",
            "Figs. 4.12–4.15 (testbed)",
            _cases_runs,
            _cases_rows,
            misses={"MPC benchmark": BENCHMARK_REALISATION},
            figure="cases",
            quick=True,
            notes=[
                "The cases are reconstructions calibrated on the PID (docs/scenarios.md): the PID rows match by "
                "construction."
            ],
            calibration={
                "PID": "each case's amplitude is bisected until this PID's error equals the testbed's, on the "
                "identified plant with the testbed's loop latency (docs/scenarios.md)"
            },
        ),
        Experiment(
            "noise",
            "Test cases A and B with 20 Hz, 0.05 m peak noise",
            "Figs. 4.17–4.18, §4.4.3 (testbed)",
            _noise_runs,
            _noise_rows,
            figure="bars",
        ),
        Experiment(
            "mpc-integral",
            "The MPC with the parallel integral term the thesis proposes (unloaded, identified plant)",
            "§5.5.1, §6.3",
            _mpci_runs,
            _mpci_rows,
            in_ledger=False,  # its thesis numbers are Table 4.4's and the test cases'
            figure="bars",
            notes=[
                "The thesis proposes the term for the loaded winch (motor leakage) and gives no result; on the "
                "unloaded identified plant it removes the bias the asymmetric valve leaves (Ki = 10 V/(rev·s), "
                "assumed). The loaded comparison is in ch5-loaded."
            ],
        ),
        Experiment(
            "prediction",
            "Heave prediction 0.25 s ahead on Test Case A, clean and with 20 Hz, 0.05 m noise",
            "Figs. 4.9, 4.19, §4.4.3",
            lambda quick: [],
            lambda m: [],
            compute=_prediction_rows,
            calibration={
                "thesis": "the thesis does not say how many modes its predictor used: 3 is the number that "
                "reproduces these errors (1, 2, 3, 4 modes give 0.0082, 0.0086, 0.0120, 0.0148 rev clean)"
            },
            notes=[
                "The thesis's metric, its 'average error' (§4.3.4) as the mean |error|, on its span (from 10 s "
                "after the predictor starts, once its observer has converged, to 240 s), scored against the "
                "clean record. The thesis predictor (3 modes) identifies its modes on the first 120 s and runs "
                "its observer over them before predicting, as the thesis's offline processing did. The thesis "
                "calls the growth with noise 'approximately a factor of 8'; its own numbers give "
                "(0.0120 + 0.06417) / 0.0120 = 6.3. The AR is far better on the clean record but follows the "
                "noise (its anchors are raw samples): with noise its error is near the noise's own."
            ],
        ),
        Experiment(
            "fig-4.20",
            "MPC robustness to the model corner frequency (×0.1 … ×10)",
            "Fig. 4.20, §4.5",
            _f420_runs,
            _f420_rows,
            misses={
                r".*error increase at ×0.1": CORNER_LAG,
                r"c: (lowest|highest) error|c: spread": "With the exact preview heavecomp's MPC tracks C better than "
                "the testbed over the whole ×0.6–1.4 range (0.54–0.68 ×), and nearly as well at every corner: the "
                "testbed's loop latency lowers C's error, most at the small corners (×0.6: 0.0392 → 0.0302 rev; ×1.4: "
                "0.0311 → 0.0289), so the spread is 5 % with it, 26 % without it, against the testbed's 31 % "
                "(docs/analysis/corner_scale.py)",
            },
            notes=[
                "The thesis gives the errors over ×0.6–1.4 once, for its 'Test Case D' (4.234e-2 to 5.570e-2 "
                "rev, a 31 % spread, §4.5). That is Test Case C: the 74 % MPC-to-PID difference it quotes for "
                "it is C's (0.1528 / 0.08765). Those errors are about half of C's 0.0877 with the predicted "
                "preview (§4.4.2), so the figure's runs did not preview the predictor; heavecomp runs them "
                "with the exact future set-point, like Table 4.2's 'optimal' column. The other cases' "
                "spreads have no thesis number."
            ],
        ),
        *OPERATION,
    ]
}  # fmt: skip
