"""Shared fixtures: the user's cache (flexdyn reduce's default files) in a temporary folder."""

import pytest


@pytest.fixture(autouse=True)
def _cache_in_tmp(tmp_path_factory, monkeypatch):
    """``flexdyn.models.reduced.store.cache_folder`` under pytest's temporary folder, never ~/.cache."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path_factory.getbasetemp() / "cache"))
