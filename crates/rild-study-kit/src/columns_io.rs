//! Fast writers for column tables: CSV with the shortest round-trip decimal of every value
//! (zmij, the Schubfach/yy algorithm serde_json uses, instead of `format!("{:.9e}")` per
//! value), filled into a large byte buffer and written in blocks, and
//! `.npy` (NumPy's binary format, version 1.0: a `<f8` C-order `rows × columns` array) that
//! `numpy.load` and MATLAB's `readNPY` read directly.
//!
//! Both take columns that may differ in length (a run stopped by an interlock): a missing
//! cell is empty in the CSV and NaN in the `.npy`.

use std::io::Write;

/// Bytes (about) of one block of CSV rows formatted before a write to the sink.
const BLOCK_BYTES: usize = 1 << 18;

/// Writes `names` as the header row, then one row per sample of the longest column.
/// Every value is printed as the shortest decimal that parses back to the same `f64`
/// (`NaN`, `inf`, `-inf` for non-finite values).
///
/// ```
/// let mut out = Vec::new();
/// rild_study_kit::columns_io::write_csv(&mut out, &["t".into(), "x".into()], &[&[0.0, 0.5], &[1e-7]]).unwrap();
/// assert_eq!(String::from_utf8(out).unwrap(), "t,x\n0.0,1e-7\n0.5,\n");
/// ```
pub fn write_csv(out: &mut dyn Write, names: &[String], columns: &[&[f64]]) -> std::io::Result<()> {
    use rayon::prelude::*;
    let mut header = names.join(",").into_bytes();
    header.push(b'\n');
    out.write_all(&header)?;
    let rows = columns.iter().map(|c| c.len()).max().unwrap_or(0);
    // Formatting is most of the cost, so row chunks are formatted on the pool, a batch at a time
    // (memory stays a few blocks, not the file), and written in order: the same bytes as one
    // thread's.
    let chunk_rows = (BLOCK_BYTES / (24 * columns.len().max(1))).max(1);
    let batch = rayon::current_num_threads().max(1) * 2;
    let mut first = 0;
    while first < rows {
        let starts: Vec<usize> =
            (0..batch).map(|i| first + i * chunk_rows).take_while(|&r| r < rows).collect();
        let blocks: Vec<Vec<u8>> =
            starts.par_iter().map(|&r| csv_rows(columns, r..(r + chunk_rows).min(rows))).collect();
        for block in &blocks {
            out.write_all(block)?;
        }
        first += starts.len() * chunk_rows;
    }
    Ok(())
}

/// The CSV text of `rows` of `columns` (an empty cell past a column's end).
fn csv_rows(columns: &[&[f64]], rows: std::ops::Range<usize>) -> Vec<u8> {
    let mut block = Vec::with_capacity(rows.len() * 24 * columns.len() + 64);
    let mut number = zmij::Buffer::new();
    for r in rows {
        for (i, c) in columns.iter().enumerate() {
            if i > 0 {
                block.push(b',');
            }
            if let Some(v) = c.get(r) {
                block.extend_from_slice(number.format(*v).as_bytes());
            }
        }
        block.push(b'\n');
    }
    block
}

/// The `.npy` header of a `<f8` C-order array of `shape`, padded so the data starts on a
/// 64-byte boundary (the format's rule).
fn npy_header(shape: (usize, usize)) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}), }}", shape.0, shape.1);
    // magic (6) + version (2) + header length (2) + dict + padding + '\n'
    let unpadded = 10 + dict.len() + 1;
    let padding = unpadded.next_multiple_of(64) - unpadded;
    let header_len = dict.len() + padding + 1;
    let mut h = Vec::with_capacity(10 + header_len);
    h.extend_from_slice(b"\x93NUMPY\x01\x00");
    // A header over 65 535 bytes would need format 2.0; two integers never come close.
    h.extend_from_slice(&u16::try_from(header_len).unwrap_or(u16::MAX).to_le_bytes());
    h.extend_from_slice(dict.as_bytes());
    h.resize(h.len() + padding, b' ');
    h.push(b'\n');
    h
}

