//! On-disk structures of the GSD file layer 2.x (doc/file-layer.rst): the 256-byte header,
//! 32-byte index entries and the NUL-separated namelist. Encoded little-endian explicitly.

/// Magic number at offset 0.
pub const GSD_MAGIC: u64 = 0x65DF_65DF_65DF_65DF;
/// Header size in bytes.
pub const HEADER_SIZE: u64 = 256;
/// Index entry size in bytes.
pub const ENTRY_SIZE: u64 = 32;
/// Namelist blocks are allocated in units of this many bytes (`GSD_NAME_SIZE`).
pub const NAME_UNIT: u64 = 64;
/// Initial index capacity of a new file (`GSD_INITIAL_INDEX_SIZE`).
pub const INITIAL_INDEX_ENTRIES: u64 = 128;
/// Initial namelist size of a new file in bytes (`GSD_INITIAL_NAME_BUFFER_SIZE`).
pub const INITIAL_NAMELIST_BYTES: u64 = 1024;
/// Maximum number of names (ids are u16; `UINT16_MAX` is reserved by the reference).
pub const MAX_NAMES: usize = 65_535;
/// File layer version we write: 2.1 (adds the char type).
pub const GSD_VERSION_WRITTEN: u32 = make_version(2, 1);

/// `major << 16 | minor` (gsd_make_version).
pub const fn make_version(major: u16, minor: u16) -> u32 {
    (major as u32) << 16 | minor as u32
}

/// Split a version into (major, minor).
pub const fn split_version(v: u32) -> (u16, u16) {
    ((v >> 16) as u16, (v & 0xFFFF) as u16)
}

/// The GSD header block (256 bytes at offset 0).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Header {
    pub index_location: u64,
    pub index_allocated_entries: u64,
    pub namelist_location: u64,
    /// Namelist size in units of 64 bytes.
    pub namelist_allocated_entries: u64,
    pub schema_version: u32,
    pub gsd_version: u32,
    pub application: [u8; 64],
    pub schema: [u8; 64],
}

fn u64_at(b: &[u8], off: usize) -> u64 {
    u64::from_le_bytes(b[off..off + 8].try_into().expect("8 bytes"))
}
fn u32_at(b: &[u8], off: usize) -> u32 {
    u32::from_le_bytes(b[off..off + 4].try_into().expect("4 bytes"))
}

/// Copy `s` into a NUL-terminated 64-byte field, truncating to 63 bytes at a char boundary.
pub fn name_field(s: &str) -> [u8; 64] {
    let mut out = [0u8; 64];
    let mut end = s.len().min(63);
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    out[..end].copy_from_slice(&s.as_bytes()[..end]);
    out
}

/// The text of a NUL-terminated 64-byte field (lossy UTF-8).
pub fn field_text(f: &[u8; 64]) -> String {
    let end = f.iter().position(|&c| c == 0).unwrap_or(64);
    String::from_utf8_lossy(&f[..end]).into_owned()
}

impl Header {
    /// Encode to the 256-byte on-disk form (magic included, reserved bytes zero).
    pub fn encode(&self) -> [u8; 256] {
        let mut b = [0u8; 256];
        b[0..8].copy_from_slice(&GSD_MAGIC.to_le_bytes());
        b[8..16].copy_from_slice(&self.index_location.to_le_bytes());
        b[16..24].copy_from_slice(&self.index_allocated_entries.to_le_bytes());
        b[24..32].copy_from_slice(&self.namelist_location.to_le_bytes());
        b[32..40].copy_from_slice(&self.namelist_allocated_entries.to_le_bytes());
        b[40..44].copy_from_slice(&self.schema_version.to_le_bytes());
        b[44..48].copy_from_slice(&self.gsd_version.to_le_bytes());
        b[48..112].copy_from_slice(&self.application);
        b[112..176].copy_from_slice(&self.schema);
        b
    }

    /// Decode; returns the magic found alongside (the caller validates it).
    pub fn decode(b: &[u8; 256]) -> (u64, Header) {
        let mut application = [0u8; 64];
        application.copy_from_slice(&b[48..112]);
        let mut schema = [0u8; 64];
        schema.copy_from_slice(&b[112..176]);
        (
            u64_at(b, 0),
            Header {
                index_location: u64_at(b, 8),
                index_allocated_entries: u64_at(b, 16),
                namelist_location: u64_at(b, 24),
                namelist_allocated_entries: u64_at(b, 32),
                schema_version: u32_at(b, 40),
                gsd_version: u32_at(b, 44),
                application,
                schema,
            },
        )
    }
}

