//! GSD element types and the little-endian scalar codec.

use std::fmt;

/// Element type of a chunk; the discriminant is the on-disk type id (file-layer.rst, gsd.h).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum GsdType {
    U8 = 1,
    U16 = 2,
    U32 = 3,
    U64 = 4,
    I8 = 5,
    I16 = 6,
    I32 = 7,
    I64 = 8,
    F32 = 9,
    F64 = 10,
    /// UTF-8 text (file layer 2.1); NUL termination allowed, not required.
    Char = 11,
}

impl GsdType {
    /// The type with on-disk id `id`, or `None` for an unknown id.
    pub fn from_id(id: u8) -> Option<GsdType> {
        use GsdType::*;
        Some(match id {
            1 => U8,
            2 => U16,
            3 => U32,
            4 => U64,
            5 => I8,
            6 => I16,
            7 => I32,
            8 => I64,
            9 => F32,
            10 => F64,
            11 => Char,
            _ => return None,
        })
    }

    /// The on-disk id.
    pub fn id(self) -> u8 {
        self as u8
    }

    /// Size of one element in bytes (`gsd_sizeof_type`).
    pub fn size(self) -> usize {
        use GsdType::*;
        match self {
            U8 | I8 | Char => 1,
            U16 | I16 => 2,
            U32 | I32 | F32 => 4,
            U64 | I64 | F64 => 8,
        }
    }
}

impl fmt::Display for GsdType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use GsdType::*;
        let s = match self {
            U8 => "u8",
            U16 => "u16",
            U32 => "u32",
            U64 => "u64",
            I8 => "i8",
            I16 => "i16",
            I32 => "i32",
            I64 => "i64",
            F32 => "f32",
            F64 => "f64",
            Char => "char",
        };
        f.write_str(s)
    }
}

/// A numeric element type that can be stored in a chunk, encoded little-endian.
///
/// # Example
/// ```
/// use colony_gsd::{GsdScalar, GsdType};
/// let mut bytes = Vec::new();
/// 1.5f32.encode_le(&mut bytes);
/// assert_eq!(bytes, 1.5f32.to_le_bytes());
/// assert_eq!(f32::decode_le(&bytes), 1.5);
/// assert_eq!(f32::TYPE, GsdType::F32);
/// ```
pub trait GsdScalar: Copy + Sized + PartialEq + fmt::Debug + 'static {
    /// The GSD type this Rust type maps to.
    const TYPE: GsdType;
    /// Append the little-endian bytes of `self` to `out`.
    fn encode_le(self, out: &mut Vec<u8>);
    /// Decode from the first `TYPE.size()` bytes of `bytes` (little-endian).
    fn decode_le(bytes: &[u8]) -> Self;
}

macro_rules! impl_scalar {
    ($($t:ty => $g:ident),* $(,)?) => {$(
        impl GsdScalar for $t {
            const TYPE: GsdType = GsdType::$g;
            fn encode_le(self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_le_bytes());
            }
            fn decode_le(bytes: &[u8]) -> Self {
                let mut b = [0u8; std::mem::size_of::<$t>()];
                b.copy_from_slice(&bytes[..std::mem::size_of::<$t>()]);
                <$t>::from_le_bytes(b)
            }
        }
    )*};
}

impl_scalar!(u8 => U8, u16 => U16, u32 => U32, u64 => U64, i8 => I8, i16 => I16,
             i32 => I32, i64 => I64, f32 => F32, f64 => F64);

/// Encode a slice of scalars to little-endian bytes.
pub(crate) fn encode_slice<T: GsdScalar>(data: &[T]) -> Vec<u8> {
    let mut out = Vec::with_capacity(data.len() * T::TYPE.size());
    for &x in data {
        x.encode_le(&mut out);
    }
    out
}

/// Decode little-endian bytes (a whole number of elements) to scalars.
pub(crate) fn decode_slice<T: GsdScalar>(bytes: &[u8]) -> Vec<T> {
    bytes.chunks_exact(T::TYPE.size()).map(T::decode_le).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_round_trip_and_sizes_match_gsd_h() {
        // gsd.h: UINT8=1 ... DOUBLE=10, CHARACTER=11; gsd_sizeof_type
        let sizes = [1, 2, 4, 8, 1, 2, 4, 8, 4, 8, 1];
        for id in 1..=11u8 {
            let t = GsdType::from_id(id).unwrap();
            assert_eq!(t.id(), id);
            assert_eq!(t.size(), sizes[id as usize - 1]);
        }
        assert_eq!(GsdType::from_id(0), None);
        assert_eq!(GsdType::from_id(12), None);
    }

    #[test]
    fn little_endian_bytes_are_explicit() {
        let mut b = Vec::new();
        0x0102_0304u32.encode_le(&mut b);
        assert_eq!(b, [4, 3, 2, 1]);
        let v = [-1.25f64, 3.0e300, f64::MIN_POSITIVE];
        assert_eq!(decode_slice::<f64>(&encode_slice(&v)), v);
        let v = [i16::MIN, -1, 0, i16::MAX];
        assert_eq!(decode_slice::<i16>(&encode_slice(&v)), v);
    }
}
