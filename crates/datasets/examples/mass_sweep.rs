//! The strip-mass study of Figs. 13/15 on a finer grid: for each speed, the mean |extreme|
//! of `Rt_stag` (leading, trailing) for 13 graphite heights from 1.0 to 2.5 cm, beside the
//! strip's mass and its rigid heave and roll frequencies on the attachments. The paper's
//! 14-span line, a centred ±0.2 m zig-zag, no randomness, the default pantograph otherwise.
//!
//! `cargo run --release -p panhead-datasets --example mass_sweep [-- SPEED ...]` (km/h;
//! 275 by default, the paper's speed for this study)

use panhead_datasets::{validate_stagger, StaggerValidation};
use panhead_pantograph::FlexiblePantograph;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let speeds: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let speeds = if speeds.is_empty() {
        vec![275.0]
    } else {
        speeds
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("| km/h | graphite (cm) | strip mass (kg) | heave / roll (Hz) | mean extreme, leading | trailing |");
    println!("|---|---|---|---|---|---|");
    for &speed in &speeds {
        // Only the mass study is wanted: the other studies shrink to what the checks need.
        let mut config = StaggerValidation::default();
        config.sweep_speeds = vec![speed];
        config.study_speed = speed;
        config.amplitudes = vec![0.1, 0.2];
        config.attachment_stiffnesses = vec![config.setup.pantograph.lumped.k3 / 4.0];
        config.graphite_heights = (0..=12).map(|i| 0.010 + 0.00125 * f64::from(i)).collect();
        let report = validate_stagger(&config, threads, &|d, t| eprint!("\r{d}/{t} runs"))?;
        eprintln!();
        let series = report
            .series
            .iter()
            .find(|s| s.figure == "13/15")
            .ok_or("no strip-mass series in the report")?;
        for (i, &height) in series.values.iter().enumerate() {
            let mut p = config.setup.pantograph.clone();
            p.strip.graphite.height = height;
            let pantograph = FlexiblePantograph::new(&p)?;
            let [heave, roll] = pantograph.rigid_strip_frequencies();
            println!(
                "| {speed} | {:.3} | {:.2} | {heave:.2} / {roll:.2} | {:.3} | {:.3} |",
                100.0 * height,
                pantograph.strip().mass,
                series.leading[i],
                series.trailing[i]
            );
        }
    }
    Ok(())
}
