"""Simulations and datasets from Python against the `panhead` program: the same rows,
the same files; interrupts, progress and bad input."""

import _thread
import json
import threading
import time

import numpy as np
import pytest

import panhead
from conftest import FIXTURES

TINY_SCENARIO = str(FIXTURES / "tiny_scenario.toml")
TINY_RUN = str(FIXTURES / "tiny_run.toml")


def read_csv_columns(path):
    lines = path.read_text().splitlines()
    names = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    return {n: [r[k] for r in rows] for k, n in enumerate(names)}


def test_simulate_gives_the_rows_of_panhead_simulate(panhead_cli, tmp_path):
    out = tmp_path / "run"
    panhead_cli("simulate", "--config", TINY_RUN, "--out", out)
    summary = json.loads((out / "summary.json").read_text())
    run = panhead.simulate(config=TINY_RUN, keep_signals=True)
    assert run["conditions"]["speed_kmh"] == summary["speed_kmh"] == 250
    assert run["conditions"]["seed"] == summary["seed"]
    assert run["steady_arms"] == summary["steady_arms"]
    assert run["detected"] == summary["detected"]
    assert run["table3"] == summary["features"]
    for name, column in read_csv_columns(out / "windows.csv").items():
        assert np.array_equal(run["windows"][name], np.array([float(v) for v in column])), name
    signals = read_csv_columns(out / "signals.csv")
    assert list(run["signals"]) == list(signals)
    for name in ("t_s", "x_m", "acc_leading_right", "acc_trailing_left"):
        assert np.array_equal(run["signals"][name], np.array([float(v) for v in signals[name]])), name
    # The same run from a dict, with an override, as `--config` and `--speed` give it.
    again = panhead.simulate(250, config={"st_amp": 0.2, "st_ct": -0.05, "seed": 3,
                                          "disturbed": [{"support": 2, "offset": 0.08}],
                                          "setup": {"line": {"catenary": {"geometry": {"spans": 4}}}}})
    assert again["table3"] == run["table3"] and again["signals"] is None
    # The strips weighed from the run's signals: the summary's estimate to the last digit.
    sig = run["signals"]
    mass = panhead.strip_mass((sig["acc_leading_right"], sig["acc_leading_left"]),
                              (sig["acc_trailing_right"], sig["acc_trailing_left"]),
                              sig["t_s"][1] - sig["t_s"][0])
    assert mass == summary["strip_mass"]


def test_strip_mass_refuses_bad_signals():
    x = np.random.default_rng(1).standard_normal(20_000)
    with pytest.raises(ValueError, match="signal length"):
        panhead.strip_mass((x[:4000], x[:4000]), (x[:4000], x[:4000]), 0.25e-3)
    with pytest.raises(ValueError, match="trailing"):
        panhead.strip_mass((x, x), (x, x[:100]), 0.25e-3)
    with pytest.raises(TypeError, match="leading"):
        panhead.strip_mass((x.astype(np.float32), x), (x, x), 0.25e-3)
    with pytest.raises(ValueError, match="dt"):
        panhead.strip_mass((x, x), (x, x), -1.0)


