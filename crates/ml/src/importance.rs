//! Permutation feature importance: how much a model's metric worsens when one feature's
//! column is shuffled, breaking its link to the target (Breiman 2001; Fisher et al. 2019).
//! Model-agnostic, so it ranks the features of any leader, stacked ensembles included.

use crate::data::{Dataset, Task};
use crate::error::Result;
use crate::metrics::{rmse, BinaryCurve};
use crate::predictor::TrainedModel;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// One feature's importance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Importance {
    /// Feature name.
    pub feature: String,
    /// Mean worsening over the repeats: RMSE increase (regression, the target's unit) or
    /// AUC-PR decrease (classification). Near 0 or negative: the model does not need it.
    pub mean: f64,
    /// Standard deviation of the worsening over the repeats.
    pub std: f64,
}

/// The importance of every feature of `model` on `data`, most important first; each
/// feature's column is shuffled `repeats` times (≥ 1), each shuffle seeded from `seed`,
/// the feature and the repeat.
pub fn permutation_importance(
    model: &TrainedModel,
    data: &Dataset,
    repeats: usize,
    seed: u64,
) -> Result<Vec<Importance>> {
    crate::error::check_range("repeats", repeats as f64, 1.0, 1e4)?;
    let metric = |p: &[f64]| match data.task {
        Task::Regression => rmse(&data.y, p),
        Task::Classification => -BinaryCurve::new(&data.y, p).aucpr(),
    };
    let base = metric(&model.predict(&data.x)?);
    let (rows, cols) = (data.x.rows(), data.x.cols());
    let mut out = Vec::with_capacity(cols);
    for j in 0..cols {
        let mut worse = Vec::with_capacity(repeats);
        for r in 0..repeats {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream((j * repeats + r) as u64);
            let mut order: Vec<usize> = (0..rows).collect();
            order.shuffle(&mut rng);
            let mut x = data.x.clone();
            for (i, &k) in order.iter().enumerate() {
                x.values[i * cols + j] = data.x.values[k * cols + j];
            }
            worse.push(metric(&model.predict(&x)?) - base);
        }
        let mean = worse.iter().sum::<f64>() / repeats as f64;
        let var = worse.iter().map(|w| (w - mean).powi(2)).sum::<f64>() / repeats as f64;
        out.push(Importance {
            feature: data.x.names[j].clone(),
            mean,
            std: var.sqrt(),
        });
    }
    out.sort_by(|a, b| b.mean.total_cmp(&a.mean));
    Ok(out)
}
