"""The order of ready jobs (workflow/scheduling.py): longest chain first."""
import json

import pytest

from workflow import scheduling

BED = "settle/D~0.025"
LONG = "hopper/a~8_mu~0.5_mu_wall~0.5_t_max~5_t_quiet~0.1"
SHORT = "hopper/a~7"


def record(tmp_path, runs, figures=None):
    path = tmp_path / "bench_tiers.json"
    path.write_text(json.dumps({"tiers": [{"tier": "figures", "profile": {
        "job_seconds_by_run": runs, "figure_seconds": figures or {}}}]}))
    return path


def test_a_bed_waits_for_its_longest_discharge(tmp_path):
    path = record(tmp_path, {BED: 10.0, LONG: 40.0, SHORT: 20.0, "fluid/default": 45.0})
    assert scheduling.run_priority("settle", "D~0.025", path) == pytest.approx(50.0, abs=0.01)
    assert scheduling.run_priority("hopper", "a~7", path) == pytest.approx(20.0, abs=0.01)
    # the bed goes before a longer job that nothing waits for
    assert scheduling.run_priority("settle", "D~0.025", path) > \
        scheduling.run_priority("fluid", "default", path)


def test_an_unrecorded_run_gets_its_scenes_median(tmp_path):
    path = record(tmp_path, {LONG: 40.0, SHORT: 20.0, "hopper/a~5": 6.0})
    assert scheduling.run_priority("hopper", "a~9", path) == pytest.approx(20.0, abs=0.01)
    assert scheduling.run_priority("vibrate", "default", path) == pytest.approx(0.0, abs=0.01)


def test_a_name_the_schema_no_longer_parses_keeps_its_own_seconds(tmp_path):
    path = record(tmp_path, {BED: 10.0, "hopper/no_such_input~1": 99.0})
    assert scheduling.run_priority("settle", "D~0.025", path) == pytest.approx(10.0, abs=0.01)
    assert scheduling.run_priority("hopper", "no_such_input~1", path) == pytest.approx(99.0, abs=0.01)


def test_no_record_orders_nothing(tmp_path):
    missing = tmp_path / "none.json"
    assert scheduling.run_priority("settle", "default", missing) == pytest.approx(0.0, abs=0.01)
    assert scheduling.figure_priority("fig6", missing) == 0.0
    broken = tmp_path / "broken.json"
    broken.write_text("{")
    assert scheduling.run_priority("settle", "default", broken) == pytest.approx(0.0, abs=0.01)


def test_figures_take_their_scripts_seconds(tmp_path):
    path = record(tmp_path, {}, {"fig7": 10.1})
    assert scheduling.figure_priority("fig7", path) == 10.1
    assert scheduling.figure_priority("fig6", path) == 0.0


def test_a_new_bed_ranks_with_the_recorded_beds_chains(tmp_path):
    path = record(tmp_path, {BED: 10.0, LONG: 40.0, SHORT: 20.0})
    # the settle scene's one recorded chain: 10 + 40
    assert scheduling.run_priority("settle", "D~0.03", path) == pytest.approx(50.0, abs=0.01)


def test_a_malformed_record_orders_nothing(tmp_path):
    for text in ('{"tiers": [null]}', '{"tiers": [{"profile": {"job_seconds_by_run": [1]}}]}',
                 '{"tiers": 3}'):
        path = tmp_path / "bad.json"
        path.write_text(text)
        scheduling.recorded.cache_clear()
        scheduling._chains.cache_clear()
        assert scheduling.run_priority("settle", "default", path) == pytest.approx(0.0, abs=0.01)


def test_a_failed_tier_orders_nothing(tmp_path):
    """A build that failed timed only part of its runs: its seconds would
    put the runs it never reached last."""
    path = tmp_path / "bench_tiers.json"
    path.write_text(json.dumps({"tiers": [{"tier": "figures", "exit_status": 1, "profile": {
        "job_seconds_by_run": {SHORT: 19.0}, "figure_seconds": {"fig4": 4.0}}}]}))
    assert scheduling.run_priority("hopper", "a~7", path) == pytest.approx(0.0, abs=0.01)
    assert scheduling.figure_priority("fig4", path) == 0.0


