"""Python overlays, never restates: every default the CLI's help shows is Rust's resolved value, the
three scenario commands take their options from one table, and the modules that build scenarios
hold no copy of a Rust default."""

import re
from pathlib import Path

import pytest
import typer.main
from heavecomp import _core
from heavecomp.cli import app
from heavecomp.cli_options import OPTIONS, resolved_default

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "heavecomp"


def _params(*command: str) -> dict[str, object]:
    cmd = typer.main.get_command(app)
    for name in command:
        cmd = cmd.commands[name]
    return {p.name: p for p in cmd.params}


def test_the_help_defaults_are_rusts_resolved_values():
    params = _params("run")
    checked = 0
    for o in OPTIONS:
        if o.default is None:
            continue
        help_text = params[o.name].help
        shown = re.search(r"\[default: ([^\]]+)\]", help_text).group(1)
        value = resolved_default(*o.default)
        expected = {True: "yes", False: "no"}.get(value, value) if isinstance(value, bool) else value
        if isinstance(expected, float) and expected.is_integer():
            expected = int(expected)
        assert shown == str(expected), (o.flag, shown, value)
        checked += 1
    assert checked >= 15


def test_run_rt_config_and_scenario_export_share_the_table():
    run, rt, export = _params("run"), _params("rt-config"), _params("scenario", "export")
    table = {o.name for o in OPTIONS}
    assert table <= set(run) and table <= set(rt)
    reference = {o.name for o in OPTIONS if o.group in ("reference", "kind")}
    assert reference <= set(export)
    for name in table & set(export):
        assert export[name].help == run[name].help == rt[name].help, name


# distinctive Rust defaults (and the numbers they are built from): the identified model's corner and
# gain (eq. 3.3/4.16), the deadband corrections (§4.3.1, §3.4) and the hydraulic plant's, the
# encoder's counts, the drum
RUST_DEFAULTS = ("23.78", "26.6167", "1.1193", "5.34", "7.14", "5.37", "7.125", "5.286", "7.145", "57600",
                 "57_600", "0.4064")  # fmt: skip
BUILDERS = ("api.py", "cli.py", "cli_options.py", "tune.py", "tuned.py", "identify.py", "rtconfig.py", "units.py",
            "io.py")  # fmt: skip


@pytest.mark.parametrize("module", BUILDERS)
def test_no_module_that_builds_scenarios_copies_a_rust_default(module):
    code = "\n".join(
        line.split("#")[0] for line in (PACKAGE / module).read_text().splitlines()
    )  # comments may cite the thesis
    found = [v for v in RUST_DEFAULTS if re.search(rf"(?<![\w.]){re.escape(v)}(?![\w])", code)]
    assert not found, f"{module} restates {found}: read them from Rust (heavecomp._core.resolve_scenario)"


def test_the_units_are_the_cores():
    from heavecomp import units

    assert units.M_PER_REV == _core.M_PER_REV and units.DRUM_DIAMETER_M == _core.DRUM_DIAMETER_M
