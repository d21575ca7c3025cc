"""The CasADi problems: built once per shape, and never a square root or log of a negative number."""
import casadi as ca
import numpy as np
import pytest

from walklib import Walker, nlp

W = Walker()


def test_built_once_per_shape():
    assert nlp.build(nlp.Window(7)) is nlp.build(nlp.Window(7))
    assert nlp.build(nlp.Window(7)) is not nlp.build(nlp.Window(8))
    assert nlp.build(nlp.Window(7)) is not nlp.build(nlp.Window(7, objective="timing", total_time=False))


@pytest.mark.parametrize("window", [nlp.Window(6), nlp.Window(6, objective="timing", total_time=False),
                                    nlp.Window(1, end_speed=False)])
def test_every_point_inside_the_bounds_evaluates_finite(window):
    """Anywhere the solver may step (inside the variable bounds), objective, constraints and their
    derivatives are finite: the formulation takes no sqrt or log of a negative number."""
    n = window.n
    solver = nlp.build(window)
    x, p = ca.MX.sym("x", n * 3), ca.MX.sym("p", n + 5)
    out = solver.oracle()(x=x, p=p)  # the problem's own expressions: f and g of (x, p)
    f = ca.Function("fg", [x, p], [out["f"], out["g"], ca.jacobian(out["g"], x), ca.gradient(out["f"], x)])
    rng = np.random.default_rng(1)
    for _ in range(300):
        delta = rng.uniform(-0.99, 0.99, n) * W.alpha  # every landing angle the terrain allows
        lower = np.concatenate([np.zeros(n), W.alpha + delta + nlp.RISE_MARGIN, np.full(n, nlp.MIN_MIDSTANCE_SPEED)])
        point = lower + rng.exponential(0.3, 3 * n) * rng.integers(0, 2, 3 * n)  # often right on a bound
        params = np.concatenate([delta, [rng.uniform(0.05, 1.0), 0.44, rng.uniform(0, 50), W.alpha, W.step_time]])
        for value in f(point, params):
            assert np.all(np.isfinite(np.asarray(value.full() if hasattr(value, "full") else value)))


@pytest.mark.parametrize("n", [7, 32, 45])  # one short chunk; two whole chunks; two and a remainder
@pytest.mark.parametrize("window", ["work", "timing", "free end"])
def test_mapped_formulation_solves_the_same_problem(monkeypatch, n, window):
    """Long windows use IPOPT on chunks of steps mapped over the window; on windows short enough for
    both, it finds the optimum the SQP on one expression graph finds."""
    window = {"work": nlp.Window(n), "timing": nlp.Window(n, objective="timing", total_time=False),
              "free end": nlp.Window(n, end_speed=False)}[window]
    delta = np.random.default_rng(n).uniform(-0.1, 0.1, n)
    args = (window, delta, W, W.midstance_speed, W.midstance_speed, n * W.step_time)
    short = nlp.solve(*args)
    monkeypatch.setattr(nlp, "SQP_MAX_STEPS", 4)
    assert nlp.methods(n) == ("ipopt",)
    mapped = nlp.solve(*args)
    assert nlp.build(window, "ipopt").name().endswith("_mapped")
    np.testing.assert_allclose(mapped.x, short.x, atol=2e-6)


@pytest.mark.parametrize("strategy", ["min-work", "reactive", "tight"])
def test_long_terrains_meet_their_constraints(strategy):
    """600 footfalls: past SQP_MAX_STEPS, so IPOPT on the mapped formulation, re-checked by plan()."""
    from walklib import Terrain, plan
    heights = np.cumsum(np.random.default_rng(6).choice([-1, 0, 1], 588)) * 0.025
    p = plan(Terrain.from_heights(np.clip(heights, -0.3, 0.3)), strategy=strategy)
    assert len(p.steps) > nlp.SQP_MAX_STEPS
    assert p.steps.midstance_speed.iloc[-1] == pytest.approx(W.midstance_speed, abs=1e-6)
    if strategy != "tight":
        assert p.total_time == pytest.approx(p.nominal_time, abs=1e-6)
    # Energy over a walk that starts and ends at the same speed: push-off plus collision work is the
    # potential energy gained, 2 alpha delta per step in the linearized pendulum.
    net = p.steps.pushoff_work.sum() + p.steps.collision_work.sum()
    assert net == pytest.approx(2 * W.alpha * p.steps.delta.sum(), abs=1e-8)
