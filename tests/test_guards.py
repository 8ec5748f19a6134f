"""Bad input is refused before any step, with a message that names it and
its valid values: by the parameter schema (workflow.schema, from the decks'
annotations) before an engine starts, and by the decks' own guards when an
engine is started on a deck by hand."""
import pytest

from conftest import ENGINES, REPO, make_run, runner
from workflow import schema

# (inputs, words the schema's message must contain)
BAD_INPUTS = [
    ({"e": 0.0}, "e must be a number in (0, 1]"),
    ({"e": 1.2}, "e = 1.2 is out of range"),
    ({"e": "ten"}, "e = 'ten' is not valid"),
    ({"D": 0.0}, "D must be a number in [0.001, 0.5)"),
    ({"D": 1e-9}, "D = 1e-09 is out of range"),
    ({"g": -9.8}, "g = -9.8 is out of range"),
    ({"copies": 2.5}, "copies must be a whole number"),
    ({"kind": "side"}, "kind must be one of pair, wall"),
    ({"restitution": 0.5}, "unknown input 'restitution'"),
]


@pytest.mark.parametrize("inputs,message", BAD_INPUTS, ids=[m for _, m in BAD_INPUTS])
def test_schema_refuses_bad_inputs(inputs, message):
    with pytest.raises(schema.ParameterError) as err:
        make_run("collision", **inputs)
    assert message in str(err.value)


# (deck variables, words the deck's GUARD FAILED message must contain)
DECK_GUARDS = [
    ({"e": 0.0}, "restitution e = 0"),
    ({"D": -0.03}, "diameter D = -0.03"),
    ({"g": -9.8}, "gravity g = -9.8"),
    ({"steps_per_contact": 5}, "time step too large"),
    ({"kn": 1.0e5}, "too soft for vmax"),
    ({"kn": 2.0e6, "vmax": 0.1, "g": 40, "load_layers": 30}, "too soft for the load"),
]


@pytest.mark.parametrize("variables,message", DECK_GUARDS, ids=[m for _, m in DECK_GUARDS])
@pytest.mark.parametrize("engine", ENGINES)
def test_deck_guards_stop_a_hand_started_engine(raw_engine, engine, variables, message):
    """The decks refuse by themselves, with a deliberate stop (decks/ENGINE/
    refuse.in), not an engine error: no 'Unknown command' line follows."""
    status, out = raw_engine("collision.in", engine, **variables)
    assert status != 0
    assert "GUARD FAILED" in out and message in out
    assert "Unknown command" not in out and "Loop time" not in out


@pytest.mark.parametrize("engine", ENGINES)
def test_guard_refusal_reads_as_a_refusal(tmp_path, raw_engine, engine):
    """The deck's guard, judged before the engine starts (workflow.guards):
    through the schema and through the runner alike the deck refuses its
    input with the guard's own message, and no engine ran; the engine
    started on the deck by hand stops at the same guard."""
    with pytest.raises(schema.ParameterError, match="collision.in refuses these inputs: "
                                                     "steps_per_contact = 5"):
        schema.Run.make("collision", {"steps_per_contact": 5, "engine": engine})
    with pytest.raises(runner.RunError) as err:
        runner.run(REPO / "decks" / "collision.in", tmp_path / "r", engine, 1,
                   {"steps_per_contact": "5"}, echo=None)
    assert "collision.in refused its input: steps_per_contact = 5" in str(err.value)
    assert not (tmp_path / "r" / "screen.log").exists()
    status, out = raw_engine("collision.in", engine, steps_per_contact=5)
    assert status != 0 and "GUARD FAILED: steps_per_contact = 5" in out


@pytest.mark.parametrize("engine", ENGINES)
def test_guard_passes_good_input(run_scene, engine):
    """The same deck with the load guard satisfied by a stiffer spring."""
    rundir = run_scene("collision", engine, kn=2.0e7, vmax=0.1, v=0.1,
                       g=40, load_layers=30)
    assert (rundir / "done.json").exists()


@pytest.mark.parametrize("engine,np_ranks,deck,message", [
    ("gromacs", 1, "collision.in", "unknown ENGINE='gromacs'"),
    ("lammps", 0, "collision.in", "NP=0 must be"),
    ("lammps", 1, "no_such_deck.in", "missing input file: deck"),
])
def test_runner_guards(tmp_path, engine, np_ranks, deck, message):
    with pytest.raises(runner.RunError, match=message):
        runner.run(REPO / "decks" / deck, tmp_path / "r", engine, np_ranks,
                   echo=None)
    assert not (tmp_path / "r").exists()


