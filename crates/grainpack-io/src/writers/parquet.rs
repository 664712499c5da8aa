//! Parquet partitions of a tiled packing: one file per tile with columns `x`, `y`(, `z`),
//! `r` (DOUBLE) and `tile` (INT32), readable as one dataset by pandas, pyarrow and
//! `dask.dataframe` (`read_parquet` of the folder).
//!
//! The `parquet` crate's column writers are used directly (no Arrow layer: the columns
//! are plain doubles). Files are written to a temporary name and renamed, so that a
//! partition either is complete or is absent.

use crate::error::GrainpackError;
use parquet::basic::Compression;
use parquet::column::reader::get_typed_column_reader;
use parquet::data_type::{DoubleType, Int32Type};
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;
use std::path::Path;
use std::sync::Arc;

/// Rows per row group: a tile of millions of particles is read back in pieces.
const ROW_GROUP_ROWS: usize = 1 << 20;

/// The column names of a `dim`-dimensional partition, `tile` aside.
pub fn parquet_columns(dim: u8) -> &'static [&'static str] {
    if dim == 2 {
        &["x", "y", "r"]
    } else {
        &["x", "y", "z", "r"]
    }
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> GrainpackError {
    GrainpackError::io(path, std::io::Error::other(format!("parquet: {e}")))
}

/// Write tile `tile`'s particles (`centres[i][..dim]`, `radii[i]`) to `path`, atomically.
pub fn write_tile_parquet<const D: usize>(
    path: &Path,
    centres: &[[f64; D]],
    radii: &[f64],
    tile: usize,
) -> Result<(), GrainpackError> {
    let cols = parquet_columns(D as u8);
    let fields: String = cols.iter().map(|c| format!("REQUIRED DOUBLE {c}; ")).collect();
    let schema = Arc::new(
        parse_message_type(&format!("message particles {{ {fields}REQUIRED INT32 tile; }}"))
            .map_err(|e| io_err(path, e))?,
    );
    let props = Arc::new(WriterProperties::builder().set_compression(Compression::SNAPPY).build());
    let tmp = path.with_extension("parquet.tmp");
    let file = std::fs::File::create(&tmp).map_err(|e| io_err(&tmp, e))?;
    let mut w = SerializedFileWriter::new(file, schema, props).map_err(|e| io_err(path, e))?;
    let tile_id = i32::try_from(tile).map_err(|_| io_err(path, "tile index beyond 2^31"))?;
    let n = radii.len();
    let mut start = 0;
    while start < n || (n == 0 && start == 0) {
        let end = (start + ROW_GROUP_ROWS).min(n);
        let mut rg = w.next_row_group().map_err(|e| io_err(path, e))?;
        let mut k = 0;
        while let Some(mut col) = rg.next_column().map_err(|e| io_err(path, e))? {
            if k < D {
                let v: Vec<f64> = centres[start..end].iter().map(|c| c[k]).collect();
                col.typed::<DoubleType>().write_batch(&v, None, None).map_err(|e| io_err(path, e))?;
            } else if k == D {
                col.typed::<DoubleType>().write_batch(&radii[start..end], None, None).map_err(|e| io_err(path, e))?;
            } else {
                let v = vec![tile_id; end - start];
                col.typed::<Int32Type>().write_batch(&v, None, None).map_err(|e| io_err(path, e))?;
            }
            col.close().map_err(|e| io_err(path, e))?;
            k += 1;
        }
        rg.close().map_err(|e| io_err(path, e))?;
        start = end;
        if n == 0 {
            break;
        }
    }
    w.close().map_err(|e| io_err(path, e))?;
    std::fs::rename(&tmp, path).map_err(|e| io_err(path, e))
}

/// Read a partition written by [`write_tile_parquet`]: the centres and radii.
pub fn read_tile_parquet<const D: usize>(path: &Path) -> Result<(Vec<[f64; D]>, Vec<f64>), GrainpackError> {
    let file = std::fs::File::open(path).map_err(|e| io_err(path, e))?;
    let reader = SerializedFileReader::new(file).map_err(|e| io_err(path, e))?;
    let mut centres: Vec<[f64; D]> = Vec::new();
    let mut radii = Vec::new();
    for g in 0..reader.metadata().num_row_groups() {
        let rg = reader.get_row_group(g).map_err(|e| io_err(path, e))?;
        let rows = rg.metadata().num_rows() as usize;
        let mut cols: Vec<Vec<f64>> = Vec::with_capacity(D + 1);
        for k in 0..=D {
            let mut r = get_typed_column_reader::<DoubleType>(rg.get_column_reader(k).map_err(|e| io_err(path, e))?);
            let mut v = Vec::with_capacity(rows);
            while v.len() < rows {
                let (recs, _, _) = r.read_records(rows - v.len(), None, None, &mut v).map_err(|e| io_err(path, e))?;
                if recs == 0 {
                    break;
                }
            }
            if v.len() != rows {
                return Err(io_err(path, format!("column {k}: {} of {rows} values", v.len())));
            }
            cols.push(v);
        }
        centres.extend((0..rows).map(|i| std::array::from_fn(|a| cols[a][i])));
        radii.extend_from_slice(&cols[D]);
    }
    Ok((centres, radii))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_partition_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("part-000003.parquet");
        let c = vec![[0.5, 1.5], [2.0, -1.0]];
        write_tile_parquet(&p, &c, &[0.1, 0.2], 3).unwrap();
        let (c2, r2) = read_tile_parquet::<2>(&p).unwrap();
        assert_eq!((c2, r2), (c, vec![0.1, 0.2]));
        let e = dir.path().join("empty.parquet");
        write_tile_parquet::<3>(&e, &[], &[], 0).unwrap();
        assert!(read_tile_parquet::<3>(&e).unwrap().1.is_empty());
    }
}
