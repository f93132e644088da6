//! Sensitivity of the EN 50318 dynamic validation to the open parameters.
//!
//! `cargo run --release -p panhead-datasets --example en50318_sweep -- c1 c2 c3 alpha beta [spans [steady_arm_mass [spacing [steady_arm_stiffness [section_start
//! [dropper_ea]]]]]]]` (the section is two spans from `section_start`, m; `dropper_ea` in N)
//! prints how many of the 32 values fall in range, the ones that do not, and the three
//! values closest to a bound (margin as a share of the range's width).

use panhead_datasets::en50318::*;
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    let mut case = Case::default();
    case.pantograph.c1 = a[0];
    case.pantograph.c2 = a[1];
    case.pantograph.c3 = a[2];
    case.catenary.damping.alpha = a[3];
    case.catenary.damping.beta = a[4];
    if a.len() > 5 {
        case.catenary.geometry.spans = a[5] as usize;
    }
    if a.len() > 6 {
        case.catenary.steady_arm.mass = a[6];
    }
    if a.len() > 7 {
        case.spacing = a[7];
    }
    if a.len() > 8 {
        case.catenary.steady_arm.stiffness = a[8];
    }
    if a.len() > 9 {
        case.section = (a[9], a[9] + 110.0);
    }
    if a.len() > 10 {
        case.catenary.dropper.axial_stiffness = a[10];
    }
    let checks = run_all(&case).unwrap();
    let mut line = format!("{a:?} pass {}:", checks.iter().filter(|c| c.pass()).count());
    for c in &checks {
        if !c.pass() {
            line += &format!(
                " {}{}/{}={:.1}[{},{}]",
                c.speed_kmh,
                &c.pantograph[..1],
                c.quantity,
                c.value,
                c.min,
                c.max
            );
        }
    }
    let mut margins: Vec<(f64, String)> = checks
        .iter()
        .map(|c| {
            let m = (c.value - c.min).min(c.max - c.value) / (c.max - c.min);
            let name = format!(
                "{}{}/{}={:.1}",
                c.speed_kmh,
                &c.pantograph[..1],
                c.quantity,
                c.value
            );
            (m, name)
        })
        .collect();
    margins.sort_by(|a, b| a.0.total_cmp(&b.0));
    line += " | closest:";
    for (m, name) in &margins[..3] {
        line += &format!(" {name} ({:.0} %)", 100.0 * m);
    }
    println!("{line}");
}
