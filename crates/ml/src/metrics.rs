//! Metrics: RMSE with a bootstrap CI95, and the binary-classification curves.
//!
//! Conventions: a row is predicted positive when its score is **at or above** the threshold
//! (as H2O does). Scores are probabilities of class 1, but any monotone score works for
//! the curves.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Root-mean-square error.
pub fn rmse(y: &[f64], p: &[f64]) -> f64 {
    let n = y.len().max(1) as f64;
    (y.iter().zip(p).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / n).sqrt()
}

/// The `q`-th percentile (0–100) of sorted values, with linear interpolation between order
/// statistics (NumPy's default `linear` method).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q / 100.0;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Percentile-bootstrap 95 % interval of the RMSE: `resamples` resamples of the rows with
/// replacement, drawn from ChaCha8 seeded with `seed`; returns the 2.5th and 97.5th
/// percentiles of the resampled RMSEs.
pub fn rmse_ci95(y: &[f64], p: &[f64], resamples: usize, seed: u64) -> [f64; 2] {
    let sq: Vec<f64> = y.iter().zip(p).map(|(a, b)| (a - b).powi(2)).collect();
    let n = sq.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut stats: Vec<f64> = (0..resamples)
        .map(|_| {
            let s: f64 = (0..n).map(|_| sq[rng.gen_range(0..n)]).sum();
            (s / n as f64).sqrt()
        })
        .collect();
    stats.sort_by(f64::total_cmp);
    [percentile(&stats, 2.5), percentile(&stats, 97.5)]
}

/// Percentile-bootstrap 95 % interval of the AUC-PR ([`BinaryCurve::aucpr`]), drawn as
/// [`rmse_ci95`] draws; a resample that holds a single class has no PR curve and is drawn
/// again. With a single class in `y` there is nothing to resample: both ends are the
/// whole set's AUC-PR.
pub fn aucpr_ci95(y: &[f64], score: &[f64], resamples: usize, seed: u64) -> [f64; 2] {
    let n = y.len();
    let positives = y.iter().filter(|&&v| v == 1.0).count();
    if positives == 0 || positives == n {
        let whole = BinaryCurve::new(y, score).aucpr();
        return [whole, whole];
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut ys, mut ss) = (vec![0.0; n], vec![0.0; n]);
    let mut stats = Vec::with_capacity(resamples);
    while stats.len() < resamples {
        for k in 0..n {
            let i = rng.gen_range(0..n);
            ys[k] = y[i];
            ss[k] = score[i];
        }
        let pos = ys.iter().filter(|&&v| v == 1.0).count();
        if pos > 0 && pos < n {
            stats.push(BinaryCurve::new(&ys, &ss).aucpr());
        }
    }
    stats.sort_by(f64::total_cmp);
    [percentile(&stats, 2.5), percentile(&stats, 97.5)]
}

/// Share of positive rows: the precision of calling every row positive, the floor of a
/// PR curve (paper Eq. 25).
pub fn baseline(y: &[f64]) -> f64 {
    y.iter().filter(|&&v| v == 1.0).count() as f64 / y.len().max(1) as f64
}

/// A 2×2 confusion matrix (counts).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Confusion {
    /// True negatives.
    pub tn: usize,
    /// False positives.
    pub fp: usize,
    /// False negatives.
    #[serde(rename = "fn")]
    pub fn_: usize,
    /// True positives.
    pub tp: usize,
}

/// The threshold that maximises an F-score, with its value and confusion matrix.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThresholdChoice {
    /// Score threshold (positive when score ≥ threshold).
    pub threshold: f64,
    /// The F-score reached.
    pub score: f64,
    /// Confusion matrix at the threshold.
    pub confusion: Confusion,
}

/// Cumulative counts at each distinct score, from the highest score down.
#[derive(Clone, Debug)]
pub struct BinaryCurve {
    thresholds: Vec<f64>,
    tps: Vec<f64>,
    fps: Vec<f64>,
    positives: f64,
    negatives: f64,
}

impl BinaryCurve {
    /// Builds the curve from 0/1 labels and scores (ties share one threshold).
    pub fn new(y: &[f64], score: &[f64]) -> Self {
        let mut order: Vec<usize> = (0..y.len()).collect();
        order.sort_by(|&a, &b| score[b].total_cmp(&score[a]));
        let (mut thresholds, mut tps, mut fps) = (Vec::new(), Vec::new(), Vec::new());
        let (mut tp, mut fp) = (0.0, 0.0);
        for (k, &i) in order.iter().enumerate() {
            if y[i] == 1.0 {
                tp += 1.0;
            } else {
                fp += 1.0;
            }
            let last_of_tie = order.get(k + 1).map_or(true, |&j| score[j] != score[i]);
            if last_of_tie {
                thresholds.push(score[i]);
                tps.push(tp);
                fps.push(fp);
            }
        }
        BinaryCurve {
            thresholds,
            tps,
            fps,
            positives: tp,
            negatives: fp,
        }
    }

