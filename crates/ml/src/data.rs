//! Tabular data: a row-major feature matrix with named columns and a target.

use crate::error::{MlError, Result};
use ndarray::ArrayView2;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// What is predicted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Task {
    /// A real-valued target; models are ranked by RMSE.
    Regression,
    /// A 0/1 target (1 = positive, e.g. a faulty steady arm); models give the probability of
    /// class 1 and are ranked by AUC-PR.
    Classification,
}

impl std::str::FromStr for Task {
    type Err = MlError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "regression" => Ok(Task::Regression),
            "classification" => Ok(Task::Classification),
            other => Err(MlError::InvalidParameter {
                field: "task".into(),
                value: other.into(),
                allowed: "`regression` or `classification`".into(),
            }),
        }
    }
}

/// A feature matrix: `rows × names.len()` finite values, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Features {
    /// Column names, in order.
    pub names: Vec<String>,
    /// Values, row-major: row `i` is `values[i * cols .. (i + 1) * cols]`.
    pub values: Vec<f64>,
}

impl Features {
    /// Builds a matrix, checking its shape and that every value is finite.
    pub fn new(names: Vec<String>, values: Vec<f64>) -> Result<Self> {
        if names.is_empty() {
            return Err(MlError::InvalidParameter {
                field: "names".into(),
                value: "[]".into(),
                allowed: "at least one feature".into(),
            });
        }
        if values.len() % names.len() != 0 {
            return Err(MlError::InvalidParameter {
                field: "values".into(),
                value: format!("{} values", values.len()),
                allowed: format!("a multiple of the {} features", names.len()),
            });
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(MlError::NonNumeric {
                line: i / names.len() + 2,
                column: names[i % names.len()].clone(),
                value: values[i].to_string(),
            });
        }
        Ok(Features { names, values })
    }

    /// Builds a matrix from an ndarray view (rows × features), checked as [`Self::new`].
    pub fn from_array(names: Vec<String>, x: ArrayView2<'_, f64>) -> Result<Self> {
        if x.ncols() != names.len() {
            return Err(MlError::InvalidParameter {
                field: "x".into(),
                value: format!("{} columns", x.ncols()),
                allowed: format!("one per name, {}", names.len()),
            });
        }
        Self::new(names, x.iter().copied().collect())
    }

    /// The matrix as an ndarray view, rows × features, without a copy.
    pub fn view(&self) -> ArrayView2<'_, f64> {
        ArrayView2::from_shape((self.rows(), self.cols()), &self.values)
            .expect("values are rows × cols")
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.values.len() / self.cols()
    }

    /// Number of columns.
    pub fn cols(&self) -> usize {
        self.names.len()
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let c = self.cols();
        &self.values[i * c..(i + 1) * c]
    }

    /// The rows at `index`, in that order.
    pub fn select(&self, index: &[usize]) -> Features {
        let mut values = Vec::with_capacity(index.len() * self.cols());
        for &i in index {
            values.extend_from_slice(self.row(i));
        }
        Features {
            names: self.names.clone(),
            values,
        }
    }

    /// Reads every column of a CSV file except `skip` (a target column, if present) as
    /// features, in file order.
    pub fn from_csv(path: &Path, skip: Option<&str>) -> Result<Self> {
        let table = Table::read(path)?;
        let keep: Vec<usize> = (0..table.header.len())
            .filter(|&j| Some(table.header[j].as_str()) != skip)
            .collect();
        table.features(&keep)
    }

    /// As [`Features::from_csv_columns`], with the target column `target` read as well;
    /// unlike a [`Dataset`], the target may hold a single class (held-out rows may).
    pub fn from_csv_labelled(
        path: &Path,
        names: &[String],
        target: &str,
        task: Task,
    ) -> Result<(Self, Vec<f64>)> {
        let table = Table::read(path)?;
        let t = table.target(target)?;
        let keep = names
            .iter()
            .map(|n| table.column(n))
            .collect::<Result<Vec<_>>>()?;
        Ok((table.features(&keep)?, table.labels(t, task)?))
    }

    /// Reads the columns `names` of a CSV file, in that order (the order a saved model
    /// reads them); other columns are left out. A missing column is an error naming it.
    pub fn from_csv_columns(path: &Path, names: &[String]) -> Result<Self> {
        let table = Table::read(path)?;
        let keep = names
            .iter()
            .map(|n| table.column(n))
            .collect::<Result<Vec<_>>>()?;
        table.features(&keep)
    }
}

