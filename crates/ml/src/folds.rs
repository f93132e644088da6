//! Fold assignment for k-fold cross-validation, shared by every model of a search.

use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// How rows are assigned to folds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FoldAssignment {
    /// Row `i` goes to fold `i mod k` (H2O AutoML's default; reproducible without a seed).
    Modulo,
    /// A seeded shuffle, then `mod k`: folds differ in size by at most one row.
    Random,
    /// Per class, a seeded shuffle dealt round-robin, so every fold holds the class ratio
    /// (classification only).
    Stratified,
    /// Consecutive rows in blocks, in order (scikit-learn's `KFold(shuffle=False)`: the
    /// first `n mod k` folds take one row more). Rows grouped by origin (the arms of one
    /// run) stay together but for one group per fold boundary, so a model cannot learn a
    /// group from its other rows.
    Contiguous,
}

impl std::str::FromStr for FoldAssignment {
    type Err = crate::MlError;
    fn from_str(s: &str) -> crate::Result<Self> {
        match s {
            "modulo" => Ok(FoldAssignment::Modulo),
            "random" => Ok(FoldAssignment::Random),
            "stratified" => Ok(FoldAssignment::Stratified),
            "contiguous" => Ok(FoldAssignment::Contiguous),
            other => Err(crate::MlError::InvalidParameter {
                field: "fold_assignment".into(),
                value: other.into(),
                allowed: "`modulo`, `random`, `stratified` or `contiguous`".into(),
            }),
        }
    }
}

/// The fold (0..`k`) of each row. `y` is only read by [`FoldAssignment::Stratified`],
/// which treats each distinct value as a class.
pub fn assign_folds(y: &[f64], k: usize, scheme: FoldAssignment, seed: u64) -> Vec<usize> {
    let n = y.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    match scheme {
        FoldAssignment::Modulo => (0..n).map(|i| i % k).collect(),
        FoldAssignment::Contiguous => {
            let (size, extra) = (n / k, n % k);
            (0..k)
                .flat_map(|f| std::iter::repeat(f).take(size + usize::from(f < extra)))
                .collect()
        }
        FoldAssignment::Random => {
            let mut order: Vec<usize> = (0..n).collect();
            order.shuffle(&mut rng);
            let mut fold = vec![0; n];
            for (pos, &i) in order.iter().enumerate() {
                fold[i] = pos % k;
            }
            fold
        }
        FoldAssignment::Stratified => {
            let mut classes: Vec<f64> = y.to_vec();
            classes.sort_by(f64::total_cmp);
            classes.dedup();
            let mut fold = vec![0; n];
            // Continue the deal across classes so fold sizes stay balanced overall.
            let mut next = 0;
            for c in classes {
                let mut members: Vec<usize> = (0..n).filter(|&i| y[i] == c).collect();
                members.shuffle(&mut rng);
                for i in members {
                    fold[i] = next % k;
                    next += 1;
                }
            }
            fold
        }
    }
}

/// Row indices of the training and holdout parts of fold `f`.
pub fn split(folds: &[usize], f: usize) -> (Vec<usize>, Vec<usize>) {
    (0..folds.len()).partition(|&i| folds[i] != f)
}
