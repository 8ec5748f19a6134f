"""`make docs`: the README and docs/*.md rendered from their templates with
the numbers of figures/*.json, and the notebooks rendered to HTML.

    python -m workflow.docs [--check] [--no-notebooks]     (FIGURES, RUNS from the environment)

Templates are docs/templates/*.md.j2 (Jinja2); README.md.j2 renders to
README.md at the top, every other one to docs/NAME.md. A template reads
numbers only from the figures' JSON (`fig.NAME...`, from $FIGURES, default
figures/) and the decks' defaults (`deck("settle", "e")`, workflow.schema),
never types them, and only formats them: a quoted result is a build output.
Rendering is idempotent. A page that cannot be rendered from the JSON there
is (a figure not built) fails the whole run, naming the template and what
it lacks, and nothing is written. With --check, nothing is written; the exit
status is 1 if a rendered page differs from the one on disk
(tests/test_docs.py runs this), naming it.

The notebooks (notebooks/*.py, jupytext percent format) are executed on
the runs of the default build (in $RUNS, default runs/) and rendered to
docs/notebooks/NAME.html (nbconvert), so that a reader sees their plots
without running anything; a notebook that fails (its runs missing) is
named, its old page removed (it would be stale), and the exit status is 1.
"""
from __future__ import annotations

import argparse
import difflib
import json
import math
import os
import sys
from pathlib import Path

import jinja2

from analysis.beverloo import paired_differences as beverloo_paired_differences
from analysis.beverloo import rate_ratios as beverloo_rate_ratios
from analysis.figure_shift import pairs_below, setting_pairs
from analysis.figure_shift import shifts as figure_shifts
from analysis.results import coverage_factor
from workflow import figures, probes, schema
from workflow import run

REPO = Path(__file__).resolve().parent.parent
TEMPLATES = REPO / "docs" / "templates"
NOTEBOOKS = REPO / "notebooks"


class DocsError(Exception):
    """A page that cannot be made from the data there is."""


def figures_dir() -> Path:
    return Path(os.environ.get("FIGURES") or REPO / "figures")


def load_figures(root: Path | None = None) -> dict:
    """{stem: JSON} of every FIGURES/*.json (variants as stem/variant)."""
    root = root or figures_dir()
    out = {}
    for path in sorted(root.rglob("*.json")):
        key = str(path.relative_to(root))[:-len(".json")]
        try:
            out[key] = json.loads(path.read_text())
        except json.JSONDecodeError as err:
            raise DocsError(f"{path}: not whole JSON ({err.msg}); rebuild it") from None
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


def refusals() -> list[tuple[str, str]]:
    """(input, message) of every probe (workflow/probes.py), as the code
    answers now: the page holds the messages the tests check, the checkout's
    path written CHECKOUT so that the page is the same in every clone."""
    return [(p.label, probes.answer(p).replace(str(REPO), "CHECKOUT").replace("|", "\\|"))
            for p in probes.PROBES]


def deck_guards() -> list[tuple[str, str]]:
    """(deck file, message) of every GUARD FAILED a deck can print."""
    import re
    out = []
    for path in sorted((REPO / "decks").rglob("*.in")):
        for m in re.finditer(r"GUARD FAILED: ([^'\"]+)", path.read_text()):
            out.append((str(path.relative_to(REPO)), m.group(1).strip().replace("|", "\\|")))
    return out


def t95(n: int) -> float:
    """The factor on a standard error over n runs that gives a two-sided
    95% interval (Student's t on n - 1 degrees of freedom)."""
    return coverage_factor(0.95, n - 1) if n > 1 else float("inf")


def z95() -> float:
    """The factor on a standard error that gives a two-sided 95% interval
    of a normal variate (an error from many samples, such as a run's
    blocks)."""
    return coverage_factor(0.95)


def environment(fig: dict | None = None) -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                             trim_blocks=True, lstrip_blocks=True)
    env.filters.update(n=number, pct=percent, spct=signed_percent)
    env.globals.update(fig=load_figures() if fig is None else fig, deck=deck,
                       figures=figures, schema=schema, math=math, refusals=refusals,
                       deck_guards=deck_guards, overlap_slack=run.OVERLAP_SLACK, t95=t95,
                       z95=z95(), beverloo_rate_ratios=beverloo_rate_ratios,
                       beverloo_paired_differences=beverloo_paired_differences,
                       figure_shifts=figure_shifts, setting_pairs=setting_pairs,
                       pairs_below=pairs_below)
    return env


def rendered(fig: dict | None = None) -> dict[Path, str]:
    """{target: text} of every page; DocsError naming the template and
    what it lacks when one cannot be rendered from `fig` (default: the
    figures' JSON)."""
    env = environment(fig)
    out = {}
    for tpl in sorted(TEMPLATES.glob("*.md.j2")):
        name = tpl.name.removesuffix(".j2")
        target = REPO / name if name == "README.md" else REPO / "docs" / name
        try:
            out[target] = env.get_template(tpl.name).render()
        except jinja2.TemplateError as err:
            raise DocsError(f"docs/templates/{tpl.name} cannot be rendered from the "
                            f"figures in {figures_dir()}: {err.message}; build the "
                            "figure it reads (make figures, make all)") from None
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
        target = out_dir / path.with_suffix(".html").name
        try:
            NotebookClient(nb, timeout=600, kernel_name="python3",
                           resources={"metadata": {"path": str(REPO)}}).execute()
        except CellExecutionError as err:
            failed.append(f"{path.name}: {str(err).strip().splitlines()[-1]}")
            target.unlink(missing_ok=True)      # a page of old runs would be stale
            continue
        body, _ = HTMLExporter().from_notebook_node(nb)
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
    try:
        pages = rendered()
    except DocsError as err:
        print(f"docs: {err}", file=sys.stderr)
        return 1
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
        failed = render_notebooks()
        for line in failed:
            print(f"docs: notebook not rendered, its page removed (make figures makes its "
                  f"runs in {os.environ.get('RUNS') or 'runs'}): {line}", file=sys.stderr)
        return 1 if failed else 0
    return 0


def guarded_main() -> int:
    """main, with a bug's traceback kept in docs/.docs-error.log instead of
    shown: the user gets one line."""
    try:
        return main()
    except Exception as err:    # a bug: kept, not shown
        import traceback
        log = REPO / "docs" / ".docs-error.log"
        log.write_text(traceback.format_exc())
        print(f"docs: failed ({type(err).__name__}: {err}); traceback in {log}",
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(guarded_main())
