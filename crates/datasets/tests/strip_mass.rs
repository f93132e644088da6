//! The strip-mass estimate: the symmetric/antisymmetric power ratio finds a known
//! resonance through a force full of harmonics (a damped oscillator's closed-form peak),
//! simulated strips of known mass are weighed, and bad signals are refused.

use panhead_datasets::strip_mass::{estimate_strip_mass, symmetric_peak_hz};
use panhead_datasets::summary::run_summary;
use panhead_datasets::{simulate, DatasetError, GainReference, Scenario};
use panhead_pantograph::FlexiblePantograph;
use panhead_sensor::SensorModel;
use rand::{Rng, SeedableRng};

const DT: f64 = 0.25e-3;

/// White noise plus strong harmonics of `base` Hz with random phases: a force like the
/// droppers' passing.
fn force(rng: &mut rand::rngs::StdRng, n: usize, base: f64) -> Vec<f64> {
    let phases: Vec<f64> = (0..12)
        .map(|_| rng.gen::<f64>() * std::f64::consts::TAU)
        .collect();
    (0..n)
        .map(|i| {
            let t = i as f64 * DT;
            let tones: f64 = phases
                .iter()
                .enumerate()
                .map(|(h, p)| 3.0 * (std::f64::consts::TAU * base * (h + 1) as f64 * t + p).sin())
                .sum();
            tones + (rng.gen::<f64>() - 0.5) * 2.0
        })
        .collect()
}

/// A two-pole resonator at `f0` Hz with damping ratio `zeta`: poles `r·e^{±iθ}`, whose
/// power response peaks where `cos ω = (1 + r²) cos θ / (2r)`.
fn resonate(x: &[f64], f0: f64, zeta: f64) -> (Vec<f64>, f64) {
    let w0 = std::f64::consts::TAU * f0 * DT;
    let r = (-zeta * w0).exp();
    let theta = w0 * (1.0 - zeta * zeta).sqrt();
    let (a1, a2) = (2.0 * r * theta.cos(), -r * r);
    let mut y = vec![0.0; x.len()];
    for i in 0..x.len() {
        let y1 = if i >= 1 { y[i - 1] } else { 0.0 };
        let y2 = if i >= 2 { y[i - 2] } else { 0.0 };
        y[i] = x[i] + a1 * y1 + a2 * y2;
    }
    let peak = ((1.0 + r * r) * theta.cos() / (2.0 * r)).acos() / (std::f64::consts::TAU * DT);
    (y, peak)
}

#[test]
fn the_ratio_finds_the_mode_not_the_force_harmonics() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let n = 40_000; // 10 s
    for (f0, zeta) in [(44.0, 0.02), (51.0, 0.03)] {
        // The same harmonics drive both motions (independent phases and noise).
        let (s, peak) = resonate(&force(&mut rng, n, 9.66), f0, zeta);
        let scale = s.iter().map(|v| v * v).sum::<f64>().sqrt() / (n as f64).sqrt();
        let d: Vec<f64> = force(&mut rng, n, 9.66)
            .iter()
            .map(|v| 0.3 * scale * v)
            .collect();
        let right: Vec<f64> = s.iter().zip(&d).map(|(s, d)| s + d).collect();
        let left: Vec<f64> = s.iter().zip(&d).map(|(s, d)| s - d).collect();
        let found = symmetric_peak_hz(&right, &left, DT, (33.0, 66.0)).unwrap();
        assert!(
            (found / peak - 1.0).abs() < 0.01,
            "resonance at {peak:.2} Hz, found {found:.2} Hz"
        );
    }
}

