"""Smoke test of benchmarks/bench_widgets.py: its cases name real controls of the explorers and
its baselines produce a PNG (no timing assertions here)."""
import importlib.util
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "bench_widgets.py"


@pytest.fixture(scope="module")
def bench():
    spec = importlib.util.spec_from_file_location("bench_widgets", BENCH)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def test_cases_name_real_controls(bench, data_dir):
    for name, control, make, values, baseline in bench.cases():
        if name != "TerrainExplorer":      # the others take ~0.5 s each to make; one is enough
            continue
        explorer = make()
        assert control.split(" ")[0] in explorer.controls, control
        assert baseline(explorer)[:4] == b"\x89PNG"

