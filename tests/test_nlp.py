"""The CasADi problems: built once per shape, and never a square root or log of a negative number."""
import casadi as ca
import numpy as np
import pytest

from walklib import Walker, nlp, steplength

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


@pytest.mark.parametrize("model", [("nonlinear", True), ("linear", False), ("nonlinear", False)])
def test_other_models_evaluate_finite_everywhere_inside_the_bounds(model):
    """The exact pendulum and the speed-dependent step length keep the same promise: every point
    the solver may visit (inside lbx/ubx, any feasible terrain) gives finite f, g and derivatives."""
    pendulum, fixed = model
    w = Walker(pendulum=pendulum, step_length_exponent=0.0 if fixed else 0.42)
    n = 5
    window = nlp.Window(n)
    solver = nlp.build(window, model=model)
    x, p = ca.MX.sym("x", n * 3), ca.MX.sym("p", solver.size1_in("p"))
    out = solver.oracle()(x=x, p=p)
    f = ca.Function("fg", [x, p], [out["f"], out["g"], ca.jacobian(out["g"], x), ca.gradient(out["f"], x)])
    rng = np.random.default_rng(2)
    for _ in range(200):
        delta = rng.uniform(-0.99, 0.99, n) * W.alpha
        lbx, ubx, _, _ = nlp.bounds(window, delta, w)
        point = lbx + rng.exponential(0.3, 3 * n) * rng.integers(0, 2, 3 * n)   # often right on a bound
        point = np.minimum(point, ubx)
        # a start speed for which the first step exists (nlp.solve refuses any other)
        low = steplength.speed_range(w.step_length * np.sin(delta[0]), w.alpha, w.midstance_speed,
                                     w.step_length_exponent)[0]
        params = nlp.parameters(window, delta, w, rng.uniform(max(low, 0.05), 1.0), 0.44, rng.uniform(0, 50))
        for value in f(point, params):
            assert np.all(np.isfinite(np.asarray(value.full() if hasattr(value, "full") else value)))