#[test]
fn simulated_strips_of_known_mass_are_weighed_within_5_percent() {
    let mut scenario = Scenario::preset("sc1").unwrap();
    scenario.setup.line.catenary.geometry.spans = 6;
    let counts = scenario.setup.counts().unwrap();
    let pantograph = FlexiblePantograph::new(&scenario.setup.pantograph).unwrap();
    for factor in [0.8, 1.0, 1.25] {
        let mut draw = scenario.draw(3, 200.0, 1, counts).unwrap();
        draw.conditions.strip_mass_factor = factor;
        let r = simulate(&scenario.setup, &draw, scenario.faulty_threshold, true).unwrap();
        let run = r.run.unwrap();
        let trace = |name: &str| {
            run.sensors
                .iter()
                .find(|s| s.name == name)
                .unwrap()
                .acceleration
                .clone()
        };
        let [lr, ll, tr, tl] = [
            "leading_right",
            "leading_left",
            "trailing_right",
            "trailing_left",
        ]
        .map(trace);
        let e = estimate_strip_mass(&pantograph, [(&lr, &ll), (&tr, &tl)], run.dt).unwrap();
        assert!(
            (e.factor / factor - 1.0).abs() < 0.05,
            "strips weighed {factor}, estimated {} (leading {}, trailing {})",
            e.factor,
            e.leading.factor,
            e.trailing.factor
        );
        assert!((e.leading.mass_kg - e.leading.factor * e.nominal_kg).abs() < 1e-12);
        assert!((e.reference_hz - pantograph.strip().modes[0].frequency_hz).abs() < 1e-12);
    }
}

#[test]
fn sensors_balanced_by_the_gain_reference_weigh_the_strip_whatever_their_gains() {
    // Scenario 1 at 200 km/h on 6 spans, strips 10 % heavy, weighed as `simulate`'s
    // summary weighs them, by ideal sensors and by sensors with ±10 % gain errors.
    let mut ideal = Scenario::preset("sc1").unwrap();
    ideal.setup.line.catenary.geometry.spans = 6;
    ideal.setup.processing.gain_reference = Some(GainReference::default());
    let mut gained = ideal.clone();
    gained.sensors = SensorModel {
        gain_error: 0.1,
        ..SensorModel::default()
    };
    let factor = 1.1;
    let weigh = |s: &Scenario| {
        let mut draw = s.draw(3, 200.0, 1, s.setup.counts().unwrap()).unwrap();
        draw.conditions.strip_mass_factor = factor;
        let r = simulate(&s.setup, &draw, s.faulty_threshold, true).unwrap();
        let summary = run_summary(&s.setup, &draw, &r).unwrap();
        summary.strip_mass.unwrap().factor
    };
    let without = |s: &Scenario| {
        let mut s = s.clone();
        s.setup.processing.gain_reference = None;
        weigh(&s)
    };
    let (a, b) = (weigh(&ideal), weigh(&gained));
    // Balanced, both sensors carry √(g_r·g_l), which the power ratio does not see.
    assert!((a - b).abs() < 1e-9, "ideal {a}, gained {b}");
    assert!((a / factor - 1.0).abs() < 0.05, "weighed {a} for {factor}");
    // Unbalanced, the gain error leaks the symmetric motion into the difference.
    let (pa, pb) = (without(&ideal), without(&gained));
    assert!((pa - pb).abs() > 1e-3, "ideal {pa}, gained {pb}");
}

#[test]
fn bad_signals_are_refused() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let x = force(&mut rng, 40_000, 9.66);
    let y = force(&mut rng, 40_000, 9.66);
    let band = (33.0, 66.0);
    // Too short for four segments of about a second.
    assert!(matches!(
        symmetric_peak_hz(&x[..8000], &y[..8000], DT, band),
        Err(DatasetError::InvalidParameter { ref field, .. }) if field == "signal length"
    ));
    assert!(matches!(
        symmetric_peak_hz(&x, &y[..100], DT, band),
        Err(DatasetError::StripMass(_))
    ));
    for dt in [0.0, -1.0, f64::NAN] {
        assert!(symmetric_peak_hz(&x, &y, dt, band).is_err());
    }
    // A band past the Nyquist frequency of a 100 Hz recorder.
    assert!(matches!(
        symmetric_peak_hz(&x, &y, 0.01, band),
        Err(DatasetError::InvalidParameter { ref field, .. }) if field == "band"
    ));
    // A ratio that only rises across the band has no mode inside it.
    let white: Vec<f64> = (0..40_000).map(|_| rng.gen::<f64>() - 0.5).collect();
    let (s, _) = resonate(&white, 150.0, 0.02);
    let right: Vec<f64> = s.iter().zip(&white).map(|(s, d)| s + d).collect();
    let left: Vec<f64> = s.iter().zip(&white).map(|(s, d)| s - d).collect();
    assert!(matches!(
        symmetric_peak_hz(&right, &left, DT, band),
        Err(DatasetError::StripMass(ref m)) if m.contains("edge")
    ));
}
