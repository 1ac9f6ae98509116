"""Checks that run with the suite (and so in CI): ruff on the Python, snakefmt on the workflow."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def _tool(name: str) -> Path:
    path = BIN / name
    if not path.exists():
        pytest.fail(f"{name} is not installed next to {sys.executable}; it is in the test extra of pyproject.toml")
    return path


def test_ruff_finds_nothing():
    """pyproject.toml [tool.ruff] says which rules; `ruff check --fix` repairs most findings."""
    done = subprocess.run([_tool("ruff"), "check", "--no-cache", "--output-format", "concise", "."],
                          cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_snakefmt_leaves_the_workflow_unchanged():
    """`snakefmt Snakefile workflow/` reformats what this finds."""
    done = subprocess.run([_tool("snakefmt"), "--check", "Snakefile", "workflow/"],
                          cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