def test_a_failed_tier_keeps_the_completed_record(tmp_path):
    from workflow import bench_tiers
    stem = tmp_path / "bench_tiers"
    done = {"tier": "figures", "exit_status": 0, "wall_seconds": 611.0}
    bench_tiers.save(stem, [done])
    bench_tiers.save(stem, [{"tier": "figures", "exit_status": 1, "wall_seconds": 28.3}])
    assert json.loads(stem.with_suffix(".json").read_text())["tiers"] == [done]
    # a completed build replaces it
    again = {**done, "wall_seconds": 600.0}
    bench_tiers.save(stem, [again])
    assert json.loads(stem.with_suffix(".json").read_text())["tiers"] == [again]


def test_the_repeats_of_timed_runs_take_turns(tmp_path):
    """make bench's second repeats start after every first one, the third
    after every second, whatever their chains: a long first repeat before
    a short second one, a second before any third."""
    path = record(tmp_path, {BED: 10.0, LONG: 40.0, SHORT: 20.0})
    first = [scheduling.run_priority("hopper", "a~7", path),
             scheduling.run_priority("vibrate", "default", path)]
    second = [scheduling.run_priority("settle", "D~0.025_repeat~2", path),
              scheduling.run_priority("hopper", "a~7_repeat~2", path)]
    third = [scheduling.run_priority("hopper", "a~7_repeat~3", path)]
    assert min(first) > max(second) and min(second) > max(third)
    assert scheduling.run_priority("vibrate", "default", path) \
        - scheduling.run_priority("vibrate", "repeat~2", path) == pytest.approx(
            scheduling.REPEAT_STEP, abs=1e-6)


def test_a_later_tier_is_timed_alone_only_on_the_earlier_tiers_build(tmp_path):
    """bench-tiers times a tier as a fresh clone builds it: its own runs
    not yet made, the runs it shares with an earlier tier all made."""
    from workflow import bench_tiers
    paths = {t: bench_tiers.made_by(bench_tiers.tier_runs(t), tmp_path)
             for t in ("figures", "studies", "beverloo", "fidelity")}
    earlier = paths["figures"] | paths["studies"] | paths["beverloo"]
    shared, own = paths["fidelity"] & earlier, paths["fidelity"] - earlier
    assert shared and own
    refusal = bench_tiers.root_refusal(tmp_path, ["fidelity"])
    assert refusal and "reuses" in refusal and "has not finished" in refusal
    # timed in the same call, the earlier tiers make what it reuses
    assert bench_tiers.root_refusal(
        tmp_path, ["figures", "studies", "beverloo", "fidelity"]) is None
    # without the beverloo tier, one of its runs is missing
    assert "beverloo tier" in bench_tiers.root_refusal(
        tmp_path, ["figures", "studies", "fidelity"])
    for p in sorted(shared):
        p.mkdir(parents=True, exist_ok=True)
        (p / "done.json").write_text("{}")
    assert bench_tiers.root_refusal(tmp_path, ["fidelity"]) is None
    # but not a root where one of its own runs has finished
    mine = sorted(own)[0]
    mine.mkdir(parents=True)
    (mine / "done.json").write_text("{}")
    refusal = bench_tiers.root_refusal(tmp_path, ["fidelity"])
    assert refusal and "own runs" in refusal and str(mine) in refusal
    # tiers out of order, repeated or unknown
    assert "order" in bench_tiers.root_refusal(tmp_path, ["studies", "figures"])
    assert "order" in bench_tiers.root_refusal(tmp_path, ["figures", "figures"])
    assert "unknown tier" in bench_tiers.root_refusal(tmp_path, ["paper"])


def test_a_configurations_1_and_2_rank_runs_run_one_after_the_other(tmp_path):
    """Runs that differ in np alone share their priority, tie-break
    included, and unrecorded runs of other configurations of the scene's
    median break their tie otherwise: make bench's 1- and 2-rank runs of a
    configuration go one after the other; the tie-break stays below 0.01 s."""
    path = record(tmp_path, {"silo/N~5000": 30.0})
    one = scheduling.run_priority("silo", "loop_timing~1_t_run~0.15", path)
    two = scheduling.run_priority("silo", "loop_timing~1_np~2_t_run~0.15", path)
    other = scheduling.run_priority("silo", "engine~liggghts_loop_timing~1_t_run~0.15", path)
    assert one == two and one != other
    assert 30.0 <= min(one, other) and max(one, other) < 30.01
