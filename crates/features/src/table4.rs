//! Table 4's features at each detected steady arm (paper §5.1.3), and the reading of
//! `Rt_stag` as the arm's lateral deviation from nominal (the nominal-geometry extension).

use crate::error::FeatureError;
use crate::steady_arm::SteadyArm;
use crate::strip::StripSignals;

/// Table 4's feature names for two strips `a` and `b`.
pub fn table4_names(a: &str, b: &str) -> Vec<String> {
    vec![
        format!("{a}_rt"),
        format!("{b}_rt"),
        format!("{a}_sawp_right"),
        format!("{a}_sawp_left"),
        format!("{b}_sawp_right"),
        format!("{b}_sawp_left"),
        "st_amp".into(),
        "st_ct".into(),
    ]
}

/// Names of [`table4_deviation`]'s three features for strips `a` and `b`.
pub fn table4_deviation_names(a: &str, b: &str) -> Vec<String> {
    vec![
        "nominal_y_m".into(),
        format!("{a}_rt_dev_m"),
        format!("{b}_rt_dev_m"),
    ]
}

/// Smallest |nominal lateral position| (m) of an arm whose `Rt_stag` sets a run's gain.
const GAIN_MIN_NOMINAL: f64 = 0.02;

/// An extension of Table 4 from the line's nominal geometry, which the classifier needs
/// anyway (paper §5.1.3): per detected arm its nominal lateral position `nominal[i]` (m)
/// and, per strip, the deviation from it that `Rt_stag` indicates. `rt[s][i]` is strip
/// `s`'s `Rt_stag` at arm `i`; a faulty arm stands out by its deviation, which a tree
/// model cannot easily form from `Rt_stag`, `St_amp` and `St_ct` alone.
///
/// The reading of `Rt_stag` as a lateral position is `y = y₀·tanh(rt/g)`, the inverse of
/// `rt = g·artanh(y/y₀)`: `Rt_stag` is a log-ratio of the two sensors' power, and one
/// sensor's response vanishes as the contact point nears the node of the strip's
/// heave-and-roll motion at `y₀` (paper Fig. 12a), so `Rt_stag` grows faster than the
/// lateral position. `saturation[s]` is strip `s`'s `y₀` (m); `None` takes the straight
/// line `y = rt/g` (the rule before the saturation was known). The run's gain `g` is the
/// median of `rt / f(nominal)` (`f` = artanh(·/y₀) or the identity) over its arms at
/// least 2 cm off centre (a least-squares fit through the origin over all arms when fewer
/// than three are; no deviation when the gain is not positive).
pub fn table4_deviation(
    rt: [&[f64]; 2],
    nominal: &[f64],
    saturation: Option<[f64; 2]>,
) -> Vec<[f64; 3]> {
    table4_deviation_calibrated(rt, nominal, saturation, false)
}

/// [`table4_deviation`], and with `offset` each strip's reading `rt = g·f(y) + c` with an
/// offset `c` fitted per run beside the gain: a right/left gain error of the strip's
/// sensors (`g_r`, `g_l`) scales their SAWP by `g²` and so adds `c = 2·log10(g_r/g_l)` to
/// every `Rt_stag` of the run. The fit alternates `g` = median of `(rt − c)/f(nominal)` and
/// `c` = median of `rt − g·f(nominal)` over the arms at least 2 cm off centre, from
/// `c = 0`, until both settle (at most 50 rounds); it needs at least two such arms on each
/// side of the centre (else `c = 0`, [`table4_deviation`]'s rule), since on one side alone
/// an offset cannot be told from a gain.
pub fn table4_deviation_calibrated(
    rt: [&[f64]; 2],
    nominal: &[f64],
    saturation: Option<[f64; 2]>,
    offset: bool,
) -> Vec<[f64; 3]> {
    // The shape of Rt_stag against the lateral position, and its inverse.
    let shape = |s: usize, y: f64| match saturation {
        Some(y0) => (y / y0[s]).clamp(-MAX_TANH, MAX_TANH).atanh(),
        None => y,
    };
    let inverse = |s: usize, v: f64| match saturation {
        Some(y0) => y0[s] * v.tanh(),
        None => v,
    };
    let gain = |s: usize| -> f64 {
        let r = rt[s];
        let ratios: Vec<f64> = r
            .iter()
            .zip(nominal)
            .filter(|(_, n)| n.abs() >= GAIN_MIN_NOMINAL)
            .map(|(v, n)| v / shape(s, *n))
            .collect();
        if ratios.len() >= 3 {
            return median(ratios);
        }
        let nn: f64 = nominal
            .iter()
            .map(|n| {
                let f = shape(s, *n);
                f * f
            })
            .sum();
        r.iter()
            .zip(nominal)
            .map(|(v, n)| v * shape(s, *n))
            .sum::<f64>()
            / nn
    };
    let fitted = |s: usize| -> (f64, f64) {
        let points: Vec<(f64, f64)> = rt[s]
            .iter()
            .zip(nominal)
            .filter(|(_, n)| n.abs() >= GAIN_MIN_NOMINAL)
            .map(|(v, n)| (shape(s, *n), *v))
            .collect();
        let sides = [
            points.iter().filter(|p| p.0 > 0.0).count(),
            points.iter().filter(|p| p.0 < 0.0).count(),
        ];
        if !offset || sides[0] < 2 || sides[1] < 2 {
            return (gain(s), 0.0);
        }
        let (mut g, mut c) = (f64::NAN, 0.0);
        for _ in 0..50 {
            let g_new = median(points.iter().map(|(f, v)| (v - c) / f).collect());
            let c_new = median(points.iter().map(|(f, v)| v - g_new * f).collect());
            let settled = (g_new - g).abs() <= 1e-12 * g_new.abs() && (c_new - c).abs() <= 1e-12;
            (g, c) = (g_new, c_new);
            if settled {
                break;
            }
        }
        (g, c)
    };
    let fits = [fitted(0), fitted(1)];
    let dev = |s: usize, i: usize| {
        let (g, c) = fits[s];
        if g > 0.0 && g.is_finite() {
            inverse(s, (rt[s][i] - c) / g) - nominal[i]
        } else {
            0.0
        }
    };
    (0..nominal.len())
        .map(|i| [nominal[i], dev(0, i), dev(1, i)])
        .collect()
}

