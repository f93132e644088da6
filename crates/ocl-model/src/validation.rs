//! Static validation against EN 50318 (paper Table 6).
//!
//! Dropper lengths 1–5 and elasticities at the support and droppers 1–5 are measured in
//! a central span of the model, away from the end anchors, and compared with the
//! standard's values and the paper's model.

use serde::Serialize;

use crate::{Catenary, CatenaryConfig, OclError};

/// Table 6 of the paper: standard dropper lengths (mm) for droppers 1–5.
pub const STANDARD_LENGTH_MM: [f64; 5] = [1023.0, 902.0, 815.0, 764.0, 747.0];
/// Table 6: the paper's model dropper lengths (mm).
pub const PAPER_LENGTH_MM: [f64; 5] = [1027.0, 908.0, 822.0, 771.0, 754.0];
/// Table 6: standard elasticity (mm/N) at the support, then droppers 1–5.
pub const STANDARD_ELASTICITY: [f64; 6] = [0.206, 0.165, 0.273, 0.345, 0.388, 0.400];
/// Table 6: the paper's model elasticity (mm/N) at the support, then droppers 1–5.
pub const PAPER_ELASTICITY: [f64; 6] = [0.196, 0.166, 0.266, 0.338, 0.381, 0.396];
/// Acceptance of a dropper length: the standard's 10 mm.
pub const LENGTH_TOLERANCE_MM: f64 = 10.0;
/// Acceptance of an elasticity: this project's 0.02 mm/N (the paper allows 0.1 mm/N).
pub const ELASTICITY_TOLERANCE: f64 = 0.02;
/// Upward test force (N) of the elasticity check; droppers may slacken under it.
pub const ELASTICITY_FORCE: f64 = 100.0;

/// Where an elasticity is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum Position {
    /// At the support (steady arm).
    #[serde(serialize_with = "support_str")]
    Support,
    /// At dropper `n` (1-based, as in the standard).
    Dropper(usize),
}

fn support_str<S: serde::Serializer>(s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str("support")
}

impl std::fmt::Display for Position {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Position::Support => write!(f, "support"),
            Position::Dropper(n) => write!(f, "dropper {n}"),
        }
    }
}

/// One dropper-length comparison.
#[derive(Debug, Clone, Serialize)]
pub struct LengthCheck {
    /// Dropper number in the span (1-based).
    pub index: usize,
    /// Model's installed length (mm).
    pub length_mm: f64,
    /// Standard's length (mm).
    pub standard_mm: f64,
    /// The paper's model (mm).
    pub paper_mm: f64,
    /// `length_mm − standard_mm`.
    pub error_mm: f64,
    /// `|error_mm| ≤ LENGTH_TOLERANCE_MM`.
    pub pass: bool,
}

/// One elasticity comparison.
#[derive(Debug, Clone, Serialize)]
pub struct ElasticityCheck {
    /// Where it is measured.
    pub position: Position,
    /// Model's elasticity (mm/N).
    pub mm_per_n: f64,
    /// Standard's elasticity (mm/N).
    pub standard_mm_per_n: f64,
    /// The paper's model (mm/N).
    pub paper_mm_per_n: f64,
    /// `mm_per_n − standard_mm_per_n`.
    pub error_mm_per_n: f64,
    /// `|error| ≤ ELASTICITY_TOLERANCE`.
    pub pass: bool,
}

/// The whole static validation.
#[derive(Debug, Clone, Serialize)]
pub struct StaticReport {
    /// Droppers 1–5.
    pub droppers: Vec<LengthCheck>,
    /// Support and droppers 1–5.
    pub elasticity: Vec<ElasticityCheck>,
    /// Spans of the validated catenary (shown in the table, not in the JSON).
    #[serde(skip)]
    pub spans: usize,
}

impl StaticReport {
    /// Whether every check passes.
    pub fn passed(&self) -> bool {
        self.droppers.iter().all(|d| d.pass) && self.elasticity.iter().all(|e| e.pass)
    }
}

/// `pass` or `FAIL`, the verdict column of every validation table.
pub fn verdict(pass: bool) -> &'static str {
    if pass {
        "pass"
    } else {
        "FAIL"
    }
}

