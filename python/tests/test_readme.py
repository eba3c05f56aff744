"""The README's pyribs example runs as shown."""

import re

import pytest

from conftest import REPO

pytest.importorskip("ribs")


def test_the_readme_example_runs_as_shown(tmp_path, monkeypatch, cli_json):
    readme = (REPO / "README.md").read_text()
    section = readme.split("## From Python", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(code.strip().splitlines()) <= 15, "a short example"
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})
    replayed = cli_json("replay", "--archive", tmp_path / "cma-me-easy" / "archive.ron", "--best", "--headless")
    assert replayed["matches_record"] is True