/// [`table4_deviation`] with one fixed reading per strip instead of each run's gain:
/// `calibration[s] = [y₀, g]` reads strip `s`'s `Rt_stag` as `y = y₀·tanh(rt/g)` (both
/// positive), fitted once on the nominal line (issue #28's noise budget: the per-run gain
/// carries every arm's error into every other, `docs/lateral-signal.md`).
pub fn table4_deviation_fixed(
    rt: [&[f64]; 2],
    nominal: &[f64],
    calibration: [[f64; 2]; 2],
) -> Vec<[f64; 3]> {
    let dev = |s: usize, i: usize| {
        let [y0, g] = calibration[s];
        y0 * (rt[s][i] / g).tanh() - nominal[i]
    };
    (0..nominal.len())
        .map(|i| [nominal[i], dev(0, i), dev(1, i)])
        .collect()
}

/// The median of `v` (the mean of the middle two for an even count).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// Fits `rt = g·artanh(y/y₀)` to points `(y, rt)` by least squares: `g` in closed form
/// for each `y₀`, `y₀` by golden-section search on `(1.02·max|y|, 20·max|y|)`. Returns
/// `(g, y₀)`, or `None` for fewer than two points or no positive gain.
pub fn fit_saturation(points: &[(f64, f64)]) -> Option<(f64, f64)> {
    let ymax = points.iter().map(|p| p.0.abs()).fold(0.0, f64::max);
    if points.len() < 2 || !(ymax > 0.0 && ymax.is_finite()) {
        return None;
    }
    let fit = |y0: f64| {
        let f: Vec<f64> = points.iter().map(|p| (p.0 / y0).atanh()).collect();
        let ff: f64 = f.iter().map(|v| v * v).sum();
        let g = f.iter().zip(points).map(|(v, p)| v * p.1).sum::<f64>() / ff;
        let sse: f64 = f
            .iter()
            .zip(points)
            .map(|(v, p)| (p.1 - g * v).powi(2))
            .sum();
        (g, sse)
    };
    let (mut a, mut b) = (1.02 * ymax, 20.0 * ymax);
    let r = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..100 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if fit(c).1 < fit(d).1 {
            b = d;
        } else {
            a = c;
        }
    }
    let y0 = 0.5 * (a + b);
    let (g, _) = fit(y0);
    (g > 0.0 && g.is_finite()).then_some((g, y0))
}

/// Largest |y/y₀| the saturating reading takes (a nominal position at or past the node).
const MAX_TANH: f64 = 0.999;

/// Checks a [`table4_deviation`] saturation: each `y₀` finite and above 0.1 m (a node
/// inside the stagger's usual range would leave no reading of it).
pub fn check_saturation(saturation: Option<[f64; 2]>) -> Result<(), FeatureError> {
    for y0 in saturation.into_iter().flatten() {
        if !(y0 > 0.1 && y0.is_finite()) {
            return Err(FeatureError::InvalidParameter {
                field: "deviation_saturation_m".into(),
                value: y0,
                allowed: "finite and > 0.1 m".into(),
            });
        }
    }
    Ok(())
}

