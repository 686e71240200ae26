"""Every bad input to the CLI prints one line `ccav: <message>` and a non-zero status (docs/cli.md);
--debug shows the traceback instead; --version prints the package version."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest
from conftest import SMALL_SCENARIO, ccav, ccav_in_process

PACKAGE_XML = (
    Path(__file__).resolve().parents[1] / "ccav_ws" / "src" / "ccav_bringup" / "package.xml"
)


def assert_one_line(result: subprocess.CompletedProcess, expected: str, status: int = 2) -> None:
    assert result.returncode == status, (result.returncode, result.stderr)
    assert result.stderr.startswith("ccav: ") and result.stderr.count("\n") == 1, result.stderr
    assert "Traceback" not in result.stderr and expected in result.stderr, result.stderr


@pytest.fixture(scope="module")
def files(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("bad")
    (folder / "typo.yaml").write_text("gama_mbps: 55\n")
    (folder / "broken.yaml").write_text("network: [unclosed\n  x: 1\n")
    (folder / "text.mcap").write_text("not a bag\n")  # 10 bytes
    (folder / "a_file").write_text("")
    return folder


SMALL = str(SMALL_SCENARIO)
CASES = {  # name: (arguments, what the one line must say)
    "missing scenario": (
        ("cells", "--scenario", "nothere.yaml"),
        "scenario: path: no such scenario file or packaged scenario: nothere.yaml",
    ),
    "misspelt key": (
        ("cells", "--scenario", "typo.yaml"),
        "scenario: gama_mbps: unknown key (did you mean gamma_mbps?)",
    ),
    "broken YAML": (
        ("route", "0", "1", "--scenario", "broken.yaml"),
        "scenario: path: broken.yaml is not valid YAML",
    ),
    "negative gamma": (
        ("route", "0", "1", "--gamma", "-5"),
        "argument --gamma: gamma must be a finite number",
    ),
    "zero gamma": (("route", "0", "1", "--gamma", "0"), "not '0'"),
    "NaN gamma": (("cells", "--gamma", "nan"), "not 'nan'"),
    "gamma not a number": (
        ("scenario", "export", "--gamma", "fast", "--output", "x.json"),
        "not 'fast'",
    ),
    "goal not an id": (
        ("route", "0", "x"),
        "argument goal: invalid int value: 'x' (see `ccav route --help`)",
    ),
    "unknown option": (("route", "0", "1", "--bogus"), "unrecognized arguments: --bogus"),
    "no start and goal": (("route",), "route: give START and GOAL"),
    "unknown goal": (
        ("route", "0", "99999", "--scenario", SMALL),
        "goal 99999 is not an intersection id in [0, ",
    ),
    "unknown algorithm": (
        ("route", "0", "1", "--algorithm", "dijkstra", "--json", "--scenario", SMALL),
        "unknown algorithm 'dijkstra'; one of ['two_layer', ",
    ),
    "missing bag (eval)": (("eval", "missing.mcap"), "missing.mcap: No such file or directory"),
    "missing bag (info)": (
        ("bag", "info", "missing.mcap"),
        "missing.mcap: No such file or directory",
    ),
    "missing bag (recover)": (
        ("bag", "recover", "missing.mcap"),
        "missing.mcap: No such file or directory",
    ),
    "text file (info)": (("bag", "info", "text.mcap"), "text.mcap: not an MCAP file"),
    "text file (eval)": (("eval", "text.mcap"), "text.mcap: not an MCAP file"),
    "output below a file": (
        ("cctc", "figures", "--output", "a_file/figures"),
        "a_file/figures: not a directory",
    ),
    "export below a file": (
        ("scenario", "export", "--scenario", SMALL, "--gamma", "55", "--output", "a_file/x.json"),
        "a_file: not a directory",
    ),
    "missing batch file": (
        ("route", "--batch", "nothere.jsonl", "--scenario", SMALL),
        "nothere.jsonl: No such file",
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_is_one_line_and_status_2(files, name) -> None:
    arguments, expected = CASES[name]
    result = ccav_in_process(*arguments, cwd=files)
    assert_one_line(result, expected)
    assert result.stdout == ""


def test_gamma_zero_never_routes_at_the_default(files) -> None:
    result = ccav("route", "0", "1", "--gamma", "0", "--json", cwd=files)
    assert result.returncode == 2 and '"gamma_used_mbps"' not in result.stdout


def test_debug_shows_the_traceback_before_or_after_the_command(files) -> None:
    for arguments in (
        ("--debug", "bag", "info", "text.mcap"),
        ("bag", "info", "text.mcap", "--debug"),
    ):
        result = ccav(*arguments, cwd=files)
        assert result.returncode != 0 and "Traceback" in result.stderr
        assert result.stderr.rstrip().endswith(
            "NotAnMcapFile: text.mcap: not an MCAP file (no MCAP magic bytes at its start)"
        )


def test_version_is_the_package_version() -> None:
    result = ccav("--version")
    assert result.returncode == 0, result.stderr
    version = ElementTree.parse(PACKAGE_XML).getroot().findtext("version")
    assert re.fullmatch(r"\d+\.\d+\.\d+", version) and result.stdout == f"ccav {version}\n"


def test_help_names_every_command_without_loading_the_core() -> None:
    """--help (and a command's --help) imports neither numpy, rclpy, matplotlib nor ccav_core."""
    probe = (
        "import sys, runpy\nsys.argv = ['ccav', *sys.argv[1:]]\n"
        "try:\n    runpy.run_module('ccav_bringup.cli', run_name='__main__')\nexcept SystemExit:\n    pass\n"
        "heavy = sorted(m for m in ('numpy', 'rclpy', 'matplotlib', 'ccav_core', 'scipy') if m in sys.modules)\n"
        "print('HEAVY', heavy)\n"
    )
    for arguments in ((), ("route",), ("bag", "info")):
        result = subprocess.run(
            [sys.executable, "-c", probe, *arguments, "--help"],
            capture_output=True,
            text=True,
            env=dict(os.environ),
            timeout=60,
        )
        assert result.returncode == 0, result.stderr
        assert result.stdout.splitlines()[-1] == "HEAVY []", result.stdout[-500:]
    assert all(command in result.stdout for command in ("info", "--verbose", "--json"))


def test_bag_info_and_eval_of_a_good_and_a_torn_recording(tmp_path) -> None:
    from rclpy.serialization import serialize_message

    from ccav_bringup.bag import BagWriter
    from ccav_msgs.msg import RateReport

    good = tmp_path / "good.mcap"
    writer = BagWriter(good)
    for bs in (10, 2):
        writer.add_topic(f"/ccav/bs_{bs}/cell_control", "ccav_msgs/msg/RateReport")
        writer.write(f"/ccav/bs_{bs}/cell_control", serialize_message(RateReport()), 10**18 + bs, 0)
    writer.close()
    (tmp_path / "torn.mcap").write_bytes(good.read_bytes()[:-200])
    result = ccav("bag", "info", "good.mcap", cwd=tmp_path)
    assert result.returncode == 0 and result.stderr == "", result.stderr
    lines = result.stdout.splitlines()
    assert lines[0] == "Files:             good.mcap" and "Storage id:        mcap" in lines
    assert (
        lines.index("Messages:          2")
        < next(i for i, t in enumerate(lines) if "bs_2/" in t)
        < next(i for i, t in enumerate(lines) if "bs_10/" in t)
    )
    torn = ccav("bag", "info", "torn.mcap", cwd=tmp_path)
    assert (
        torn.returncode == 0
        and "INCOMPLETE" in torn.stdout
        and "`ccav bag recover torn.mcap`" in torn.stdout
    )
    assert_one_line(ccav("eval", "torn.mcap", cwd=tmp_path), "`ccav bag recover torn.mcap`")
    as_json = ccav("bag", "info", "torn.mcap", "--json", cwd=tmp_path)
    assert as_json.returncode == 0 and '"complete": false' in as_json.stdout
