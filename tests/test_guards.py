"""Bad input is refused before any step, with a message that names it."""
import pytest

from conftest import ENGINES, REPO, runner

# (deck variables, words the GUARD FAILED message must contain)
BAD_PHYSICS = [
    ({"e": 0.0}, "restitution e = 0"),
    ({"e": 1.2}, "restitution e = 1.2"),
    ({"D": 0.0}, "diameter D = 0"),
    ({"D": -0.03}, "diameter D = -0.03"),
    ({"g": -9.8}, "gravity g = -9.8"),
    ({"steps_per_contact": 5}, "time step too large"),
    ({"kn": 1.0e5}, "too soft for vmax"),
    ({"kn": 2.0e6, "vmax": 0.1, "g": 40, "load_layers": 30},
     "too soft for the load"),
]


@pytest.mark.parametrize("variables,message", BAD_PHYSICS,
                         ids=[m for _, m in BAD_PHYSICS])
@pytest.mark.parametrize("engine", ENGINES)
def test_contact_guards(run_deck, tmp_path, engine, variables, message):
    with pytest.raises(runner.RunError) as err:
        run_deck("collision.in", engine, name="bad", **variables)
    assert "GUARD FAILED" in str(err.value)
    assert message in str(err.value)
    # refused before the first step: no trajectory, no done.json
    assert not (tmp_path / "bad" / "traj.dump").exists()
    assert not (tmp_path / "bad" / "done.json").exists()


@pytest.mark.parametrize("engine", ENGINES)
def test_guard_passes_good_input(run_deck, engine):
    """The same deck with the load guard satisfied by a stiffer spring."""
    rundir = run_deck("collision.in", engine, kn=2.0e7, vmax=0.1, v=0.1,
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
