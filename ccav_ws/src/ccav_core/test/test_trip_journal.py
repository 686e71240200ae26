"""The fleet's trip journal: a restarted fleet drives only the trips without a result."""

import pytest

from ccav_core.sim.trip_journal import TripJournal, read_journal

PLAN = [("two_layer_0", 0, "two_layer", 3, 9), ("shortest_time_0", 0, "shortest_time", 3, 9)]


def test_no_journal_is_an_empty_one(tmp_path) -> None:
    state = read_journal(tmp_path / "none.jsonl")
    assert state.plan is None and not state.recorded and state.remaining() == []


def test_the_plan_and_the_recorded_trips_read_back(tmp_path) -> None:
    path = tmp_path / "state" / "journal.jsonl"
    journal = TripJournal(path)
    journal.write_plan(PLAN)
    journal.write_recorded("two_layer_0", 0)
    journal.write_clock(120.5)
    journal.write_clock(110.0)
    state = read_journal(path)
    assert state.plan == PLAN and state.recorded == {("two_layer_0", 0)}
    assert state.clock_s == 120.5
    assert state.remaining() == PLAN[1:]


def test_a_torn_last_line_is_skipped_then_cut_off_before_the_next_append(tmp_path) -> None:
    path = tmp_path / "journal.jsonl"
    journal = TripJournal(path)
    journal.write_plan(PLAN)
    with open(path, "a") as file:
        file.write('{"recorded": ["two_lay')  # killed while writing
    assert read_journal(path).remaining() == PLAN
    TripJournal(path).write_recorded("shortest_time_0", 0)  # the restarted fleet's
    assert read_journal(path).remaining() == PLAN[:1]


def test_a_broken_line_before_the_last_is_refused(tmp_path) -> None:
    path = tmp_path / "journal.jsonl"
    path.write_text('{"recorded": 3}\n{"recorded": ["a", 1]}\n')
    with pytest.raises(ValueError, match="line 1"):
        read_journal(path)
    path.write_text('{"clock": NaN}\n{"recorded": ["a", 1]}\n')
    with pytest.raises(ValueError, match="line 1"):
        read_journal(path)
