//! Every model family: it learns, it round-trips through serde, and its parameters are
//! checked.

mod common;

use panhead_ml::models::{Fitted, GbmParams, ModelSpec, TreeParams};
use panhead_ml::{rmse, BinaryCurve, MlError, Task};

fn families(task: Task) -> Vec<ModelSpec> {
    let trees = TreeParams {
        trees: 30,
        feature_fraction: 0.5,
        min_samples_leaf: 2,
        max_depth: 16,
    };
    vec![
        ModelSpec::Glm {
            alpha: 1e-3,
            l1_ratio: if task == Task::Regression { 0.5 } else { 0.0 },
        },
        ModelSpec::GamPath { l1_ratio: 0.5 },
        ModelSpec::RandomForest(trees),
        ModelSpec::ExtraTrees(trees),
        ModelSpec::Gbm(GbmParams {
            rounds: 100,
            learning_rate: 0.1,
            max_depth: 3,
            subsample: 0.8,
            colsample: 1.0,
            l2: 1.0,
            min_leaf_weight: 1.0,
        }),
        ModelSpec::Knn {
            k: 10,
            distance_weighted: false,
        },
    ]
}

#[test]
fn regressors_beat_the_mean_and_round_trip() {
    let train = common::friedman(400, 3, 0.5, 1);
    let test = common::friedman(200, 3, 0.5, 2);
    let cols = train.x.cols();
    let mean = train.y.iter().sum::<f64>() / train.y.len() as f64;
    let base = rmse(&test.y, &vec![mean; test.y.len()]);
    for spec in families(Task::Regression) {
        let fit = spec
            .fit(Task::Regression, &train.x.values, cols, &train.y, 5)
            .unwrap();
        let p = fit.predict(&test.x.values, cols).unwrap();
        let e = rmse(&test.y, &p);
        // Friedman #1 has sd ≈ 5; the linear model explains most of it, the others more.
        assert!(
            e < 0.6 * base,
            "{}: RMSE {e} vs mean-only {base}",
            spec.family()
        );
        let back: Fitted = serde_json::from_str(&serde_json::to_string(&fit).unwrap()).unwrap();
        assert_eq!(
            back.predict(&test.x.values, cols).unwrap(),
            p,
            "{}",
            spec.family()
        );
    }
}

#[test]
fn classifiers_give_probabilities_of_class_one() {
    let train = common::blobs(1500, 0.15, 3);
    let test = common::blobs(800, 0.15, 4);
    let cols = train.x.cols();
    for spec in families(Task::Classification) {
        let fit = spec
            .fit(Task::Classification, &train.x.values, cols, &train.y, 5)
            .unwrap();
        let p = fit.predict(&test.x.values, cols).unwrap();
        assert!(
            p.iter().all(|v| (0.0..=1.0).contains(v)),
            "{}",
            spec.family()
        );
        // Class 1 is the shifted blob: a probability of class 0 would give AUC < 0.5. The
        // Bayes AUC is Φ(1.5) = 0.933 (mean shift 1.5 in two unit-variance features).
        let auc = BinaryCurve::new(&test.y, &p).roc_auc();
        assert!(auc > 0.85 && auc < 0.945, "{}: AUC {auc}", spec.family());
        let mean_p = p.iter().sum::<f64>() / p.len() as f64;
        assert!(
            (mean_p - 0.15).abs() < 0.05,
            "{}: mean p {mean_p}",
            spec.family()
        );
    }
}

#[test]
fn fits_are_seeded() {
    let d = common::friedman(200, 2, 0.5, 9);
    let cols = d.x.cols();
    for spec in families(Task::Regression) {
        let a = spec
            .fit(Task::Regression, &d.x.values, cols, &d.y, 3)
            .unwrap();
        let b = spec
            .fit(Task::Regression, &d.x.values, cols, &d.y, 3)
            .unwrap();
        assert_eq!(
            a.predict(&d.x.values, cols).unwrap(),
            b.predict(&d.x.values, cols).unwrap()
        );
    }
}

