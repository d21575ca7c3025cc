"""Momentum persistence (paper Discussion: ~70% carried per step, < 1% of the energy after seven)."""
import numpy as np
import pytest

from walklib import Walker
from walklib.persistence import persistence


def test_paper_figures():
    p = persistence(Walker(), n_steps=10)
    # Paper: "About 70% of the forward momentum from one step is carried into the next".
    assert p.carry_fraction == pytest.approx(0.70, abs=0.05)
    # Paper: "less than 1% of the forward kinetic energy persists beyond seven steps".
    assert p.steps.energy_fraction.iloc[7] < 0.01
    assert p.steps.energy_fraction.iloc[6] > 0.01  # ... and it does take about that long
    assert p.steps_until_energy_below(0.01) == 7


def test_decay_is_geometric_and_matches_the_linearization():
    p = persistence(Walker(), n_steps=10, perturbation=1e-6)
    carried = p.steps.carried.to_numpy()[1:]
    assert np.allclose(carried, p.carry_fraction, rtol=1e-4)
    assert np.allclose(p.steps.energy_fraction, p.steps.momentum_fraction**2)


def test_persistence_distance():
    p = persistence(Walker())
    w = Walker()
    # after one persistence distance the speed perturbation has fallen by a factor e
    assert p.carry_fraction ** (p.distance / w.step_length) == pytest.approx(np.exp(-1))


def test_bad_arguments():
    with pytest.raises(ValueError, match="n_steps must be a whole number >= 1, got 0"):
        persistence(n_steps=0)
    with pytest.raises(ValueError, match="perturbation must be between 0 and the mid-stance speed"):
        persistence(perturbation=1.0)
