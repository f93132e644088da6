//! Recordings of a pantograph in service: the four strip accelerations against time, with
//! the train's position (odometry) or speed, read from CSV, Parquet or `.npy` with a JSON
//! sidecar, checked sample by sample, then processed in the distance domain as the
//! simulations are (SAWP in time, windows in distance; see `docs/recordings.md`).
//!
//! Columns (names configurable with [`RecordingColumns`]):
//!
//! | column | unit | |
//! |---|---|---|
//! | `t_s` | s | strictly increasing, uniformly sampled (±1 % jitter) |
//! | `x_m` | m | position of the pantograph's centre along the line, increasing |
//! | `speed_kmh` | km/h | instead of `x_m`: integrated from `x0_m` (trapezoidal) |
//! | `acc_leading_right` … `acc_trailing_left` | m/s² | vertical, right = +y looking along travel |
//!
//! Support (mast) positions along the line, when the line's survey is known, come from
//! the sidecar (`supports_m`) or the caller.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::DatasetError;

/// Most samples a recording may hold (20 million: 83 min at 4 kHz), checked before the
/// columns are read where the format tells the count (Parquet, `.npy`) and while reading
/// a CSV.
pub const MAX_ROWS: usize = 20_000_000;

/// Largest relative deviation of a sampling interval from the median interval.
pub const JITTER: f64 = 0.01;

/// The acceleration columns' default names, in [`Recording::acc`] order.
pub const ACC_COLUMNS: [&str; 4] = [
    "acc_leading_right",
    "acc_leading_left",
    "acc_trailing_right",
    "acc_trailing_left",
];

/// The names a recording's columns have in its file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecordingColumns {
    /// Time (s).
    pub t_s: String,
    /// Position (m); read when present.
    pub x_m: String,
    /// Speed (km/h); read when the position column is absent.
    pub speed_kmh: String,
    /// Leading strip, right sensor (m/s²).
    pub acc_leading_right: String,
    /// Leading strip, left sensor (m/s²).
    pub acc_leading_left: String,
    /// Trailing strip, right sensor (m/s²).
    pub acc_trailing_right: String,
    /// Trailing strip, left sensor (m/s²).
    pub acc_trailing_left: String,
}

impl Default for RecordingColumns {
    fn default() -> Self {
        Self {
            t_s: "t_s".into(),
            x_m: "x_m".into(),
            speed_kmh: "speed_kmh".into(),
            acc_leading_right: ACC_COLUMNS[0].into(),
            acc_leading_left: ACC_COLUMNS[1].into(),
            acc_trailing_right: ACC_COLUMNS[2].into(),
            acc_trailing_left: ACC_COLUMNS[3].into(),
        }
    }
}

impl RecordingColumns {
    /// Renames column `key` (one of the documented names) to `name`.
    pub fn rename(&mut self, key: &str, name: &str) -> Result<(), DatasetError> {
        let slot = match key {
            "t_s" => &mut self.t_s,
            "x_m" => &mut self.x_m,
            "speed_kmh" => &mut self.speed_kmh,
            "acc_leading_right" => &mut self.acc_leading_right,
            "acc_leading_left" => &mut self.acc_leading_left,
            "acc_trailing_right" => &mut self.acc_trailing_right,
            "acc_trailing_left" => &mut self.acc_trailing_left,
            _ => {
                return Err(DatasetError::Parse(format!(
                    "recording column {key:?}: must be one of t_s, x_m, speed_kmh, {}",
                    ACC_COLUMNS.join(", ")
                )))
            }
        };
        *slot = name.into();
        Ok(())
    }

    fn acc(&self) -> [&str; 4] {
        [
            &self.acc_leading_right,
            &self.acc_leading_left,
            &self.acc_trailing_right,
            &self.acc_trailing_left,
        ]
    }

    fn all(&self) -> Vec<&str> {
        let mut v = vec![self.t_s.as_str(), &self.x_m, &self.speed_kmh];
        v.extend(self.acc());
        v
    }
}

