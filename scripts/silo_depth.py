"""Figure `silo_depth` (issue 16): does the exit velocity of the
constant-head silo depend on the depth of the bed, with and without
friction?

    python -m scripts.silo_depth FIGURES/silo_depth SILO_RUN...

The silo of `make beverloo` (80 D wide, a = 10 D) filled with N disks (N:
setting COUNTS), so that its constant head is about N / 78 rows high,
frictionless and with mu = 0.5 (setting MUS). For each run: the head h
(the bed's top above the floor), the outlet's centre velocity v0 and the
rate W over the steady window (scripts/beverloo.summarise). Panels: v0
against sqrt(h) with Torricelli's sqrt(2 g h); W against h. A fluid's v0
would grow as sqrt(2 g h); the draining hopper's exit velocity falls with
the fill height at a fraction of that rate (fig6.json: depth_slope).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from analysis import beverloo as silo
from scripts import figio


def main(stem: str, runs: dict, facts: dict) -> None:
    runs = [silo.load(d) for d in dict.fromkeys(runs.values())]
    series: dict[float, list[dict]] = {}
    for run in runs:
        s = silo.hole_summary([run])
        head = float(run.scene["bed_height"])
        series.setdefault(float(run.model["mu"]), []).append(
            {"N": run.N, "head": head, "head_over_D": head / run.model["D"],
             "v0": s["v0"], "v0_err": s["v0_err"], "W": s["W"], "W_err": s["W_err"],
             "v0_over_sqrt_gA": s["v0_over_sqrt_gA"],
             "peak_overlap_disk_disk_over_D": s["peak_overlap_disk_disk_over_D"],
             "peak_overlap_disk_wall_over_D": s["peak_overlap_disk_wall_over_D"]})
    g = runs[0].model["g"]
    fig, (ax_v, ax_w) = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    data = {"a_over_D": facts["a_over_D"], "width_over_D": facts["width_over_D"], "series": {},
            "torricelli_slope": float(np.sqrt(2 * g))}
    for k, (mu, pts) in enumerate(sorted(series.items())):
        pts.sort(key=lambda p: p["head"])
        h = np.array([p["head"] for p in pts])
        v0 = np.array([p["v0"] for p in pts])
        ve = np.array([p["v0_err"] for p in pts])
        dep = silo.head_dependence(h, v0, ve, g)
        slope, slope_err = dep["slope_v0_vs_sqrt_h"], dep["slope_err"]
        colour = f"C{k}"
        ax_v.errorbar(np.sqrt(h), v0, yerr=ve, marker="o", color=colour, capsize=2,
                      label=f"mu = {mu:g}: slope {slope:.2f} +- {slope_err:.2f} "
                            f"= {dep['slope_over_torricelli']:.2f} of Torricelli")
        ax_w.errorbar(h, [p["W"] for p in pts], yerr=[p["W_err"] for p in pts],
                      marker="o", color=colour, capsize=2, label=f"mu = {mu:g}")
        data["series"][f"{mu:g}"] = {"points": pts, **{k: v for k, v in dep.items()
                                                       if k != "torricelli_slope"}}
    x = np.linspace(0, np.sqrt(max(p["head"] for ps in series.values() for p in ps)), 20)
    ax_v.plot(x, data["torricelli_slope"] * x, "k--", lw=1, label="fluid: sqrt(2 g h)")
    ax_v.set_xlabel("sqrt(head h / L)")
    ax_v.set_ylabel("outlet centre velocity v0 [L/T]")
    ax_v.set_ylim(0, None)
    ax_v.legend(fontsize=8)
    ax_v.set_title(f"(a) constant-head silo, {facts['width_over_D']:g} D wide, "
                   f"a = {facts['a_over_D']} D",
                   fontsize=9)
    ax_w.set_xlabel("head h [L]")
    ax_w.set_ylabel("flow rate W [disks per T]")
    ax_w.legend(fontsize=8)
    ax_w.set_title("(b) the rate against the head", fontsize=9)
    data["engines"] = figio.engines([r.record for r in runs])
    # the contact model of each mu's runs, as the deck printed it (which
    # rule and spring the numbers are of)
    data["models"] = {f"{float(r.model['mu']):g}": r.model for r in runs}
    figio.save(fig, stem, data)
    for mu, d in data["series"].items():
        print(f"mu {mu}: v0 against sqrt(h): slope {d['slope_v0_vs_sqrt_h']:.2f} +- "
              f"{d['slope_err']:.2f} ({d['slope_over_torricelli']:.2f} of Torricelli)")


if __name__ == "__main__":
    figio.cli(main, "silo_depth")