/// Table 4's 8 features at each detected steady arm: `Rt_stag` of both strips, the four
/// SAWPs, and the nominal stagger amplitude and centre (m).
pub fn table4(
    strips: [&StripSignals; 2],
    arms: &[SteadyArm],
    st_amp: f64,
    st_ct: f64,
) -> Result<Vec<Vec<f64>>, FeatureError> {
    let (ra, rb) = (strips[0].rt_stag()?, strips[1].rt_stag()?);
    if rb.len() != ra.len() {
        return Err(FeatureError::LengthMismatch {
            field: format!("{}.windows", strips[1].name),
            found: rb.len(),
            expected: ra.len(),
        });
    }
    arms.iter()
        .map(|arm| {
            let k = arm.window;
            if k >= ra.len() {
                return Err(FeatureError::InvalidParameter {
                    field: "steady arm window".into(),
                    value: k as f64,
                    allowed: format!("below {}", ra.len()),
                });
            }
            Ok(vec![
                ra[k],
                rb[k],
                strips[0].sawp_right[k],
                strips[0].sawp_left[k],
                strips[1].sawp_right[k],
                strips[1].sawp_left[k],
                st_amp,
                st_ct,
            ])
        })
        .collect()
}

#[cfg(test)]
mod deviation_tests {
    use super::*;

    #[test]
    fn a_fixed_reading_inverts_its_own_curve() {
        // rt = g·artanh(y/y₀) for known positions: the reading gives back y − nominal.
        let cal = [[0.4, 1.9], [0.35, 1.7]];
        let y: [f64; 4] = [0.25, -0.1, 0.02, -0.28];
        let nominal = [0.2, -0.2, 0.0, -0.2];
        let rt: Vec<Vec<f64>> = (0..2)
            .map(|s| {
                y.iter()
                    .map(|v| cal[s][1] * (v / cal[s][0]).atanh())
                    .collect()
            })
            .collect();
        for (i, row) in table4_deviation_fixed([&rt[0], &rt[1]], &nominal, cal)
            .iter()
            .enumerate()
        {
            assert_eq!(row[0], nominal[i]);
            for s in 0..2 {
                assert!((row[1 + s] - (y[i] - nominal[i])).abs() < 1e-12, "{i} {s}");
            }
        }
    }

    #[test]
    fn a_sensor_gain_offset_is_fitted_out() {
        // rt = g·artanh(y/y₀) + c with c = 2·log10(1.1/0.9) (a ±10 % right/left gain
        // error); two of eight arms displaced. The medians see six exact arms, so the fit
        // recovers g and c and every deviation exactly.
        let y0: [f64; 2] = [0.46, 0.386];
        let nominal: [f64; 8] = [0.25, -0.15, 0.25, -0.15, 0.25, -0.15, 0.25, -0.15];
        let dev = [0.0, 0.07, 0.0, 0.0, -0.06, 0.0, 0.0, 0.0];
        let c = 2.0 * (1.1f64 / 0.9).log10();
        let rt: [Vec<f64>; 2] = [0, 1].map(|s| {
            nominal
                .iter()
                .zip(&dev)
                .map(|(n, d)| 3.0 * ((n + d) / y0[s]).atanh() + c)
                .collect()
        });
        let fitted = table4_deviation_calibrated([&rt[0], &rt[1]], &nominal, Some(y0), true);
        for (row, d) in fitted.iter().zip(&dev) {
            assert!(
                (row[1] - d).abs() < 1e-12 && (row[2] - d).abs() < 1e-12,
                "{row:?}"
            );
        }
        // Without the offset the gain error reads as deviations of every arm.
        let plain = table4_deviation([&rt[0], &rt[1]], &nominal, Some(y0));
        let rms = (plain
            .iter()
            .zip(&dev)
            .map(|(row, d)| (row[1] - d).powi(2))
            .sum::<f64>()
            / 8.0)
            .sqrt();
        assert!(rms > 0.01, "{rms}");
        // Arms on one side only: an offset is not identifiable, the plain rule is kept.
        let one_side = [0.25, 0.2, 0.25, 0.2];
        let rt1 = [0.9, 0.7, 0.95, 0.72];
        assert_eq!(
            table4_deviation_calibrated([&rt1, &rt1], &one_side, Some(y0), true),
            table4_deviation([&rt1, &rt1], &one_side, Some(y0))
        );
    }

