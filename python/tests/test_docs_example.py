"""The pyribs example of docs/python.md runs as shown."""

import re

import pytest

from conftest import REPO

pytest.importorskip("ribs")


def test_the_pyribs_example_runs_as_shown(tmp_path, monkeypatch, cli_json):
    page = (REPO / "docs" / "python.md").read_text()
    section = page.split("## CMA-ME with pyribs", 1)[1]
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(code.strip().splitlines()) <= 15, "a short example"
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "docs/python.md", "exec"), {})
    replayed = cli_json("replay", "--archive", tmp_path / "cma-me-easy" / "archive.ron", "--best", "--headless")
    assert replayed["matches_record"] is True