def test_a_scenario_run_is_the_datasets_record_and_generate_its_files(panhead_cli, tmp_path):
    cli = tmp_path / "cli"
    panhead_cli("dataset", "generate", "--scenario", TINY_SCENARIO, "--speed", 300,
                "--count", 3, "--seed", 7, "--out", cli, "--threads", 1)
    record = json.loads((cli / "runs" / "0000002.json").read_text())
    run = panhead.simulate(300, scenario=TINY_SCENARIO, seed=7, index=2)
    # A record holds its conditions at the top level, beside the rows.
    rows_keys = {"arms", "detected", "table3", "table4"}
    assert run["conditions"] == {k: v for k, v in record.items() if k not in rows_keys}
    assert run["steady_arms"] == record["arms"]
    assert run["detected"] == record["detected"]
    assert list(run["table3"].values()) == record["table3"]
    rows = record["table4"]
    assert list(run["table4"]["arm"]) == [r["arm"] for r in rows]
    assert list(run["table4"]["faulty"]) == [r["faulty"] for r in rows]
    names = [n for n in run["table4"] if n not in ("arm", "faulty")]
    assert [[run["table4"][n][i] for n in names] for i in range(len(rows))] == [r["features"] for r in rows]

    py = tmp_path / "py"
    seen = []
    manifest = panhead.dataset.generate(py, TINY_SCENARIO, 300, 3, seed=7, threads=2,
                                        progress=lambda done, total: seen.append((done, total)))
    assert manifest["complete"] is True and seen[-1] == (3, 3)
    for f in ("manifest.json", "runs.csv", "table3.csv", "table4.csv", "table4.parquet"):
        assert (py / f).read_bytes() == (cli / f).read_bytes(), f

    tables = panhead.dataset.load(py, pandas=False)
    t3 = read_csv_columns(cli / "table3.csv")
    for name, column in t3.items():
        assert np.array_equal(tables["table3"][name], np.array([float(v) for v in column]))
    assert tables["runs"]["seed"].dtype == np.uint64
    pd = pytest.importorskip("pandas", reason="pandas is not installed: the DataFrame form is untested")
    frames = panhead.dataset.load(py, pandas=True)
    assert isinstance(frames["table4"], pd.DataFrame)
    assert frames["table4"]["leading_rt"].tolist() == tables["table4"]["leading_rt"].tolist()


class Enough(Exception):
    pass


def test_ctrl_c_stops_a_generation_and_a_rerun_resumes(tmp_path):
    out = tmp_path / "stopped"
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    t0 = time.monotonic()
    try:
        # About 150 s of work: only an interrupt ends it this soon.
        with pytest.raises(KeyboardInterrupt):
            panhead.dataset.generate(out, TINY_SCENARIO, 300, 2000, seed=7, threads=2)
    finally:
        timer.cancel()
    stopped_after = time.monotonic() - t0
    kept = len(list((out / "runs").iterdir()))
    assert kept < 2000 and stopped_after < 20, (kept, stopped_after)
    assert not (out / "table3.csv").exists()
    # A rerun resumes from the runs kept; an exception in the progress callback stops it
    # the same way.
    seen = []

    def progress(done, total):
        seen.append((done, total))
        if done > kept:
            raise Enough

    with pytest.raises(Enough):
        panhead.dataset.generate(out, TINY_SCENARIO, 300, 2000, seed=7, threads=2,
                                 progress=progress)
    assert seen[0][0] >= kept and seen[0][1] == 2000
    assert kept < len(list((out / "runs").iterdir())) < 2000
    with pytest.raises(ValueError, match="tiny"):
        # A different dataset in the same folder is refused, naming what it holds.
        panhead.dataset.generate(out, TINY_SCENARIO, 300, 13, seed=7)


def test_bad_input_is_a_python_exception(tmp_path):
    with pytest.raises(ValueError, match="speed_kmh"):
        panhead.simulate(-5)
    with pytest.raises(ValueError, match="st_amp"):
        panhead.simulate(st_amp=float("nan"))
    with pytest.raises(ValueError, match="neither sc1"):
        panhead.simulate(300, scenario="sc9")
    with pytest.raises(ValueError, match="unknown field"):
        panhead.simulate(300, scenario={"name": "x", "wires": 3})
    with pytest.raises(ValueError, match="speed_kmh"):
        panhead.simulate(scenario="sc1")
    with pytest.raises(ValueError, match="config"):
        panhead.simulate(300, scenario="sc1", st_amp=0.1)
    with pytest.raises(TypeError, match="scenario"):
        panhead.simulate(300, scenario=3)
    with pytest.raises(OSError):
        panhead.simulate(config=str(tmp_path / "missing.toml"))
    big = tmp_path / "big.toml"
    big.write_text("# " + "x" * (2 << 20))
    with pytest.raises(ValueError, match="bytes"):
        panhead.simulate(config=str(big))
    with pytest.raises(ValueError, match="threads"):
        panhead.dataset.generate(tmp_path / "d", "sc1", 300, 2, threads=0)
    with pytest.raises(ValueError, match="count"):
        panhead.dataset.generate(tmp_path / "d", "sc1", 300, 0)
    with pytest.raises(TypeError, match="progress"):
        panhead.dataset.generate(tmp_path / "d", "sc1", 300, 2, progress=5)
    with pytest.raises(ValueError, match="not a dataset folder"):
        panhead.dataset.load(tmp_path)


