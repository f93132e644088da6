//! Table 3, steady-arm detection, Table 4 and the feature table, on synthetic signals
//! whose features are known in closed form.

use panhead_features::{
    detect_steady_arms, span_phase, strip_feature_names, table3, table4, table4_names,
    DetectionConfig, Extremum, FeatureError, FeatureTable, SteadyArm, StripSignals, Table3Config,
};

const HOP: f64 = 1.25;

/// Windowed SAWPs of a strip whose Rt_stag is `a·cos(2πx/110)` around `c` (log10 units),
/// with a span-periodic modulation of both sensors.
fn strip(name: &str, a: f64, c: f64, n: usize) -> StripSignals {
    let mut right = Vec::new();
    let mut left = Vec::new();
    for k in 0..n {
        let x = k as f64 * HOP;
        let rt = c + a * (std::f64::consts::TAU * x / 110.0).cos();
        // Span modulation plus a little deterministic roughness.
        let base = 2.0
            + 0.5 * (std::f64::consts::TAU * x / 55.0).sin()
            + 0.01 * ((k * 7919) % 17) as f64 / 17.0;
        right.push(base * 10f64.powf(rt / 2.0));
        left.push(base * 10f64.powf(-rt / 2.0));
    }
    StripSignals {
        name: name.into(),
        sawp_right: right,
        sawp_left: left,
    }
}

#[test]
fn table3_features_of_a_known_zig_zag() {
    let n = 616; // 770 m
    let s = strip("leading", 0.6, 0.1, n);
    let (names, v) = table3(std::slice::from_ref(&s), &Table3Config::default()).unwrap();
    assert_eq!(names, strip_feature_names("leading"));
    assert_eq!(names.len(), 18);
    let get = |f: &str| {
        v[names
            .iter()
            .position(|n| n == &format!("leading_{f}"))
            .unwrap()]
    };
    // Rt = 0.1 + 0.6·cos: mean 0.1, std 0.6/√2, extremes 0.7 and −0.5.
    assert!((get("rt_mean") - 0.1).abs() < 0.01);
    assert!((get("rt_std") - 0.6 / 2f64.sqrt()).abs() < 0.01);
    assert!((get("rt_max") - 0.7).abs() < 1e-3 && (get("rt_min") + 0.5).abs() < 1e-3);
    assert!((get("rt_rel_max_mean") - 0.7).abs() < 1e-3);
    assert!((get("rt_rel_min_mean") + 0.5).abs() < 1e-3);
    // The right sensor's SAWP varies at 110 m (stagger) and 55 m (span): the PSD's two
    // dominant wavelengths.
    let (w1, w2) = (get("psd_wavelength1_right"), get("psd_wavelength2_right"));
    let mut w = [w1, w2];
    w.sort_by(f64::total_cmp);
    assert!(
        (w[0] - 55.0).abs() < 2.0 && (w[1] - 110.0).abs() < 4.0,
        "{w:?}"
    );
    assert!(get("psd_peak1_right") >= get("psd_peak2_right"));
    assert!(get("sawp_mean_right") > get("sawp_mean_left"));
    // Two strips: 36 features.
    let (names, _) = table3(
        &[s.clone(), strip("trailing", 0.5, 0.0, n)],
        &Table3Config::default(),
    )
    .unwrap();
    assert_eq!(names.len(), 36);
    assert_eq!(names[18], "trailing_sawp_mean_right");
}

#[test]
fn no_stagger_falls_back_to_the_mean() {
    let s = strip("leading", 0.0, 0.05, 300);
    let (names, v) = table3(std::slice::from_ref(&s), &Table3Config::default()).unwrap();
    let k = names
        .iter()
        .position(|n| n == "leading_rt_rel_max_mean")
        .unwrap();
    assert!((v[k] - 0.05).abs() < 1e-12 && (v[k + 1] - 0.05).abs() < 1e-12);
}

