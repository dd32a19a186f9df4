"""Shared fixtures."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def sem_base():
    """SEMParams of the baseline case ``cases/sem_aero.toml`` (one source for every test)."""
    from astpe_mdao.case import load_case
    from astpe_mdao.studies.sem_aero import sem_params

    return sem_params(load_case(ROOT / "cases" / "sem_aero.toml").data["vehicle"])