    /// Area under the ROC curve (trapezoids; ties count one half).
    pub fn roc_auc(&self) -> f64 {
        let (mut area, mut tp0, mut fp0) = (0.0, 0.0, 0.0);
        for (&tp, &fp) in self.tps.iter().zip(&self.fps) {
            area += (fp - fp0) * (tp + tp0) / 2.0;
            tp0 = tp;
            fp0 = fp;
        }
        area / (self.positives * self.negatives)
    }

    /// Area under the precision–recall curve as H2O computes it: between consecutive
    /// thresholds the false positives grow linearly with the true positives (Davis &
    /// Goadrich 2006), and precision is integrated over recall in closed form.
    pub fn aucpr(&self) -> f64 {
        if self.negatives == 0.0 {
            return 1.0;
        }
        if self.positives == 0.0 {
            return 0.0;
        }
        let p = self.positives;
        let (mut area, mut tp0, mut fp0) = (0.0, 0.0, 0.0);
        for (&tp, &fp) in self.tps.iter().zip(&self.fps) {
            // On the segment, fp = fp0 + h (tp - tp0), so precision = r / (a r + b) with
            // r = tp / p; integrate it over r from r0 to r1.
            let (a, b) = if tp == tp0 {
                (1.0, 0.0)
            } else {
                let h = (fp - fp0) / (tp - tp0);
                (1.0 + h, (fp0 - h * tp0) / p)
            };
            let (r1, r0) = (tp / p, tp0 / p);
            area += if b != 0.0 {
                (r1 - r0 - b / a * ((a * r1 + b).ln() - (a * r0 + b).ln())) / a
            } else {
                (r1 - r0) / a
            };
            tp0 = tp;
            fp0 = fp;
        }
        area
    }

    /// Average precision, Σ (Rₙ − Rₙ₋₁) Pₙ over thresholds (scikit-learn's
    /// `average_precision_score`, no interpolation).
    pub fn average_precision(&self) -> f64 {
        let mut r0 = 0.0;
        let mut ap = 0.0;
        for (&tp, &fp) in self.tps.iter().zip(&self.fps) {
            let r = tp / self.positives;
            ap += (r - r0) * tp / (tp + fp);
            r0 = r;
        }
        ap
    }

    /// Precision, recall and threshold at each distinct score, highest score first.
    pub fn pr_curve(&self) -> Vec<[f64; 3]> {
        self.tps
            .iter()
            .zip(&self.fps)
            .zip(&self.thresholds)
            .map(|((&tp, &fp), &t)| [tp / (tp + fp), tp / self.positives, t])
            .collect()
    }

    /// The threshold that maximises F-beta (F1: `beta` = 1, F2: `beta` = 2); the first,
    /// i.e. highest, threshold wins a tie.
    pub fn best_f(&self, beta: f64) -> ThresholdChoice {
        let b2 = beta * beta;
        let mut best = 0;
        let mut best_f = f64::NEG_INFINITY;
        for (i, (&tp, &fp)) in self.tps.iter().zip(&self.fps).enumerate() {
            let fn_ = self.positives - tp;
            let f = (1.0 + b2) * tp / ((1.0 + b2) * tp + b2 * fn_ + fp);
            if f > best_f {
                best_f = f;
                best = i;
            }
        }
        ThresholdChoice {
            threshold: self.thresholds[best],
            score: best_f,
            confusion: self.confusion_at(best),
        }
    }

    fn confusion_at(&self, i: usize) -> Confusion {
        let (tp, fp) = (self.tps[i], self.fps[i]);
        Confusion {
            tn: (self.negatives - fp) as usize,
            fp: fp as usize,
            fn_: (self.positives - tp) as usize,
            tp: tp as usize,
        }
    }

    /// Confusion matrix at an arbitrary threshold.
    pub fn confusion(y: &[f64], score: &[f64], threshold: f64) -> Confusion {
        let mut c = Confusion {
            tn: 0,
            fp: 0,
            fn_: 0,
            tp: 0,
        };
        for (&t, &s) in y.iter().zip(score) {
            match (t == 1.0, s >= threshold) {
                (true, true) => c.tp += 1,
                (true, false) => c.fn_ += 1,
                (false, true) => c.fp += 1,
                (false, false) => c.tn += 1,
            }
        }
        c
    }
}