#[test]
fn steady_arms_at_the_peaks_and_notches() {
    // Extremes every 55 m: peaks at 0, 110, 220 …, notches at 55, 165 ….
    let n = 616;
    let s = strip("leading", 0.4, 0.0, n);
    let rt = s.rt_stag().unwrap();
    let arms = detect_steady_arms(&rt, 0.0, &DetectionConfig::default()).unwrap();
    let positions: Vec<f64> = arms.iter().map(|a| a.position).collect();
    // Inner extremes only (the ends are not peaks): 55, 110, …, 715.
    assert_eq!(arms.len(), 13, "{positions:?}");
    for (i, a) in arms.iter().enumerate() {
        let expect = 55.0 * (i + 1) as f64;
        assert!(
            (a.position - expect).abs() <= HOP,
            "{} vs {expect}",
            a.position
        );
        assert_eq!(
            a.kind,
            if i % 2 == 0 {
                Extremum::Notch
            } else {
                Extremum::Peak
            }
        );
        assert!((a.prominence - 0.8).abs() < 0.01 && a.width > 10.0);
    }
    // Small stagger: below the prominence threshold, nothing is detected.
    let weak = strip("leading", 0.05, 0.0, n).rt_stag().unwrap();
    assert!(detect_steady_arms(&weak, 0.0, &DetectionConfig::default())
        .unwrap()
        .is_empty());
    // Narrow spikes (a single window) are rejected by the 10 m width.
    let mut spiky = vec![0.0; 200];
    spiky[100] = 1.0;
    assert!(detect_steady_arms(&spiky, 0.0, &DetectionConfig::default())
        .unwrap()
        .is_empty());
}

#[test]
fn one_detection_per_span_on_the_comb_of_the_arms() {
    use panhead_features::one_per_span;
    let arm = |position: f64, prominence: f64, kind| SteadyArm {
        window: (position / HOP).round() as usize,
        position,
        kind,
        prominence,
        width: 20.0,
        placed: false,
    };
    // Arms every 55 m from 30 m, jittered by up to 6 m; a weaker extremum at mid-span
    // after every third arm and a second one 9 m after arm 5.
    let jitter = [0.0, 3.0, -6.0, 5.0, -2.0, 6.0, -4.0, 1.0, 0.0, -5.0, 2.0];
    let mut found = Vec::new();
    for (k, j) in jitter.iter().enumerate() {
        let kind = [Extremum::Notch, Extremum::Peak][k % 2];
        found.push(arm(30.0 + 55.0 * k as f64 + j, 0.6 + 0.02 * k as f64, kind));
        if k % 3 == 0 {
            found.push(arm(57.5 + 55.0 * k as f64, 0.25, kind));
        }
    }
    found.push(arm(30.0 + 55.0 * 5.0 + 6.0 + 9.0, 0.3, Extremum::Peak));
    found.sort_by(|a, b| a.position.total_cmp(&b.position));
    let kept = one_per_span(found.clone(), 55.0);
    let at: Vec<f64> = kept.iter().map(|a| a.position).collect();
    let expect: Vec<f64> = jitter
        .iter()
        .enumerate()
        .map(|(k, j)| 30.0 + 55.0 * k as f64 + j)
        .collect();
    assert_eq!(at, expect);
    // The comb's phase wraps: the same arms shifted to straddle a multiple of the span.
    let shifted: Vec<SteadyArm> = found
        .iter()
        .map(|a| arm(a.position + 25.0, a.prominence, a.kind))
        .collect();
    let at: Vec<f64> = one_per_span(shifted, 55.0)
        .iter()
        .map(|a| a.position - 25.0)
        .collect();
    assert_eq!(at, expect);
    assert!(one_per_span(Vec::new(), 55.0).is_empty());
    // Through the detector; a bad span is an error.
    let rt = strip("leading", 0.4, 0.0, 616).rt_stag().unwrap();
    let spans = DetectionConfig {
        span: Some(55.0),
        ..DetectionConfig::default()
    };
    // A clean zig-zag keeps its 13 extrema, and the tooth at 0 m (the signal's first
    // window, where no extremum can stand) gets a placed arm of the alternating kind.
    let arms = detect_steady_arms(&rt, 0.0, &spans).unwrap();
    assert_eq!(arms.len(), 14);
    assert!(arms[1..].iter().all(|a| !a.placed && a.prominence > 0.7));
    let p = arms[0];
    assert!(
        p.placed && p.position == 0.0 && p.prominence == 0.0,
        "{p:?}"
    );
    assert_eq!((arms[1].kind, p.kind), (Extremum::Notch, Extremum::Peak));
    // Too few extrema for a comb: what was found, nothing placed.
    let few: Vec<f64> = rt.iter().take(130).copied().collect();
    let arms = detect_steady_arms(&few, 0.0, &spans).unwrap();
    assert_eq!(arms.len(), 2);
    assert!(arms.iter().all(|a| !a.placed));
    // A span finer than the windows places nothing (and does not loop over the teeth).
    let fine = DetectionConfig {
        span: Some(1e-9),
        ..DetectionConfig::default()
    };
    assert!(detect_steady_arms(&rt, 0.0, &fine)
        .unwrap()
        .iter()
        .all(|a| !a.placed));
    for bad in [0.0, -55.0, f64::NAN] {
        let config = DetectionConfig {
            span: Some(bad),
            ..DetectionConfig::default()
        };
        let e = detect_steady_arms(&rt, 0.0, &config).unwrap_err();
        assert!(e.to_string().contains("span"), "{e}");
    }
}

