//! The contact-strip FE model against hand computation and closed forms.

use std::f64::consts::PI;

use panhead_pantograph::frame::{Element, Frame};
use panhead_pantograph::section::{BeamSection, Graphite};
use panhead_pantograph::{StripConfig, StripModel};

/// Mass, centre of mass and roll inertia of the strip's centreline by hand: the band
/// (straight, on the axis) and two quarter-circle horns `y = h + R·sin φ`,
/// `z = −R·(1 − cos φ)`.
fn by_hand(c: &StripConfig) -> (f64, f64) {
    let band = c.graphite.on(&c.carrier).mass;
    let horn = c.carrier.section().mass;
    let (l, h) = (c.graphite_length, c.graphite_length / 2.0);
    let r = (c.total_width - c.graphite_length) / 2.0;
    let mass = band * l + 2.0 * horn * PI * r / 2.0;
    let y2 = r * (h * h * PI / 2.0 + 2.0 * h * r + r * r * PI / 4.0);
    let z2 = r.powi(3) * (3.0 * PI / 4.0 - 2.0);
    let z1 = -r * r * (PI / 2.0 - 1.0);
    let zc = 2.0 * horn * z1 / mass;
    let inertia = band * l.powi(3) / 12.0 + 2.0 * horn * (y2 + z2) - mass * zc * zc;
    (mass, inertia)
}

#[test]
fn mass_and_inertia_match_hand_computation() {
    let c = StripConfig::default();
    let (mass, inertia) = by_hand(&c);
    // Table 1 gives 3.887 kg by hand; the paper reports 3.9 kg and 0.65 kg·m².
    assert!((mass - 3.8866).abs() < 1e-3, "{mass}");
    let fine = StripConfig {
        horn_elements: 96,
        ..c.clone()
    };
    let coarse = StripModel::new(&c, 300.0).unwrap();
    let model = StripModel::new(&fine, 300.0).unwrap();
    // Chords shorten the horns slightly: 12 elements are within 0.2 %, 96 within 1e-4.
    assert!((coarse.mass / mass - 1.0).abs() < 2e-3);
    assert!((coarse.inertia / inertia - 1.0).abs() < 2e-3);
    assert!(
        (model.mass / mass - 1.0).abs() < 1e-4,
        "{} vs {mass}",
        model.mass
    );
    assert!(
        (model.inertia / inertia - 1.0).abs() < 1e-4,
        "{} vs {inertia}",
        model.inertia
    );
    assert!((model.inertia - 0.65).abs() < 0.05);
}

#[test]
fn graphite_height_sets_the_strip_mass() {
    // The paper's wear study: 1 cm of graphite gives 2.55 kg, 2.5 cm gives 4.55 kg.
    for (h, m) in [(0.01, 2.55), (0.025, 4.55)] {
        let c = StripConfig {
            graphite: Graphite {
                height: h,
                ..Graphite::default()
            },
            ..StripConfig::default()
        };
        let s = StripModel::new(&c, 300.0).unwrap();
        assert!((s.mass - m).abs() < 0.01, "{h}: {}", s.mass);
    }
}

#[test]
fn free_free_uniform_beam_matches_closed_form() {
    let (l, n) = (1.3, 60);
    let section = BeamSection {
        ea: 68e9 * 237e-6,
        ei: 500.0,
        mass: 2.0,
    };
    let frame = Frame {
        nodes: (0..=n).map(|i| (l * i as f64 / n as f64, 0.0)).collect(),
        elements: (0..n)
            .map(|i| Element {
                a: i,
                b: i + 1,
                section,
            })
            .collect(),
    };
    let modes = frame.modes().unwrap();
    // Three rigid motions of a free body in the plane.
    let top = modes.omega2[3];
    assert!(modes.omega2[..3].iter().all(|w| w.abs() < 1e-8 * top));
    // βL roots of cos βL · cosh βL = 1.
    let beta_l = [4.730_040_7, 7.853_204_6, 10.995_607_8, 14.137_165_5];
    for (k, bl) in beta_l.iter().enumerate() {
        let exact = bl * bl / (l * l) * (section.ei / section.mass).sqrt();
        let fe = modes.omega2[3 + k].sqrt();
        assert!(
            ((fe - exact) / exact).abs() < 1e-5,
            "mode {k}: {fe} vs {exact}"
        );
    }
}