def test_rt_stag_of_a_runs_signals_is_the_studys_windows():
    run = panhead.simulate(config=TINY_RUN, keep_signals=True)
    s, w = run["signals"], run["windows"]
    dt = s["t_s"][1] - s["t_s"][0]
    # Windows over the measured section; each strip 0.25 m (half the strip spacing) off
    # the pantograph's centre, the leading one ahead.
    section = (w["x_m"][0] - 2.5, w["x_m"][-1] + 2.5)
    for strip, shift in (("leading", 0.25), ("trailing", -0.25)):
        centres, rt = panhead.rt_stag(s[f"acc_{strip}_right"], s[f"acc_{strip}_left"], dt,
                                      band=panhead.DEFAULT_BAND, positions=s["x_m"] + shift,
                                      section=section)
        assert np.array_equal(centres, w["x_m"])
        assert np.array_equal(rt, w[f"rt_{strip}"]), strip


def test_window_means_of_sawp_are_the_studys_window_sawp():
    run = panhead.simulate(config=TINY_RUN, keep_signals=True)
    s, w = run["signals"], run["windows"]
    dt = s["t_s"][1] - s["t_s"][0]
    section = (w["x_m"][0] - 2.5, w["x_m"][-1] + 2.5)
    strips = {}
    for strip, shift in (("leading", 0.25), ("trailing", -0.25)):
        pair = []
        for side in ("right", "left"):
            sawp = panhead.sawp(s[f"acc_{strip}_{side}"], dt, band=panhead.DEFAULT_BAND)
            centres, means = panhead.window_means(sawp, s["x_m"] + shift, section=section)
            assert np.array_equal(centres, w["x_m"])
            assert np.array_equal(means, w[f"sawp_{strip}_{side}"]), (strip, side)
            pair.append(means)
        strips[strip] = tuple(pair)
    assert panhead.features.table3(strips) == run["table3"]
    with pytest.raises(ValueError, match="positions"):
        panhead.window_means(np.ones(10), np.arange(9.0))


def test_infer_gives_the_diagnosis_of_panhead_infer(panhead_cli, tmp_path):
    study = tmp_path / "study"
    panhead_cli("reproduce", "--config", FIXTURES / "tiny_reproduce.toml", "--out", study,
                "--threads", 2)
    run = tmp_path / "run"
    panhead_cli("simulate", "--config", TINY_RUN, "--out", run)
    recording = run / "signals.csv"
    theirs = json.loads(panhead_cli("infer", "--models", study, "--recording", recording,
                                    "--json").stdout)
    ours = panhead.infer(recording, study)
    assert ours == theirs
    assert len(ours["sections"]) >= 1 and len(ours["arms"]) >= 1
    # Renamed columns and the line's supports: as `--column` and `--supports` give them.
    supports = [0.0, 55.0, 110.0, 165.0, 220.0]
    (tmp_path / "supports.txt").write_text("\n".join(map(str, supports)) + "\n")
    theirs = json.loads(panhead_cli("infer", "--models", study, "--recording", recording,
                                    "--column", "t_s=t_s", "--supports",
                                    tmp_path / "supports.txt", "--json").stdout)
    named = panhead.infer(recording, study, columns={"t_s": "t_s"}, supports=supports)
    assert named == theirs and named != ours
    assert [a["support_m"] for a in named["arms"]] == [55.0, 110.0, 165.0]
    with pytest.raises(ValueError, match="column"):
        panhead.infer(recording, study, columns={"speed": "v"})
    with pytest.raises((ValueError, OSError)):
        panhead.infer(recording, tmp_path / "no-study")


def test_ctrl_c_returns_from_a_long_simulation_at_once():
    # The paper's 14-span line at 100 km/h: seconds of work; the interrupt returns within
    # a tick (50 ms) and leaves the run to finish unseen on its worker thread.
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    t0 = time.monotonic()
    try:
        with pytest.raises(KeyboardInterrupt):
            panhead.simulate(100)
    finally:
        timer.cancel()
    assert time.monotonic() - t0 < 1.5
