"""How far a figure's seed ensembles move when a setting changes.

A figure JSON holds ensembles: dicts with `n_seeds` and, per quantity,
`KEY_seeds` (the values of its seeds, analysis.results.ensemble). The same
figure built with another setting (a variant) holds the same ensembles at
the same places. `shifts` compares each quantity of each ensemble with at
least two seeds on both sides: the variant's mean minus the default's, its
Welch interval (analysis.results.unpaired_difference: the seeds' runs
differ only in their random start, and two settings' runs of one seed
decorrelate, so they are not paired), and whether it is resolved, at each
interval's own level and at the family's (Bonferroni over every quantity
compared). Units are the quantities' own; `relative` is the shift over the
default's mean.
"""
from __future__ import annotations

from analysis.results import unpaired_difference

SEEDS = "_seeds"


def ensembles(tree, where: str = "") -> list[tuple[str, dict]]:
    """(path, ensemble) of every dict in a figure JSON that has `n_seeds`,
    in document order; a path joins dict keys with "/" and list indices as
    [i]."""
    found = []
    if isinstance(tree, dict):
        if "n_seeds" in tree:
            found.append((where, tree))
        for key, value in tree.items():
            found += ensembles(value, f"{where}/{key}" if where else str(key))
    elif isinstance(tree, list):
        for i, value in enumerate(tree):
            found += ensembles(value, f"{where}[{i}]")
    return found


def shifts(default: dict, variant: dict, level: float = 0.95) -> dict:
    """Every quantity of every ensemble that both figures hold with at
    least two seeds: {"rows": [{path, quantity, n, default, variant,
    difference, interval, relative, relative_interval, resolved,
    resolved_familywise}], "compared": m, "resolved": count at `level`,
    "resolved_familywise": count at 1 - (1 - level) / m, "single_seed":
    ensembles left out for one seed on a side, "level": level}. A path
    held by one figure only raises ValueError (the two were not built from
    the same plan)."""
    mine = dict(ensembles(default))
    theirs = dict(ensembles(variant))
    if set(mine) != set(theirs):
        odd = sorted(set(mine) ^ set(theirs))
        raise ValueError(f"the figures hold different ensembles ({odd[0]} is in one only): "
                         "they were not built from the same plan")
    pairs, single = [], []
    for path, ens in mine.items():
        other = theirs[path]
        if min(ens["n_seeds"], other["n_seeds"]) < 2:
            single.append(path)
            continue
        for key in ens:
            if key.endswith(SEEDS) and key != "n_seeds" and key in other:
                pairs.append((path, key[:-len(SEEDS)], ens[key], other[key]))
    m = len(pairs)
    family = 1.0 - (1.0 - level) / m if m else level
    rows = []
    for path, quantity, a, b in pairs:
        d = unpaired_difference(a, b, level)
        wide = unpaired_difference(a, b, family)
        rows.append({"path": path, "quantity": quantity, "n": d["n"],
                     "default": float(sum(a) / len(a)), "variant": float(sum(b) / len(b)),
                     "difference": d["difference"], "interval": d["interval"],
                     "relative": d["relative"], "relative_interval": d["relative_interval"],
                     "resolved": d["resolved"], "resolved_familywise": wide["resolved"]})
    return {"rows": rows, "compared": m, "level": level,
            "resolved": sum(r["resolved"] for r in rows),
            "resolved_familywise": sum(r["resolved_familywise"] for r in rows),
            "single_seed": single}
