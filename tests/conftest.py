"""Shared fixtures. The real records in ../shared/data are optional: tests that need them skip
cleanly on a fresh clone."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SHARED_DATA = Path(os.environ.get("HEAVECOMP_SHARED_DATA", REPO.parent / "shared" / "data"))


@pytest.fixture
def shared_data() -> Path:
    if not SHARED_DATA.is_dir():
        pytest.skip(f"real records not available ({SHARED_DATA})")
    return SHARED_DATA


@pytest.fixture
def heave_csv(tmp_path):
    """Writes a small heave CSV from rows and returns its path."""

    def write(text: str, name: str = "heave.csv") -> Path:
        p = tmp_path / name
        p.write_text(text)
        return p

    return write
