"""The pyribs examples run as shown: the one of docs/python.md, and examples/pyribs_cma_me.py
at a tiny budget."""

import re
import subprocess
import sys

import pytest

from conftest import REPO, binary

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


def test_the_example_script_runs_and_its_run_replays(tmp_path):
    out = tmp_path / "cma-me"
    done = subprocess.run(
        [sys.executable, str(REPO / "examples" / "pyribs_cma_me.py"), "--trials-budget", "120",
         "--emitters", "2", "--batch", "10", "--out", str(out), "--sheepdog", str(binary())],
        capture_output=True, text=True, timeout=600,
    )
    assert done.returncode == 0, done.stderr
    assert "saved" in done.stdout and "matches the archive's record" in done.stdout, done.stdout
    assert (out / "archive.ron").exists() and (out / "metrics.csv").exists()
