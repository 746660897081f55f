"""The one numeric option type (cli/options.py: Number): finite, in range, the unit named,
exit 2 before any work."""

from __future__ import annotations

from pathlib import Path

import click
import pytest
from test_cli_manners import CG, invoke, write_run

from granular_cg.cli import options as opts


def test_a_number_is_finite_in_range_and_names_its_unit():
    t = opts.Number("time, in t = sqrt(d/g)", low=0, low_open=True)
    assert t.convert("2.5", None, None) == 2.5 and t.convert(3, None, None) == 3.0
    for bad, shown in (("inf", "got inf"), ("nan", "got nan"), ("0", "got 0"),
                       ("-1", "got -1"), ("abc", "got 'abc'")):
        with pytest.raises(click.BadParameter) as err:
            t.convert(bad, None, None)
        assert f"expected a finite number > 0 (time, in t = sqrt(d/g)), {shown}" in str(
            err.value)
    assert opts.COUNT.convert("4", None, None) == 4
    with pytest.raises(click.BadParameter, match="a whole number >= 1"):
        opts.COUNT.convert("2.5", None, None)
    assert opts.WIDTHS.convert("0.1, 0.2,0.4", None, None) == (0.1, 0.2, 0.4)
    with pytest.raises(click.BadParameter, match="got inf"):
        opts.WIDTHS.convert("0.1,inf", None, None)
    with pytest.raises(click.BadParameter, match=r"< 90 \(degrees\), got 95"):
        opts.INCLINATION.convert("95", None, None)


# each: a command line (RUN: a three-snapshot run) and the option its message names
REFUSED = [
    (["coarse-grain", "RUN", *CG, "--w", "inf"], "--w"),
    (["coarse-grain", "RUN", *CG, "--w", "0.3,nan"], "--w"),
    (["coarse-grain", "RUN", *CG, "--wt", "inf"], "--wt"),
    (["coarse-grain", "RUN", *CG, "--cutoff", "inf"], "--cutoff"),
    (["coarse-grain", "RUN", *CG, "--phase-period", "1", "--phase-bins", "0"], "--phase-bins"),
    (["coarse-grain", "RUN", *CG, "--n", "0"], "--n"),
    (["export", "FIELDS", "--w", "inf"], "--w"),
    (["fit-closure", "segregation", "FIELDS", "--theta", "95"], "--theta"),
    (["steadiness", "DIR", "--window", "9", "1"], "--window"),
    (["run-chute", "--dry-run", "--out", "NEW", "--t-end", "inf"], "--t-end"),
    (["run-chute", "--dry-run", "--out", "NEW", "--length", "inf"], "--length"),
    (["run-chute", "--dry-run", "--out", "NEW", "--dump-every", "inf"], "--dump-every"),
    (["run-chute", "--dry-run", "--out", "NEW", "--restart-every", "inf"], "--restart-every"),
    (["run-chute", "--dry-run", "--out", "NEW", "--dt-factor", "inf"], "--dt-factor"),
    (["run-chute", "--dry-run", "--out", "NEW", "--size-ratio", "inf"], "--size-ratio"),
    (["run-chute", "--dry-run", "--out", "NEW", "--kt-ratio", "inf"], "--kt-ratio"),
    (["run-chute", "--dry-run", "--out", "NEW", "--theta", "95"], "--theta"),
    (["run-vibrated", "--dry-run", "-o", "NEW", "--gamma", "3", "--frequency", "0.3",
      "--t-end", "inf"], "--t-end"),
]


@pytest.mark.parametrize("args, option", REFUSED, ids=[" ".join(a[:1] + a[-2:])
                                                      for a, _ in REFUSED])
def test_nonsense_numbers_exit_2_naming_the_option_before_any_work(tmp_path, args, option):
    run = write_run(tmp_path / "run", 3)[0].parent
    (tmp_path / "f.nc").write_bytes(b"")  # never opened: the option is refused first
    names = {"RUN": str(run / "dump.*"), "FIELDS": str(tmp_path / "f.nc"), "DIR": str(run),
             "NEW": str(tmp_path / "new")}
    res = invoke(*[names.get(a, a) for a in args],
                 *([] if args[0].startswith("run-") else ["-o", str(tmp_path / "out.nc")]))
    assert res.exit_code == 2, res.output
    assert f"Invalid value for '{option}'" in res.output and "expected" in res.output
    assert "Traceback" not in res.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.nc", "run"]


def test_a_width_scan_still_parses(tmp_path):
    run = write_run(tmp_path / "run", 3)[0].parent
    res = invoke("coarse-grain", str(run / "dump.*"), *CG, "--n", "5", "--w", "0.3,0.5",
                 "-o", str(tmp_path / "o.nc"))
    assert res.exit_code == 0, res.output
    assert Path(tmp_path / "o.nc").is_file()
