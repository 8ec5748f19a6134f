"""edmd: the paper's own method, event-driven molecular dynamics of
inelastic hard disks in 2D under gravity (Hong & McLennan, Physica A 1992),
as a third engine of this project beside LAMMPS and LIGGGHTS.

    python -m edmd DECK -var NAME VALUE ...      (edmd/__main__.py)
    python -m edmd.bench                          (events per second)

runs the scene named by the deck's stem (settle, hopper, vibrate,
collision, gas) in the working directory and writes the files the LAMMPS decks
write for it (edmd/io.py), plus events.txt (collision counts per frame).
Its inputs, and the soft-contact inputs it refuses, are in edmd/inputs.py;
its own defaults in decks/edmd/contact.in.

Modules: kernel (numba: prediction, calendar, cell list, collision rules),
system (state and geometry), inputs (what it takes and refuses), io
(writers), run (what every scene shares: frames, screen lines,
checkpoints), settle, hopper, vibrate, collision, gas (the scenes), bench.
Units: L = m = kT = 1 as in the decks; every time written is step * tick
(tick: an input, 1e-6 by default; events themselves are at exact times).

The model: disks of radius r_i and mass m_i = m (d_i / D)^2 fly on exact
parabolas under gravity g along -y; at contact the relative velocity's
normal part is reversed and scaled by e, its tangential part scaled by e_t
(e_t_wall at walls, the floor and the hole's corners, which are fixed
points), momentum conserved, no spin. The TC model (t_c > 0): a collision
is elastic when either disk collided (with anything) less than t_c before.
A run that collapses (collapse_n consecutive collisions of one disk less
than collapse_dt apart) stops with "ERROR: inelastic collapse ...".

Its speed (events per second, `make bench`) is in figures/bench.json; how
its results differ from the soft engines' on the same inputs, and how they
depend on t_c, in figures/hard_vs_soft.json (`make hard-vs-soft`).
"""
__version__ = "0.1.0"