/// A recording's JSON sidecar (`FILE.json` beside `FILE`, e.g. `run.npy.json`): required
/// for `.npy`, whose array has no column names; optional for CSV and Parquet.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RecordingMeta {
    /// The names of a 2-D `.npy` array's columns, in order.
    pub columns: Vec<String>,
    /// Positions of the line's supports (m), increasing; empty when not surveyed.
    pub supports_m: Vec<f64>,
    /// Position at the first sample when only the speed is recorded (m).
    pub x0_m: f64,
}

impl RecordingMeta {
    /// The sidecar of `path`, if there is one.
    pub fn sidecar(path: &Path) -> Result<Option<Self>, DatasetError> {
        let side = sidecar_path(path);
        match std::fs::read_to_string(&side) {
            Ok(text) => serde_json::from_str(&text)
                .map(Some)
                .map_err(|e| corrupt(&side, format!("sidecar: {e}"))),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(source) => Err(DatasetError::Io { path: side, source }),
        }
    }
}

/// `FILE.json` beside `FILE`.
pub fn sidecar_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".json");
    PathBuf::from(s)
}

fn corrupt(path: &Path, message: impl Into<String>) -> DatasetError {
    DatasetError::Corrupt {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

fn at_row(path: &Path, row: usize, message: impl std::fmt::Display) -> DatasetError {
    corrupt(path, format!("row {row}: {message}"))
}

/// Named columns read from a file, NaN where a cell is empty.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Columns {
    /// Column names.
    pub names: Vec<String>,
    /// Their values.
    pub values: Vec<Vec<f64>>,
}

impl Columns {
    fn get(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.values[i].as_slice())
    }
}

const NPY_MAGIC: &[u8] = b"\x93NUMPY";
const PARQUET_MAGIC: &[u8] = b"PAR1";

/// Reads the columns named `wanted` that `path` holds (others are skipped): Parquet and
/// `.npy` are known by their magic bytes, anything else is CSV with a header row.
pub fn read_columns(
    path: &Path,
    wanted: &[&str],
    meta: &RecordingMeta,
) -> Result<Columns, DatasetError> {
    let io = |source| DatasetError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut head = [0u8; 6];
    let n = {
        use std::io::Read;
        let mut f = std::fs::File::open(path).map_err(io)?;
        f.read(&mut head).map_err(io)?
    };
    let columns = if head[..n].starts_with(NPY_MAGIC) {
        read_npy(path, wanted, meta)?
    } else if head[..n].starts_with(PARQUET_MAGIC) {
        read_parquet(path, wanted)?
    } else {
        read_csv(path, wanted)?
    };
    // A name twice would make the reading depend on which one is taken.
    for (i, name) in columns.names.iter().enumerate() {
        if columns.names[..i].contains(name) {
            return Err(corrupt(
                path,
                format!("column {name:?} appears more than once"),
            ));
        }
    }
    Ok(columns)
}

fn read_csv(path: &Path, wanted: &[&str]) -> Result<Columns, DatasetError> {
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| corrupt(path, e.to_string()))?;
    let header = reader
        .headers()
        .map_err(|e| corrupt(path, format!("header: {e}")))?
        .clone();
    let picked: Vec<(usize, String)> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| wanted.contains(h))
        .map(|(i, h)| (i, h.to_string()))
        .collect();
    let mut values = vec![Vec::new(); picked.len()];
    for (r, record) in reader.records().enumerate() {
        let row = r + 1;
        let record = record.map_err(|e| at_row(path, row, e))?;
        if row > MAX_ROWS {
            return Err(at_row(path, row, format!("more than {MAX_ROWS} samples")));
        }
        for ((i, name), col) in picked.iter().zip(&mut values) {
            let cell = record.get(*i).unwrap_or("");
            let v = if cell.is_empty() {
                f64::NAN
            } else {
                cell.parse::<f64>()
                    .map_err(|_| at_row(path, row, format!("{name} = {cell:?} is not a number")))?
            };
            col.push(v);
        }
    }
    Ok(Columns {
        names: picked.into_iter().map(|(_, n)| n).collect(),
        values,
    })
}