#[test]
fn table4_rows_and_csv_round_trip() {
    let n = 616;
    let (a, b) = (
        strip("leading", 0.4, 0.0, n),
        strip("trailing", 0.45, 0.0, n),
    );
    let rt = a.rt_stag().unwrap();
    let arms = detect_steady_arms(&rt, 0.0, &DetectionConfig::default()).unwrap();
    let rows = table4([&a, &b], &arms, 0.2, -0.03).unwrap();
    assert_eq!(rows.len(), arms.len());
    let k = arms[0].window;
    assert_eq!(rows[0][0], rt[k]);
    assert_eq!(rows[0][5], b.sawp_left[k]);
    assert_eq!((rows[0][6], rows[0][7]), (0.2, -0.03));
    let mut names = table4_names("leading", "trailing");
    names.push("faulty".into());
    let mut t = FeatureTable::new(names);
    for r in rows {
        let mut r = r;
        r.push(0.0);
        t.push(r).unwrap();
    }
    let mut buf = Vec::new();
    t.write_csv(&mut buf).unwrap();
    let back = FeatureTable::read_csv(&buf[..]).unwrap();
    assert_eq!(back, t);
    assert_eq!(back.column("st_amp").unwrap()[0], 0.2);
    assert!(t.push(vec![1.0]).is_err());
    assert!(t.push(vec![f64::NAN; 9]).is_err());
    let bad = FeatureTable::read_csv("a,b\n1,x\n".as_bytes()).unwrap_err();
    assert!(
        bad.to_string().contains("line 2") && bad.to_string().contains("`b`"),
        "{bad}"
    );
}

#[test]
fn bad_signals_are_errors() {
    let mut s = strip("leading", 0.4, 0.0, 100);
    s.sawp_left.pop();
    assert!(matches!(
        s.rt_stag(),
        Err(FeatureError::LengthMismatch { .. })
    ));
    let mut s = strip("leading", 0.4, 0.0, 100);
    s.sawp_right[3] = 0.0;
    assert!(s.rt_stag().is_err());
    s.sawp_right[3] = f64::NAN;
    assert!(matches!(
        s.rt_stag(),
        Err(FeatureError::NonFinite { index: 3, .. })
    ));
    let tiny = strip("leading", 0.4, 0.0, 3);
    assert!(table3(&[tiny], &Table3Config::default()).is_err());
}

