"""Every figure's plan: the runs it reads, each under a role.

One module per figure target (FIGURES below, in the order `make` lists
them), each defining `FIGURE = Figure(...)` with its plan function
`plan(settings) -> list[Plan]` (workflow.figures). A plan is data about
runs: it imports the schema and other plans, never a figure script, so
that reading it (the Snakefile does, for every build) starts no plotting.
"""
FIGURES = ("contact", "settle", "fig1", "fig3", "fig4", "fig5", "fig6", "fig7",
           "onset", "clogging", "repose", "speed_accuracy", "stability_map", "beverloo",
           "silo_depth", "paper_table", "hard_vs_soft", "bench")
