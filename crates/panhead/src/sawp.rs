//! `panhead sawp`: scale-averaged wavelet power of one signal.

use std::io::Write as _;
use std::path::Path;

use panhead_wavelet::{MorletCwt, Padding, ScaleBand};

use crate::error::CliError;
use crate::signal_io::{read_signal, write_column};

/// Parses `1/12` or `0.0833`.
pub fn parse_fraction(s: &str) -> Result<f64, String> {
    let v = match s.split_once('/') {
        Some((a, b)) => {
            let (a, b): (f64, f64) = (
                a.trim()
                    .parse()
                    .map_err(|_| format!("bad numerator in `{s}`"))?,
                b.trim()
                    .parse()
                    .map_err(|_| format!("bad denominator in `{s}`"))?,
            );
            a / b
        }
        None => s
            .trim()
            .parse()
            .map_err(|_| format!("`{s}` is not a number"))?,
    };
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("`{s}` must be a positive number"))
    }
}

/// Reads the signal, computes its SAWP over the band and writes one value per sample.
pub fn run(input: &Path, dt: f64, band: ScaleBand, out: &Path) -> Result<bool, CliError> {
    crate::output::check_output("--out", out, &[("--input", input)])?;
    let x = read_signal(input)?;
    let mut cwt = MorletCwt::new(x.len(), dt, &band, Padding::Minimal)?;
    let sawp = cwt.sawp(&x)?;
    if let Some(i) = sawp.iter().position(|v| !v.is_finite()) {
        let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        return Err(CliError::Input {
            path: input.to_path_buf(),
            line: 0,
            message: format!(
                "the SAWP overflows at sample {i} (the signal reaches {peak:e}; its power must stay below about 1e300): nothing written"
            ),
        });
    }
    write_column(out, &sawp)?;
    // A report on stderr: a closed stderr is no reason to fail after the work is done.
    let _ = writeln!(
        std::io::stderr(),
        "{} samples, {} scales ({:.2}–{:.2} Hz), padded to {}: wrote {}",
        x.len(),
        cwt.scales().len(),
        cwt.frequencies()[cwt.scales().len() - 1],
        cwt.frequencies()[0],
        cwt.padded_len(),
        out.display()
    );
    Ok(true)
}
