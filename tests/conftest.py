"""Shared fixtures: one synthesised design per session (the solver runs once)."""

from __future__ import annotations

import pytest

from sumo_lpv.lpv.design import Design, DesignSettings, load_design, synthesize_design


@pytest.fixture(scope="session")
def fresh_design() -> Design:
    """The default settings solved now, not read from the shipped file."""
    return synthesize_design(DesignSettings())


@pytest.fixture(scope="session")
def shipped_design() -> Design:
    return load_design()
