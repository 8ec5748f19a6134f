"""workflow/checkpoint.py on made-up run directories: reading a checkpoint,
cutting the outputs back to it, dropping repeated frames, and starting
afresh when the attempt differs. (The silo deck's kill-and-resume is in
tests/test_beverloo.py.)"""
import json

import pytest

from workflow import checkpoint


def frame(step, ids):
    atoms = "".join(f"{i} 1 0.{i} 0.5\n" for i in ids)
    return (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(ids)}\n"
            "ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n-0.5 0.5\n"
            f"ITEM: ATOMS id type x y\n{atoms}")


def write_checkpoint(d, step=200, t=0.2, data="checkpoint_200.data"):
    (d / data).write_text("state\n")
    (d / checkpoint.CHECKPOINT).write_text(
        f"variable ck_step index {step}\nvariable ck_t index {t}\n"
        f"variable ck_data index {data}\n"
        "variable ck_dumps string 'traj.dump'\n"
        "variable ck_tables string 'table.txt'\nvariable ck_n_out index 17\n")


SIGNATURE = {"deck": "decks/silo.in", "engine": "lammps", "variables": {"a": "10"}}


def test_read_checkpoint(tmp_path):
    write_checkpoint(tmp_path)
    ck = checkpoint.read(tmp_path)
    assert ck["step"] == 200 and ck["t"] == 0.2 and ck["n_out"] == "17"
    assert ck["dumps"] == ["traj.dump"] and ck["tables"] == ["table.txt"]
    (tmp_path / "checkpoint_200.data").unlink()
    with pytest.raises(checkpoint.CheckpointError, match="missing"):
        checkpoint.read(tmp_path)
    assert checkpoint.read(tmp_path / "nowhere") is None


def test_dump_is_cut_back_and_a_partial_frame_dropped(tmp_path):
    dump = tmp_path / "traj.dump"
    partial = frame(300, [1, 2, 3])[:-12]          # killed while writing
    dump.write_text(frame(100, [1, 2]) + frame(200, [1, 2, 3]) + frame(300, [1]) + partial)
    assert [s for s, _ in checkpoint.dump_frames(dump.read_text())] == [100, 200, 300]
    checkpoint.cut_dump(dump, 200)
    assert dump.read_text() == frame(100, [1, 2]) + frame(200, [1, 2, 3])


def test_repeated_frames_keep_the_first(tmp_path):
    """The resumed run writes the checkpoint's frame again (an exit frame
    then empty): the first copy stays."""
    dump = tmp_path / "exits.dump"
    dump.write_text(frame(100, [4]) + frame(200, [5, 6]) + frame(200, []) + frame(300, [7]))
    checkpoint.drop_repeated_frames(dump)
    assert dump.read_text() == frame(100, [4]) + frame(200, [5, 6]) + frame(300, [7])


def test_table_is_cut_back(tmp_path):
    table = tmp_path / "table.txt"
    table.write_text("# t n\n0.1 1\n0.2 2\n0.30000001 3\n# t n\n0.4 4\n0.5 5")
    checkpoint.cut_table(table, 0.2 * (1 + 1e-12))
    assert table.read_text() == "# t n\n0.1 1\n0.2 2\n# t n\n"


def test_prepare_resumes_only_the_same_attempt(tmp_path):
    assert checkpoint.prepare(tmp_path, SIGNATURE) is None      # a fresh run
    assert json.loads((tmp_path / checkpoint.ATTEMPT).read_text()) == SIGNATURE
    write_checkpoint(tmp_path)
    (tmp_path / "traj.dump").write_text(frame(200, [1]) + frame(300, [1]))
    (tmp_path / "table.txt").write_text("0.2 1\n0.3 2\n")
    ck = checkpoint.prepare(tmp_path, SIGNATURE)
    assert ck["step"] == 200
    assert (tmp_path / "traj.dump").read_text() == frame(200, [1])
    assert (tmp_path / "table.txt").read_text() == "0.2 1\n"
    checkpoint.finish(tmp_path, ck)
    assert not (tmp_path / checkpoint.CHECKPOINT).exists()
    assert not list(tmp_path.glob("checkpoint_*.data"))
    # another hole: the checkpoint is not this run's, start afresh
    write_checkpoint(tmp_path)
    other = {**SIGNATURE, "variables": {"a": "12"}}
    assert checkpoint.prepare(tmp_path, other) is None
    assert not (tmp_path / checkpoint.CHECKPOINT).exists()
    assert json.loads((tmp_path / checkpoint.ATTEMPT).read_text()) == other
