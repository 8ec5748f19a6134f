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

from analysis.results import mean_interval, unpaired_difference

SEEDS = "_seeds"


def ensembles(tree, keys: tuple = ()) -> list[tuple[tuple, dict]]:
    """(keys, ensemble) of every dict in a figure JSON that has `n_seeds`,
    in document order; keys are the dict keys and list indices that lead
    to it from the top (path_name spells them)."""
    found = []
    if isinstance(tree, dict):
        if "n_seeds" in tree:
            found.append((keys, tree))
        for key, value in tree.items():
            found += ensembles(value, keys + (key,))
    elif isinstance(tree, list):
        for i, value in enumerate(tree):
            found += ensembles(value, keys + (i,))
    return found


def path_name(keys: tuple) -> str:
    """keys as a path: dict keys joined by "/", list indices as [i]."""
    out = ""
    for k in keys:
        out += f"[{k}]" if isinstance(k, int) else (f"/{k}" if out else str(k))
    return out


def shifts(default: dict, variant: dict, level: float = 0.95) -> dict:
    """Every quantity of every ensemble that both figures hold with at
    least two seeds: {"rows": [{path, keys, quantity, n, default, variant,
    difference, interval, relative, relative_interval, resolved,
    resolved_familywise}], "compared": m, "resolved": count at `level`,
    "resolved_familywise": count at 1 - (1 - level) / m, "single_seed":
    ensembles left out for one seed on a side, "level": level}. A path
    held by one figure only raises ValueError (the two were not built from
    the same plan)."""
    mine = dict(ensembles(default))
    theirs = dict(ensembles(variant))
    if set(mine) != set(theirs):
        odd = sorted(map(path_name, set(mine) ^ set(theirs)))
        raise ValueError(f"the figures hold different ensembles ({odd[0]} is in one only): "
                         "they were not built from the same plan")
    pairs, single = [], []
    for keys, ens in mine.items():
        other = theirs[keys]
        if min(ens["n_seeds"], other["n_seeds"]) < 2:
            single.append(path_name(keys))
            continue
        for key in ens:
            if key.endswith(SEEDS) and key != "n_seeds" and key in other:
                pairs.append((keys, key[:-len(SEEDS)], ens[key], other[key]))
    m = len(pairs)
    family = 1.0 - (1.0 - level) / m if m else level
    rows = []
    for keys, quantity, a, b in pairs:
        d = unpaired_difference(a, b, level)
        wide = unpaired_difference(a, b, family)
        rows.append({"path": path_name(keys), "keys": list(keys), "quantity": quantity,
                     "n": d["n"], "default": mean_interval(a)["mean"],
                     "variant": mean_interval(b)["mean"],
                     "difference": d["difference"], "interval": d["interval"],
                     "relative": d["relative"], "relative_interval": d["relative_interval"],
                     "resolved": d["resolved"], "resolved_familywise": wide["resolved"]})
    return {"rows": rows, "compared": m, "level": level,
            "resolved": sum(r["resolved"] for r in rows),
            "resolved_familywise": sum(r["resolved_familywise"] for r in rows),
            "single_seed": single}


def most_seeds(figure: dict) -> int:
    """The most seeds any ensemble of a figure JSON holds (0 for none)."""
    return max((ens["n_seeds"] for _, ens in ensembles(figure)), default=0)


def setting_pairs(figs: dict, stem: str, setting: str, value: str | None = None) -> list[dict]:
    """The builds of figure `stem` that differ in `setting` alone, one at
    `value` (None: at any value), the other without it. figs is {key:
    JSON} of every figure JSON: the default build under `stem`, a variant
    under "stem/VARIANT" with its settings (text, as given) in its
    "settings". One pair for each variant that has the setting and whose
    other settings name a build (the default where it has none):
    [{"default": key, "variant": key, "value": the setting's, "settings":
    the pair's other settings, "seeds": the fewer of the two builds'
    largest ensembles' seeds}], the most seeds first."""
    by_settings = {}
    for key, data in figs.items():
        if key == stem or key.startswith(stem + "/"):
            by_settings[tuple(sorted((data.get("settings") or {}).items()))] = key
    out = []
    for settings, key in by_settings.items():
        given = dict(settings)
        if setting not in given or (value is not None and given[setting] != value):
            continue
        at = given.pop(setting)
        base = by_settings.get(tuple(sorted(given.items())))
        if base is not None:
            out.append({"default": base, "variant": key, "settings": given, "value": at,
                        "seeds": min(most_seeds(figs[base]), most_seeds(figs[key]))})
    return sorted(out, key=lambda p: -p["seeds"])


def pairs_below(figs: dict, stem: str, setting: str, limit: float,
                settings: dict | None = None) -> list[dict]:
    """The pairs of setting_pairs whose value (a number as text) lies
    below `limit` (a stiffer spring: overlap_tol below the deck's), of one
    set of other settings: `settings`, or where that is None those of the
    widest such pair; the value nearest the limit first."""
    below = [p for p in setting_pairs(figs, stem, setting) if float(p["value"]) < limit]
    if settings is None and below:
        settings = below[0]["settings"]
    return sorted((p for p in below if p["settings"] == settings),
                  key=lambda p: -float(p["value"]))
