//! The search end to end: ranking, determinism across thread counts, training, saving,
//! predicting, and bad input.

mod common;

use panhead_ml::{
    cross_validate, train, AutoMlParams, Dataset, Features, MlError, Task, TrainedModel,
};

fn small() -> AutoMlParams {
    let mut p = AutoMlParams::default();
    p.folds = 4;
    p.max_models = 7;
    p
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn regression_search_ranks_and_beats_the_mean() {
    let d = common::friedman(300, 5, 0.5, 1);
    let r = cross_validate(&d, &small(), &|_| {}).unwrap();
    let lb = &r.leaderboard;
    assert_eq!(lb[0].model, r.leader);
    assert!(lb.windows(2).all(|w| w[0].metric <= w[1].metric));
    // 7 base models and the two ensembles.
    assert_eq!(lb.len(), 9);
    assert!(lb.iter().any(|e| e.model == "StackedEnsemble_AllModels"));
    let m = r.regression.unwrap();
    let mean = d.y.iter().sum::<f64>() / d.y.len() as f64;
    let sd = (d.y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / d.y.len() as f64).sqrt();
    assert!(m.rmse < 0.5 * sd, "rmse {} vs sd {sd}", m.rmse);
    assert!(m.rmse_ci95[0] < m.rmse && m.rmse < m.rmse_ci95[1]);
    assert_eq!(panhead_ml::rmse(&d.y, &r.leader_oof), m.rmse);
}

#[test]
fn results_do_not_depend_on_thread_count() {
    let d = common::blobs(600, 0.2, 5);
    let one = in_pool(1, || cross_validate(&d, &small(), &|_| {}).unwrap());
    let two = in_pool(2, || cross_validate(&d, &small(), &|_| {}).unwrap());
    let strip = |r: &panhead_ml::CvReport| {
        r.leaderboard
            .iter()
            .map(|e| (e.model.clone(), e.metric))
            .collect::<Vec<_>>()
    };
    assert_eq!(strip(&one), strip(&two));
    assert_eq!(one.leader_oof, two.leader_oof);
    assert_eq!(one.classification, two.classification);
}

#[test]
fn classification_reports_thresholds_and_confusions() {
    let d = common::blobs(800, 0.12, 6);
    let r = cross_validate(&d, &small(), &|_| {}).unwrap();
    let c = r.classification.unwrap();
    assert!(c.aucpr > 0.5 && c.auc > 0.85, "{} {}", c.aucpr, c.auc);
    assert!(r.leaderboard.windows(2).all(|w| w[0].metric >= w[1].metric));
    // F2 weighs recall more, so its threshold is not above F1's.
    assert!(c.f2.threshold <= c.f1.threshold);
    for t in [c.f1, c.f2] {
        let k = t.confusion;
        assert_eq!(k.tn + k.fp + k.fn_ + k.tp, 800);
        assert_eq!(k.tp + k.fn_, d.y.iter().filter(|&&v| v == 1.0).count());
    }
}

#[test]
fn trained_model_saves_loads_and_predicts() {
    let dir = std::env::temp_dir().join(format!("panhead-ml-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for d in [common::friedman(200, 2, 0.5, 2), common::blobs(400, 0.2, 3)] {
        let (report, model) = train(&d, &small(), &|_| {}).unwrap();
        assert_eq!(model.leader, report.leader);
        let path = dir.join("model.json");
        model.save(&path).unwrap();
        let back = TrainedModel::load(&path).unwrap();
        let p = model.predict(&d.x).unwrap();
        assert_eq!(back.predict(&d.x).unwrap(), p);
        assert_eq!(p.len(), d.y.len());
        // Columns in another order are refused, not silently misread.
        let mut names = d.x.names.clone();
        names.swap(0, 1);
        let swapped = Features::new(names, d.x.values.clone()).unwrap();
        assert!(matches!(
            back.predict(&swapped),
            Err(MlError::FeatureMismatch { .. })
        ));
    }
}

#[test]
fn bad_input_gives_clear_errors() {
    let dir = std::env::temp_dir().join(format!("panhead-ml-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let ok = write("ok.csv", "a,b,y\n1,2,0\n3,4,1\n5,6,0\n");
    let e = Dataset::from_csv(&ok, "z", Task::Regression).unwrap_err();
    assert!(matches!(e, MlError::MissingTarget { .. }), "{e}");
    assert!(e.to_string().contains("a,b,y"));

    let cell = write("cell.csv", "a,b,y\n1,2,0\n3,x,1\n");
    let e = Dataset::from_csv(&cell, "y", Task::Regression).unwrap_err();
    assert!(e.to_string().contains("line 3, column `b`: `x`"), "{e}");

    let nan = write("nan.csv", "a,y\n1,0\nNaN,1\n");
    let e = Dataset::from_csv(&nan, "y", Task::Regression).unwrap_err();
    assert!(matches!(e, MlError::NonNumeric { line: 3, .. }), "{e}");

    let one = write("one.csv", "a,y\n1,healthy\n2,healthy\n");
    let e = Dataset::from_csv(&one, "y", Task::Classification).unwrap_err();
    assert!(matches!(e, MlError::SingleClass { class: 0 }), "{e}");

    let label = write("label.csv", "a,y\n1,0\n2,broken\n");
    let e = Dataset::from_csv(&label, "y", Task::Classification).unwrap_err();
    assert!(e.to_string().contains("`broken`"), "{e}");

    let d = Dataset::from_csv(&ok, "y", Task::Regression).unwrap();
    let e = cross_validate(&d, &AutoMlParams::default(), &|_| {}).unwrap_err();
    assert!(
        matches!(
            e,
            MlError::TooFewRows {
                rows: 3,
                folds: 10,
                ..
            }
        ),
        "{e}"
    );

    // Every fold needs every class, whatever the fold assignment (a fold without
    // positives has no PR curve).
    let c = common::blobs(100, 0.05, 1);
    for scheme in [
        None,
        Some(panhead_ml::FoldAssignment::Modulo),
        Some(panhead_ml::FoldAssignment::Random),
    ] {
        let mut params = AutoMlParams::default();
        params.fold_assignment = scheme;
        let e = cross_validate(&c, &params, &|_| {}).unwrap_err();
        assert!(matches!(e, MlError::TooFewRows { .. }), "{scheme:?}: {e}");
    }

    let e = cross_validate(
        &common::friedman(50, 0, 0.1, 1),
        &{
            let mut p = AutoMlParams::default();
            p.folds = 1;
            p
        },
        &|_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("`folds`"), "{e}");
}

/// A small wide table (54 training rows per fold, 36 features, as the quick profile's
/// Table 3): the GLMs choose their penalty on a path and stay sane, and no leaderboard
/// entry is a blow-up (above 3 standard deviations of the target, see `BLOW_UP`).
#[test]
fn small_wide_tables_give_no_blow_ups() {
    let d = common::friedman(60, 31, 0.5, 3);
    let mut p = AutoMlParams::default();
    p.folds = 10;
    p.max_models = 12;
    let r = cross_validate(&d, &p, &|_| {}).unwrap();
    let mean = d.y.iter().sum::<f64>() / d.y.len() as f64;
    let sd = (d.y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / d.y.len() as f64).sqrt();
    for e in &r.leaderboard {
        assert!(
            e.metric <= panhead_ml::BLOW_UP * sd,
            "{}: {} vs sd {sd}",
            e.model,
            e.metric
        );
    }
    let glm = r
        .leaderboard
        .iter()
        .find(|e| e.model.starts_with("GLM"))
        .unwrap();
    assert!(glm.metric < sd, "{}: {} vs sd {sd}", glm.model, glm.metric);
}
