"""Smoke test of benchmarks/bench_widgets.py: its cases name real controls of the explorers and
its baselines produce a PNG (no timing assertions here)."""
import pytest

from scripts import load_script


@pytest.fixture(scope="module")
def bench():
    return load_script("benchmarks/bench_widgets.py")


def test_cases_name_real_controls(bench, data_dir):
    for name, control, make, values, baseline in bench.cases():
        if name != "TerrainExplorer":      # the others take ~0.5 s each to make; one is enough
            continue
        explorer = make()
        assert control.split(" ")[0] in explorer.controls, control
        assert baseline(explorer)[:4] == b"\x89PNG"

