//! The bad-input corpus: for every command, inputs that once crashed, exhausted memory or
//! passed silently. Each case must end with exit code 2 (bad input) and a message naming
//! the problem, no panic, and no output file left behind; a closed stdout ends a command
//! quietly. Cases grow with every command.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("panhead-bad-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// One case: files to lay down (name, content), the arguments (`{d}` is the scratch
/// folder), a text the message must hold, and an output that must not exist.
struct Case {
    files: &'static [(&'static str, &'static str)],
    args: &'static [&'static str],
    needle: &'static str,
    no_output: Option<&'static str>,
}

const SIGNAL: &str = "sig.txt";

const CASES: &[Case] = &[
    // Work and memory bounded before they are spent (these exhausted 24 GB or ran for hours).
    Case {
        files: &[("spans.toml", "[geometry]\nspans = 1000\n")],
        args: &["validate", "static", "--config", "{d}/spans.toml"],
        needle: "43.2 GB",
        no_output: None,
    },
    Case {
        files: &[("spans2.toml", "[geometry]\nspans = 100000\n")],
        args: &["validate", "static", "--config", "{d}/spans2.toml"],
        needle: "geometry.spans",
        no_output: None,
    },
    Case {
        files: &[("mesh.toml", "[mesh]\ncontact_wire_elements = 20000\n")],
        args: &["validate", "static", "--config", "{d}/mesh.toml"],
        needle: "at most 1000 elements",
        no_output: None,
    },
    Case {
        files: &[("strip.toml", "[strip]\nband_elements = 200000\n")],
        args: &["pantograph", "--config", "{d}/strip.toml"],
        needle: "strip.band_elements",
        no_output: None,
    },
    Case {
        files: &[],
        args: &[
            "sawp",
            "--input",
            "{d}/sig.txt",
            "--dt",
            "0.00025",
            "--dj",
            "1e-7",
            "--out",
            "{d}/o1.csv",
        ],
        needle: "4096 scales",
        no_output: Some("o1.csv"),
    },
    Case {
        files: &[],
        args: &[
            "sawp",
            "--input",
            "{d}/sig.txt",
            "--dt",
            "1e-12",
            "--out",
            "{d}/o2.csv",
        ],
        needle: "longest period",
        no_output: Some("o2.csv"),
    },
    Case {
        files: &[],
        args: &[
            "sawp",
            "--input",
            "{d}/sig.txt",
            "--dt",
            "0.00025",
            "--fmin",
            "1e-300",
            "--out",
            "{d}/o3.csv",
        ],
        needle: "dj",
        no_output: Some("o3.csv"),
    },
    // Misleading messages.
    Case {
        files: &[],
        args: &[
            "sawp",
            "--input",
            "{d}/sig.txt",
            "--dt",
            "-0.001",
            "--out",
            "{d}/o4.csv",
        ],
        needle: "`dt` = -0.001",
        no_output: Some("o4.csv"),
    },
    // Meaningless output from valid-looking input.
    Case {
        files: &[("big.txt", "1e300\n-1e300\n1e300\n-1e300\n")],
        args: &[
            "sawp",
            "--input",
            "{d}/big.txt",
            "--dt",
            "0.1",
            "--fmin",
            "3",
            "--fmax",
            "4",
            "--out",
            "{d}/o5.csv",
        ],
        needle: "overflows",
        no_output: Some("o5.csv"),
    },
    Case {
        files: &[],
        args: &[
            "sawp",
            "--input",
            "{d}/sig.txt",
            "--dt",
            "0.00025",
            "--out",
            "{d}/sig.txt",
        ],
        needle: "is the input --input",
        no_output: None,
    },
    // Destinations checked before long work.
    Case {
        files: &[],
        args: &[
            "sawp",
            "--input",
            "{d}/sig.txt",
            "--dt",
            "0.00025",
            "--out",
            "{d}/missing/o.csv",
        ],
        needle: "does not exist",
        no_output: Some("missing"),
    },
    Case {
        files: &[("t.csv", "a,b,y\n1,2,3\n2,3,4\n3,4,5\n4,5,6\n")],
        args: &[
            "ml",
            "train",
            "--data",
            "{d}/t.csv",
            "--target",
            "y",
            "--task",
            "regression",
            "--save",
            "{d}/missing/m.json",
        ],
        needle: "does not exist",
        no_output: Some("missing"),
    },
    // Column names that make a model's features ambiguous.
    Case {
        files: &[("dup.csv", "a,y,y\n1,2,3\n2,3,4\n3,4,5\n")],
        args: &[
            "ml",
            "cv",
            "--data",
            "{d}/dup.csv",
            "--target",
            "y",
            "--task",
            "regression",
        ],
        needle: "repeats column 2",
        no_output: None,
    },
    Case {
        files: &[("empty.csv", "a,,y\n1,2,3\n2,3,4\n3,4,5\n")],
        args: &[
            "ml",
            "cv",
            "--data",
            "{d}/empty.csv",
            "--target",
            "y",
            "--task",
            "regression",
        ],
        needle: "header column 2: is empty",
        no_output: None,
    },
    // The datasets commands.
    Case {
        files: &[("sc.toml", "name = \"x\"\nspeed_std = 1\n")],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/sc.toml",
            "--speed",
            "100",
            "--count",
            "2",
            "--out",
            "{d}/ds1",
        ],
        needle: "speed_std",
        no_output: Some("ds1"),
    },
    Case {
        files: &[],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "sc1",
            "--speed",
            "100",
            "--count",
            "0",
            "--out",
            "{d}/ds2",
        ],
        needle: "count = 0",
        no_output: Some("ds2"),
    },
    Case {
        files: &[],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "sc1",
            "--speed",
            "100",
            "--count",
            "2",
            "--shard",
            "3/2",
            "--out",
            "{d}/ds3",
        ],
        needle: "shard",
        no_output: Some("ds3"),
    },
    Case {
        files: &[],
        args: &["dataset", "info", "{d}/nothing"],
        needle: "not a dataset folder",
        no_output: None,
    },
    Case {
        files: &[(
            "sat.toml",
            "[setup]\ndeviation_saturation_m = [0.46, 0.05]\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/sat.toml",
            "--speed",
            "200",
            "--count",
            "2",
            "--out",
            "{d}/sat",
        ],
        needle: "deviation_saturation_m",
        no_output: Some("sat"),
    },
    Case {
        files: &[("span.toml", "[setup]\ndetection_one_per_span = 3\n")],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/span.toml",
            "--speed",
            "200",
            "--count",
            "2",
            "--out",
            "{d}/span",
        ],
        needle: "detection_one_per_span",
        no_output: Some("span"),
    },
    // `validate stagger --setup` and `--dispersion-runs`: refused before any run.
    Case {
        files: &[],
        args: &["validate", "stagger", "--setup", "{d}/absent.toml"],
        needle: "absent.toml",
        no_output: None,
    },
    Case {
        files: &[(
            "setup1.toml",
            "[processing.band]\nfmin = 60.0\nfmax = 50.0\n",
        )],
        args: &["validate", "stagger", "--setup", "{d}/setup1.toml"],
        needle: "fmax",
        no_output: None,
    },
    Case {
        files: &[("setup2.toml", "[pantograph]\nmass = 3.0\n")],
        args: &["validate", "stagger", "--setup", "{d}/setup2.toml"],
        needle: "unknown field",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["validate", "stagger", "--dispersion-runs", "1"],
        needle: "dispersion.runs",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["validate", "stagger", "--dispersion-runs", "x"],
        needle: "dispersion-runs",
        no_output: None,
    },
    // `validate strip-mass`: every setting checked before any run.
    Case {
        files: &[],
        args: &["validate", "strip-mass", "--runs", "1"],
        needle: "runs",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["validate", "strip-mass", "--runs", "100000"],
        needle: "runs",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["validate", "strip-mass", "--scatter", "0.7"],
        needle: "strip_mass_scatter",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["validate", "strip-mass", "--scatter", "-0.1"],
        needle: "strip_mass_scatter",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["validate", "strip-mass", "--speeds", "100,-5"],
        needle: "speed_kmh",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["validate", "strip-mass", "--speeds", "0.01"],
        needle: "steps",
        no_output: None,
    },
    Case {
        files: &[("mass1.toml", "runs = 4\nweight = 3\n")],
        args: &["validate", "strip-mass", "--config", "{d}/mass1.toml"],
        needle: "unknown field",
        no_output: None,
    },
    Case {
        files: &[("mass2.toml", "[sensors]\nbits = 40\n")],
        args: &["validate", "strip-mass", "--config", "{d}/mass2.toml"],
        needle: "bits",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["validate", "strip-mass", "--config", "{d}/absent.toml"],
        needle: "absent.toml",
        no_output: None,
    },
    Case {
        files: &[("run.toml", "speed_kmh = 100\nstagger = 3\n")],
        args: &["simulate", "--config", "{d}/run.toml", "--out", "{d}/sim1"],
        needle: "stagger",
        no_output: Some("sim1"),
    },
    Case {
        files: &[],
        args: &["simulate", "--st-amp", "-0.1", "--out", "{d}/sim2"],
        needle: "st_amp",
        no_output: Some("sim2"),
    },
    // Speeds that vary: a reversing pantograph, knots out of order, a shape out of range.
    Case {
        files: &[(
            "profile.toml",
            "speed_profile = { basis = \"position\", points = [[0.0, 200.0], [100.0, -5.0]] }\n",
        )],
        args: &[
            "simulate",
            "--config",
            "{d}/profile.toml",
            "--out",
            "{d}/sim3",
        ],
        needle: "`speed_profile.points[1][1]` = -5: must be finite and > 0 km/h",
        no_output: Some("sim3"),
    },
    Case {
        files: &[(
            "order.toml",
            "speed_profile = { basis = \"time\", points = [[2.0, 200.0], [1.0, 100.0]] }\n",
        )],
        args: &[
            "simulate",
            "--config",
            "{d}/order.toml",
            "--out",
            "{d}/sim4",
        ],
        needle: "`speed_profile.points[1][0]` = 1: must be above the previous knot",
        no_output: Some("sim4"),
    },
    Case {
        files: &[(
            "ramp.toml",
            "name = \"v\"\n[speed_variation]\nshape = \"ramp\"\nchange = 2.5\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/ramp.toml",
            "--speed",
            "100",
            "--count",
            "1",
            "--out",
            "{d}/ds_ramp",
        ],
        needle: "speed_variation.change = 2.5",
        no_output: Some("ds_ramp"),
    },
    // Sensor models (#30): each field out of range, and a range that clips the signal.
    Case {
        files: &[(
            "s_noise.toml",
            "name = \"s\"\n[sensors]\nnoise_rms = -0.5\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/s_noise.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_sensor0",
        ],
        needle: "sensors.noise_rms",
        no_output: Some("ds_sensor0"),
    },
    Case {
        files: &[(
            "s_rate.toml",
            "name = \"s\"\n[sensors]\nsampling_hz = 5000\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/s_rate.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_sensor1",
        ],
        needle: "sensors.sampling_hz",
        no_output: Some("ds_sensor1"),
    },
    Case {
        files: &[(
            "s_bits.toml",
            "name = \"s\"\n[sensors]\nrange_m_s2 = 500\nbits = 1\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/s_bits.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_sensor2",
        ],
        needle: "sensors.bits",
        no_output: Some("ds_sensor2"),
    },
    Case {
        files: &[(
            "s_bits2.toml",
            "name = \"s\"\n[sensors]\nrange_m_s2 = 500\nbits = 33\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/s_bits2.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_sensor3",
        ],
        needle: "sensors.bits",
        no_output: Some("ds_sensor3"),
    },
    Case {
        files: &[("s_gain.toml", "name = \"s\"\n[sensors]\ngain_error = 1.0\n")],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/s_gain.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_sensor4",
        ],
        needle: "sensors.gain_error",
        no_output: Some("ds_sensor4"),
    },
    Case {
        files: &[(
            "s_clip.toml",
            "name = \"s\"\n[sensors]\nrange_m_s2 = 1e-6\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/s_clip.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_sensor5",
        ],
        needle: "sensors.range_m_s2",
        // Found only once a run is recorded: the folder keeps its manifest (to resume
        // with a corrected scenario is refused as another dataset) and no record.
        no_output: None,
    },
    Case {
        files: &[("mass.toml", "name = \"m\"\nstrip_mass_scatter = 0.6\n")],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/mass.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_mass",
        ],
        needle: "strip_mass_scatter = 0.6",
        no_output: Some("ds_mass"),
    },
    Case {
        files: &[("asym.toml", "name = \"m\"\nstrip_asymmetry_scatter = 1.5\n")],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/asym.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_asym",
        ],
        needle: "strip_asymmetry_scatter = 1.5",
        no_output: Some("ds_asym"),
    },
    Case {
        files: &[(
            "asym_run.toml",
            "[setup.pantograph.strip]\ngraphite_asymmetry = -1.0\n",
        )],
        args: &["simulate", "--config", "{d}/asym_run.toml", "--out", "{d}/sim_asym"],
        needle: "graphite_asymmetry",
        no_output: Some("sim_asym"),
    },
    Case {
        files: &[(
            "cal1.toml",
            "name = \"c\"\n[setup]\ndeviation_calibration = [[200.0, 0.4, 1.9, 0.35, 1.7], [100.0, 0.4, 1.9, 0.35, 1.7]]\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/cal1.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_cal1",
        ],
        needle: "setup.deviation_calibration[1].speed_kmh",
        no_output: Some("ds_cal1"),
    },
    Case {
        files: &[(
            "cal2.toml",
            "name = \"c\"\n[setup]\ndeviation_calibration = [[300.0, 0.4, -1.9, 0.35, 1.7]]\n",
        )],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "{d}/cal2.toml",
            "--speed",
            "300",
            "--count",
            "1",
            "--out",
            "{d}/ds_cal2",
        ],
        needle: "setup.deviation_calibration[0].g_leading",
        no_output: Some("ds_cal2"),
    },
    // Messages that once blamed the wrong thing.
    Case {
        files: &[(
            "d3.toml",
            "[geometry]\ndropper_positions = [4.5, 27.5, 50.5]\n",
        )],
        args: &["validate", "static", "--config", "{d}/d3.toml"],
        needle: "geometry.dropper_positions",
        no_output: None,
    },
    Case {
        files: &[("g0.toml", "gravity = 0.0\n")],
        args: &["validate", "static", "--config", "{d}/g0.toml"],
        needle: "`gravity` = 0",
        no_output: None,
    },
    // `panhead reproduce`: the profile is checked before any folder is made.
    Case {
        files: &[("rp1.toml", "name = \"x\"\nfoo = 1\n")],
        args: &["reproduce", "--config", "{d}/rp1.toml", "--out", "{d}/rp1"],
        needle: "foo",
        no_output: Some("rp1"),
    },
    Case {
        files: &[("rp2.toml", "folds = 1\n")],
        args: &["reproduce", "--config", "{d}/rp2.toml", "--out", "{d}/rp2"],
        needle: "`folds` = 1",
        no_output: Some("rp2"),
    },
    Case {
        files: &[("rpc1.toml", "[conditions]\nstrip_mass_scatter = 0.7\n")],
        args: &["reproduce", "--config", "{d}/rpc1.toml", "--out", "{d}/rpc1"],
        needle: "strip_mass_scatter",
        no_output: Some("rpc1"),
    },
    Case {
        files: &[("rpc2.toml", "[conditions.sensors]\nbits = 1\n")],
        args: &["reproduce", "--config", "{d}/rpc2.toml", "--out", "{d}/rpc2"],
        needle: "bits",
        no_output: Some("rpc2"),
    },
    Case {
        files: &[("rpc3.toml", "[conditions]\nwear = 1\n")],
        args: &["reproduce", "--config", "{d}/rpc3.toml", "--out", "{d}/rpc3"],
        needle: "wear",
        no_output: Some("rpc3"),
    },
    Case {
        files: &[("rp3.toml", "[runs]\nsc1 = 2\nsc2 = 2\nsc3 = 1\n")],
        args: &["reproduce", "--config", "{d}/rp3.toml", "--out", "{d}/rp3"],
        needle: "runs.sc1",
        no_output: Some("rp3"),
    },
    Case {
        files: &[("rp4.toml", "speeds_kmh = [100.0, 0.0]\n")],
        args: &["reproduce", "--config", "{d}/rp4.toml", "--out", "{d}/rp4"],
        needle: "speeds_kmh",
        no_output: Some("rp4"),
    },
    Case {
        files: &[(
            "rp7.toml",
            "[models]\nregression = 6\nclassification = 6\narm_lateral = 0\n",
        )],
        args: &["reproduce", "--config", "{d}/rp7.toml", "--out", "{d}/rp7"],
        needle: "`models.arm_lateral` = 0",
        no_output: Some("rp7"),
    },
    Case {
        files: &[("rp6.toml", "fig17_runs = 1\n")],
        args: &["reproduce", "--config", "{d}/rp6.toml", "--out", "{d}/rp6"],
        needle: "`fig17_runs` = 1",
        no_output: Some("rp6"),
    },
    Case {
        files: &[],
        args: &["reproduce", "--profile", "huge", "--out", "{d}/rp5"],
        needle: "smoke, quick or paper",
        no_output: Some("rp5"),
    },
    Case {
        files: &[("held.csv", "a,y\n1,2\n")],
        args: &[
            "ml",
            "score",
            "--model",
            "{d}/no-model.json",
            "--data",
            "{d}/held.csv",
        ],
        needle: "no-model.json",
        no_output: None,
    },
    // Lane widths are the solver's; others are refused before any run.
    Case {
        files: &[],
        args: &["dataset", "bench", "--lanes", "5"],
        needle: "--lanes 5",
        no_output: None,
    },
    Case {
        files: &[],
        args: &["dataset", "bench", "--lanes", "8", "--runs", "0"],
        needle: "--runs 0",
        no_output: None,
    },
    // `reproduce --verify` of a folder that is no study, and of one not finished (the
    // cases that need a finished study are in tests/cli_reproduce.rs).
    Case {
        files: &[],
        args: &["reproduce", "--verify", "{d}/no-study"],
        needle: "not a `panhead reproduce` folder",
        no_output: None,
    },
    Case {
        files: &[("unfinished/profile.json", "{}")],
        args: &["reproduce", "--verify", "{d}/unfinished"],
        needle: "checksums.json",
        no_output: Some("unfinished/checksums.json"),
    },
    // A crawling pantograph: the run's steps bounded before its traces are reserved
    // (these asked for 2.4 GB, or overflowed a capacity).
    Case {
        files: &[],
        args: &["simulate", "--speed", "0.01", "--out", "{d}/slow"],
        needle: "run steps (duration / dt)",
        no_output: Some("slow/summary.json"),
    },
    Case {
        files: &[],
        args: &["simulate", "--speed", "1e-300", "--out", "{d}/slower"],
        needle: "at most 1000000",
        no_output: Some("slower/summary.json"),
    },
    Case {
        files: &[],
        args: &[
            "dataset",
            "generate",
            "--scenario",
            "sc1",
            "--speed",
            "0.01",
            "--count",
            "2",
            "--out",
            "{d}/slowds",
        ],
        needle: "run steps (duration / dt)",
        no_output: Some("slowds/table3.csv"),
    },
];

fn expand(arg: &str, d: &Path) -> String {
    arg.replace("{d}", d.to_str().unwrap())
}

#[test]
fn every_bad_input_is_a_clear_error() {
    let d = scratch();
    let signal: String = (0..4000)
        .map(|i| format!("{}\n", (i as f64 * 0.05).sin()))
        .collect();
    std::fs::write(d.join(SIGNAL), signal).unwrap();
    let mut failures = Vec::new();
    for case in CASES {
        for (name, text) in case.files {
            let path = d.join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        let args: Vec<String> = case.args.iter().map(|a| expand(a, &d)).collect();
        let o = Command::new(env!("CARGO_BIN_EXE_panhead"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        let left = case.no_output.filter(|p| d.join(p).exists());
        if o.status.code() != Some(2)
            || err.contains("panicked")
            || !err.contains(case.needle)
            || left.is_some()
        {
            failures.push(format!(
                "{}: exit {:?}, stderr {err:?}{}",
                case.args.join(" "),
                o.status.code(),
                left.map_or(String::new(), |p| format!(", left {p}"))
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A reader that closes the pipe (`| head -1`) ends the program quietly, not with a panic.
#[test]
fn a_closed_stdout_is_not_a_crash() {
    let d = scratch();
    std::fs::write(
        d.join("t.csv"),
        "a,b,y\n1,2,3\n2,3,4\n3,4,5\n4,5,6\n5,6,7\n6,7,8\n",
    )
    .unwrap();
    let data = d.join("t.csv");
    let runs: Vec<Vec<String>> = vec![
        vec!["validate".into(), "static".into(), "--json".into()],
        vec!["pantograph".into()],
        vec![
            "ml".into(),
            "cv".into(),
            "--data".into(),
            data.to_string_lossy().into(),
            "--target".into(),
            "y".into(),
            "--task".into(),
            "regression".into(),
            "--folds".into(),
            "3".into(),
            "--max-models".into(),
            "2".into(),
        ],
    ];
    for args in runs {
        let mut child = Command::new(env!("CARGO_BIN_EXE_panhead"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let mut err = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        let status = child.wait().unwrap();
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(status.code(), Some(0), "{args:?}: {err}");
    }
}

/// With stdout and stderr both gone (a reader of `2>&1 | head` that went away), the
/// progress and the error message are lost, never a panic: the exit code still says it.
#[test]
fn a_closed_stderr_is_not_a_crash() {
    let d = scratch();
    let fixture = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/fixtures/");
    let study = d.join("closed-stderr-study");
    let runs: Vec<(Vec<String>, i32)> = vec![
        (
            vec![
                "reproduce".into(),
                "--config".into(),
                format!("{fixture}tiny_reproduce.toml"),
                "--out".into(),
                study.to_string_lossy().into(),
            ],
            0,
        ),
        (
            vec![
                "infer".into(),
                "--recording".into(),
                d.join("no-such.csv").to_string_lossy().into(),
                "--models".into(),
                d.to_string_lossy().into(),
            ],
            2,
        ),
    ];
    for (args, code) in runs {
        let mut child = Command::new(env!("CARGO_BIN_EXE_panhead"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        drop(child.stderr.take());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "{args:?}");
    }
    assert!(study.join("checksums.json").is_file());
}

/// A model file of an older format is refused on load, naming the file (the check of a
/// file whose parts disagree is in `crates/ml/tests/models.rs`).
#[test]
fn an_old_model_file_is_refused() {
    let d = scratch().join("model");
    std::fs::create_dir_all(&d).unwrap();
    let rows: String = (0..60)
        .map(|i| {
            let (a, b) = ((i % 7) as f64, (i % 5) as f64);
            format!("{a},{b},{}\n", 2.0 * a - b)
        })
        .collect();
    std::fs::write(d.join("t.csv"), format!("a,b,y\n{rows}")).unwrap();
    let p = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_panhead"))
            .args(args)
            .output()
            .unwrap()
    };
    let (data, model) = (d.join("t.csv"), d.join("m.json"));
    let (data, model) = (data.to_str().unwrap(), model.to_str().unwrap());
    let o = p(&[
        "ml",
        "train",
        "--data",
        data,
        "--target",
        "y",
        "--task",
        "regression",
        "--folds",
        "3",
        "--max-models",
        "1",
        "--save",
        model,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(model).unwrap()).unwrap();
    v["format"] = serde_json::json!("panhead-ml/1");
    let old = d.join("old.json");
    std::fs::write(&old, v.to_string()).unwrap();
    let out = d.join("p.csv");
    let o = p(&[
        "ml",
        "predict",
        "--model",
        old.to_str().unwrap(),
        "--data",
        data,
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("retrain") && err.contains("old.json"), "{err}");
    assert!(!out.exists());
}

/// A recording of `rows` samples at `rate` Hz (position and the four accelerations),
/// each row passed through `edit(row, cells)` first.
fn recording(rows: usize, rate: f64, edit: &dyn Fn(usize, &mut Vec<String>)) -> String {
    let mut text = String::from(
        "t_s,x_m,acc_leading_right,acc_leading_left,acc_trailing_right,acc_trailing_left\n",
    );
    for i in 0..rows {
        let t = i as f64 / rate;
        let a = (t * 60.0).sin();
        let mut cells = vec![
            t.to_string(),
            (5.0 + 50.0 * t).to_string(),
            a.to_string(),
            (0.5 * a).to_string(),
            a.to_string(),
            (0.5 * a).to_string(),
        ];
        edit(i, &mut cells);
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    text
}

/// `panhead infer` refuses a bad recording before any work, naming the row and the
/// problem, and writes nothing.
#[test]
fn bad_recordings_are_clear_errors() {
    let d = scratch().join("recordings");
    std::fs::create_dir_all(&d).unwrap();
    // A models folder: the profile is all the checks of the recording need.
    let models = d.join("models");
    std::fs::create_dir_all(&models).unwrap();
    std::fs::write(models.join("profile.json"), "{}").unwrap();
    let fine = |_: usize, _: &mut Vec<String>| {};
    let cases: Vec<(&str, Vec<u8>, &[&str], &str)> = vec![
        (
            "gap.csv",
            recording(2000, 1000.0, &|i, c| {
                if i >= 700 {
                    c[0] = (i as f64 / 1000.0 + 0.05).to_string();
                }
            })
            .into_bytes(),
            &[],
            "row 701: a gap: Δt = 0.051",
        ),
        (
            "back.csv",
            recording(2000, 1000.0, &|i, c| {
                if i == 300 {
                    c[0] = "0.1".into();
                }
            })
            .into_bytes(),
            &[],
            "row 301: time 0.1 s does not follow",
        ),
        (
            "nan.csv",
            recording(2000, 1000.0, &|i, c| {
                if (400..412).contains(&i) {
                    c[3] = if i % 2 == 0 {
                        String::new()
                    } else {
                        "NaN".into()
                    };
                }
            })
            .into_bytes(),
            &[],
            "row 401: acc_leading_left is missing or not finite for 12 rows",
        ),
        (
            "text.csv",
            recording(2000, 1000.0, &|i, c| {
                if i == 9 {
                    c[2] = "n/a".into();
                }
            })
            .into_bytes(),
            &[],
            "row 10: acc_leading_right = \"n/a\" is not a number",
        ),
        (
            "reverse.csv",
            recording(2000, 1000.0, &|i, c| {
                if i >= 1200 {
                    c[1] = (5.0 + 60.0 - 50.0 * (i as f64 / 1000.0 - 1.2)).to_string();
                }
            })
            .into_bytes(),
            &[],
            "row 1202: position",
        ),
        (
            "speed.csv",
            recording(2000, 1000.0, &|i, c| {
                c[1] = if i == 50 { "-3".into() } else { "180".into() };
            })
            .replacen("x_m", "speed_kmh", 1)
            .into_bytes(),
            &[],
            "row 51: speed_kmh = -3 km/h is negative",
        ),
        (
            "slow.csv",
            recording(2000, 60.0, &fine).into_bytes(),
            &[],
            "sampled at 60.0 Hz: the SAWP band reaches 35.3 Hz, so the rate must exceed 70.6 Hz",
        ),
        (
            "missing.csv",
            recording(2000, 1000.0, &fine)
                .replace(",acc_trailing_left", ",other")
                .into_bytes(),
            &[],
            "no column \"acc_trailing_left\"",
        ),
        (
            "short.csv",
            recording(2000, 1000.0, &fine).into_bytes(),
            &[],
            "at least one section: 715 m",
        ),
        (
            "renamed.csv",
            recording(2000, 1000.0, &fine).into_bytes(),
            &["--column", "time=t"],
            "recording column \"time\": must be one of t_s",
        ),
        (
            "bare.npy",
            b"\x93NUMPY\x01\x00".to_vec(),
            &[],
            "needs the sidecar",
        ),
        (
            "twice.csv",
            recording(2000, 1000.0, &fine)
                .replacen(",acc_trailing_left", ",x_m", 1)
                .into_bytes(),
            &[],
            "column \"x_m\" appears more than once",
        ),
    ];
    let mut failures = Vec::new();
    for (name, content, extra, needle) in &cases {
        let path = d.join(name);
        std::fs::write(&path, content).unwrap();
        let out = d.join(format!("{name}.diag.json"));
        let mut args = vec![
            "infer".to_string(),
            "--models".into(),
            models.to_string_lossy().into(),
            "--recording".into(),
            path.to_string_lossy().into(),
            "--out".into(),
            out.to_string_lossy().into(),
        ];
        args.extend(extra.iter().map(|s| s.to_string()));
        let o = Command::new(env!("CARGO_BIN_EXE_panhead"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        if o.status.code() != Some(2)
            || err.contains("panicked")
            || !err.contains(needle)
            || out.exists()
        {
            failures.push(format!(
                "{name}: exit {:?}, stderr {err:?}",
                o.status.code()
            ));
        }
    }
    // An output that is an input, or lies in the models folder: refused, the input kept.
    let rec = d.join("kept.csv");
    let text = recording(2000, 1000.0, &fine);
    std::fs::write(&rec, &text).unwrap();
    let r = rec.to_string_lossy().to_string();
    let profile = models.join("profile.json");
    let p = profile.to_string_lossy().to_string();
    let dotted = format!("{}/./kept.csv", d.display());
    for (out, needle) in [
        (r.as_str(), "is the input --recording"),
        (dotted.as_str(), "is the input --recording"),
        (p.as_str(), "lies inside the input --models"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_panhead"))
            .args([
                "infer",
                "--models",
                models.to_str().unwrap(),
                "--recording",
                &r,
                "--out",
                out,
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        if o.status.code() != Some(2) || !err.contains(needle) {
            failures.push(format!(
                "--out {out}: exit {:?}, stderr {err:?}",
                o.status.code()
            ));
        }
    }
    if std::fs::read_to_string(&rec).unwrap() != text
        || std::fs::read_to_string(&profile).unwrap() != "{}"
    {
        failures.push("an input was written over".into());
    }
    // Models of a one-span line: no section (this once allocated without bound, 4 GB).
    let one = d.join("one-span");
    std::fs::create_dir_all(&one).unwrap();
    std::fs::write(
        one.join("profile.json"),
        r#"{"setup": {"line": {"catenary": {"geometry": {"spans": 1}}}}}"#,
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args([
            "infer",
            "--models",
            one.to_str().unwrap(),
            "--recording",
            &r,
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    if o.status.code() != Some(2) || !err.contains("geometry.spans = 1: must be at least 2") {
        failures.push(format!(
            "one-span models: exit {:?}, stderr {err:?}",
            o.status.code()
        ));
    }
    // A folder that `panhead reproduce` did not make.
    let o = Command::new(env!("CARGO_BIN_EXE_panhead"))
        .args([
            "infer",
            "--models",
            d.to_str().unwrap(),
            "--recording",
            "x.csv",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    if o.status.code() != Some(2) || !err.contains("no profile.json") {
        failures.push(format!("no profile: {err:?}"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
