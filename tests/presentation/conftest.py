"""Each test's figures closed after it (pyplot keeps every figure it made until closed)."""

import matplotlib.pyplot as plt
import pytest


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")
