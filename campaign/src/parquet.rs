//! `summary.parquet`: the summary table as one Parquet row group, every column optional
//! (INT64, DOUBLE, BOOLEAN, or UTF-8 BYTE_ARRAY), uncompressed, written with the `parquet`
//! crate's low-level column writer. pandas (`pd.read_parquet`) and polars load it directly.

use std::sync::Arc;

use parquet::basic::{LogicalType, Repetition, Type as Physical};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use crate::file::SweepError;
use crate::summary::{Cell, Kind, Table};

fn err(e: parquet::errors::ParquetError) -> SweepError {
    SweepError::Plot { name: "summary.parquet".into(), message: e.to_string() }
}

/// The table as the bytes of a Parquet file.
pub fn to_parquet(t: &Table) -> Result<Vec<u8>, SweepError> {
    let fields = t
        .columns
        .iter()
        .zip(&t.kinds)
        .map(|(name, kind)| {
            let (physical, logical) = match kind {
                Kind::Int => (Physical::INT64, None),
                Kind::Float => (Physical::DOUBLE, None),
                Kind::Bool => (Physical::BOOLEAN, None),
                Kind::Text => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
            };
            Type::primitive_type_builder(name, physical)
                .with_repetition(Repetition::OPTIONAL)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(err)?;
    let schema = Arc::new(Type::group_type_builder("summary").with_fields(fields).build().map_err(err)?);
    let props = Arc::new(WriterProperties::builder().set_created_by("xcheck sweep".into()).build());
    let mut buf = Vec::new();
    let mut w = SerializedFileWriter::new(&mut buf, schema, props).map_err(err)?;
    let mut rg = w.next_row_group().map_err(err)?;
    let mut col = 0;
    while let Some(mut c) = rg.next_column().map_err(err)? {
        let cells = t.rows.iter().map(|r| &r[col]);
        let defs: Vec<i16> = cells.clone().map(|c| i16::from(!matches!(c, Cell::Float(None) | Cell::Bool(None)))).collect();
        match t.kinds[col] {
            Kind::Int => {
                let v: Vec<i64> = cells.filter_map(|c| if let Cell::Int(i) = c { Some(*i) } else { None }).collect();
                c.typed::<Int64Type>().write_batch(&v, Some(&defs), None).map_err(err)?;
            }
            Kind::Float => {
                let v: Vec<f64> = cells.filter_map(|c| if let Cell::Float(x) = c { *x } else { None }).collect();
                c.typed::<DoubleType>().write_batch(&v, Some(&defs), None).map_err(err)?;
            }
            Kind::Bool => {
                let v: Vec<bool> = cells.filter_map(|c| if let Cell::Bool(x) = c { *x } else { None }).collect();
                c.typed::<BoolType>().write_batch(&v, Some(&defs), None).map_err(err)?;
            }
            Kind::Text => {
                let v: Vec<ByteArray> = cells.map(|c| ByteArray::from(c.to_text().into_bytes())).collect();
                c.typed::<ByteArrayType>().write_batch(&v, Some(&defs), None).map_err(err)?;
            }
        }
        c.close().map_err(err)?;
        col += 1;
    }
    rg.close().map_err(err)?;
    w.close().map_err(err)?;
    Ok(buf)
}
