//! Fold assignment.

use panhead_ml::{assign_folds, FoldAssignment};

#[test]
fn modulo_is_row_mod_k() {
    let f = assign_folds(&[0.0; 23], 5, FoldAssignment::Modulo, 1);
    assert!(f.iter().enumerate().all(|(i, &v)| v == i % 5));
}

#[test]
fn contiguous_folds_are_scikit_learns_kfold() {
    // `[k for k, (_, te) in enumerate(KFold(5).split(range(23))) for _ in te]`
    let sklearn = [
        0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 4,
    ];
    assert_eq!(
        assign_folds(&[0.0; 23], 5, FoldAssignment::Contiguous, 1),
        sklearn
    );
    assert_eq!(
        "contiguous".parse::<FoldAssignment>().unwrap(),
        FoldAssignment::Contiguous
    );
}

#[test]
fn random_folds_are_balanced_and_seeded() {
    let y = vec![0.0; 103];
    let f = assign_folds(&y, 10, FoldAssignment::Random, 7);
    let mut counts = [0; 10];
    f.iter().for_each(|&v| counts[v] += 1);
    assert!(counts.iter().all(|&c| c == 10 || c == 11), "{counts:?}");
    assert_eq!(f, assign_folds(&y, 10, FoldAssignment::Random, 7));
    assert_ne!(f, assign_folds(&y, 10, FoldAssignment::Random, 8));
}

#[test]
fn stratified_folds_keep_the_class_ratio() {
    // 11 % positives, as in the faulty steady-arm table.
    let y: Vec<f64> = (0..1000).map(|i| f64::from(u8::from(i % 9 == 0))).collect();
    let pos = y.iter().filter(|&&v| v == 1.0).count();
    let f = assign_folds(&y, 10, FoldAssignment::Stratified, 3);
    for k in 0..10 {
        let rows = f.iter().filter(|&&v| v == k).count();
        let p = (0..y.len()).filter(|&i| f[i] == k && y[i] == 1.0).count();
        assert!((99..=101).contains(&rows), "fold {k}: {rows} rows");
        assert!(
            p == pos / 10 || p == pos / 10 + 1,
            "fold {k}: {p} positives"
        );
    }
}