#[test]
fn flexible_modes_are_orthogonal_to_rigid_motions() {
    let c = StripConfig::default();
    let frame = c.frame();
    let (_, m) = frame.matrices();
    let modes = frame.modes().unwrap();
    let s = StripModel::new(&c, 300.0).unwrap();
    for r in [frame.rigid(0, 0.0), frame.rigid(1, s.mass_centre_z)] {
        for j in 3..8 {
            let phi = modes.shapes.column(j);
            let dot = (phi.transpose() * &m * &r)[(0, 0)];
            assert!(dot.abs() < 1e-9, "mode {j}: {dot}");
        }
    }
}

#[test]
fn strip_modes_converge_under_mesh_refinement() {
    let freqs = |band: usize, horn: usize| {
        let c = StripConfig {
            band_elements: band,
            horn_elements: horn,
            ..StripConfig::default()
        };
        let s = StripModel::new(&c, 300.0).unwrap();
        s.modes.iter().map(|m| m.frequency_hz).collect::<Vec<_>>()
    };
    let (a, b, c) = (freqs(10, 3), freqs(20, 6), freqs(80, 24));
    assert_eq!(b.len(), c.len());
    for k in 0..c.len() {
        let (e1, e2) = ((a[k] - c[k]).abs(), (b[k] - c[k]).abs());
        assert!(e2 < e1 && e2 < 0.01 * c[k], "mode {k}: {a:?} {b:?} {c:?}");
    }
    // Four flexible modes below 300 Hz, the first near 50 Hz (paper Section 3.3).
    assert_eq!(c.len(), 4);
    assert!(c[0] > 40.0 && c[0] < 55.0, "{c:?}");
}

#[test]
fn shapes_interpolate_and_reject_positions_off_the_strip() {
    let s = StripModel::new(&StripConfig::default(), 300.0).unwrap();
    let a = s.shape(0.3).unwrap();
    let b = s.shape(0.3 + 1e-7).unwrap();
    for (u, v) in a.iter().zip(&b) {
        assert!((u - v).abs() < 1e-4 * u.abs().max(1e-3));
    }
    // The first flexible mode is symmetric, the second antisymmetric.
    let (l, r) = (s.shape(-0.4).unwrap(), s.shape(0.4).unwrap());
    assert!((l[0] - r[0]).abs() < 1e-9 && (l[1] + r[1]).abs() < 1e-9);
    assert!(s.shape(0.6).is_err() && s.shape(f64::NAN).is_err());
}

#[test]
fn a_partial_section_table_keeps_its_other_defaults() {
    let c = panhead_pantograph::FlexibleConfig::from_toml_str("[strip.graphite]\nheight = 0.015\n")
        .unwrap();
    let d = panhead_pantograph::FlexibleConfig::default();
    assert_eq!(c.strip.graphite.height, 0.015);
    assert_eq!(c.strip.graphite.density, d.strip.graphite.density);
    assert_eq!(c.strip.carrier, d.strip.carrier);
}

#[test]
fn graphite_asymmetry_moves_the_centre_of_mass_by_hand() {
    // Graphite density (1 ± a) on the band's right and left halves: the same mass, and a
    // first moment of ρ_g·A_g·a·L²/4 about the centre (each half's mass a·ρ_g·A_g·L/2 more
    // or less, at ±L/4), whatever the mesh.
    let base = StripConfig::default();
    let nominal = StripModel::new(&base, 300.0).unwrap();
    assert_eq!(nominal.mass_moment_y, 0.0);
    for a in [0.2, -0.35] {
        let c = StripConfig {
            graphite_asymmetry: a,
            ..base.clone()
        };
        let s = StripModel::new(&c, 300.0).unwrap();
        let g = &c.graphite;
        let want = g.density * g.height * g.width * a * c.graphite_length.powi(2) / 4.0;
        assert!((s.mass / nominal.mass - 1.0).abs() < 1e-12, "{a}");
        assert!(
            (s.mass_moment_y / want - 1.0).abs() < 1e-9,
            "{a}: {} against {want}",
            s.mass_moment_y
        );
    }
    let bad = StripConfig {
        graphite_asymmetry: 1.0,
        ..base
    };
    assert!(StripModel::new(&bad, 300.0)
        .unwrap_err()
        .to_string()
        .contains("graphite_asymmetry"));
}
