"""SAWP, CWT and Rt_stag from Python against the Rust program (bit for bit), the NumPy
Torrence & Compo and pycwt fixtures, and a closed form."""

import re

import numpy as np
import pytest

import panhead
from conftest import WAVELET_FIXTURES

DT = 0.25e-3


def fixture_signal():
    return np.loadtxt(WAVELET_FIXTURES / "wavelet_signal.csv")


def test_sawp_equals_the_programs_bit_for_bit(panhead_cli, tmp_path):
    out = tmp_path / "sawp.csv"
    panhead_cli("sawp", "--input", WAVELET_FIXTURES / "wavelet_signal.csv", "--dt", DT,
                "--out", out)
    # The program writes Rust's shortest round-trip digits: float() reads them back exactly.
    theirs = np.array([float(v) for v in out.read_text().split()])
    ours = panhead.sawp(fixture_signal(), DT)
    assert ours.dtype == np.float64 and ours.shape == theirs.shape
    assert np.array_equal(ours, theirs)


def test_sawp_and_power_match_the_numpy_torrence_compo_fixture():
    ref = np.loadtxt(WAVELET_FIXTURES / "wavelet_tc_numpy.csv", delimiter=",")
    x = fixture_signal()
    for padding in ("torrence_compo", "minimal"):
        sawp = panhead.sawp(x, DT, padding=padding)
        w, scales, freqs = panhead.cwt(x, DT, padding=padding)
        assert w.shape == (40, 3000) and scales.shape == (40,) and freqs[0] == pytest.approx(50.0)
        power = np.abs(w) ** 2
        for col, ours in [(0, sawp), (1, power[0]), (2, power[13]), (3, power[26]), (4, power[39])]:
            peak = np.abs(ref[:, col]).max()
            assert np.abs(ours - ref[:, col]).max() / peak < 1e-9, (padding, col)


def test_sawp_matches_pycwt_away_from_its_short_padding():
    # pycwt pads to the next power of two only (its largest scales wrap around) and omits
    # the Heaviside factor: compare mid-signal, as the Rust test does.
    ref = np.loadtxt(WAVELET_FIXTURES / "wavelet_pycwt.csv", delimiter=",")[1000:2000]
    x = fixture_signal()
    sawp = panhead.sawp(x, DT)[1000:2000]
    power = np.abs(panhead.cwt(x, DT)[0]) ** 2
    assert np.abs(sawp - ref[:, 0]).max() / np.abs(ref[:, 0]).max() < 2e-6
    for col, j in [(1, 0), (2, 13), (3, 26)]:
        p = power[j, 1000:2000]
        assert np.abs(p - ref[:, col]).max() / np.abs(ref[:, col]).max() < 1e-7


def test_rt_stag_per_sample_and_in_distance_windows():
    n = 8000
    t = np.arange(n) * DT
    left = np.sin(2 * np.pi * 20 * t) + 0.3 * np.sin(2 * np.pi * 31 * t)
    right = 2.0 * left  # twice the amplitude: four times the power everywhere
    rt = panhead.rt_stag(right, left, DT)
    assert np.array_equal(rt, np.log10(panhead.sawp(right, DT) / panhead.sawp(left, DT)))
    assert np.abs(rt - np.log10(4)).max() < 1e-12
    # At 300 km/h (83.3 m/s): 5 m windows every 1.25 m over the positions' extent.
    x = 10.0 + t * 300 / 3.6
    centres, rt_w = panhead.rt_stag(right, left, DT, positions=x)
    assert centres[0] == pytest.approx(12.5) and np.allclose(np.diff(centres), 1.25)
    assert len(centres) == int((x[-1] - x[0] - 5.0) / 1.25 + 1e-9) + 1
    assert np.abs(rt_w - np.log10(4)).max() < 1e-12
    centres, _ = panhead.rt_stag(right, left, DT, positions=x, section=(20.0, 40.0))
    assert centres[0] == 22.5 and centres[-1] == 37.5


def test_bad_arrays_are_clear_exceptions_never_a_crash():
    x = np.sin(np.arange(4000) * 0.1)
    cases = [
        (x.astype(np.float32), TypeError, "float64"),
        (x[::2], ValueError, "contiguous"),
        (np.array([], dtype=np.float64), ValueError, "at least 2"),
        (np.where(np.arange(4000) == 7, np.nan, x), ValueError, "signal[7] is NaN"),
        (np.where(np.arange(4000) == 9, np.inf, x), ValueError, "signal[9] is inf"),
        (x.reshape(2, 2000), ValueError, "1-D"),
        (list(x), TypeError, "NumPy array"),
        # Never touched: calloc'd pages cost nothing until written.
        (np.zeros(panhead.MAX_SAMPLES + 1), ValueError, "at most"),
    ]
    for bad, kind, words in cases:
        with pytest.raises(kind, match=re.escape(words)):
            panhead.sawp(bad, DT)
    with pytest.raises(ValueError, match="dt"):
        panhead.sawp(x, 0.0)
    with pytest.raises(ValueError, match="fmax"):
        panhead.sawp(x, 0.05)  # Nyquist 10 Hz, below the band
    with pytest.raises(ValueError, match="padding"):
        panhead.sawp(x, DT, padding="zeros")
    with pytest.raises(ValueError, match="left"):
        panhead.rt_stag(x, x[:100].copy(), DT)
    with pytest.raises(ValueError, match="positions"):
        panhead.rt_stag(x, x, DT, positions=np.arange(10.0))
    with pytest.raises(ValueError):
        panhead.rt_stag(x, x, DT, positions=np.arange(4000.0)[::-1].copy())
    with pytest.raises(ValueError, match="right"):
        panhead.rt_stag(np.zeros(4000), x, DT)  # zero power: no ratio, not a NaN
    # The whole transform is bounded before it is computed.
    with pytest.raises(ValueError, match="complex values"):
        panhead.cwt(np.zeros(4_000_000), DT)