/// One 32-byte index entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IndexEntry {
    pub frame: u64,
    pub n: u64,
    /// Stored as i64 on disk; a negative value is rejected by the reader.
    pub location: i64,
    pub m: u32,
    pub id: u16,
    pub type_id: u8,
    pub flags: u8,
}

impl IndexEntry {
    /// Encode to 32 bytes.
    pub fn encode(&self) -> [u8; 32] {
        let mut b = [0u8; 32];
        b[0..8].copy_from_slice(&self.frame.to_le_bytes());
        b[8..16].copy_from_slice(&self.n.to_le_bytes());
        b[16..24].copy_from_slice(&self.location.to_le_bytes());
        b[24..28].copy_from_slice(&self.m.to_le_bytes());
        b[28..30].copy_from_slice(&self.id.to_le_bytes());
        b[30] = self.type_id;
        b[31] = self.flags;
        b
    }

    /// Decode from 32 bytes.
    pub fn decode(b: &[u8]) -> IndexEntry {
        IndexEntry {
            frame: u64_at(b, 0),
            n: u64_at(b, 8),
            location: u64_at(b, 16) as i64,
            m: u32_at(b, 24),
            id: u16::from_le_bytes([b[28], b[29]]),
            type_id: b[30],
            flags: b[31],
        }
    }
}

/// Encode names as the 2.x namelist content: each name followed by a NUL (no padding).
pub fn encode_names<S: AsRef<str>>(names: &[S]) -> Vec<u8> {
    let mut out = Vec::new();
    for n in names {
        out.extend_from_slice(n.as_ref().as_bytes());
        out.push(0);
    }
    out
}

/// Parse a namelist block into raw names (without NULs) and the number of bytes used.
/// `v1` selects the 1.x layout (64-byte slots). Parsing stops at the first empty name.
pub fn parse_names(block: &[u8], v1: bool) -> (Vec<Vec<u8>>, usize) {
    let mut names = Vec::new();
    let mut pos = 0usize;
    while pos < block.len() && block[pos] != 0 {
        let end = block[pos..].iter().position(|&c| c == 0).map_or(block.len(), |e| pos + e);
        names.push(block[pos..end].to_vec());
        pos = if v1 { pos + NAME_UNIT as usize } else { end + 1 };
    }
    (names, pos.min(block.len()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_field_offsets_match_spec() {
        let h = Header {
            index_location: 256,
            index_allocated_entries: 128,
            namelist_location: 4352,
            namelist_allocated_entries: 16,
            schema_version: make_version(1, 4),
            gsd_version: GSD_VERSION_WRITTEN,
            application: name_field("colony"),
            schema: name_field("hoomd"),
        };
        let b = h.encode();
        // offsets from the file-layer.rst struct gsd_header
        assert_eq!(&b[0..8], &[0xDF, 0x65, 0xDF, 0x65, 0xDF, 0x65, 0xDF, 0x65]);
        assert_eq!(u64_at(&b, 8), 256);
        assert_eq!(u64_at(&b, 24), 4352);
        assert_eq!(u32_at(&b, 40), 0x0001_0004);
        assert_eq!(u32_at(&b, 44), 0x0002_0001);
        assert_eq!(&b[48..55], b"colony\0");
        assert_eq!(&b[112..118], b"hoomd\0");
        assert!(b[176..].iter().all(|&c| c == 0));
        assert_eq!(Header::decode(&b), (GSD_MAGIC, h));
        // the reference's new-file layout: 256 + 128*32 = 4352, + 1024 = 5376
        assert_eq!(HEADER_SIZE + INITIAL_INDEX_ENTRIES * ENTRY_SIZE, 4352);
    }

    #[test]
    fn entry_round_trip_and_offsets() {
        let e = IndexEntry { frame: 7, n: 3, location: 5376, m: 4, id: 513, type_id: 9, flags: 0 };
        let b = e.encode();
        assert_eq!(u64_at(&b, 16), 5376);
        assert_eq!(&b[28..32], &[1, 2, 9, 0]);
        assert_eq!(IndexEntry::decode(&b), e);
    }

    #[test]
    fn names_parse_v2_and_v1() {
        let mut block = encode_names(&["a", "log/x"]);
        block.resize(64, 0);
        let (names, used) = parse_names(&block, false);
        assert_eq!(names, vec![b"a".to_vec(), b"log/x".to_vec()]);
        assert_eq!(used, 8);
        let mut v1 = vec![0u8; 192];
        v1[..1].copy_from_slice(b"a");
        v1[64..66].copy_from_slice(b"bc");
        let (names, _) = parse_names(&v1, true);
        assert_eq!(names, vec![b"a".to_vec(), b"bc".to_vec()]);
        assert_eq!(name_field(&"é".repeat(40))[62], 0, "truncated at a char boundary");
    }
}
