//! Minimal writer (and reader, for round-trip checks) of NumPy `.npy` files.
//!
//! Format version 1.0 as specified in NumPy's `numpy.lib.format` (NEP 1):
//! magic `\x93NUMPY`, version bytes `1 0`, a little-endian `u16` header length,
//! then an ASCII Python-dict header `{'descr': '<f8', 'fortran_order': False,
//! 'shape': (ny, nx), }` padded with spaces and terminated by `\n` so that the
//! data start at a multiple of 64 bytes, then the raw little-endian `f64` data
//! in C (row-major) order.

use std::io::{Read, Write};

/// Errors from reading or writing `.npy` data.
#[derive(Debug, thiserror::Error)]
pub enum NpyError {
    #[error("npy i/o error: {0}")]
    Io(#[from] std::io::Error),
    #[error("npy data length {len} does not match shape {shape:?}")]
    Shape { len: usize, shape: Vec<usize> },
    #[error("npy header too long ({0} bytes) for format version 1.0")]
    HeaderTooLong(usize),
    #[error("not a supported npy file: {0}")]
    Format(String),
}

/// The header dictionary text for an `<f8` C-order array of `shape`.
fn header_dict(shape: &[usize]) -> String {
    let dims = match shape.len() {
        1 => format!("({},)", shape[0]),
        _ => format!("({})", shape.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", ")),
    };
    format!("{{'descr': '<f8', 'fortran_order': False, 'shape': {dims}, }}")
}

/// Write `data` (C order, product of `shape` elements) as a v1.0 `.npy` stream.
///
/// # Example
/// ```
/// let mut buf = Vec::new();
/// colony_analysis::npy::write_f64(&mut buf, &[2, 3], &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
/// assert_eq!(&buf[..6], b"\x93NUMPY");
/// assert_eq!(buf.len(), 128 + 6 * 8);
/// ```
pub fn write_f64<W: Write>(mut w: W, shape: &[usize], data: &[f64]) -> Result<(), NpyError> {
    let n: usize = shape.iter().product();
    if n != data.len() {
        return Err(NpyError::Shape { len: data.len(), shape: shape.to_vec() });
    }
    let mut header = header_dict(shape);
    // 6 magic + 2 version + 2 length bytes precede the header; pad to 64.
    let unpadded = 10 + header.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    header.push_str(&" ".repeat(pad));
    header.push('\n');
    if header.len() > u16::MAX as usize {
        return Err(NpyError::HeaderTooLong(header.len()));
    }
    w.write_all(b"\x93NUMPY\x01\x00")?;
    w.write_all(&(header.len() as u16).to_le_bytes())?;
    w.write_all(header.as_bytes())?;
    let mut bytes = Vec::with_capacity(data.len() * 8);
    for v in data {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    w.write_all(&bytes)?;
    Ok(())
}

/// Read a v1.0 `<f8` C-order `.npy` stream written by [`write_f64`]
/// (returns shape and data). Only this exact dtype/order is accepted.
pub fn read_f64<R: Read>(mut r: R) -> Result<(Vec<usize>, Vec<f64>), NpyError> {
    let mut pre = [0u8; 10];
    r.read_exact(&mut pre)?;
    if &pre[..6] != b"\x93NUMPY" || pre[6] != 1 {
        return Err(NpyError::Format("bad magic or version (need 1.0)".into()));
    }
    let hlen = u16::from_le_bytes([pre[8], pre[9]]) as usize;
    let mut h = vec![0u8; hlen];
    r.read_exact(&mut h)?;
    let h = String::from_utf8(h).map_err(|_| NpyError::Format("header is not ASCII".into()))?;
    if !h.contains("'descr': '<f8'") || !h.contains("'fortran_order': False") {
        return Err(NpyError::Format(format!("unsupported header {h:?}")));
    }
    let open = h.find("'shape': (").ok_or_else(|| NpyError::Format("no shape".into()))? + 10;
    let close = open + h[open..].find(')').ok_or_else(|| NpyError::Format("unterminated shape".into()))?;
    let shape: Vec<usize> = h[open..close]
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().map_err(|_| NpyError::Format(format!("bad shape entry {s:?}"))))
        .collect::<Result<_, _>>()?;
    let n: usize = shape.iter().product();
    let mut bytes = vec![0u8; n * 8];
    r.read_exact(&mut bytes)?;
    let data = bytes.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    Ok((shape, data))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_is_exactly_numpy_v1() {
        let mut buf = Vec::new();
        write_f64(&mut buf, &[3, 4], &[0.5; 12]).unwrap();
        // Header as numpy 1.x/2.x `np.save` writes it for a (3, 4) float64 array.
        let dict = b"{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }";
        assert_eq!(&buf[..8], b"\x93NUMPY\x01\x00");
        let hlen = u16::from_le_bytes([buf[8], buf[9]]) as usize;
        assert_eq!((10 + hlen) % 64, 0);
        assert_eq!(&buf[10..10 + dict.len()], dict);
        assert_eq!(buf[10 + hlen - 1], b'\n');
        assert!(buf[10 + dict.len()..10 + hlen - 1].iter().all(|&b| b == b' '));
        assert_eq!(&buf[10 + hlen..10 + hlen + 8], &0.5f64.to_le_bytes());
    }

    #[test]
    fn round_trip_and_shape_errors() {
        let data: Vec<f64> = (0..6).map(|i| i as f64 * 1.5 - 2.0).collect();
        let mut buf = Vec::new();
        write_f64(&mut buf, &[2, 3], &data).unwrap();
        let (shape, back) = read_f64(&buf[..]).unwrap();
        assert_eq!(shape, vec![2, 3]);
        assert_eq!(back, data);
        let mut one = Vec::new();
        write_f64(&mut one, &[6], &data).unwrap();
        assert_eq!(read_f64(&one[..]).unwrap().0, vec![6]);
        assert!(matches!(write_f64(Vec::new(), &[2, 2], &data), Err(NpyError::Shape { .. })));
        assert!(read_f64(&b"garbage!garbage!"[..]).is_err());
    }
}
