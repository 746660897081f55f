"""Rendering engine decks from the templates in ``inputs/<engine>/``.

Templates are plain engine input files with ``@{name}`` placeholders (``$`` is the
engines' own variable syntax, so it stays untouched). They are looked up in

1. the directory named by ``$GRANFLOW_INPUTS``, if set;
2. ``inputs/`` beside the package (a source checkout or an editable install);
3. ``granular_cg/templates/`` inside the installed package (a regular wheel).
"""

from __future__ import annotations

import os
import string
from pathlib import Path

from granular_cg.errors import GranflowError

_PACKAGE_DIR = Path(__file__).resolve().parent.parent


class DeckTemplate(string.Template):
    """``string.Template`` with ``@`` as the delimiter: ``@{name}``."""

    delimiter = "@"


def template_dirs() -> list[Path]:
    """Candidate template roots, in lookup order."""
    dirs = []
    env = os.environ.get("GRANFLOW_INPUTS")
    if env:
        dirs.append(Path(env))
    dirs.append(_PACKAGE_DIR.parent / "inputs")
    dirs.append(_PACKAGE_DIR / "templates")
    return dirs


def find_template(engine: str, name: str) -> Path:
    """Path of template ``name`` for ``engine``; a clear error if none is found."""
    tried = []
    for root in template_dirs():
        candidate = root / engine / name
        if candidate.is_file():
            return candidate
        tried.append(str(candidate))
    raise GranflowError(f"deck template not found; looked in {', '.join(tried)}",
                        where=f"{engine}/{name}")


def format_value(value: object) -> str:
    """Numbers at full precision (repr of a float round-trips), everything else as str."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def render(engine: str, name: str, context: dict[str, object]) -> str:
    """Fill template ``name`` of ``engine`` with ``context``; missing keys are an error."""
    path = find_template(engine, name)
    text = DeckTemplate(path.read_text())
    try:
        return text.substitute({k: format_value(v) for k, v in context.items()})
    except KeyError as exc:  # a template needs a value the engine did not provide
        raise GranflowError(f"template needs a value for {exc.args[0]!r}",
                            path=str(path)) from None