#[test]
fn span_phase_finds_where_a_sinusoid_of_the_span_peaks() {
    // A cosine of the span's period peaking 12 m after each multiple of 55 m plus a
    // constant, over 10.3 spans from 2.5 m: exact. A component of another period, 17 m,
    // leaks a little into the fit.
    let (first, spacing, span) = (2.5, 1.25, 55.0);
    for peak in [12.0, -20.0, 27.0] {
        for (other, tolerance) in [(0.0, 1e-9), (0.4, 0.1)] {
            let v: Vec<f64> = (0..453)
                .map(|k| {
                    let x = first + k as f64 * spacing;
                    3.0 + 0.7 * (std::f64::consts::TAU * (x - peak) / span).cos()
                        + other * (std::f64::consts::TAU * x / 17.0).sin()
                })
                .collect();
            let got = span_phase(&v, first, spacing, span).unwrap();
            let d = (got - peak) / span;
            assert!(
                (d - d.round()).abs() * span < tolerance,
                "{got} against {peak}"
            );
            assert!(got > -span / 2.0 && got <= span / 2.0);
        }
    }
    assert_eq!(span_phase(&[1.0; 100], 0.0, 1.25, 55.0), None);
    assert_eq!(span_phase(&[1.0], 0.0, 1.25, 55.0), None);
    assert_eq!(span_phase(&[1.0, 2.0, 3.0], 0.0, 1.25, 0.0), None);
}

#[test]
fn known_teeth_place_an_arm_at_every_tooth_however_weak_the_signal() {
    // No extremum passes the thresholds: a fitted comb has nothing to stand on, known
    // teeth place all 14 arms, of the kind the sign of Rt shows at each.
    let rt: Vec<f64> = (0..616)
        .map(|k| 0.01 * (std::f64::consts::TAU * k as f64 * 1.25 / 110.0).cos())
        .collect();
    let fitted = DetectionConfig {
        span: Some(55.0),
        ..DetectionConfig::default()
    };
    assert!(detect_steady_arms(&rt, 0.0, &fitted).unwrap().is_empty());
    let known = DetectionConfig {
        teeth: Some(0.0),
        ..fitted
    };
    let arms = detect_steady_arms(&rt, 0.0, &known).unwrap();
    assert_eq!(arms.len(), 14);
    for (k, a) in arms.iter().enumerate() {
        assert!(a.placed && a.prominence == 0.0);
        assert_eq!(a.position, 55.0 * k as f64);
        let kind = if k % 2 == 0 {
            Extremum::Peak
        } else {
            Extremum::Notch
        };
        assert_eq!(a.kind, kind, "{a:?}");
    }
    // Teeth a quarter span and more off every extremum drop them: a clean zig-zag's
    // extrema stand at multiples of 55 m, the teeth at 27.5 m + k·55 m keep none of them.
    let clean = strip("leading", 0.4, 0.0, 616).rt_stag().unwrap();
    let off = DetectionConfig {
        teeth: Some(27.5),
        ..fitted
    };
    let arms = detect_steady_arms(&clean, 0.0, &off).unwrap();
    assert!(arms.iter().all(|a| a.placed), "{arms:?}");
    // On the right teeth the found extrema are kept where they are.
    let on = DetectionConfig {
        teeth: Some(0.0),
        ..fitted
    };
    let arms = detect_steady_arms(&clean, 0.0, &on).unwrap();
    assert_eq!(arms.iter().filter(|a| !a.placed).count(), 13);
    // Teeth are unused without a span, and must be finite.
    let unused = DetectionConfig {
        teeth: Some(27.5),
        ..DetectionConfig::default()
    };
    assert_eq!(
        detect_steady_arms(&clean, 0.0, &unused).unwrap(),
        detect_steady_arms(&clean, 0.0, &DetectionConfig::default()).unwrap()
    );
    let bad = DetectionConfig {
        teeth: Some(f64::NAN),
        ..fitted
    };
    let e = detect_steady_arms(&clean, 0.0, &bad).unwrap_err();
    assert!(e.to_string().contains("teeth"), "{e}");
}
