"""``granflow validate``: the validation report's results and figures from reduced data."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from granular_cg.cli.main import Command
from granular_cg.cli.summary import emit, json_flag, quiet_flag


@click.command("validate", cls=Command, short_help="Regenerate the validation report.",
               context_settings={"show_default": True})
@click.argument("directory", type=click.Path(exists=True, file_okay=False), default="validation")
@click.option("--check", is_flag=True,
              help="Also compare with the results.json already there; exit 1 if they differ "
                   "beyond rounding (results.json is then left as it was).")
@json_flag
@quiet_flag
def validate(directory: str, check: bool, as_json: bool, quiet: bool) -> None:
    """Regenerate DIRECTORY/results.json, results.md and figures/ from DIRECTORY/data.

    The data are the reduced results of the validation campaign (workflows/thesis); no DEM
    runs. Each experiment gets its value, uncertainty (block averages or seeds) and verdict
    against the thesis (docs/validation.md).

    \b
    Example:
        granflow validate validation --check
    """
    from granular_cg.io.output import write_text
    from granular_cg.validation import results
    from granular_cg.validation.campaign import Campaign
    from granular_cg.validation.experiments import TABLE_5_1, run_all
    from granular_cg.validation.figures import draw_all
    from granular_cg.validation.profiles import write_table_profiles

    root = Path(directory)
    campaign = Campaign(root)
    entries = run_all(campaign)
    target = root / "results.json"
    if check and target.is_file():
        diff = results.differences(results.document(entries), results.load(target))
        if diff:
            click.echo(f"{target}: the regenerated results differ from the committed ones:",
                       err=True)
            for line in diff:
                click.echo(f"  {line}", err=True)
            sys.exit(1)
    results.write(entries, target)
    write_text(root / "results.md", results.markdown(entries, campaign))
    write_table_profiles(campaign, TABLE_5_1)
    figures = draw_all(campaign, entries, root / "figures")
    counts = {v: sum(e.verdict == v for e in entries.values())
              for v in ("agrees", "differs", "no thesis value")}
    emit({"output": str(target), "experiments": len(entries), "runs": len(campaign.runs),
          "verdicts": counts, "figures": list(figures)},
         f"{target}: {len(entries)} experiments from {len(campaign.runs)} runs "
         f"({', '.join(f'{n} {v}' for v, n in counts.items())}); figures: "
         f"{', '.join(figures) or 'none'}", as_json=as_json, quiet=quiet)
