"""Figure `fig1` (paper fig 1): a fluid drains like Torricelli, grains do not.

Roles (workflow/plans/fig1.py): `granular`, a decks/hopper.in run; `fluid`,
a decks/fluid_hopper.in run (a Lennard-Jones liquid in a box of the same
shape). Panels: (a) exit
velocity against time, each in units of Torricelli's sqrt(2 g h0) at the
initial fill height h0 and of the time that takes to empty half the box;
(b) exit velocity against fill height, both normalised, on log axes, with
Torricelli's v ~ h^(1/2) and the paper's depth-independent v ~ h^0; the
fitted exponent of each.
"""
from __future__ import annotations


import matplotlib.pyplot as plt
import numpy as np

from analysis import contact, hopper
from scripts import figio


def main(stem: str, runs: dict, facts: dict) -> None:
    cases = {"granular": hopper.load(runs["granular"]), "fluid": hopper.load(runs["fluid"])}
    curves = {name: hopper.depth_curve(run) for name, run in cases.items()}
    labels = {"granular": f"disks, {contact.model_name(cases['granular'].model)}",
              "fluid": f"Lennard-Jones liquid, T = {cases['fluid'].model['T']:g}"}
    fig, (ax_t, ax_h) = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
    for k, (name, run) in enumerate(cases.items()):
        c = curves[name]
        v = hopper.running_mean(run.exits.speed, 25) / c["v0"]
        ax_t.plot(run.exits.t / c["t_half"], v, color=f"C{k}", label=labels[name])
        h_t = np.interp(run.exits.t, run.t, run.fill_heights)
        ax_t.plot(run.exits.t / c["t_half"], np.sqrt(h_t / c["h0"]), color=f"C{k}",
                  ls=":", lw=1)
        ax_h.errorbar(c["h_over_h0"], c["v_over_torricelli0"], yerr=c["v_err"],
                      marker="o", color=f"C{k}", capsize=2,
                      label=f"{labels[name]}: v ~ h^{c['exponent']:.2f} "
                            f"+- {c['exponent_err']:.2f}")
    h = np.linspace(0.05, 1.0, 50)
    ax_h.plot(h, np.sqrt(h), "k--", lw=1, label="Torricelli: v = sqrt(2 g h), h^0.5")
    ax_h.plot(h, np.full_like(h, curves["granular"]["v_over_torricelli0"].mean()),
              "k:", lw=1, label="depth-independent (the paper's grains), h^0")
    ax_h.set_xscale("log")
    ax_h.set_yscale("log")
    ax_h.set_xlabel("fill height h / h0")
    ax_h.set_ylabel("exit velocity / sqrt(2 g h0)")
    ax_h.set_title("(b) steady stage, binned by fill height", fontsize=9)
    ax_h.legend(fontsize=7)
    ax_t.set_xlabel("t / (time to empty half)")
    ax_t.set_ylabel("running mean exit velocity / sqrt(2 g h0)")
    ax_t.set_title("(a) exit velocity; dotted: sqrt(h(t)/h0), Torricelli's decay",
                   fontsize=9)
    ax_t.set_ylim(0, None)
    ax_t.legend(fontsize=8)
    fig.suptitle("Draining a box through a hole: fluid against grains "
                 f"(hole {cases['granular'].a:g} D and {cases['fluid'].a:g} sigma)",
                 fontsize=11)
    figio.save(fig, stem, {
        name: {k: v for k, v in c.items() if k != "summary"}
        | {"a": cases[name].a, "v_mean": c["summary"]["v_mean"],
           "depth_slope": c["summary"]["depth_slope"],
           "torricelli_slope": c["summary"]["torricelli_slope"],
           "parameters": cases[name].model,
           "engines": figio.engines([cases[name].record])}
        for name, c in curves.items()})


if __name__ == "__main__":
    figio.cli(main, "fig1")
