"""The command line: python -m edmd DECK -var NAME VALUE -var NAME VALUE ...

Runs the scene named by DECK's stem (decks/settle.in, hopper.in,
vibrate.in, collision.in, gas.in; the deck itself is never read as commands) in the
working directory, which is the run directory. Prints first
`EDMD (hm-edmd VERSION, numba VERSION)`, then the scene's tagged lines and
progress rows, and at the end `Loop time of ...` and `EDMD EVENTS: ...`.

Exit status 0 when the run finished; 1 after one line
`GUARD FAILED: <input> = <value>: <why, valid range>` (a refused input,
before any long work) or `ERROR: <message>` (a failure of the run, such as
an inelastic collapse); no traceback for either.
"""
from __future__ import annotations

import sys


def parse(argv: list[str]) -> tuple[str, dict]:
    if not argv or argv[0].startswith("-"):
        raise ValueError("usage: python -m edmd DECK -var NAME VALUE ...")
    deck, rest, given = argv[0], argv[1:], {}
    k = 0
    while k < len(rest):
        if rest[k] not in ("-var", "-v"):
            raise ValueError(f"{rest[k]}: expected -var NAME VALUE")
        if k + 2 >= len(rest):
            raise ValueError(f"{rest[k]} {' '.join(rest[k + 1:])}: expected -var NAME VALUE")
        name, value = rest[k + 1], rest[k + 2]
        if name in given:
            raise ValueError(f"{name} = {value}: given twice")
        given[name] = value
        k += 3
    return deck, given


def main(argv=None) -> int:
    from edmd import run as common
    argv = sys.argv[1:] if argv is None else argv
    common.say(common.banner())
    try:
        deck, given = parse(argv)
    except (ValueError, IndexError) as err:
        common.say(f"GUARD FAILED: {err}")
        return 1
    from edmd import inputs
    from edmd.system import EngineError
    try:
        values = inputs.resolve(deck, given)
    except inputs.InputError as err:
        common.say(f"GUARD FAILED: {err}")
        return 1
    scene = values["scene"]
    if scene == "settle":
        from edmd import settle as mod
    elif scene == "hopper":
        from edmd import hopper as mod
    elif scene == "vibrate":
        from edmd import vibrate as mod
    elif scene == "gas":
        from edmd import gas as mod
    else:
        from edmd import collision as mod
    try:
        return mod.run(values)
    except common.GuardError as err:
        common.say(f"GUARD FAILED: {err}")
        return 1
    except EngineError as err:
        common.say(f"ERROR: {err}")
        return 1
    except OSError as err:
        common.say(f"ERROR: {err.filename or ''}: {err.strerror}")
        return 1


if __name__ == "__main__":
    sys.exit(main())
