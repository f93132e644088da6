"""Table 3, Table 4 and steady-arm detection on arrays: a closed-form zig-zag, and the
rows a simulation computed from the same windows."""

import numpy as np
import pytest

import panhead
from conftest import FIXTURES


def test_detects_the_arms_of_a_zigzag():
    # Rt_stag of a zig-zag: peaks every 110 m, notches halfway, windows every 1.25 m.
    k = np.arange(616)
    rt = 0.5 * np.cos(2 * np.pi * k * 1.25 / 110.0)
    arms = panhead.features.detect_steady_arms(rt, 2.5)
    positions = np.array([a["position"] for a in arms])
    kinds = [a["kind"] for a in arms]
    assert len(arms) >= 12
    assert np.allclose(np.diff(positions), 55.0, atol=1.3)
    assert kinds[:2] in (["peak", "notch"], ["notch", "peak"])
    for a in arms:
        assert a["position"] == pytest.approx(2.5 + 1.25 * a["window"])
        assert a["prominence"] == pytest.approx(1.0, abs=0.01) or a["window"] in (0, 615)


def test_known_teeth_place_every_arm_of_a_weak_zigzag():
    # Too weak for the thresholds: nothing found, but known teeth place an arm at each.
    k = np.arange(616)
    rt = 0.01 * np.cos(2 * np.pi * k * 1.25 / 110.0)
    assert panhead.features.detect_steady_arms(rt, 0.0, span=55.0) == []
    arms = panhead.features.detect_steady_arms(rt, 0.0, span=55.0, teeth=0.0)
    assert [a["position"] for a in arms] == [55.0 * i for i in range(14)]
    assert all(a["placed"] for a in arms)
    assert [a["kind"] for a in arms[:2]] == ["peak", "notch"]
    with pytest.raises(ValueError, match="teeth"):
        panhead.features.detect_steady_arms(rt, 0.0, span=55.0, teeth=float("nan"))


def test_table3_and_table4_reproduce_a_simulations_rows():
    run = panhead.simulate(config=str(FIXTURES / "tiny_run.toml"))
    w = run["windows"]
    strips = {s: (w[f"sawp_{s}_right"], w[f"sawp_{s}_left"]) for s in ("leading", "trailing")}
    assert panhead.features.table3(strips) == run["table3"]
    t4 = run["table4"]
    assert len(t4["arm"]) > 0
    # Each row's window: where the leading strip's Rt_stag takes the row's value.
    windows = [int(np.flatnonzero(w["rt_leading"] == v)[0]) for v in t4["leading_rt"]]
    ours = panhead.features.table4(strips["leading"], strips["trailing"], windows,
                                   0.2, -0.05)
    assert list(ours) == ["arm", "leading_rt", "trailing_rt", "leading_sawp_right",
                          "leading_sawp_left", "trailing_sawp_right", "trailing_sawp_left",
                          "st_amp", "st_ct"]
    for name in list(ours)[1:]:
        assert np.array_equal(ours[name], t4[name]), name


def test_bad_feature_input_is_a_clear_exception():
    r = np.ones(100)
    with pytest.raises(ValueError, match="leading"):
        panhead.features.table3({"leading": (r, np.ones(99))})
    with pytest.raises(TypeError, match="pair"):
        panhead.features.table3({"leading": r})
    with pytest.raises(ValueError, match="at least one"):
        panhead.features.table3({})
    with pytest.raises(ValueError, match="window"):
        panhead.features.table4((r, r), (r, r), [100], 0.1, 0.0)
    with pytest.raises(TypeError, match="arms\\[0\\]"):
        panhead.features.table4((r, r), (r, r), [-1], 0.1, 0.0)
    with pytest.raises(ValueError, match="st_amp"):
        panhead.features.table4((r, r), (r, r), [3], float("nan"), 0.0)
    with pytest.raises(ValueError, match="rt\\[2\\] is NaN"):
        panhead.features.detect_steady_arms(np.array([0.0, 1.0, np.nan]), 0.0)


def test_the_walkthrough_of_docs_python_md_runs(tmp_path):
    import subprocess
    import sys

    from conftest import ROOT

    r = subprocess.run([sys.executable, "docs/examples/python_walkthrough.py",
                        str(tmp_path / "rt.png")], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # The example recording's line has 13 steady arms; the disturbed one at 385 m is found.
    assert r.stdout.startswith("13 steady arms:") and "386.2 m (notch)" in r.stdout
