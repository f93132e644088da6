//! The candidate models of a search: fixed presets per family, then a seeded random search
//! over a documented grid.
//!
//! The grid (every value is drawn uniformly from its list):
//!
//! | family | parameter | values |
//! |---|---|---|
//! | GBM | rounds | 100, 200, 400, 800 |
//! | GBM | learning_rate | 0.01, 0.03, 0.05, 0.1 |
//! | GBM | max_depth | 2, 3, 4, 5, 6, 8 |
//! | GBM | subsample | 0.6, 0.7, 0.8, 0.9, 1.0 |
//! | GBM | colsample | 0.4, 0.6, 0.8, 1.0 |
//! | GBM | l2 | 0, 1, 3, 10 |
//! | GBM | min_leaf_weight | 1, 3, 5, 10 |
//! | DRF, XRT | trees | 50, 100, 200 |
//! | DRF, XRT | feature_fraction | 0.2, 0.33, 0.5, 0.7, 1.0 |
//! | DRF, XRT | min_samples_leaf | 1, 2, 5, 10 |
//! | DRF, XRT | max_depth | 8, 16, 32 |
//! | GLM | l1_ratio | 0, 0.25, 0.5, 0.75, 1 (the penalty's strength is chosen on its path by inner CV) |
//! | KNN | k | 3, 5, 10, 20, 40 |
//! | KNN | distance_weighted | false, true |
//!
//! GBM draws with `rounds × 2^max_depth × features` above [`GBM_BUDGET`] are redrawn: their
//! cost grows with that product (on 600 rows × 36 features the limit is 6400 leaf-rounds,
//! on 8 features 28 800), and on tables of the paper's size longer, deeper boosting gains
//! nothing.
//!
//! The GAM ([`ModelSpec::GamPath`], the path GLM on each feature's `z`, `tanh z` and
//! clipped `z²`) is a preset for both tasks; it is not drawn.
//!
//! Random draws pick GBM with probability 1/2 and each of DRF, XRT, GLM and KNN with 1/8,
//! since boosting gains most from tuning (as in H2O AutoML, which spends most of its budget
//! on boosting grids).

use crate::data::Task;
use crate::models::{GbmParams, ModelSpec, TreeParams};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Largest `rounds × 2^max_depth × features` of a drawn GBM.
pub const GBM_BUDGET: usize = 230_400;

/// The presets, one list per family, interleaved so that a small `max_models` still covers
/// every family.
pub fn presets(task: Task) -> Vec<ModelSpec> {
    let gbm = |rounds, learning_rate, max_depth, subsample, colsample| {
        ModelSpec::Gbm(GbmParams {
            rounds,
            learning_rate,
            max_depth,
            subsample,
            colsample,
            l2: 1.0,
            min_leaf_weight: 1.0,
        })
    };
    let trees = |feature_fraction, min_samples_leaf| TreeParams {
        trees: 100,
        feature_fraction,
        min_samples_leaf,
        max_depth: 32,
    };
    let (ff, leaf) = match task {
        // H2O's defaults: p/3 features for regression, √p for classification.
        Task::Regression => (1.0 / 3.0, 1),
        Task::Classification => (0.4, 2),
    };
    vec![
        gbm(300, 0.05, 3, 0.8, 0.8),
        ModelSpec::RandomForest(trees(ff, leaf)),
        // A nearly unpenalised fit: where the relation is linear and clean (Table 3 at
        // 100 km/h) it beats the path's inner-CV choice; where it extrapolates wildly it is
        // left out as a blow-up (`automl::BLOW_UP`).
        ModelSpec::Glm {
            alpha: 1e-3,
            l1_ratio: if task == Task::Regression { 0.5 } else { 0.0 },
        },
        ModelSpec::ExtraTrees(trees(ff, leaf)),
        ModelSpec::Knn {
            k: 10,
            distance_weighted: true,
        },
        // H2O's default GLM: l1 share 0.5 with a lambda search (inner CV needs some rows:
        // on a handful the fixed penalty above serves better, so it comes first).
        ModelSpec::GlmPath { l1_ratio: 0.5 },
        // The path GLM on an additive basis of each feature (docs/ml.md: St_amp on the
        // quick profile's Table 3 from 8.0 to 5.7 mm).
        ModelSpec::GamPath { l1_ratio: 0.5 },
        gbm(400, 0.03, 4, 0.8, 0.8),
        gbm(400, 0.05, 2, 0.8, 0.8),
        gbm(100, 0.1, 6, 0.7, 0.6),
        gbm(100, 0.1, 8, 0.8, 0.8),
        ModelSpec::RandomForest(TreeParams {
            trees: 200,
            feature_fraction: 0.5,
            min_samples_leaf: 5,
            max_depth: 32,
        }),
    ]
}

/// `count` random draws from the grid, seeded, skipping any spec already in `taken`.
pub fn random_draws(
    task: Task,
    features: usize,
    count: usize,
    seed: u64,
    taken: &[ModelSpec],
) -> Vec<ModelSpec> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_5ea2c4);
    let mut out: Vec<ModelSpec> = Vec::with_capacity(count);
    let mut attempts = 0;
    while out.len() < count && attempts < 100 * count.max(1) {
        attempts += 1;
        let spec = draw(task, &mut rng);
        if let ModelSpec::Gbm(p) = &spec {
            if (p.rounds << p.max_depth) * features > GBM_BUDGET {
                continue;
            }
        }
        if !taken.contains(&spec) && !out.contains(&spec) {
            out.push(spec);
        }
    }
    out
}

fn pick<T: Copy>(rng: &mut ChaCha8Rng, values: &[T]) -> T {
    *values.choose(rng).expect("grid lists are not empty")
}

fn draw(_task: Task, rng: &mut ChaCha8Rng) -> ModelSpec {
    let tree = |rng: &mut ChaCha8Rng| TreeParams {
        trees: pick(rng, &[50, 100, 200]),
        feature_fraction: pick(rng, &[0.2, 0.33, 0.5, 0.7, 1.0]),
        min_samples_leaf: pick(rng, &[1, 2, 5, 10]),
        max_depth: pick(rng, &[8, 16, 32]),
    };
    match rng.gen_range(0..8) {
        0..=3 => ModelSpec::Gbm(GbmParams {
            rounds: pick(rng, &[100, 200, 400, 800]),
            learning_rate: pick(rng, &[0.01, 0.03, 0.05, 0.1]),
            max_depth: pick(rng, &[2, 3, 4, 5, 6, 8]),
            subsample: pick(rng, &[0.6, 0.7, 0.8, 0.9, 1.0]),
            colsample: pick(rng, &[0.4, 0.6, 0.8, 1.0]),
            l2: pick(rng, &[0.0, 1.0, 3.0, 10.0]),
            min_leaf_weight: pick(rng, &[1.0, 3.0, 5.0, 10.0]),
        }),
        4 => ModelSpec::RandomForest(tree(rng)),
        5 => ModelSpec::ExtraTrees(tree(rng)),
        6 => ModelSpec::GlmPath {
            l1_ratio: pick(rng, &[0.0, 0.25, 0.5, 0.75, 1.0]),
        },
        _ => ModelSpec::Knn {
            k: pick(rng, &[3, 5, 10, 20, 40]),
            distance_weighted: rng.gen_bool(0.5),
        },
    }
}

/// The first `max_models` candidates: presets, then random draws.
pub fn candidates(task: Task, features: usize, max_models: usize, seed: u64) -> Vec<ModelSpec> {
    let mut list = presets(task);
    list.truncate(max_models);
    let extra = random_draws(task, features, max_models - list.len(), seed, &list);
    list.extend(extra);
    list
}
