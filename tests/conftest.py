"""Shared fixtures: one synthesised design per session (the solver runs once)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from sumo_lpv.lpv.design import Design, DesignSettings, load_design, synthesize_design

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(scope="session")
def fresh_design() -> Design:
    """The default settings solved now, not read from the shipped file."""
    return synthesize_design(DesignSettings())


@pytest.fixture(scope="session")
def shipped_design() -> Design:
    return load_design()


@pytest.fixture(scope="session")
def networks(tmp_path_factory):
    """Paths of the synthetic test networks, built once per session."""
    import sumo_networks

    root = tmp_path_factory.mktemp("networks")
    return {name: getattr(sumo_networks, name)(root / name)
            for name in ("straight", "curve", "ring", "signalled", "grid3")}