def test_missing_required_input(tmp_path):
    with pytest.raises(runner.RunError, match="missing input file: .*bed"):
        runner.run(REPO / "decks" / "collision.in", tmp_path / "r",
                   requires=[tmp_path / "bed"], echo=None)
    unfinished = tmp_path / "settled"
    unfinished.mkdir()
    with pytest.raises(runner.RunError, match="has not finished"):
        runner.run(REPO / "decks" / "collision.in", tmp_path / "r",
                   requires=[unfinished], echo=None)


def test_cli_rejects_bad_np(capsys):
    with pytest.raises(SystemExit):
        runner.parse_args(["decks/collision.in", "r", "--np", "two"])
    assert "NP='two'" in capsys.readouterr().err


# formulas as the decks write them: precedence, a minus after an operand
# and before one, right-associative powers, comparisons and logic as 1/0,
# the functions the guards use
FORMULAS = ["20-floor(20)", "-2^2", "2^3^2", "2*-3+1", "-(3-5)*2", "7 % 3 - 1",
            "1 < 2 || 0 != 0", "2 < 1 && 1", "!0 + 1", "!(3 >= 3)", "3 == 3.0",
            "sqrt(2)*ceil(1.5)/floor(2.5)", "round(2.4)+round(-2.6)", "round(2.5)", "round(-0.5)", "round(-2.5)", "exp(ln(3))",
            "atan2(1,1)*4/PI", "1.5e-3*1e3", ".5+2"]


@pytest.mark.parametrize("engine", ENGINES)
def test_formulas_read_as_the_engines_read_them(tmp_path, raw_engine, engine):
    """workflow.guards evaluates equal-style formulas (a formula read once
    into a tree, then evaluated) to the value each engine gives them, to
    its 15 printed digits: the guards judged before an engine starts are
    the decks' own."""
    from workflow import guards
    deck = tmp_path / "formulas.in"
    deck.write_text("".join(f"variable f{k} equal \"{f}\"\nprint \"FORMULA {k} ${{f{k}}}\"\n"
                            for k, f in enumerate(FORMULAS)))
    _, out = raw_engine(deck, engine)
    printed = {int(w[1]): w[2] for w in (line.split() for line in out.splitlines())
               if len(w) == 3 and w[0] == "FORMULA"}
    assert sorted(printed) == list(range(len(FORMULAS))), out[-2000:]
    for k, formula in enumerate(FORMULAS):
        ours = guards.engine_format(guards.evaluate(formula, lambda name: None))
        assert float(ours) == float(printed[k]), (formula, ours, printed[k])


def test_a_resolved_run_skips_the_guards_alone():
    """Run.resolved (the schedule's reading of recorded runs) names and
    values a run as Run.make does and checks every input's declared range,
    but walks no deck guard: a run a guard refuses is resolved, one out of
    a declared range is not."""
    refused = {"steps_per_contact": 5}
    with pytest.raises(schema.ParameterError, match="time step too large"):
        schema.Run.make("collision", refused)
    assert schema.Run.resolved("collision", refused).name == "steps_per_contact~5"
    with pytest.raises(schema.ParameterError, match="e = 1.2 is out of range"):
        schema.Run.resolved("collision", {"e": 1.2})
    made = schema.parse("hopper", "a~7_bed.seed~49979687")
    resolved = schema.parse("hopper", "a~7_bed.seed~49979687", guarded=False)
    assert (resolved, resolved.values) == (made, made.values)
    assert resolved.upstream(guarded=False) == made.upstream()


# one disk in a 2D box, integrated as the scenes integrate theirs, then set
# moving along z at vz: no scene's input can do that
OFF_PLANE_DECK = """
units           lj
dimension       2
atom_style      sphere
region          box block 0 1 0 1 -0.5 0.5
create_box      1 box
create_atoms    1 single 0.5 0.5 0.0
set             atom 1 diameter 0.1 density 1.0
variable        spin index 0
variable        integrate_group index all
include         ${decks}/lammps/integrate.in
set             atom 1 vz ${vz}
timestep        0.001
run             1500
"""


def test_a_disk_off_the_plane_stops_the_run(tmp_path, raw_engine):
    """LAMMPS keeps the disks in the xy plane without fix enforce2d (no
    force leaves it; decks/lammps/integrate.in), checked every 1000 steps:
    a disk moving along z stops the run at step 1000, naming the check; the
    same disk at vz = 0 runs to the end."""
    deck = tmp_path / "off_plane.in"
    deck.write_text(OFF_PLANE_DECK)
    status, text = raw_engine(deck, "lammps", vz=0.01)
    assert status != 0
    assert "Fix halt condition for fix-id disks_left_the_xy_plane met on step 1000" in text
    status, text = raw_engine(deck, "lammps", vz=0)
    assert status == 0 and "for 1500 steps" in text, text[-2000:]
