"""analysis.cost: the loop's cost read from the engines' Loop time lines."""
import pytest

from analysis import cost


def test_first_run_from_a_fraction_of_the_steps():
    """The first run command starting at or after the fraction of all the
    run's steps: run commands of 0, 100, 100, 200 steps start at 0, 0, 100
    and 200 of 400."""
    steps = [0, 100, 100, 200]
    assert cost.first_run_from(steps, 0.0) == 0
    assert cost.first_run_from(steps, 0.25) == 2
    assert cost.first_run_from(steps, 0.3) == 3      # none starts between 100 and 200
    assert cost.first_run_from(steps, 0.5) == 3
    assert cost.first_run_from(steps, 1.0) == 4      # none is left
    with pytest.raises(ValueError, match="fraction = 1.5"):
        cost.first_run_from(steps, 1.5)


def test_parked_atom_steps_count_each_exit_to_the_runs_end():
    # three run commands of 0, 100 and 100 steps: a disk logged at step 100
    # is carried through the last 100, one at step 200 through none
    loops = [(0.0, 0, 900), (1.0, 100, 900), (1.0, 100, 900)]
    assert cost.parked_atom_steps([100, 100, 200], loops) == 200
    assert cost.parked_atom_steps([], loops) == 0
    with pytest.raises(cost.DataError, match="outside"):
        cost.parked_atom_steps([250], loops)
