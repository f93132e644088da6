//! The one Parquet reader: numeric columns of a file that may lie.
//!
//! A file's footer says how many rows each row group holds; a damaged or hand-made file
//! can claim more than its pages carry, and the parquet crate's record API then panics
//! (an index out of bounds). This reader takes each wanted column through the crate's
//! column reader, counts what the pages really give against what the footer claims, and
//! refuses any difference. Whatever still goes wrong inside the crate is caught and
//! returned as the file's error, without the panic's message on stderr.

use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};
use std::path::Path;
use std::sync::Once;

use parquet::basic::Type as Physical;
use parquet::column::reader::{ColumnReader, ColumnReaderImpl};
use parquet::data_type::DataType;
use parquet::errors::ParquetError;
use parquet::file::reader::{FileReader, RowGroupReader, SerializedFileReader};

/// Named numeric columns of a Parquet file: `(names, values)` of the columns named in
/// `wanted` that the file holds, in the file's order, NaN where a value is null. At most
/// `max_rows` rows are read (the footer's count is checked before any column is).
pub fn read_numeric_columns(
    path: &Path,
    wanted: &[&str],
    max_rows: usize,
) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    contained(|| read(path, wanted, max_rows))
}

fn read(
    path: &Path,
    wanted: &[&str],
    max_rows: usize,
) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let pq = |e: ParquetError| format!("parquet: {e}");
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let reader = SerializedFileReader::new(file).map_err(pq)?;
    let meta = reader.metadata();
    let claimed = meta.file_metadata().num_rows();
    let groups: Vec<i64> = meta.row_groups().iter().map(|g| g.num_rows()).collect();
    if claimed < 0 || groups.iter().any(|&r| r < 0) {
        return Err(format!(
            "the footer claims a negative row count ({claimed})"
        ));
    }
    if groups.iter().sum::<i64>() != claimed {
        return Err(format!(
            "the footer claims {claimed} rows, its row groups {}",
            groups.iter().sum::<i64>()
        ));
    }
    let rows = usize::try_from(claimed).unwrap_or(usize::MAX);
    if rows > max_rows {
        return Err(format!("{rows} samples: at most {max_rows} are read"));
    }
    let schema = meta.file_metadata().schema_descr();
    let mut picked = Vec::new();
    for (i, c) in schema.columns().iter().enumerate() {
        if !wanted.contains(&c.name()) {
            continue;
        }
        if c.max_rep_level() > 0 {
            return Err(format!(
                "column {}: a repeated column, not one value a row",
                c.name()
            ));
        }
        if !matches!(
            c.physical_type(),
            Physical::DOUBLE | Physical::FLOAT | Physical::INT32 | Physical::INT64
        ) {
            return Err(format!(
                "column {}: {} values are not numbers",
                c.name(),
                c.physical_type()
            ));
        }
        picked.push((i, c.name().to_string(), c.max_def_level()));
    }
    let mut values = vec![Vec::new(); picked.len()];
    for (g, &group_rows) in groups.iter().enumerate() {
        let group = reader.get_row_group(g).map_err(pq)?;
        let group_rows = group_rows as usize;
        for ((i, name, max_def), out) in picked.iter().zip(&mut values) {
            let got = read_column(group.as_ref(), *i, group_rows, *max_def, out)
                .map_err(|e| format!("row group {g}, column {name}: {}", pq(e)))?;
            if got != group_rows {
                return Err(format!(
                    "row group {g}, column {name}: the footer claims {group_rows} rows, the pages hold {got}"
                ));
            }
        }
    }
    Ok((picked.into_iter().map(|(_, n, _)| n).collect(), values))
}

/// Appends the `rows` values of column `i` to `out` (NaN for nulls); returns how many
/// rows the pages gave.
fn read_column(
    group: &dyn RowGroupReader,
    i: usize,
    rows: usize,
    max_def: i16,
    out: &mut Vec<f64>,
) -> Result<usize, ParquetError> {
    match group.get_column_reader(i)? {
        ColumnReader::DoubleColumnReader(r) => drain(r, rows, max_def, out, |v| *v),
        ColumnReader::FloatColumnReader(r) => drain(r, rows, max_def, out, |v| f64::from(*v)),
        ColumnReader::Int32ColumnReader(r) => drain(r, rows, max_def, out, |v| f64::from(*v)),
        ColumnReader::Int64ColumnReader(r) => drain(r, rows, max_def, out, |v| *v as f64),
        _ => Err(ParquetError::General("not a numeric column".into())),
    }
}

fn drain<T: DataType>(
    mut reader: ColumnReaderImpl<T>,
    rows: usize,
    max_def: i16,
    out: &mut Vec<f64>,
    to_f64: impl Fn(&T::T) -> f64,
) -> Result<usize, ParquetError> {
    // Capacity grows with what is read, never with what the footer claims.
    let (mut values, mut defs) = (Vec::new(), Vec::new());
    let mut done = 0;
    while done < rows {
        let levels = (max_def > 0).then_some(&mut defs);
        let (records, _, _) = reader.read_records(rows - done, levels, None, &mut values)?;
        if records == 0 {
            break;
        }
        done += records;
    }
    if max_def == 0 {
        if values.len() != done {
            return Err(ParquetError::General(format!(
                "{} values for {done} rows",
                values.len()
            )));
        }
        out.extend(values.iter().map(to_f64));
    } else {
        let present = defs.iter().filter(|&&d| d == max_def).count();
        if defs.len() != done || present != values.len() {
            return Err(ParquetError::General(format!(
                "{} values and {} levels for {done} rows",
                values.len(),
                defs.len()
            )));
        }
        let mut next = values.iter();
        out.extend(
            defs.iter()
                .map(|&d| match (d == max_def).then(|| next.next()) {
                    Some(Some(v)) => to_f64(v),
                    _ => f64::NAN,
                }),
        );
    }
    Ok(done)
}

thread_local! {
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// Runs `f`, turning a panic inside it into an error; the panic's message is kept off
/// stderr (the previous hook still runs for every other panic).
fn contained<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                previous(info);
            }
        }));
    });
    let was = QUIET.with(|q| q.replace(true));
    let result = panic::catch_unwind(AssertUnwindSafe(f));
    QUIET.with(|q| q.set(was));
    result.unwrap_or_else(|payload| {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(format!("unreadable (the parquet reader failed: {what})"))
    })
}
