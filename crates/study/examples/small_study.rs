//! A small study in Rust: the test profile `tests/fixtures/tiny_reproduce.toml` (two
//! speeds on a 4-span line, a few runs each) made in `target/small-study` (resumed when
//! run again), then each speed's model scores.
//!
//! `cargo run --release -p panhead-study --example small_study` (run from the repository
//! root; about 10 s on two cores)

use panhead_study::reproduce::{Profile, Study};
use panhead_study::StudyError;

fn main() -> Result<(), StudyError> {
    let path = std::path::Path::new("tests/fixtures/tiny_reproduce.toml");
    let text = panhead_study::error::read_text(path)?;
    let profile: Profile = toml::from_str(&text).map_err(|e| StudyError::Input {
        path: path.to_path_buf(),
        line: 0,
        message: e.to_string(),
    })?;
    let study = Study::from_profile(profile, "target/small-study")?;
    let done = study.run()?;
    for o in &done.outcomes {
        let rmse = |r: &panhead_study::reproduce::RegressionOutcome| {
            r.cv.regression.as_ref().map_or(f64::NAN, |m| 1e3 * m.rmse)
        };
        let aucpr =
            o.sa.cv
                .classification
                .as_ref()
                .map_or(f64::NAN, |m| m.aucpr);
        println!(
            "{} km/h: St_amp {:.2} mm, St_ct {:.2} mm (CV RMSE), M_SA AUC-PR {:.3}",
            o.speed_kmh,
            rmse(&o.st_amp),
            rmse(&o.st_ct),
            aucpr
        );
    }
    println!(
        "{:.1} s; report.md and results.json in {}",
        done.timings.total,
        study.dir.display()
    );
    if let Some(e) = done.figure_error {
        return Err(e);
    }
    Ok(())
}