/// A feature matrix with its target.
#[derive(Clone, Debug, PartialEq)]
pub struct Dataset {
    /// The features.
    pub x: Features,
    /// The target, one per row (0.0 / 1.0 for classification).
    pub y: Vec<f64>,
    /// Name of the target column.
    pub target: String,
    /// The task.
    pub task: Task,
}

impl Dataset {
    /// Builds a dataset, checking lengths and, for classification, that `y` holds 0/1 and
    /// both classes.
    pub fn new(x: Features, y: Vec<f64>, target: &str, task: Task) -> Result<Self> {
        if y.len() != x.rows() {
            return Err(MlError::InvalidParameter {
                field: "y".into(),
                value: format!("{} values", y.len()),
                allowed: format!("one per row ({} rows)", x.rows()),
            });
        }
        for (i, &v) in y.iter().enumerate() {
            let ok = match task {
                Task::Regression => v.is_finite(),
                Task::Classification => v == 0.0 || v == 1.0,
            };
            if !ok {
                return Err(match task {
                    Task::Regression => MlError::NonNumeric {
                        line: i + 2,
                        column: target.into(),
                        value: v.to_string(),
                    },
                    Task::Classification => MlError::BadLabel {
                        line: i + 2,
                        column: target.into(),
                        value: v.to_string(),
                    },
                });
            }
        }
        if task == Task::Classification {
            let positives = y.iter().filter(|&&v| v == 1.0).count();
            if positives == 0 || positives == y.len() {
                return Err(MlError::SingleClass {
                    class: u8::from(positives > 0),
                });
            }
        }
        Ok(Dataset {
            x,
            y,
            target: target.into(),
            task,
        })
    }

    /// Reads a CSV file with a header; `target` names the target column, every other column
    /// is a feature. Classification targets are `0`/`1` or `healthy`/`faulty`
    /// (case-insensitive; `faulty` is class 1).
    pub fn from_csv(path: &Path, target: &str, task: Task) -> Result<Self> {
        Self::from_csv_ignoring(path, target, task, &[])
    }

    /// As [`Dataset::from_csv`], with the columns `ignore` left out of the features (an
    /// identifier, or another target: `run` and `st_ct` when `st_amp` is learnt). Every
    /// name in `ignore` must be a column, so a misspelt one is not silently kept.
    pub fn from_csv_ignoring(
        path: &Path,
        target: &str,
        task: Task,
        ignore: &[String],
    ) -> Result<Self> {
        let table = Table::read(path)?;
        let t = table.target(target)?;
        let dropped = ignore
            .iter()
            .map(|n| table.column(n))
            .collect::<Result<Vec<_>>>()?;
        let keep: Vec<usize> = (0..table.header.len())
            .filter(|&j| j != t && !dropped.contains(&j))
            .collect();
        let x = table.features(&keep)?;
        let y = table.labels(t, task)?;
        Dataset::new(x, y, target, task)
    }

    /// The features `names` (in that order, as a saved model reads them) and the target of
    /// a CSV file; other columns are left out, whatever they hold.
    pub fn from_csv_columns(
        path: &Path,
        names: &[String],
        target: &str,
        task: Task,
    ) -> Result<Self> {
        let (x, y) = Features::from_csv_labelled(path, names, target, task)?;
        Dataset::new(x, y, target, task)
    }

    /// The rows at `index`, in that order.
    pub fn select(&self, index: &[usize]) -> Dataset {
        Dataset {
            x: self.x.select(index),
            y: index.iter().map(|&i| self.y[i]).collect(),
            target: self.target.clone(),
            task: self.task,
        }
    }
}