    #[test]
    fn a_displaced_arm_stands_out_by_its_deviation() {
        // Rt = 4.5 per metre of lateral position; arm 3 displaced 6 cm, the others 1 cm or less.
        let nominal = [0.2, -0.2, 0.2, -0.2, 0.2, -0.2];
        let dev = [0.01, -0.005, 0.0, 0.06, 0.0, 0.01];
        let rt: Vec<f64> = nominal
            .iter()
            .zip(&dev)
            .map(|(n, d)| 4.5 * (n + d))
            .collect();
        let rt2: Vec<f64> = rt.iter().map(|v| 0.9 * v).collect();
        let out = table4_deviation([&rt, &rt2], &nominal, None);
        for (i, row) in out.iter().enumerate() {
            assert_eq!(row[0], nominal[i]);
            // The median gain is within a few per cent of 4.5, so each deviation is close.
            assert!((row[1] - dev[i]).abs() < 0.012, "{i}: {row:?}");
            assert!((row[2] - row[1]).abs() < 1e-12, "the gain cancels");
        }
        assert!(
            out[3][1].abs()
                > 3.0
                    * out
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| *i != 3)
                        .map(|(_, r)| r[1].abs())
                        .fold(0.0, f64::max)
        );
    }

    #[test]
    fn centred_lines_fall_back_to_least_squares_or_zero() {
        // Fewer than three arms off centre: a fit through the origin.
        let nominal = [0.03, 0.0, -0.01];
        let rt = [0.135, 0.0, -0.045];
        let out = table4_deviation([&rt, &rt], &nominal, None);
        assert!(out.iter().all(|r| r[1].abs() < 1e-12), "{out:?}");
        // All on the centre line: no gain, no deviation, no NaN.
        let out = table4_deviation([&[0.1, -0.1], &[0.1, -0.1]], &[0.0, 0.0], None);
        assert!(out.iter().all(|r| r[1] == 0.0 && r[2] == 0.0));
    }

    #[test]
    fn the_saturating_reading_inverts_an_artanh_trace_exactly() {
        // Rt_stag = 2.2·artanh(y/0.46) on the leading strip, 1.9·artanh(y/0.39) on the
        // trailing one, arms as far out as 0.3 m: the true positions come back.
        let nominal = [0.3, -0.28, 0.15, -0.1, 0.25, -0.3, 0.05];
        let dev = [0.0, 0.02, -0.03, 0.0, 0.06, 0.01, 0.0];
        let y0 = [0.46, 0.39];
        let trace = |g: f64, y0: f64| -> Vec<f64> {
            nominal
                .iter()
                .zip(&dev)
                .map(|(n, d)| g * ((n + d) / y0).atanh())
                .collect()
        };
        let (lead, trail) = (trace(2.2, y0[0]), trace(1.9, y0[1]));
        let out = table4_deviation([&lead, &trail], &nominal, Some(y0));
        // The median gain over the arms is exact: three of seven have no deviation.
        for (i, row) in out.iter().enumerate() {
            assert!((row[1] - dev[i]).abs() < 1e-12, "{i}: {row:?}");
            assert!((row[2] - dev[i]).abs() < 1e-12, "{i}: {row:?}");
        }
        // The straight line misreads the same trace by centimetres far from the centre.
        let line = table4_deviation([&lead, &trail], &nominal, None);
        assert!((line[0][1] - dev[0]).abs() > 0.01, "{:?}", line[0]);
    }

    #[test]
    fn a_saturation_must_lie_beyond_the_stagger() {
        assert!(check_saturation(None).is_ok());
        assert!(check_saturation(Some([0.46, 0.39])).is_ok());
        for bad in [0.05, f64::NAN, f64::INFINITY, -1.0] {
            let e = check_saturation(Some([0.46, bad])).unwrap_err();
            assert!(e.to_string().contains("deviation_saturation_m"), "{e}");
        }
    }

    #[test]
    fn the_saturation_fit_recovers_an_artanh_law() {
        let points: Vec<(f64, f64)> = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3]
            .iter()
            .map(|&a| (a, 2.2 * (a / 0.46f64).atanh()))
            .collect();
        let (g, y0) = fit_saturation(&points).unwrap();
        assert!(
            (g - 2.2).abs() < 1e-6 && (y0 - 0.46).abs() < 1e-6,
            "{g} {y0}"
        );
        // A straight line has no node in reach: the fit runs to the search's far end.
        let line: Vec<(f64, f64)> = points.iter().map(|p| (p.0, 5.0 * p.0)).collect();
        let (_, y0) = fit_saturation(&line).unwrap();
        assert!(y0 > 5.0, "{y0}");
        assert!(fit_saturation(&points[..1]).is_none());
    }
}