#[test]
fn bad_parameters_are_named() {
    let bad = [
        ModelSpec::Knn {
            k: 0,
            distance_weighted: false,
        },
        ModelSpec::RandomForest(TreeParams {
            trees: 10,
            feature_fraction: 1.5,
            min_samples_leaf: 1,
            max_depth: 8,
        }),
        ModelSpec::Glm {
            alpha: 0.1,
            l1_ratio: 0.5,
        },
    ];
    let fields = ["knn.k", "feature_fraction", "glm.l1_ratio"];
    for (spec, field) in bad.iter().zip(fields) {
        match spec.check(Task::Classification) {
            Err(MlError::InvalidParameter { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{spec:?}: {other:?}"),
        }
    }
}

/// Adding a constant to the target moves every regressor's predictions by that constant
/// and nothing else (stagger targets in millimetres sit far from zero): the error is the
/// same to rounding for the GLM (which once lost 45 % here: smartcore's elastic net does
/// not centre the target), GBM and k-NN. Tree ensembles fit the centred target too, but
/// the rounding of the centring can flip a near tie between two splits, so their error
/// may move by a little (measured: 0.05 %; 0.4 % before centring).
#[test]
fn regression_is_invariant_to_a_target_offset() {
    let train = common::friedman(300, 3, 0.5, 4);
    let test = common::friedman(100, 3, 0.5, 5);
    let cols = train.x.cols();
    for spec in families(Task::Regression) {
        let errors: Vec<f64> = [0.0, 1000.0]
            .iter()
            .map(|&c| {
                let y: Vec<f64> = train.y.iter().map(|v| v + c).collect();
                let fit = spec
                    .fit(Task::Regression, &train.x.values, cols, &y, 5)
                    .unwrap();
                let p = fit.predict(&test.x.values, cols).unwrap();
                let truth: Vec<f64> = test.y.iter().map(|v| v + c).collect();
                rmse(&truth, &p)
            })
            .collect();
        let tolerance = match spec {
            ModelSpec::RandomForest(_) | ModelSpec::ExtraTrees(_) => 0.01,
            _ => 1e-6,
        };
        assert!(
            (errors[1] - errors[0]).abs() <= tolerance * errors[0],
            "{}: RMSE {} without the offset, {} with it",
            spec.family(),
            errors[0],
            errors[1]
        );
    }
}

/// A saved model whose parts disagree (weights for two features, three names) is refused
/// on load, where it once predicted from the wrong columns.
#[test]
fn a_model_file_whose_parts_disagree_is_refused() {
    use panhead_ml::models::{LinearFit, Standardizer};
    use panhead_ml::{Predictor, TrainedModel};
    let good = |names: &[&str], weights: Vec<f64>| TrainedModel {
        format: panhead_ml::predictor::FORMAT.into(),
        task: Task::Regression,
        target: "y".into(),
        features: names.iter().map(|s| s.to_string()).collect(),
        leader: "GLM_1".into(),
        threshold: None,
        predictor: Predictor::Single(Fitted::Linear(LinearFit {
            scaling: Standardizer {
                mean: vec![0.0; 2],
                scale: vec![1.0; 2],
            },
            weights,
            intercept: 0.5,
            logistic: false,
        })),
    };
    let dir = std::env::temp_dir().join(format!("panhead-ml-model-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.json");
    good(&["a", "b"], vec![1.0, 2.0]).save(&path).unwrap();
    assert!(TrainedModel::load(&path).is_ok());
    for (names, weights, needle) in [
        (
            &["a", "b", "c"][..],
            vec![1.0, 2.0],
            "per-feature parameters",
        ),
        (&["a", "b"][..], vec![1.0], "per-feature parameters"),
        (&["a", "a"][..], vec![1.0, 2.0], "empty or repeated"),
    ] {
        good(names, weights).save(&path).unwrap();
        let e = TrainedModel::load(&path).unwrap_err().to_string();
        assert!(e.contains(needle) && e.contains("m.json"), "{e}");
    }
}

/// A saved additive model whose basis does not fit its features (three basis columns per
/// feature) is refused on load.
#[test]
fn an_additive_model_with_the_wrong_basis_is_refused() {
    use panhead_ml::models::{AdditiveFit, LinearFit, Standardizer};
    use panhead_ml::{Predictor, TrainedModel};
    let scaling = |k: usize| Standardizer {
        mean: vec![0.0; k],
        scale: vec![1.0; k],
    };
    let model = |basis: usize| TrainedModel {
        format: panhead_ml::predictor::FORMAT.into(),
        task: Task::Regression,
        target: "y".into(),
        features: vec!["a".into(), "b".into()],
        leader: "GAM_1".into(),
        threshold: None,
        predictor: Predictor::Single(Fitted::Additive(AdditiveFit {
            scaling: scaling(2),
            linear: LinearFit {
                scaling: scaling(basis),
                weights: vec![0.1; basis],
                intercept: 0.0,
                logistic: false,
            },
        })),
    };
    let dir = std::env::temp_dir().join(format!("panhead-ml-gam-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("gam.json");
    model(6).save(&path).unwrap();
    let loaded = TrainedModel::load(&path).unwrap();
    // z = 0 for both features: tanh 0 = 0, 0² = 0, so only the intercept is left.
    let x = panhead_ml::Features::new(vec!["a".into(), "b".into()], vec![0.0, 0.0]).unwrap();
    assert_eq!(loaded.predict(&x).unwrap(), vec![0.0]);
    model(4).save(&path).unwrap();
    let e = TrainedModel::load(&path).unwrap_err().to_string();
    assert!(
        e.contains("basis parameters") && e.contains("gam.json"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A saved tree whose split names a feature the file does not have, or whose child points
/// back (a loop prediction would never leave), is refused on load.
#[test]
fn a_damaged_tree_is_refused() {
    use panhead_ml::models::TreesFit;
    use panhead_ml::{Node, Predictor, TrainedModel, Tree};
    let model = |feature: usize, low: usize| TrainedModel {
        format: panhead_ml::predictor::FORMAT.into(),
        task: Task::Regression,
        target: "y".into(),
        features: vec!["a".into(), "b".into()],
        leader: "DRF_1".into(),
        threshold: None,
        predictor: Predictor::Single(Fitted::Trees(TreesFit {
            trees: vec![Tree {
                nodes: vec![
                    Node::Split {
                        feature,
                        threshold: 0.5,
                        low,
                        high: 2,
                        missing: 2,
                    },
                    Node::Leaf { value: 1.0 },
                    Node::Leaf { value: 2.0 },
                ],
            }],
            offset: 10.0,
        })),
    };
    let dir = std::env::temp_dir().join(format!("panhead-ml-tree-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("t.json");
    model(1, 1).save(&path).unwrap();
    let ok = TrainedModel::load(&path).unwrap();
    let x =
        panhead_ml::Features::new(vec!["a".into(), "b".into()], vec![0.0, 0.2, 0.0, 0.9]).unwrap();
    assert_eq!(ok.predict(&x).unwrap(), vec![11.0, 12.0]);
    for (feature, low, needle) in [(2, 1, "feature 2 of 2"), (1, 0, "child 0")] {
        model(feature, low).save(&path).unwrap();
        let e = TrainedModel::load(&path).unwrap_err().to_string();
        assert!(e.contains(needle) && e.contains("t.json"), "{e}");
    }
}
