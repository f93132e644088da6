//! Column tables written as CSV (for everything) and Parquet (for pandas, polars, Spark).
//!
//! CSV numbers are Rust's shortest round-trip form, so a value read back is the value
//! written; Parquet files are Snappy-compressed, one row group, columns `REQUIRED`.

use std::fmt::Write as _;
use std::sync::Arc;

use parquet::basic::Compression;
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;

use crate::error::DatasetError;

/// One column's values.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Real numbers (Parquet `DOUBLE`).
    F64(Vec<f64>),
    /// Signed integers (`INT64`).
    I64(Vec<i64>),
    /// Unsigned integers (`INT64` annotated unsigned, e.g. seeds).
    U64(Vec<u64>),
    /// Text (`BYTE_ARRAY` UTF-8).
    Text(Vec<String>),
}

impl Column {
    fn len(&self) -> usize {
        match self {
            Column::F64(v) => v.len(),
            Column::I64(v) => v.len(),
            Column::U64(v) => v.len(),
            Column::Text(v) => v.len(),
        }
    }

    fn write_cell(&self, i: usize, out: &mut String) {
        let _ = match self {
            Column::F64(v) => write!(out, "{}", v[i]),
            Column::I64(v) => write!(out, "{}", v[i]),
            Column::U64(v) => write!(out, "{}", v[i]),
            Column::Text(v) => write!(out, "{}", v[i]),
        };
    }

    /// The Parquet field of a column named `name`.
    fn parquet_field(&self, name: &str) -> String {
        match self {
            Column::F64(_) => format!("REQUIRED DOUBLE {name};"),
            Column::I64(_) => format!("REQUIRED INT64 {name};"),
            Column::U64(_) => format!("REQUIRED INT64 {name} (INTEGER(64,false));"),
            Column::Text(_) => format!("REQUIRED BYTE_ARRAY {name} (UTF8);"),
        }
    }
}

/// Named columns of equal length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    names: Vec<String>,
    columns: Vec<Column>,
}

impl Table {
    /// An empty table.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a column; every column must have as many rows as the first.
    pub fn push(&mut self, name: impl Into<String>, column: Column) -> &mut Self {
        debug_assert!(self
            .columns
            .first()
            .map_or(true, |c| c.len() == column.len()));
        self.names.push(name.into());
        self.columns.push(column);
        self
    }

    /// Column names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The columns with their names, in order.
    pub fn columns(&self) -> impl Iterator<Item = (&str, &Column)> {
        self.names.iter().map(String::as_str).zip(&self.columns)
    }

    /// Rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Column::len)
    }

    /// The CSV text: a header, then one line per row.
    pub fn to_csv(&self) -> String {
        let mut out = self.names.join(",") + "\n";
        for i in 0..self.rows() {
            for (k, c) in self.columns.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                c.write_cell(i, &mut out);
            }
            out.push('\n');
        }
        out
    }

    /// The Parquet file's bytes.
    pub fn to_parquet(&self) -> Result<Vec<u8>, DatasetError> {
        let err = |e: parquet::errors::ParquetError| DatasetError::Parquet(e.to_string());
        let fields: String = self
            .names
            .iter()
            .zip(&self.columns)
            .map(|(n, c)| c.parquet_field(n) + " ")
            .collect();
        let schema =
            Arc::new(parse_message_type(&format!("message table {{ {fields}}}")).map_err(err)?);
        let props = Arc::new(
            WriterProperties::builder()
                .set_compression(Compression::SNAPPY)
                .set_created_by(format!("panhead {}", env!("CARGO_PKG_VERSION")))
                .build(),
        );
        let mut writer = SerializedFileWriter::new(Vec::new(), schema, props).map_err(err)?;
        let mut group = writer.next_row_group().map_err(err)?;
        let mut k = 0;
        while let Some(mut col) = group.next_column().map_err(err)? {
            match &self.columns[k] {
                Column::F64(v) => col.typed::<DoubleType>().write_batch(v, None, None),
                Column::I64(v) => col.typed::<Int64Type>().write_batch(v, None, None),
                Column::U64(v) => {
                    // Unsigned values are stored in the same 64 bits.
                    let bits: Vec<i64> = v.iter().map(|&x| x as i64).collect();
                    col.typed::<Int64Type>().write_batch(&bits, None, None)
                }
                Column::Text(v) => {
                    let bytes: Vec<ByteArray> =
                        v.iter().map(|s| ByteArray::from(s.as_str())).collect();
                    col.typed::<ByteArrayType>().write_batch(&bytes, None, None)
                }
            }
            .map_err(err)?;
            col.close().map_err(err)?;
            k += 1;
        }
        group.close().map_err(err)?;
        writer.into_inner().map_err(err)
    }

    /// Writes `stem.csv` and `stem.parquet` in `dir`, each through a temporary name.
    pub fn write(&self, dir: &std::path::Path, stem: &str) -> Result<(), DatasetError> {
        crate::files::write_atomic(&dir.join(format!("{stem}.csv")), self.to_csv().as_bytes())?;
        crate::files::write_atomic(&dir.join(format!("{stem}.parquet")), &self.to_parquet()?)
    }
}
