"""Writers (and the one reader) of the files a run directory holds, in the
formats the LAMMPS decks write them (decks/lammps/dump.in, dump_exits.in,
write_data, fix print), so that analysis/ reads them unchanged.

Units are those of the run (L = m = kT = 1): lengths [L], velocities
[L/T], times [T] = step * tick.
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np

FLOAT = "%.12g"          # dump_modify format float %.12g
BOX_FMT = "%.16e %.16e\n"


def _box_text(box) -> str:
    (x0, x1), (y0, y1) = box
    return ("ITEM: BOX BOUNDS ff ff pp\n" + BOX_FMT % (x0, x1) + BOX_FMT % (y0, y1)
            + BOX_FMT % (-0.5, 0.5))


def _g(x) -> str:
    return FLOAT % x


def frame_text(step: int, box, columns: str, rows) -> str:
    """One dump frame: header and rows (each an iterable of already
    formatted words)."""
    head = (f"ITEM: TIMESTEP\n{int(step)}\nITEM: NUMBER OF ATOMS\n{len(rows)}\n"
            + _box_text(box) + f"ITEM: ATOMS {columns}\n")
    return head + "".join(" ".join(r) + "\n" for r in rows)


class Dump:
    """traj.dump: every frame all N disks sorted by id, columns
    id type x y z vx vy vz radius (decks/lammps/dump.in)."""

    COLUMNS = "id type x y z vx vy vz radius"

    def __init__(self, path: Path, box, append: bool = False):
        self.fh = open(path, "a" if append else "w")
        self.box = box

    def frame(self, step, ids, types, pos, vel, radius):
        lines = [f"{i} {t} {_g(x)} {_g(y)} 0 {_g(vx)} {_g(vy)} 0 {_g(r)}"
                 for i, t, x, y, vx, vy, r in zip(ids, types, pos[:, 0], pos[:, 1],
                                                   vel[:, 0], vel[:, 1], radius)]
        self.fh.write(f"ITEM: TIMESTEP\n{int(step)}\nITEM: NUMBER OF ATOMS\n{len(lines)}\n"
                      + _box_text(self.box) + f"ITEM: ATOMS {self.COLUMNS}\n"
                      + "\n".join(lines) + ("\n" if lines else ""))
        self.fh.flush()

    def close(self):
        self.fh.close()


class ExitDump:
    """exits.dump: one frame per exit step, rows id type x y vx vy of the
    disks logged at that step (decks/lammps/dump_exits.in writes one frame
    every exit_every steps, most of them empty; analysis reads both)."""

    COLUMNS = "id type x y vx vy"

    def __init__(self, path: Path, box, append: bool = False):
        self.fh = open(path, "a" if append else "w")
        self.box = box

    def frame(self, step, rows):
        lines = [f"{int(i)} 1 {_g(x)} {_g(y)} {_g(vx)} {_g(vy)}" for i, x, y, vx, vy in rows]
        self.fh.write(f"ITEM: TIMESTEP\n{int(step)}\nITEM: NUMBER OF ATOMS\n{len(lines)}\n"
                      + _box_text(self.box) + f"ITEM: ATOMS {self.COLUMNS}\n"
                      + "".join(ln + "\n" for ln in lines))
        self.fh.flush()

    def close(self):
        self.fh.close()


class Table:
    """A whitespace table with one `# name name ...` title line (fix print
    ... title), one row per call, numbers in %.15g."""

    def __init__(self, path: Path, names, append: bool = False):
        self.fh = open(path, "a" if append else "w")
        if not append:
            self.fh.write("# " + " ".join(names) + "\n")
        self.n = len(names)

    def row(self, *values):
        if len(values) != self.n:
            raise ValueError(f"{len(values)} values for {self.n} columns")
        self.fh.write(" ".join(str(int(v)) if isinstance(v, (int, np.integer))
                               else "%.15g" % v for v in values) + "\n")
        self.fh.flush()

    def close(self):
        self.fh.close()


def write_data(path: Path, header: str, step: int, box, ids, types, diameter, density,
               pos, vel):
    """A LAMMPS data file, atom style sphere (Atoms: id type diameter density
    x y z ix iy iz; Velocities: id vx vy vz wx wy wz), positions and
    velocities to the last digit (repr). `header` is the first line. The
    file is written aside and moved into place: it is whole or absent."""
    (x0, x1), (y0, y1) = box
    out = [f"{header}, timestep = {int(step)}, units = lj", "",
           f"{len(ids)} atoms", "2 atom types", "",
           f"{x0!r} {x1!r} xlo xhi", f"{y0!r} {y1!r} ylo yhi", "-0.5 0.5 zlo zhi", "",
           "Atoms # sphere", ""]
    for i, t, d, rho, (x, y) in zip(ids, types, diameter, density, pos):
        out.append(f"{int(i)} {int(t)} {float(d)!r} {float(rho)!r} {float(x)!r} {float(y)!r} 0 0 0 0")
    out += ["", "Velocities", ""]
    for i, (vx, vy) in zip(ids, vel):
        out.append(f"{int(i)} {float(vx)!r} {float(vy)!r} 0 0 0 0")
    text = "\n".join(out) + "\n"
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def read_data(path: Path) -> dict:
    """A data file of atom style sphere (write_data's or ours): first line,
    ids, types, diameter, density, pos (N, 2), vel (N, 2) (zero if there is
    no Velocities section), box ((x0, x1), (y0, y1)); rows sorted by id."""
    lines = Path(path).read_text().split("\n")
    first = lines[0]
    box = [None, None]
    atoms, vels = {}, {}
    section = None
    for line in lines[1:]:
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if words[-2:] == ["xlo", "xhi"]:
            box[0] = (float(words[0]), float(words[1]))
        elif words[-2:] == ["ylo", "yhi"]:
            box[1] = (float(words[0]), float(words[1]))
        elif words[0] in ("Atoms", "Velocities", "Masses", "Bonds"):
            section = words[0]
        elif section == "Atoms":
            atoms[int(words[0])] = (int(words[1]), float(words[2]), float(words[3]),
                                    float(words[4]), float(words[5]))
        elif section == "Velocities":
            vels[int(words[0])] = (float(words[1]), float(words[2]))
    if not atoms:
        raise ValueError(f"{path}: no Atoms section")
    ids = np.array(sorted(atoms))
    a = np.array([atoms[i] for i in ids])
    v = np.array([vels.get(i, (0.0, 0.0)) for i in ids])
    return {"first": first, "ids": ids, "types": a[:, 0].astype(int), "diameter": a[:, 1],
            "density": a[:, 2], "pos": a[:, 3:5], "vel": v, "has_velocities": bool(vels),
            "box": tuple(box)}
