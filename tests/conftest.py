import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(0)


def random_q(rng, size):
    """Random joint vectors within the sheet arm's limits, shape (size, 3)."""
    return np.column_stack([rng.uniform(-np.pi, np.pi, size), rng.uniform(-np.pi, np.pi, size),
                            rng.uniform(5, 10, size)])
