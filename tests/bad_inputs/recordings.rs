//! `panhead infer` on bad recordings and models folders: refused before any work, naming
//! the row and the problem, nothing written.

use super::*;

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