fn read_parquet(path: &Path, wanted: &[&str]) -> Result<Columns, DatasetError> {
    let (names, values) = crate::parquet_read::read_numeric_columns(path, wanted, MAX_ROWS)
        .map_err(|why| corrupt(path, why))?;
    Ok(Columns { names, values })
}

/// The columns of a `.npy` array of float64 or float32: a 1-D array is one column, a 2-D
/// one is samples × columns (C or Fortran order, this machine's byte order). The bytes
/// are viewed in place, so a header that claims more data than the file holds is refused
/// before any allocation; the error says why the array could not be read.
pub fn npy_columns(bytes: &[u8]) -> Result<Vec<Vec<f64>>, String> {
    use ndarray::{ArrayView1, ArrayView2};
    use ndarray_npy::ViewNpyExt;
    // A view needs the data aligned for its element type; `fs::read` gives no promise.
    let mut copy = Vec::new();
    let buf = if bytes.as_ptr().align_offset(8) == 0 {
        bytes
    } else {
        copy.resize(bytes.len() + 8, 0u8);
        let k = copy.as_ptr().align_offset(8);
        copy[k..k + bytes.len()].copy_from_slice(bytes);
        &copy[k..k + bytes.len()]
    };
    let wide = |v: &[f32]| -> Vec<f64> { v.iter().map(|&x| f64::from(x)).collect() };
    if let Ok(a) = ArrayView1::<f64>::view_npy(buf) {
        Ok(vec![a.to_vec()])
    } else if let Ok(a) = ArrayView1::<f32>::view_npy(buf) {
        Ok(vec![wide(&a.to_vec())])
    } else if let Ok(a) = ArrayView2::<f64>::view_npy(buf) {
        Ok(a.columns().into_iter().map(|c| c.to_vec()).collect())
    } else if let Ok(a) = ArrayView2::<f32>::view_npy(buf) {
        Ok(a.columns().into_iter().map(|c| wide(&c.to_vec())).collect())
    } else {
        Err(ArrayView2::<f64>::view_npy(buf)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default())
    }
}

fn read_npy(path: &Path, wanted: &[&str], meta: &RecordingMeta) -> Result<Columns, DatasetError> {
    if meta.columns.is_empty() {
        return Err(corrupt(
            path,
            format!(
                "a .npy recording needs the sidecar {} naming its columns ({{\"columns\": [\"t_s\", \"x_m\", …]}})",
                sidecar_path(path).display()
            ),
        ));
    }
    let bytes = std::fs::read(path).map_err(|source| DatasetError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let columns = npy_columns(&bytes).map_err(|why| {
        corrupt(
            path,
            format!("not a 2-D float64 or float32 array (samples × columns): {why}"),
        )
    })?;
    if columns.len() != meta.columns.len() {
        return Err(corrupt(
            path,
            format!(
                "{} columns, the sidecar names {}",
                columns.len(),
                meta.columns.len()
            ),
        ));
    }
    if columns.first().map_or(0, Vec::len) > MAX_ROWS {
        return Err(corrupt(
            path,
            format!("at most {MAX_ROWS} samples are read"),
        ));
    }
    let (names, values) = meta
        .columns
        .iter()
        .cloned()
        .zip(columns)
        .filter(|(n, _)| wanted.contains(&n.as_str()))
        .unzip();
    Ok(Columns { names, values })
}

/// The first stream of a simulation's seed that its sensors draw from (the installation
/// and the scenario's draws take 0–18): channel `k` of [`ACC_COLUMNS`] (strip `s`'s right
/// sensor is channel `2s`, its left the next) is sensor `SENSOR_STREAM + k`.
pub const SENSOR_STREAM: u64 = 32;

/// A checked recording: uniformly sampled, positions increasing, every value finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Sampling interval (s): the median of the time steps.
    pub dt: f64,
    /// Time (s).
    pub t_s: Vec<f64>,
    /// Position of the pantograph's centre (m).
    pub x_m: Vec<f64>,
    /// The four strip accelerations (m/s²), in [`ACC_COLUMNS`] order.
    pub acc: [Vec<f64>; 4],
    /// Support positions (m), increasing; empty when unknown.
    pub supports_m: Vec<f64>,
}

