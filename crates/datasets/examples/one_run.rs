//! One run of the paper's pantograph on the paper's line: the run `panhead simulate`
//! makes by default (300 km/h, `St_amp` 0.2 m, `St_ct` 0, seed 1), its steady arms as
//! installed and as found on `Rt_stag`, and the first features of its Table 3 row.
//!
//! `cargo run --release -p panhead-datasets --example one_run` (a few seconds)

use panhead_datasets::{simulate, table3_names, RunConfig};

fn main() -> Result<(), panhead_datasets::DatasetError> {
    let config = RunConfig::default();
    let draw = config.draw()?;
    let r = simulate(&config.setup, &draw, config.faulty_threshold, false)?;
    println!(
        "{} km/h, St_amp {} m, St_ct {} m: {} steady arms in the section",
        draw.conditions.speed_kmh,
        draw.conditions.st_amp,
        draw.conditions.st_ct,
        r.arms.len()
    );
    for arm in &r.arms {
        let found = r.detected.iter().find(|d| {
            d.matched_arm
                .is_some_and(|i| (r.arms[i].x_m - arm.x_m).abs() < 1e-9)
        });
        println!(
            "  arm at {:6.1} m, deviation {:+.3} m: {}",
            arm.x_m,
            arm.deviation_m,
            found.map_or("not found".to_string(), |d| format!(
                "found at {:.1} m ({:?})",
                d.x_m, d.kind
            ))
        );
    }
    for (name, value) in table3_names().iter().zip(&r.table3).take(6) {
        println!("  {name} = {value:.4}");
    }
    println!(
        "solver {:.2} s, processing {:.2} s",
        r.solver_seconds, r.processing_seconds
    );
    Ok(())
}