/// The table `panhead validate static` prints: Table 6's lengths and elasticities beside
/// the standard's and the paper's, and the overall verdict.
impl std::fmt::Display for StaticReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "Static validation of the simple AC catenary (EN 50318, paper Table 6)"
        )?;
        writeln!(
            f,
            "central span of {} spans; elasticity under a {ELASTICITY_FORCE} N uplift force\n",
            self.spans
        )?;
        writeln!(
            f,
            "Dropper lengths [mm], tolerance ±{LENGTH_TOLERANCE_MM} mm"
        )?;
        let head = |f: &mut std::fmt::Formatter<'_>, first: &str| {
            writeln!(
                f,
                "{first:<10}{:>10}{:>10}{:>10}{:>10}  result",
                "model", "standard", "paper", "error"
            )
        };
        head(f, "dropper")?;
        for d in &self.droppers {
            writeln!(
                f,
                "{:<10}{:>10.1}{:>10.0}{:>10.0}{:>+10.1}  {}",
                d.index,
                d.length_mm,
                d.standard_mm,
                d.paper_mm,
                d.error_mm,
                verdict(d.pass)
            )?;
        }
        writeln!(
            f,
            "\nElasticity [mm/N], tolerance ±{ELASTICITY_TOLERANCE} mm/N"
        )?;
        head(f, "position")?;
        for e in &self.elasticity {
            writeln!(
                f,
                "{:<10}{:>10.3}{:>10.3}{:>10.3}{:>+10.3}  {}",
                e.position.to_string(),
                e.mm_per_n,
                e.standard_mm_per_n,
                e.paper_mm_per_n,
                e.error_mm_per_n,
                verdict(e.pass)
            )?;
        }
        let overall = if self.passed() {
            "all checks pass"
        } else {
            "SOME CHECKS FAIL"
        };
        write!(f, "\n{overall}")
    }
}

/// Runs the static validation on `config` (at least two spans): lengths in the span after
/// the central support, elasticities at that support and those droppers, with the test
/// force [`ELASTICITY_FORCE`].
pub fn static_validation(config: &CatenaryConfig) -> Result<StaticReport, OclError> {
    // Table 6 compares droppers 1–5 of a span after a central support.
    if config.geometry.spans < 2 {
        return Err(OclError::InvalidParameter {
            field: "geometry.spans".into(),
            value: config.geometry.spans as f64,
            allowed: "≥ 2 for the static validation (a span after a central support)".into(),
        });
    }
    if config.geometry.dropper_positions.len() < 5 {
        return Err(OclError::InvalidParameter {
            field: "geometry.dropper_positions".into(),
            value: config.geometry.dropper_positions.len() as f64,
            allowed:
                "at least 5 droppers per span for the static validation (it checks droppers 1–5)"
                    .into(),
        });
    }
    let cat = Catenary::new(config)?;
    let span = config.geometry.spans / 2;
    let lengths = cat.installed_lengths();
    let in_span: Vec<usize> = (0..cat.droppers().len())
        .filter(|&i| cat.droppers()[i].span == span)
        .collect();
    let droppers = (0..5)
        .map(|k| {
            let length_mm = 1e3 * lengths[in_span[k]];
            let error_mm = length_mm - STANDARD_LENGTH_MM[k];
            LengthCheck {
                index: k + 1,
                length_mm,
                standard_mm: STANDARD_LENGTH_MM[k],
                paper_mm: PAPER_LENGTH_MM[k],
                error_mm,
                pass: error_mm.abs() <= LENGTH_TOLERANCE_MM,
            }
        })
        .collect();
    let support_x = cat.supports()[span].x;
    let mut elasticity = Vec::with_capacity(6);
    for k in 0..6 {
        let (position, x) = if k == 0 {
            (Position::Support, support_x)
        } else {
            (Position::Dropper(k), cat.droppers()[in_span[k - 1]].x)
        };
        let mm_per_n = 1e3 * cat.elasticity(x, ELASTICITY_FORCE)?;
        let error = mm_per_n - STANDARD_ELASTICITY[k];
        elasticity.push(ElasticityCheck {
            position,
            mm_per_n,
            standard_mm_per_n: STANDARD_ELASTICITY[k],
            paper_mm_per_n: PAPER_ELASTICITY[k],
            error_mm_per_n: error,
            pass: error.abs() <= ELASTICITY_TOLERANCE,
        });
    }
    Ok(StaticReport {
        droppers,
        elasticity,
        spans: config.geometry.spans,
    })
}
