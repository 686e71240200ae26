"""The run's progress: the fleet's /diagnostics read as phases, the ETA, the status line on a
terminal and the plain lines in a log (no ROS)."""

from __future__ import annotations

import io

import pytest

from ccav_bringup.progress import Eta, ProgressDisplay, Status, fleet_status, render

SURVEY = {"phase": "survey", "survey_passes_done": "4", "survey_passes_total": "9"}


class FakeTerminal(io.StringIO):
    def isatty(self) -> bool:
        return True


class Clock:
    def __init__(self) -> None:
        self.now_s = 0.0

    def __call__(self) -> float:
        return self.now_s


def test_each_phase_of_the_fleet_reads_as_a_status() -> None:
    assert fleet_status({**SURVEY, "survey_reports": "972000"}) == Status(
        "survey", 4, 9, "passes", "972,000 reports sent"
    )
    judging = {"phase": "converging", "survey_reports": "2000", "ratemap_reports_judged": "500"}
    assert fleet_status(judging) == Status(
        "rate map", 500, 2000, "reports judged", "building the cells"
    )
    # the rate map has judged the survey: the cells must then stay unchanged for settle_s
    settling = {**judging, "ratemap_reports_judged": "2000", "quiet_s": "7.25", "settle_s": "3"}
    assert fleet_status(settling) == Status("settling", 3, 3.0, "s", "cells and ESM unchanged")
    trips = {"phase": "trips", "trips_done": "5", "trips_total": "12", "active_avs": "4"}
    assert fleet_status(trips).detail == "4 driving"
    assert fleet_status({**trips, "held_avs": "2"}).detail == "4 driving, 2 held at origin"
    assert fleet_status({**trips, "trips_done": "12"}).finished
    assert fleet_status({**trips, "phase": "done", "trips_done": "12"}).finished


@pytest.mark.parametrize(
    "values",
    [
        {},
        {"phase": "done"},  # refused its scenario: no trips
        {"phase": "done", "trips_done": "0", "trips_total": "0"},
        {"phase": "survey", "survey_passes_done": "x", "survey_passes_total": "9"},
        {"phase": "survey", "survey_passes_done": "1", "survey_passes_total": "0"},
        {"phase": "converging", "quiet_s": "nan", "settle_s": "3"},
        {"phase": "trips", "trips_done": "1"},
        {"phase": "reticulating", "trips_done": "1", "trips_total": "2"},
    ],
)
def test_values_that_say_nothing_usable_give_no_status(values) -> None:
    assert fleet_status(values) is None


def test_the_eta_follows_the_recent_rate_and_restarts_with_each_phase() -> None:
    eta = Eta(window_s=10.0)
    assert eta.update(Status("survey", 0, 100, "passes"), 0.0) is None  # not moving yet
    assert eta.update(Status("survey", 10, 100, "passes"), 1.0) == pytest.approx(9.0)
    for t in range(2, 21):  # the rate drops to 1 per second: the window forgets the fast start
        eta.update(Status("survey", 8 + t, 100, "passes"), float(t))
    assert eta.update(Status("survey", 29, 100, "passes"), 21.0) == pytest.approx(71.0)
    assert eta.update(Status("trips", 0, 10, "trips"), 22.0) is None  # a new phase, no rate
    assert eta.update(Status("trips", 10, 10, "trips"), 23.0) == 0.0


def test_a_status_line_has_its_bar_counts_detail_and_eta() -> None:
    status = Status("survey", 4, 9, "passes", "972,000 reports sent")
    line = render(status, 65.0, bar=True)
    assert line == (
        "[ccav] survey [==========>             ]  44% 4/9 passes, 972,000 reports sent, ETA 1:05"
    )
    assert render(status, None, bar=False) == (
        "[ccav] survey  44% 4/9 passes, 972,000 reports sent"
    )
    assert render(Status("settling", 2.5, 3.0, "s"), 4000.0, bar=False).endswith(
        "2.5/3 s, ETA 1:06:40"
    )
    assert "ETA" not in render(Status("trips", 12, 12, "trips"), 0.0, bar=True)


def test_on_a_terminal_the_line_is_redrawn_in_place_with_other_output_above_it() -> None:
    terminal, clock = FakeTerminal(), Clock()
    display = ProgressDisplay(terminal, clock=clock, delay_s=0.0)
    display.update(Status("trips", 1, 4, "trips"))
    display.write_line("[WARN] [ccav.router]: something\n")
    clock.now_s = 1.0
    display.update(Status("trips", 2, 4, "trips"))
    display.close()
    text = terminal.getvalue()
    assert "\n" not in text.replace("[WARN] [ccav.router]: something\n", "")  # one line, redrawn
    frames = [frame.removeprefix("\033[K") for frame in text.split("\r")]
    assert frames[1].startswith("[ccav] trips [")
    # the log line is written over the cleared status line, which is then drawn again under it
    assert frames[2] == "[WARN] [ccav.router]: something\n" + frames[1]
    assert frames[3].startswith("[ccav] trips [============") and "2/4 trips" in frames[3]
    assert text.endswith("\r\033[K")  # closed: the cursor is back on a clean line


def test_in_a_log_there_are_plain_lines_a_few_per_phase() -> None:
    log, clock = io.StringIO(), Clock()
    display = ProgressDisplay(log, plain_period_s=15.0, clock=clock, delay_s=0.0)
    for second in range(40):  # one update per second, as the fleet's diagnostics come
        clock.now_s = float(second)
        display.update(Status("survey", min(second, 30), 30, "passes"))
    display.update(Status("trips", 0, 2, "trips"))
    display.write_line("a node's line")
    lines = log.getvalue().splitlines()
    # the phase's first update, one per 15 s, its end once (not again while it stays ended)
    assert [line.split(" ")[1] for line in lines[:3]] == ["survey"] * 3
    assert "0/30" in lines[0] and "15/30" in lines[1] and "30/30" in lines[2]
    assert lines[3].startswith("[ccav] trips") and lines[4] == "a node's line"
    assert len(lines) == 5 and "\r" not in log.getvalue() and "\033" not in log.getvalue()


def test_a_job_quicker_than_the_delay_shows_nothing_and_a_slower_one_shows_from_then_on() -> None:
    log, clock = io.StringIO(), Clock()
    display = ProgressDisplay(log, clock=clock, delay_s=1.0)
    display.update(Status("evaluation", 0.5, 2.0, "MB read"))
    clock.now_s = 0.9
    display.update(Status("evaluation", 1.0, 2.0, "MB read"))
    assert log.getvalue() == ""  # an error now would stay one line
    clock.now_s = 1.0
    display.update(Status("evaluation", 2.0, 2.0, "MB read"))
    assert log.getvalue() == "[ccav] evaluation 100% 2/2 MB read\n"