fn parse_number(cell: &str) -> Option<f64> {
    cell.parse::<f64>().ok().filter(|v| v.is_finite())
}

fn parse_label(cell: &str) -> Option<f64> {
    match cell.to_ascii_lowercase().as_str() {
        "0" | "0.0" | "healthy" => Some(0.0),
        "1" | "1.0" | "faulty" => Some(1.0),
        _ => None,
    }
}

/// A CSV file as text cells.
struct Table {
    source: String,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Result<Self> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| MlError::Io {
            path: source.clone(),
            source: e,
        })?;
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let csv_err = |e: csv::Error| MlError::Csv {
            source_name: source.clone(),
            message: e.to_string(),
        };
        let header: Vec<String> = reader
            .headers()
            .map_err(csv_err)?
            .iter()
            .map(str::to_string)
            .collect();
        let mut rows = Vec::new();
        for record in reader.records() {
            rows.push(
                record
                    .map_err(csv_err)?
                    .iter()
                    .map(str::to_string)
                    .collect(),
            );
        }
        if header.is_empty() || rows.is_empty() {
            return Err(MlError::Csv {
                source_name: source,
                message: "needs a header line and at least one row".into(),
            });
        }
        // A column is known by its name alone: an empty or repeated name would make a
        // feature that a saved model can never be matched against (or a target twice).
        for (j, name) in header.iter().enumerate() {
            let problem = if name.is_empty() {
                Some("is empty".to_string())
            } else {
                header[..j]
                    .iter()
                    .position(|h| h == name)
                    .map(|k| format!("{name:?} repeats column {}", k + 1))
            };
            if let Some(p) = problem {
                return Err(MlError::Csv {
                    source_name: source,
                    message: format!(
                        "header column {}: {p}; every column needs its own name",
                        j + 1
                    ),
                });
            }
        }
        Ok(Table {
            source,
            header,
            rows,
        })
    }

    fn target(&self, target: &str) -> Result<usize> {
        self.header
            .iter()
            .position(|h| h == target)
            .ok_or_else(|| MlError::MissingTarget {
                target: target.into(),
                columns: self.header.join(","),
            })
    }

    /// Column `t` as a target: finite numbers (regression) or class labels.
    fn labels(&self, t: usize, task: Task) -> Result<Vec<f64>> {
        let target = &self.header[t];
        self.rows
            .iter()
            .enumerate()
            .map(|(r, row)| {
                let cell = row[t].trim();
                let v = match task {
                    Task::Regression => parse_number(cell),
                    Task::Classification => parse_label(cell),
                };
                v.ok_or_else(|| {
                    let (line, column, value) = (r + 2, target.clone(), cell.to_string());
                    match task {
                        Task::Regression => MlError::NonNumeric {
                            line,
                            column,
                            value,
                        },
                        Task::Classification => MlError::BadLabel {
                            line,
                            column,
                            value,
                        },
                    }
                })
            })
            .collect()
    }

    fn column(&self, name: &str) -> Result<usize> {
        self.header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| MlError::MissingColumn {
                source_name: self.source.clone(),
                column: name.into(),
                columns: self.header.join(","),
            })
    }

    fn features(&self, keep: &[usize]) -> Result<Features> {
        if keep.is_empty() {
            return Err(MlError::Csv {
                source_name: self.source.clone(),
                message: "has no feature columns".into(),
            });
        }
        let mut values = Vec::with_capacity(self.rows.len() * keep.len());
        for (r, row) in self.rows.iter().enumerate() {
            for &j in keep {
                let cell = row[j].as_str();
                values.push(parse_number(cell).ok_or_else(|| MlError::NonNumeric {
                    line: r + 2,
                    column: self.header[j].clone(),
                    value: cell.to_string(),
                })?);
            }
        }
        Features::new(
            keep.iter().map(|&j| self.header[j].clone()).collect(),
            values,
        )
    }
}
