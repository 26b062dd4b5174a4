//! Guards summary.parquet: read back with the parquet crate's own reader, every column and
//! value equals the summary table's (what pandas and polars would load).

use crate::sweep_common;
use sweep_common::*;

use campaign::{Cell, Shard, Table};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

#[test]
fn the_parquet_summary_reads_back_with_the_same_values() {
    let s = sweep(&SIX.replace("values = [2500.0, 3000.0]", "values = [2500.0, -3.0]"));
    let tmp = tempfile::tempdir().unwrap();
    let r = run(&s, tmp.path(), Shard::ALL, 2);
    let table = Table::of(&r.records);
    let reader = SerializedFileReader::new(bytes::Bytes::from(bytes(tmp.path(), "summary.parquet"))).unwrap();
    let schema: Vec<String> = reader.metadata().file_metadata().schema_descr().columns().iter().map(|c| c.name().to_string()).collect();
    assert_eq!(schema, table.columns);
    let rows: Vec<_> = reader.get_row_iter(None).unwrap().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), table.rows.len());
    let (mut numbers, mut nulls) = (0, 0);
    for (row, want) in rows.iter().zip(&table.rows) {
        for ((_, got), cell) in row.get_column_iter().zip(want) {
            match (got, cell) {
                (Field::Long(a), Cell::Int(b)) => assert_eq!(a, b),
                (Field::Double(a), Cell::Float(Some(b))) => {
                    assert_eq!(a.to_bits(), b.to_bits());
                    numbers += 1;
                }
                (Field::Bool(a), Cell::Bool(Some(b))) => assert_eq!(a, b),
                (Field::Str(a), Cell::Text(b)) => assert_eq!(a, b),
                (Field::Null, Cell::Float(None) | Cell::Bool(None)) => nulls += 1,
                (g, w) => panic!("{g:?} read back for {w:?}"),
            }
        }
    }
    // Both kinds occur: the invalid cases (kp = -3) have no measured values.
    assert!(numbers > 50 && nulls > 50, "{numbers} numbers, {nulls} nulls");
}
