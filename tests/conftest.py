"""Shared fixtures."""

import numpy as np
import pytest


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator, the same in every test."""
    return np.random.default_rng(20041004)


@pytest.fixture(scope="module")
def dask_client():
    """A LocalCluster of one worker and its client, for one test module (started at the
    module's first test that asks for it)."""
    from drake_vs.studies.dask_cluster import DaskConfig, connect

    client = connect(DaskConfig(workers=1))
    yield client
    cluster = client.cluster
    client.close()
    cluster.close()
