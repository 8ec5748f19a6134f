"""`make docs`: the README and docs/*.md rendered from their templates with
the numbers of figures/*.json, and the notebooks rendered to HTML.

    python -m scripts.docs [--check] [--no-notebooks]

Templates are docs/templates/*.md.j2 (Jinja2); README.md.j2 renders to
README.md at the top, every other one to docs/NAME.md. A template reads
numbers only from the figures' JSON (`fig.NAME...`) and the decks'
defaults (`deck("settle", "e")`, workflow.schema), never types them: a
quoted result is a build output. Rendering is idempotent. With --check,
nothing is written; the exit status is 1 if a rendered page differs from
the one on disk (tests/test_docs.py runs this), naming it.

The notebooks (notebooks/*.py, jupytext percent format) are executed on
the runs of the default build and rendered to docs/notebooks/NAME.html
(nbconvert), so that a reader sees their plots without running anything;
a notebook that fails (its runs missing) is named and left as it was.
"""
from __future__ import annotations

import argparse
import difflib
import json
import math
import sys
from pathlib import Path

import jinja2

from workflow import figures, schema

REPO = Path(__file__).resolve().parent.parent
TEMPLATES = REPO / "docs" / "templates"
NOTEBOOKS = REPO / "notebooks"
FIGURES = REPO / "figures"


def load_figures() -> dict:
    """{stem: JSON} of every figures/*.json (variants as stem/variant)."""
    out = {}
    for path in sorted(FIGURES.rglob("*.json")):
        key = str(path.relative_to(FIGURES).with_suffix(""))
        out[key] = json.loads(path.read_text())
    return out


def number(x, digits: int = 3) -> str:
    """A number with `digits` significant digits (no trailing zeros beyond
    them; integers stay whole)."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if isinstance(x, int) or (isinstance(x, float) and x.is_integer() and abs(x) >= 10):
        return f"{int(round(x))}"
    return f"{x:.{digits}g}"


def percent(x, digits: int = 2) -> str:
    return "–" if x is None else f"{100 * x:.{digits}g}%"


def signed_percent(x, digits: int = 2) -> str:
    """A relative difference with its sign: +7.8%, −1.2%."""
    if x is None:
        return "–"
    text = f"{100 * abs(x):.{digits}g}%"
    return ("+" if x >= 0 else "−") + text


def deck(scene: str, name: str) -> str:
    """A deck input's default, as the deck states it."""
    return schema.specs(scene)[name].default


# the refusals docs/refusals.md lists: (what a user gives, the call that
# checks it); each is run when the page is made, so the page holds the
# messages the code gives now
REFUSAL_PROBES = (
    ("make fig6 HOLES=abc", ("build", ["fig6"], "HOLES=abc")),
    ("make fig6 HOLES=1", ("build", ["fig6"], "HOLES=1")),
    ("make fig3 PD=2", ("build", ["fig3"], "PD=2")),
    ("make settle G=-40", ("build", ["settle"], "G=-40")),
    ("make settle SIDE=0", ("build", ["settle"], "SIDE=0")),
    ("make settle SEED=abc", ("build", ["settle"], "SEED=abc")),
    ("make fig6 E=ten", ("build", ["fig6"], "E=ten")),
    ("make fig6 restitution=0.5", ("build", ["fig6"], "restitution=0.5")),
    ("make fig1 HOLES=8", ("build", ["fig1"], "HOLES=8")),
    ("make fig6 ENGINE=gromacs", ("build", ["fig6"], "ENGINE=gromacs")),
    ("make fig6 ENGINE=liggghts bed.seed=12", ("build", ["fig6"], "ENGINE=liggghts bed.seed=12")),
    ("make run RUN=hopper/a~7_D~0.02", ("run", "hopper/a~7_D~0.02")),
    ("make run RUN=settle/e~0.95", ("run", "settle/e~0.95")),
    ("run.py decks/settle.in R -v restitution 0.5", ("deck", "settle.in", {"restitution": "0.5"})),
    ("run.py decks/settle.in R -v engine liggghts", ("deck", "settle.in", {"engine": "liggghts"})),
    ("run.py decks/settle.in R -v dt 0.001", ("deck", "settle.in", {"dt": "0.001"})),
    ("run.py decks/settle.in R -v e ten", ("deck", "settle.in", {"e": "ten"})),
    ("run.py decks/settle.in R -v seed -5", ("deck", "settle.in", {"seed": "-5"})),
    ("run.py decks/hopper.in R -v a 1", ("deck", "hopper.in", {"a": "1"})),
    ("run.py decks/hopper.in R -v bed nowhere.data", ("deck", "hopper.in", {"bed": "nowhere.data"})),
)


