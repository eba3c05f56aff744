"""Shared by the package's tests: the `sheepdog` command they hold the package to."""

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def pytest_sessionfinish(session, exitstatus):
    """Under SHEEPDOG_NO_SKIP=1 (as `.ci/run` sets) a skipped test fails the run, so that CI
    runs everything."""
    if os.environ.get("SHEEPDOG_NO_SKIP", "") in ("", "0"):
        return
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    skipped = reporter.stats.get("skipped", []) if reporter else []
    if skipped:
        for report in skipped:
            print(f"\nSKIPPED {report.nodeid}: {report.longrepr}, and SHEEPDOG_NO_SKIP is set")
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def binary() -> Path:
    """The `sheepdog` command the tests hold the package to."""
    given = os.environ.get("SHEEPDOG_BIN")
    if given:
        return Path(given)
    for profile in ("debug", "release"):
        path = REPO / "target" / profile / "sheepdog"
        if path.exists():
            return path
    subprocess.run(
        ["cargo", "build", "--locked", "--no-default-features", "--bin", "sheepdog"],
        cwd=REPO,
        check=True,
    )
    return REPO / "target" / "debug" / "sheepdog"


@pytest.fixture(scope="session")
def cli():
    """Runs `sheepdog ARGS` and returns its standard output; a failure fails the test."""
    binary_path = binary()

    def run(*args, check=True):
        done = subprocess.run(
            [str(binary_path), *map(str, args)],
            cwd=REPO,
            capture_output=True,
            text=True,
            timeout=600,
        )
        if check and done.returncode != 0:
            raise AssertionError(f"sheepdog {' '.join(map(str, args))} failed:\n{done.stderr}")
        return done

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args: json.loads(cli(*args, "--json").stdout)


def write_genome(path: Path, weights) -> Path:
    """A genome file as `sheepdog evaluate --genome` reads it: floats written to round-trip."""
    path.write_text("[" + ", ".join(repr(float(w)) for w in weights) + "]")
    return path
