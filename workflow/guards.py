"""A deck's own guards, evaluated before any engine starts.

Every deck checks its inputs itself (`if "COND" then "print 'GUARD FAILED:
...'" "${refuse}"`), so that an engine started on it by hand refuses bad
input too. The same guards are the schema's cross-input checks: this module
reads a deck the way LAMMPS and LIGGGHTS do, as far as that needs no atom
(variables of the styles index, equal and string, `${NAME}` and `$x`
substitution, include, label, jump SELF, if/then/elif/else, print), and
reports the first guard that fails, with the deck's own message, for the
input values given. A guard whose condition needs something only a running
engine knows (an atom count, a per-atom compute, the bed that read_data
brings) is left to the engine, as is everything after the first `run`
command that moves anything (`run 0` only sets up computes).

Equal-style formulas are evaluated in the engines' syntax and precedence
(LAMMPS `variable` doc: parentheses, unary minus and !, ^, * / %, + -,
< <= > >=, == !=, &&, ||) with their math functions; a number substituted
by `${NAME}` is formatted as they format it ("%.15g").
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from workflow import decks


class Unknown(Exception):
    """A value only a running engine knows."""


@dataclass(frozen=True)
class Refusal:
    """A guard that fails: its message (after GUARD FAILED:) and where."""

    message: str
    path: Path
    line: int

    def __str__(self) -> str:
        return self.message


# ---- equal-style formulas -------------------------------------------------------
_TOKEN = re.compile(r"\s*(?:(\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)"
                    r"|(v_\w+|[A-Za-z_]\w*)|(<=|>=|==|!=|&&|\|\||[-+*/%^()<>!,]))")
_FUNCTIONS = {
    "sqrt": math.sqrt, "exp": math.exp, "ln": math.log, "log": math.log10,
    "abs": abs, "sin": math.sin, "cos": math.cos, "tan": math.tan,
    "asin": math.asin, "acos": math.acos, "atan": math.atan, "atan2": math.atan2,
    "ceil": math.ceil, "floor": math.floor,
    # the engines' round: halves up, to +inf (-0.5 -> 0; Python's round: to even)
    "round": lambda x: float(math.ceil(x) if x - math.floor(x) >= 0.5 else math.floor(x)),
}
_CONSTANTS = {"PI": math.pi}
# binary operators, loosest first (the engines' precedence)
_LEVELS = (("||",), ("&&",), ("==", "!="), ("<", "<=", ">", ">="), ("+", "-"),
           ("*", "/", "%"), ("^",))


def _tokens(text: str) -> tuple[str, ...]:
    out, pos = [], 0
    text = text.strip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise Unknown(f"cannot read {text[pos:]!r}")
        out.append(m.group(m.lastindex))
        pos = m.end()
    return tuple(out)


class _Formula:
    """An equal-style formula read into a tree of tuples: ("n", value),
    ("v", name), ("neg", x), ("!", x), (op, a, b), ("f", name, args)."""

    def __init__(self, text: str):
        self.tokens, self.k = _tokens(text), 0

    def tree(self) -> tuple:
        node = self.binary(0)
        if self.k != len(self.tokens):
            raise Unknown(f"trailing {self.tokens[self.k:]}")
        return node

    def peek(self):
        return self.tokens[self.k] if self.k < len(self.tokens) else None

    def take(self):
        tok = self.peek()
        if tok is None:
            raise Unknown("formula ends early")
        self.k += 1
        return tok

    def binary(self, level: int) -> tuple:
        if level == len(_LEVELS):
            return self.unary()
        left = self.binary(level + 1)
        while self.peek() in _LEVELS[level]:
            op = self.take()
            right = self.binary(level + 1)      # left to right, ^ too (2^3^2 = 64)
            left = (op, left, right)
        return left

    def unary(self) -> tuple:
        tok = self.peek()
        if tok in ("-", "!"):
            self.take()
            return ("neg" if tok == "-" else tok, self.unary())
        return self.atom()

    def atom(self) -> tuple:
        tok = self.take()
        if tok == "(":
            node = self.binary(0)
            if self.take() != ")":
                raise Unknown("unbalanced parentheses")
            return node
        if tok[0].isdigit() or tok[0] == ".":
            return ("n", float(tok))
        if tok in _CONSTANTS:
            return ("n", _CONSTANTS[tok])
        if tok.startswith("v_"):
            return ("v", tok[2:])
        if tok in _FUNCTIONS and self.peek() == "(":
            self.take()
            args = [self.binary(0)]
            while self.peek() == ",":
                self.take()
                args.append(self.binary(0))
            if self.take() != ")":
                raise Unknown("unbalanced parentheses")
            return ("f", tok, tuple(args))
        # thermo keywords (step, atoms), group functions (count, xcm),
        # computes and fixes: a running engine's
        raise Unknown(tok)


@lru_cache(maxsize=8192)
def _tree(text: str) -> tuple:
    """The formula's tree, each text read once (a walk evaluates the same
    formulas many times over)."""
    return _Formula(text).tree()


def _value(node: tuple, lookup) -> float:
    kind = node[0]
    if kind == "n":
        return node[1]
    if kind == "v":
        return float(lookup(node[1]))
    if kind == "neg":
        return -_value(node[1], lookup)
    if kind == "!":
        return float(_value(node[1], lookup) == 0.0)
    if kind == "f":
        return float(_FUNCTIONS[node[1]](*(_value(a, lookup) for a in node[2])))
    return _apply(kind, _value(node[1], lookup), _value(node[2], lookup))


def _apply(op: str, a: float, b: float) -> float:
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    if op == "/":
        if b == 0.0:
            raise Unknown("division by zero")
        return a / b
    if op == "%":
        return math.fmod(a, b) if b else 0.0
    if op == "^":
        return a ** b
    comparisons = {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b, "==": a == b,
                   "!=": a != b, "&&": a != 0.0 and b != 0.0, "||": a != 0.0 or b != 0.0}
    return float(comparisons[op])


def evaluate(text: str, lookup) -> float:
    """An equal-style formula's value; `lookup(name)` gives a variable's
    (v_NAME). Unknown when it needs a running engine."""
    try:
        return _value(_tree(text), lookup)
    except (ValueError, OverflowError, ZeroDivisionError, TypeError) as err:
        raise Unknown(str(err)) from None


def engine_format(x: float) -> str:
    """A number as the engines substitute it for ${NAME} ("%.15g")."""
    return f"{x:.15g}"


# ---- a deck, read as the engines read it up to its first run ----------------------
_IF = re.compile(r'^if\s+"([^"]*)"\s+then\s+(.*)$')
_QUOTED = re.compile(r'"([^"]*)"|\'([^\']*)\'')
_SUBST = re.compile(r"\$\{(\w+)\}|\$([A-Za-z])")
_GUARD = "GUARD FAILED:"


class _Stop(Exception):
    """The walk cannot go on without a running engine (or has refused)."""


class _Reader:
    def __init__(self, engine: str, values: dict):
        self.engine = engine
        # style, text: index/string keep their text, equal its formula
        self.vars: dict[str, tuple[str, str]] = {
            "engine": ("index", engine), "decks": ("index", str(decks.DECKS))}
        for k, v in values.items():
            if v is not None:
                self.vars[k] = ("index", str(v))
        # equal-style values as evaluated since the last definition: a
        # value depends on the other variables alone, and a deck's formulas
        # name one another many times over
        self.evaluated: dict[str, str] = {}
        self.refusal: Refusal | None = None
        self.depth = 0

    def define(self, name: str, style: str, text: str) -> None:
        self.vars[name] = (style, text)
        self.evaluated.clear()

    # -- values
    def lookup(self, name: str) -> str:
        if name not in self.vars:
            raise Unknown(name)
        style, text = self.vars[name]
        if style == "equal":
            if name not in self.evaluated:
                self.evaluated[name] = engine_format(evaluate(text, self.lookup))
            return self.evaluated[name]
        if style in ("index", "string"):
            return text
        raise Unknown(name)

    def substitute(self, text: str) -> str:
        return _SUBST.sub(lambda m: self.lookup(m.group(1) or m.group(2)), text)

    # -- commands
    def walk(self, path: Path) -> None:
        self.depth += 1
        if self.depth > 50:
            raise _Stop()
        lines = [(n, c) for n, c, _ in decks.file_lines(path)]
        labels = {c.split()[1]: k for k, (n, c) in enumerate(lines)
                  if c.split()[0] == "label" and len(c.split()) > 1}
        k = 0
        while k < len(lines):
            number, command = lines[k]
            target = self.command(path, number, command)
            if target is None:
                k += 1
            elif target not in labels:
                raise _Stop()          # a jump to a label this walk cannot see
            else:
                k = labels[target] + 1
        self.depth -= 1

    def command(self, path: Path, number: int, command: str) -> str | None:
        """Execute one command; the label to jump to, or None."""
        word = command.split()[0]
        if word == "if":
            return self.if_command(path, number, command)
        if word == "run" and self.zero_steps(command):
            return None       # `run 0` sets up computes; nothing moves
        if word in ("run", "next", "quit", "write_restart"):
            raise _Stop()
        if word == "variable":
            self.variable(command)
        elif word == "include":
            self.include(command)
        elif word == "jump":
            return self.jump(command)
        elif word == "print":
            self.print_command(path, number, command)
        return None

    def zero_steps(self, command: str) -> bool:
        try:
            return float(self.substitute(command.split()[1])) == 0.0
        except (Unknown, ValueError, IndexError):
            return False

    def variable(self, command: str) -> None:
        words = command.split(None, 3)
        if len(words) < 3:
            return
        name, style, rest = words[1], words[2], words[3] if len(words) > 3 else ""
        if style == "delete":
            self.vars.pop(name, None)
            self.evaluated.clear()
            return
        if style == "index":
            if name not in self.vars:
                try:
                    self.define(name, "index", self.substitute(rest.split()[0]))
                except Unknown:
                    self.define(name, "unknown", "")
            return
        try:
            text = self.substitute(rest.strip().strip('"').strip("'"))
        except Unknown:
            self.define(name, "unknown", "")
            return
        if style in ("equal", "string"):
            self.define(name, style, text)
        else:                     # atom, loop, ...: a running engine's
            self.define(name, "unknown", "")

    def include(self, command: str) -> None:
        try:
            target = decks.deck_file(Path(self.substitute(command.split()[1])))
        except Unknown:
            raise _Stop() from None
        if target is not None:
            self.walk(target)

    def jump(self, command: str) -> str | None:
        words = command.split()
        if len(words) < 3 or words[1] != "SELF":
            raise _Stop()
        try:
            return self.substitute(words[2])
        except Unknown:
            raise _Stop() from None

    def print_command(self, path: Path, number: int, command: str) -> None:
        m = _QUOTED.search(command)
        text = (m.group(1) if m.group(1) is not None else m.group(2)) if m else \
            command.split(None, 1)[1]
        if _GUARD in text:
            try:
                message = self.substitute(text)
            except Unknown:
                message = text
            self.refusal = Refusal(message.split(_GUARD, 1)[1].strip(), path, number)
            raise _Stop()

    def if_command(self, path: Path, number: int, command: str) -> str | None:
        m = _IF.match(command)
        if not m:
            raise _Stop()
        branches = self.branches(m.group(1), m.group(2))
        for condition, body in branches:
            try:
                holds = condition is None or evaluate(self.substitute(condition),
                                                      self.lookup) != 0.0
            except Unknown:
                return None     # left to the engine
            if holds:
                for inner in body:
                    target = self.command(path, number, inner)
                    if target is not None:
                        return target
                return None
        return None

    @staticmethod
    def branches(condition: str, rest: str) -> list[tuple[str | None, list[str]]]:
        """(condition, commands) of if/elif/else; None for else."""
        out, current, words = [(condition, [])], None, []
        pos = 0
        while pos < len(rest):
            m = re.compile(r'\s*("([^"]*)"|\'([^\']*)\'|(\S+))').match(rest, pos)
            if not m:
                break
            pos = m.end()
            words.append(m.group(2) if m.group(2) is not None else
                         m.group(3) if m.group(3) is not None else m.group(4))
        k = 0
        while k < len(words):
            w = words[k]
            if w == "elif" and k + 1 < len(words):
                out.append((words[k + 1], []))
                k += 2
                continue
            if w == "else":
                out.append((None, []))
                k += 1
                continue
            out[-1][1].append(w)
            k += 1
        del current
        return out


@lru_cache(maxsize=4096)
def _check(deck: str, engine: str, items: tuple) -> Refusal | None:
    reader = _Reader(engine, dict(items))
    try:
        reader.walk(Path(deck))
    except _Stop:
        pass
    return reader.refusal


def refusal(deck: Path, engine: str, values: dict) -> Refusal | None:
    """The first of the deck's guards that refuses these input values (None:
    none does, or none can be judged before the engine runs). `values`:
    every input's value as text (None: derived by the deck)."""
    items = tuple(sorted((k, None if v is None else str(v)) for k, v in values.items()))
    return _check(str(Path(deck).resolve()), engine, items)
