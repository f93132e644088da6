//! One run's windows, for reading a trace by eye: the paper's 14-span line with a centred
//! ±0.2 m zig-zag, no randomness, the default flexible-strip pantograph at `SPEED` km/h.
//! Prints one line per window: centre (m), the wire's lateral position (m), the leading
//! strip's `Rt_stag`, its right and left window SAWP ((m/s²)²), and the trailing strip's
//! `Rt_stag`. Optional: the window length (m), its overlap and the band's lowest frequency
//! (Hz), to look closer than the paper's 5 m / 75 % / 5 Hz.
//!
//! `cargo run --release -p panhead-datasets --example trace_windows -- SPEED [LENGTH OVERLAP [FMIN]]`

use panhead_datasets::{run_cases, Line, Processing, Processor, RunCase, StaggerValidation};
use panhead_interaction_solver::IntegrationParameters;
use panhead_ocl_model::{StaggerConfig, StaggerGeometry};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let usage = "usage: trace_windows SPEED [LENGTH OVERLAP [FMIN]]";
    let Some(&speed_kmh) = args.first() else {
        return Err(usage.into());
    };
    if args.len() == 2 || args.len() > 4 {
        return Err(usage.into());
    }
    let config = StaggerValidation::default();
    let mut processing = Processing::default();
    if let [_, length, overlap, ..] = args[..] {
        processing.window.length = length;
        processing.window.overlap = overlap;
    }
    if let Some(&fmin) = args.get(3) {
        processing.band.fmin = fmin;
    }
    let line = Line::new(&config.setup.line)?;
    let nominal = StaggerConfig {
        amplitude: 0.2,
        centre: 0.0,
        first_right: true,
    };
    let stagger = StaggerGeometry::new(&nominal, line.supports(), &[], &[])?;
    let case = RunCase {
        speed_kmh,
        pantograph: config.setup.pantograph.clone(),
        stagger: stagger.clone(),
        wear: None,
    };
    let section = line.section();
    let consume = |_: usize, out| Processor::new(processing)?.process(&out, 0, section);
    let mut runs = run_cases(
        &line,
        IntegrationParameters::default(),
        &[case],
        1,
        &consume,
        &|_, _| {},
    )?;
    let w = runs.remove(0);
    let (lead, trail) = (&w.strips[0], &w.strips[1]);
    println!("centre_m lateral_m rt_leading sawp_right sawp_left rt_trailing");
    for (i, &x) in w.centre.iter().enumerate() {
        println!(
            "{x:.2} {:.3} {:.4} {:.4e} {:.4e} {:.4}",
            stagger.lateral_at(x),
            lead.rt[i],
            lead.windows.sawp_right[i],
            lead.windows.sawp_left[i],
            trail.rt[i]
        );
    }
    Ok(())
}
