"""The code names no tracker issue: the tracker is not in the repository, so a comment or docstring
says what a thing is, or names the docs page that describes it (docs/*.md and CHANGELOG.md keep
their history)."""

from __future__ import annotations

import pathlib
import re

REPO = pathlib.Path(__file__).resolve().parents[1]
CHECKED = ("ccav_ws/src", "tests", "scripts")
# Python, shell, build and package files, configuration, interface definitions
SOURCE_NAME = re.compile(r"\.(py|sh|cmake|txt|cfg|toml|xml|ya?ml|msg|srv|action)$")
SKIPPED_DIRS = {"build", "install", "log", "__pycache__"}
ISSUE_NUMBER = re.compile(r"\bissues? ?#?[0-9]+", re.IGNORECASE)


def _source_files() -> list[pathlib.Path]:
    files = []
    for folder in CHECKED:
        for path in (REPO / folder).rglob("*"):
            parts = path.relative_to(REPO).parts
            if SOURCE_NAME.search(path.name) and path.is_file() and not SKIPPED_DIRS & set(parts):
                files.append(path)
    return files


def test_the_code_names_no_tracker_issue() -> None:
    files = _source_files()
    assert any(path.suffix == ".py" for path in files)
    mentions = [
        f"{path.relative_to(REPO)}:{number}: {line.strip()}"
        for path in files
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1)
        if ISSUE_NUMBER.search(line)
    ]
    assert not mentions, "\n".join(mentions)