def refusals() -> list[tuple[str, str]]:
    """(input, message) of every probe above, as the code answers now."""
    from scripts import run as runner
    from workflow import build
    out = []
    for label, probe in REFUSAL_PROBES:
        try:
            if probe[0] == "build":
                build.figure_targets(probe[1], build.settings_from(probe[2], None), "figures")
            elif probe[0] == "run":
                build.run_target(probe[1], {})
            else:
                runner.check_variables(runner.DECKS / probe[1], "lammps", probe[2])
            message = "(accepted)"
        except (figures.SettingError, schema.ParameterError, runner.RunError) as err:
            message = str(err)
        out.append((label, message.replace(str(REPO) + "/", "").replace("|", "\\|")))
    return out


def deck_guards() -> list[tuple[str, str]]:
    """(deck file, message) of every GUARD FAILED a deck can print."""
    import re
    out = []
    for path in sorted((REPO / "decks").rglob("*.in")):
        for m in re.finditer(r"GUARD FAILED: ([^'\"]+)", path.read_text()):
            out.append((str(path.relative_to(REPO)), m.group(1).strip().replace("|", "\\|")))
    return out


def environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                             trim_blocks=True, lstrip_blocks=True)
    env.filters.update(n=number, pct=percent, spct=signed_percent)
    env.globals.update(fig=load_figures(), deck=deck, figures=figures, schema=schema,
                       math=math, refusals=refusals, deck_guards=deck_guards)
    return env


def rendered() -> dict[Path, str]:
    env = environment()
    out = {}
    for tpl in sorted(TEMPLATES.glob("*.md.j2")):
        name = tpl.name.removesuffix(".j2")
        target = REPO / name if name == "README.md" else REPO / "docs" / name
        out[target] = env.get_template(tpl.name).render()
    return out


def render_notebooks() -> list[str]:
    """Execute and render each notebook to docs/notebooks/NAME.html; return
    the ones that failed (their default runs missing, say), each with the
    last line of its error."""
    import jupytext
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError
    from nbconvert import HTMLExporter

    failed = []
    out_dir = REPO / "docs" / "notebooks"
    out_dir.mkdir(parents=True, exist_ok=True)
    for path in sorted(NOTEBOOKS.glob("*.py")):
        nb = jupytext.read(path)
        try:
            NotebookClient(nb, timeout=600, kernel_name="python3",
                           resources={"metadata": {"path": str(REPO)}}).execute()
        except CellExecutionError as err:
            failed.append(f"{path.name}: {str(err).strip().splitlines()[-1]}")
            continue
        body, _ = HTMLExporter().from_notebook_node(nb)
        target = out_dir / path.with_suffix(".html").name
        tmp = target.with_name(f".{target.name}.tmp")
        tmp.write_text(body)
        tmp.replace(target)
    return failed


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="write nothing; fail if a page is not what the JSON renders")
    parser.add_argument("--no-notebooks", action="store_true")
    args = parser.parse_args(argv)
    pages = rendered()
    stale = []
    for target, text in pages.items():
        old = target.read_text() if target.exists() else ""
        if old == text:
            continue
        if args.check:
            diff = difflib.unified_diff(old.splitlines(), text.splitlines(), str(target),
                                        "rendered", lineterm="", n=0)
            stale.append("\n".join(list(diff)[:12]))
        else:
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(text)
            print(f"docs: wrote {target.relative_to(REPO)}")
    if args.check:
        if stale:
            print("docs: pages that disagree with figures/*.json (make docs):\n"
                  + "\n".join(stale), file=sys.stderr)
            return 1
        print(f"docs: {len(pages)} pages agree with figures/*.json")
        return 0
    if not args.no_notebooks:
        for line in render_notebooks():
            print(f"docs: notebook not rendered (make figures makes its runs): {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
