//! The sweep behind the flexible pantograph's default attachment damping: for each total
//! attachment damping `c3` (N·s/m, shared by the four attachments) and each speed of the
//! Fig. 8 sweep, the correlation of `Rt_stag` with the wire's lateral position (leading,
//! trailing) and the leading strip's mean relative maximum, on the paper's 14-span line
//! with a ±0.2 m zig-zag and no randomness.
//!
//! `cargo run --release -p panhead-datasets --example damping_sweep [-- C3 ...]`

use panhead_datasets::{
    measure, run_cases, Line, LineConfig, Processing, Processor, RunCase, StaggerValidation,
};
use panhead_features::DetectionConfig;
use panhead_interaction_solver::IntegrationParameters;
use panhead_ocl_model::{StaggerConfig, StaggerGeometry};
use panhead_pantograph::FlexiblePantograph;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dampings: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let dampings = if dampings.is_empty() {
        vec![0.0, 10.0, 20.0, 40.0, 80.0]
    } else {
        dampings
    };
    let base = StaggerValidation::default();
    let line = Line::new(&LineConfig::default())?;
    let st = StaggerConfig::default();
    let geometry = StaggerGeometry::new(&st, line.supports(), &[], &[])?;
    let mut cases = Vec::new();
    for &c3 in &dampings {
        for &speed in &base.sweep_speeds {
            let mut p = base.setup.pantograph.clone();
            p.lumped.c3 = c3;
            cases.push(RunCase {
                speed_kmh: speed,
                pantograph: p,
                stagger: geometry.clone(),
                wear: None,
            });
        }
    }
    let detection = DetectionConfig::default();
    let consume = |_i: usize, out| {
        let w = Processor::new(Processing::default())?.process(&out, 0, line.section())?;
        measure(&w, &line, &st, &geometry, &detection)
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let m = run_cases(
        &line,
        IntegrationParameters::default(),
        &cases,
        threads,
        &consume,
        &|d, t| eprint!("\r{d}/{t} runs"),
    )?;
    eprintln!();
    let p = FlexiblePantograph::new(&base.setup.pantograph)?;
    let (k, mass) = (base.setup.pantograph.lumped.k3 / 4.0, p.strip().mass);
    let critical = 2.0 * (2.0 * k * mass).sqrt();
    println!("| c3 (N·s/m) | heave damping ratio | km/h | r leading | r trailing | mean max leading | missed + false arms |");
    println!("|---|---|---|---|---|---|---|");
    let n = base.sweep_speeds.len();
    for (i, &c3) in dampings.iter().enumerate() {
        for (j, &speed) in base.sweep_speeds.iter().enumerate() {
            let r = &m[i * n + j];
            println!(
                "| {c3} | {:.3} | {speed} | {:.3} | {:.3} | {:.3} | {} |",
                (2.0 * c3 / 4.0) / critical,
                r.correlation[0],
                r.correlation[1],
                r.mean_max[0],
                r.missed + r.false_detections
            );
        }
    }
    Ok(())
}