/// Writes the columns as one `rows × columns` little-endian `f64` array in `.npy` format
/// (rows = the longest column; missing cells are NaN). Column names are not part of the
/// format: the caller writes them beside it.
///
/// ```
/// let mut out = Vec::new();
/// rild_study_kit::columns_io::write_npy(&mut out, &[&[1.0, 2.0], &[3.0]]).unwrap();
/// assert_eq!(&out[..6], b"\x93NUMPY");
/// assert_eq!(out.len(), 128 + 4 * 8);
/// assert!(f64::from_le_bytes(out[128 + 24..].try_into().unwrap()).is_nan());
/// ```
pub fn write_npy(out: &mut dyn Write, columns: &[&[f64]]) -> std::io::Result<()> {
    let rows = columns.iter().map(|c| c.len()).max().unwrap_or(0);
    out.write_all(&npy_header((rows, columns.len())))?;
    let mut block = Vec::with_capacity(BLOCK_BYTES + 8 * columns.len());
    for r in 0..rows {
        for c in columns {
            block.extend_from_slice(&c.get(r).copied().unwrap_or(f64::NAN).to_le_bytes());
        }
        if block.len() >= BLOCK_BYTES {
            out.write_all(&block)?;
            block.clear();
        }
    }
    out.write_all(&block)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Columns of four lengths (the longest, ending part way, ending on a power of two, empty):
    /// each row has a cell per column, empty in the CSV and NaN in the `.npy` past a column's
    /// end, and every value as formatted by Rust's shortest round trip. 700 rows fit one block;
    /// 50 000 rows are many blocks over several parallel batches, which must come out in order.
    #[test]
    fn ragged_columns_leave_empty_cells_and_nans() {
        for (rows, part) in [(700, 300), (50_000, 21_111)] {
            ragged(rows, part);
        }
    }

    fn ragged(rows: u32, part: usize) {
        let long: Vec<f64> = (0..rows).map(|i| f64::from(i) * 0.5 + f64::from(i % 7) * 1e-3).collect();
        let columns: [&[f64]; 4] = [&long, &long[..part], &long[..256], &[]];
        let names: Vec<String> = ["a", "b", "c", "d"].map(String::from).to_vec();
        let mut csv = Vec::new();
        write_csv(&mut csv, &names, &columns).unwrap();
        let mut expected = String::from("a,b,c,d\n");
        let mut npy_cells = Vec::new();
        for r in 0..rows as usize {
            let cells: Vec<String> =
                columns.iter().map(|c| c.get(r).map(|v| format!("{v:?}")).unwrap_or_default()).collect();
            expected += &(cells.join(",") + "\n");
            npy_cells.extend(columns.iter().map(|c| c.get(r).copied().unwrap_or(f64::NAN)));
        }
        assert_eq!(String::from_utf8(csv).unwrap(), expected);
        let mut npy = Vec::new();
        write_npy(&mut npy, &columns).unwrap();
        let data: Vec<f64> =
            npy[128..].chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
        assert_eq!(data.len(), npy_cells.len());
        assert!(data.iter().zip(&npy_cells).all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn csv_values_parse_back_exactly() {
        let values: Vec<f64> =
            (0..2000).map(|i| (f64::from(i) * 0.731).sin() * 10f64.powi(i % 40 - 20)).collect();
        let mut out = Vec::new();
        write_csv(&mut out, &["v".into()], &[&values, &[f64::NAN, f64::INFINITY, -f64::INFINITY]]).unwrap();
        let text = String::from_utf8(out).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("v"));
        for (i, (line, want)) in lines.zip(&values).enumerate() {
            let first = line.split(',').next().unwrap();
            assert_eq!(first.parse::<f64>().unwrap().to_bits(), want.to_bits(), "row {i}: {line}");
        }
        assert!(
            text.contains(",NaN\n") && text.contains(",inf\n") && text.contains(",-inf\n"),
            "{text:.200}"
        );
    }

    #[test]
    fn npy_header_is_aligned_and_describes_the_array() {
        for shape in [(0, 0), (3, 2), (600_000, 31), (usize::MAX, 99)] {
            let h = npy_header(shape);
            assert_eq!(h.len() % 64, 0, "{shape:?}");
            assert_eq!(usize::from(u16::from_le_bytes([h[8], h[9]])), h.len() - 10);
            let dict = std::str::from_utf8(&h[10..]).unwrap();
            assert!(dict.contains(&format!("'shape': ({}, {})", shape.0, shape.1)), "{dict}");
            assert!(dict.ends_with('\n'));
        }
        let mut out = Vec::new();
        write_npy(&mut out, &[&[1.0, 2.0], &[3.0, 4.0], &[5.0, 6.0]]).unwrap();
        let start = 10 + usize::from(u16::from_le_bytes([out[8], out[9]]));
        let data: Vec<f64> =
            out[start..].chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
        assert_eq!(data, [1.0, 3.0, 5.0, 2.0, 4.0, 6.0], "row-major");
    }
}