impl Recording {
    /// Reads and checks a recording file, with its sidecar when there is one; `supports`
    /// (m) replaces the sidecar's support positions when given.
    pub fn read(
        path: &Path,
        names: &RecordingColumns,
        supports: Option<Vec<f64>>,
    ) -> Result<Self, DatasetError> {
        let mut meta = RecordingMeta::sidecar(path)?.unwrap_or_default();
        if let Some(s) = supports {
            meta.supports_m = s;
        }
        let columns = read_columns(path, &names.all(), &meta)?;
        Self::from_columns(path, &columns, names, &meta)
    }

    /// Checks columns read from `source` (named in errors).
    pub fn from_columns(
        source: &Path,
        columns: &Columns,
        names: &RecordingColumns,
        meta: &RecordingMeta,
    ) -> Result<Self, DatasetError> {
        let need = |name: &str, what: &str| {
            columns.get(name).ok_or_else(|| {
                corrupt(
                    source,
                    format!(
                        "no column {name:?} ({what}); it has {}",
                        if columns.names.is_empty() {
                            "none of the recording's columns".into()
                        } else {
                            columns.names.join(", ")
                        }
                    ),
                )
            })
        };
        let t = need(&names.t_s, "time, s")?;
        let acc = names.acc().map(|n| need(n, "acceleration, m/s²"));
        let acc: Vec<&[f64]> = acc.into_iter().collect::<Result<_, _>>()?;
        let position = columns.get(&names.x_m);
        let speed = if position.is_none() {
            Some(need(
                &names.speed_kmh,
                &format!(
                    "speed, km/h, needed without a position column {:?}",
                    names.x_m
                ),
            )?)
        } else {
            None
        };
        let rows = t.len();
        if rows < 2 {
            return Err(corrupt(
                source,
                format!("{rows} samples: at least 2 needed"),
            ));
        }
        // Every value finite; a run of missing values is named from its first row.
        let mut checked: Vec<(&str, &[f64])> = vec![(&names.t_s, t)];
        if let Some(x) = position {
            checked.push((&names.x_m, x));
        }
        if let Some(v) = speed {
            checked.push((&names.speed_kmh, v));
        }
        checked.extend(names.acc().into_iter().zip(acc.iter().copied()));
        for (name, col) in &checked {
            if let Some(i) = col.iter().position(|v| !v.is_finite()) {
                let len = col[i..].iter().take_while(|v| !v.is_finite()).count();
                let what = if len > 1 {
                    format!("{name} is missing or not finite for {len} rows from here")
                } else {
                    format!("{name} = {} is missing or not finite", col[i])
                };
                return Err(at_row(source, i + 1, what));
            }
        }
        // Time: increasing and uniformly sampled.
        for i in 1..rows {
            if t[i] <= t[i - 1] {
                return Err(at_row(
                    source,
                    i + 1,
                    format!(
                        "time {} s does not follow {} s (time must increase)",
                        t[i],
                        t[i - 1]
                    ),
                ));
            }
        }
        let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        steps.sort_by(f64::total_cmp);
        let dt = steps[steps.len() / 2];
        for i in 1..rows {
            let h = t[i] - t[i - 1];
            if (h - dt).abs() > JITTER * dt {
                let kind = if h > dt { "a gap" } else { "an uneven step" };
                return Err(at_row(
                    source,
                    i + 1,
                    format!(
                        "{kind}: Δt = {h} s where the sampling interval is {dt} s (±{}%); \
                         the wavelet needs uniform sampling: split or resample the recording",
                        JITTER * 100.0
                    ),
                ));
            }
        }
        // Position: given, or the speed integrated.
        let x: Vec<f64> = match (position, speed) {
            (Some(x), _) => x.to_vec(),
            (None, Some(v)) => {
                if let Some(i) = v.iter().position(|&v| v < 0.0) {
                    return Err(at_row(
                        source,
                        i + 1,
                        format!(
                            "{} = {} km/h is negative (the train reverses)",
                            names.speed_kmh, v[i]
                        ),
                    ));
                }
                let mut x = Vec::with_capacity(rows);
                x.push(meta.x0_m);
                for i in 1..rows {
                    let step = 0.5 * (v[i] + v[i - 1]) / 3.6 * (t[i] - t[i - 1]);
                    x.push(x[i - 1] + step);
                }
                x
            }
            (None, None) => unreachable!("the speed column is required without a position"),
        };
        for i in 1..rows {
            if x[i] <= x[i - 1] {
                let what = if x[i] < x[i - 1] {
                    "decreases (negative speed: the train reverses)"
                } else {
                    "does not advance (the train stands still)"
                };
                return Err(at_row(
                    source,
                    i + 1,
                    format!(
                        "position {} m {what} from {} m; positions must increase: split the \
                         recording where it stops",
                        x[i],
                        x[i - 1]
                    ),
                ));
            }
        }
        for (i, s) in meta.supports_m.iter().enumerate() {
            if !s.is_finite() || (i > 0 && *s <= meta.supports_m[i - 1]) {
                return Err(corrupt(
                    source,
                    format!(
                        "supports_m[{i}] = {s}: support positions must be finite and increasing"
                    ),
                ));
            }
        }
        Ok(Self {
            dt,
            t_s: t.to_vec(),
            x_m: x,
            acc: [0, 1, 2, 3].map(|k| acc[k].to_vec()),
            supports_m: meta.supports_m.clone(),
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// Whether it holds no samples (never, once checked).
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// Fails unless the sampling rate resolves a band up to `fmax` (Hz): above twice it.
    pub fn check_rate(&self, source: &Path, fmax: f64) -> Result<(), DatasetError> {
        let rate = 1.0 / self.dt;
        if rate <= 2.0 * fmax {
            return Err(corrupt(
                source,
                format!(
                    "sampled at {rate:.1} Hz: the SAWP band reaches {fmax} Hz, so the rate \
                     must exceed {} Hz",
                    2.0 * fmax
                ),
            ));
        }
        Ok(())
    }

    /// The recording as `sensors` would have made it, for testing a method on one: each
    /// acceleration channel (in [`ACC_COLUMNS`] order) through its own sensor under
    /// `seed`, channel `k` being sensor `SENSOR_STREAM + k` (the numbering of a simulated
    /// run's sensors, [`crate::process::Processor::process_recorded`], so a simulated run
    /// written as a recording and recorded here gives the dataset's rows); time and
    /// position read at the recorder's ticks. The ideal model returns a copy.
    pub fn recorded_by(
        &self,
        sensors: &panhead_sensor::SensorModel,
        seed: u64,
    ) -> Result<Self, DatasetError> {
        let acq = panhead_sensor::Acquisition::new(sensors, self.dt)?;
        let mut acc: [Vec<f64>; 4] = Default::default();
        for (k, a) in acc.iter_mut().enumerate() {
            *a = acq.record(&self.acc[k], seed, SENSOR_STREAM + k as u64)?;
        }
        Ok(Self {
            dt: acq.output_dt(),
            t_s: acq.resample(&self.t_s),
            x_m: acq.resample(&self.x_m),
            acc,
            supports_m: self.supports_m.clone(),
        })
    }

    /// Mean speed (km/h) between positions `from` and `to` (m).
    pub fn mean_speed_kmh(&self, from: f64, to: f64) -> Option<f64> {
        let i0 = self.x_m.partition_point(|&x| x < from);
        let i1 = self.x_m.partition_point(|&x| x < to);
        (i1 > i0 + 1)
            .then(|| 3.6 * (self.x_m[i1 - 1] - self.x_m[i0]) / (self.t_s[i1 - 1] - self.t_s[i0]))
    }
}
