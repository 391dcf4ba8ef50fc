//! Validating GSD reader (file layer 1.x and 2.x).

use std::collections::HashMap;
use std::fs::File;
use std::path::{Path, PathBuf};

use crate::error::{corrupt, io_err, GsdError, Result};
use crate::io::read_at;
use crate::layout::{
    field_text, parse_names, split_version, Header, IndexEntry, ENTRY_SIZE, GSD_MAGIC, HEADER_SIZE, MAX_NAMES,
    NAME_UNIT,
};
use crate::types::{decode_slice, GsdScalar, GsdType};

/// The validated structure of a file: header, names, and the committed index entries.
#[derive(Debug, Clone)]
pub(crate) struct Parsed {
    pub header: Header,
    pub file_size: u64,
    /// Every name in the namelist, in id order (lossy UTF-8 for names no entry uses).
    pub names: Vec<String>,
    /// Committed entries: those before the first slot with location 0.
    pub entries: Vec<IndexEntry>,
    /// 1.x file (64-byte name slots, entries not sorted by id).
    pub v1: bool,
}

impl Parsed {
    /// Number of frames: last committed entry's frame + 1.
    pub fn frame_count(&self) -> u64 {
        self.entries.last().map_or(0, |e| e.frame + 1)
    }

    /// End of the data of entry `e` (validated not to overflow).
    pub fn data_end(e: &IndexEntry) -> u64 {
        let ty = GsdType::from_id(e.type_id).expect("validated type");
        e.location as u64 + e.n * e.m as u64 * ty.size() as u64
    }
}

/// Read and validate the structure of the GSD file `file` (see docs/GSD.md, "Reader validation").
pub(crate) fn parse(file: &File, path: &Path) -> Result<Parsed> {
    let file_size = file.metadata().map_err(io_err(path, "reading metadata of"))?.len();
    if file_size < HEADER_SIZE {
        return Err(GsdError::BadMagic {
            path: path.to_path_buf(),
            what: format!("file is {file_size} bytes, shorter than the 256-byte header"),
        });
    }
    let mut hb = [0u8; 256];
    read_at(file, path, &mut hb, 0)?;
    let (magic, header) = Header::decode(&hb);
    if magic != GSD_MAGIC {
        return Err(GsdError::BadMagic { path: path.to_path_buf(), what: format!("found {magic:#018x}") });
    }
    let (major, minor) = split_version(header.gsd_version);
    if !(major == 1 || major == 2) {
        return Err(GsdError::UnsupportedVersion {
            path: path.to_path_buf(),
            major,
            minor,
            expected: "this reader supports file layer 1.x and 2.x",
        });
    }
    let v1 = major == 1;

    // namelist block
    let nl_bytes = header.namelist_allocated_entries.checked_mul(NAME_UNIT).filter(|&b| b > 0).ok_or_else(|| {
        corrupt(path, format!("namelist_allocated_entries = {} is invalid", header.namelist_allocated_entries))
    })?;
    let nl_end = header.namelist_location.checked_add(nl_bytes);
    if header.namelist_location < HEADER_SIZE || !fits(nl_end, file_size) {
        return Err(corrupt(
            path,
            format!(
                "namelist block [{}, +{nl_bytes}) lies outside the file ({file_size} bytes)",
                header.namelist_location
            ),
        ));
    }
    let mut block = vec![0u8; nl_bytes as usize];
    read_at(file, path, &mut block, header.namelist_location)?;
    if block[block.len() - 1] != 0 {
        return Err(corrupt(path, "namelist block does not end in a NUL byte"));
    }
    let (raw_names, _) = parse_names(&block, v1);
    if raw_names.len() > MAX_NAMES {
        return Err(corrupt(path, format!("namelist holds {} names, more than 65535", raw_names.len())));
    }

    // index block
    let cap = header.index_allocated_entries;
    let idx_bytes = cap
        .checked_mul(ENTRY_SIZE)
        .filter(|&b| b > 0)
        .ok_or_else(|| corrupt(path, format!("index_allocated_entries = {cap} is invalid")))?;
    let idx_end = header.index_location.checked_add(idx_bytes);
    if header.index_location < HEADER_SIZE || !fits(idx_end, file_size) {
        return Err(corrupt(
            path,
            format!("index block [{}, +{idx_bytes}) lies outside the file ({file_size} bytes)", header.index_location),
        ));
    }
    let mut ib = vec![0u8; idx_bytes as usize];
    read_at(file, path, &mut ib, header.index_location)?;
    let mut entries = Vec::new();
    for (slot, chunk) in ib.chunks_exact(ENTRY_SIZE as usize).enumerate() {
        let e = IndexEntry::decode(chunk);
        if e.location == 0 {
            break;
        }
        validate_entry(path, slot, &e, entries.last(), raw_names.len(), cap, file_size, v1)?;
        entries.push(e);
    }

    // names: strict UTF-8 where an entry uses them
    let mut used = vec![false; raw_names.len()];
    for e in &entries {
        used[e.id as usize] = true;
    }
    let mut names = Vec::with_capacity(raw_names.len());
    for (i, raw) in raw_names.into_iter().enumerate() {
        match String::from_utf8(raw) {
            Ok(s) => names.push(s),
            Err(err) if !used[i] => names.push(String::from_utf8_lossy(err.as_bytes()).into_owned()),
            Err(_) => return Err(corrupt(path, format!("name {i} in the namelist is not UTF-8"))),
        }
    }
    Ok(Parsed { header, file_size, names, entries, v1 })
}

/// True when an overflow-checked end offset lies within the file.
fn fits(end: Option<u64>, file_size: u64) -> bool {
    matches!(end, Some(e) if e <= file_size)
}

#[allow(clippy::too_many_arguments)]
fn validate_entry(
    path: &Path,
    slot: usize,
    e: &IndexEntry,
    prev: Option<&IndexEntry>,
    n_names: usize,
    cap: u64,
    file_size: u64,
    v1: bool,
) -> Result<()> {
    let bad = |what: String| Err(corrupt(path, format!("index entry {slot}: {what}")));
    let Some(ty) = GsdType::from_id(e.type_id) else {
        return bad(format!("unknown type id {}", e.type_id));
    };
    if e.flags != 0 {
        return bad(format!("flags = {}, expected 0", e.flags));
    }
    if e.location < HEADER_SIZE as i64 {
        return bad(format!("data location {} lies inside the header", e.location));
    }
    let end =
        e.n.checked_mul(e.m as u64)
            .and_then(|k| k.checked_mul(ty.size() as u64))
            .and_then(|b| b.checked_add(e.location as u64));
    if !fits(end, file_size) {
        return bad(format!(
            "data {}x{} {ty} at {} runs past the end of the file ({file_size} bytes)",
            e.n, e.m, e.location
        ));
    }
    if e.frame >= cap {
        return bad(format!("frame {} is not below the index capacity {cap}", e.frame));
    }
    if e.id as usize >= n_names {
        return bad(format!("name id {} but the namelist has {n_names} names", e.id));
    }
    if let Some(p) = prev {
        let ordered = if v1 { p.frame <= e.frame } else { (p.frame, p.id) <= (e.frame, e.id) };
        if !ordered {
            return bad(format!(
                "entries out of order: (frame {}, id {}) after (frame {}, id {})",
                e.frame, e.id, p.frame, p.id
            ));
        }
    }
    Ok(())
}

/// Type and shape of one chunk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChunkInfo {
    pub ty: GsdType,
    /// Rows.
    pub n: u64,
    /// Columns.
    pub m: u32,
    /// Byte offset of the data in the file.
    pub location: u64,
}

impl ChunkInfo {
    /// Number of elements `n·m`.
    pub fn len(&self) -> u64 {
        self.n * self.m as u64
    }
    /// True when the chunk has no elements.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Read-only access to a GSD file. Cheap to share between threads (`read_*` use positioned reads).
///
/// # Example
/// ```
/// use colony_gsd::{GsdReader, GsdWriter};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("t.gsd");
/// let mut w = GsdWriter::create(&path, "doc", "hoomd", (1, 4)).unwrap();
/// w.write_chunk("configuration/step", 1, 1, &[42u64]).unwrap();
/// w.end_frame().unwrap();
/// let r = GsdReader::open(&path).unwrap();
/// assert_eq!(r.frame_count(), 1);
/// assert_eq!(r.read_chunk::<u64>(0, "configuration/step").unwrap(), Some(vec![42]));
/// ```
#[derive(Debug)]
pub struct GsdReader {
    path: PathBuf,
    file: File,
    p: Parsed,
    ids: HashMap<String, u16>,
    used: Vec<bool>,
}

impl GsdReader {
    /// Open and validate `path`.
    pub fn open(path: impl AsRef<Path>) -> Result<GsdReader> {
        let path = path.as_ref();
        let file = File::open(path).map_err(io_err(path, "opening"))?;
        let p = parse(&file, path)?;
        let mut ids = HashMap::new();
        for (i, n) in p.names.iter().enumerate() {
            // 1.x files may repeat a truncated name; the first id wins as in the reference.
            ids.entry(n.clone()).or_insert(i as u16);
        }
        let mut used = vec![false; p.names.len()];
        for e in &p.entries {
            used[e.id as usize] = true;
        }
        Ok(GsdReader { path: path.to_path_buf(), file, p, ids, used })
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// Number of committed frames.
    pub fn frame_count(&self) -> u64 {
        self.p.frame_count()
    }
    /// Application name from the header.
    pub fn application(&self) -> String {
        field_text(&self.p.header.application)
    }
    /// Schema name from the header (e.g. "hoomd").
    pub fn schema(&self) -> String {
        field_text(&self.p.header.schema)
    }
    /// Schema version (major, minor).
    pub fn schema_version(&self) -> (u16, u16) {
        split_version(self.p.header.schema_version)
    }
    /// File layer version (major, minor).
    pub fn gsd_version(&self) -> (u16, u16) {
        split_version(self.p.header.gsd_version)
    }
    /// The file's length in bytes when it was opened: every chunk's data lies within it, and
    /// readers bound what a claim not backed by data (a count, a row number) may allocate by it.
    pub fn file_size(&self) -> u64 {
        self.p.file_size
    }

    /// Names of the chunks present in the file (used by at least one committed entry), in id order.
    pub fn chunk_names(&self) -> Vec<&str> {
        self.p.names.iter().zip(&self.used).filter(|(_, &u)| u).map(|(n, _)| n.as_str()).collect()
    }

    fn frame_entries(&self, frame: u64) -> &[IndexEntry] {
        let lo = self.p.entries.partition_point(|e| e.frame < frame);
        let hi = self.p.entries.partition_point(|e| e.frame <= frame);
        &self.p.entries[lo..hi]
    }

    /// The chunks of `frame` with their names, in file order.
    pub fn frame_chunks(&self, frame: u64) -> Vec<(&str, ChunkInfo)> {
        self.frame_entries(frame).iter().map(|e| (self.p.names[e.id as usize].as_str(), info(e))).collect()
    }

    /// Type and shape of chunk `name` in `frame`, or `None` when absent (or frame out of range).
    pub fn find_chunk(&self, frame: u64, name: &str) -> Option<ChunkInfo> {
        let &id = self.ids.get(name)?;
        let es = self.frame_entries(frame);
        let e = if self.p.v1 {
            es.iter().find(|e| e.id == id)
        } else {
            es.binary_search_by_key(&id, |e| e.id).ok().map(|i| &es[i])
        }?;
        Some(info(e))
    }

    fn check_frame(&self, frame: u64) -> Result<()> {
        if frame >= self.frame_count() {
            return Err(GsdError::FrameOutOfRange { path: self.path.clone(), frame, count: self.frame_count() });
        }
        Ok(())
    }

    /// Raw bytes of a chunk with its info; `None` when the chunk is absent from `frame`.
    pub fn read_bytes(&self, frame: u64, name: &str) -> Result<Option<(ChunkInfo, Vec<u8>)>> {
        self.check_frame(frame)?;
        let Some(ci) = self.find_chunk(frame, name) else { return Ok(None) };
        let mut buf = vec![0u8; ci.len() as usize * ci.ty.size()];
        read_at(&self.file, &self.path, &mut buf, ci.location)?;
        Ok(Some((ci, buf)))
    }

    /// The `n·m` elements of a chunk, row-major; `None` when absent from `frame`.
    /// Errors with `TypeMismatch` when the chunk's type is not `T::TYPE`.
    pub fn read_chunk<T: GsdScalar>(&self, frame: u64, name: &str) -> Result<Option<Vec<T>>> {
        self.check_frame(frame)?;
        match self.find_chunk(frame, name) {
            None => Ok(None),
            Some(ci) if ci.ty != T::TYPE => Err(GsdError::TypeMismatch {
                path: self.path.clone(),
                name: name.to_string(),
                expected: T::TYPE,
                found: ci.ty,
            }),
            Some(_) => {
                let (_, bytes) = self.read_bytes(frame, name)?.expect("found above");
                Ok(Some(decode_slice(&bytes)))
            }
        }
    }

    /// A `char` chunk as text (up to the first NUL, if any).
    pub fn read_chars(&self, frame: u64, name: &str) -> Result<Option<String>> {
        let Some((ci, bytes)) = self.read_bytes(frame, name)? else { return Ok(None) };
        if ci.ty != GsdType::Char {
            return Err(GsdError::TypeMismatch {
                path: self.path.clone(),
                name: name.to_string(),
                expected: GsdType::Char,
                found: ci.ty,
            });
        }
        self.text(name, &bytes).map(Some)
    }

    /// A list of strings stored as an `N×M` i8/u8/char matrix of NUL-padded rows
    /// (as `particles/types`).
    pub fn read_strings(&self, frame: u64, name: &str) -> Result<Option<Vec<String>>> {
        let Some((ci, bytes)) = self.read_bytes(frame, name)? else { return Ok(None) };
        if !matches!(ci.ty, GsdType::I8 | GsdType::U8 | GsdType::Char) {
            return Err(GsdError::TypeMismatch {
                path: self.path.clone(),
                name: name.to_string(),
                expected: GsdType::I8,
                found: ci.ty,
            });
        }
        if ci.m == 0 {
            // N rows of no bytes: a claim no data backs, bounded by the file
            if ci.n > self.p.file_size {
                return Err(corrupt(
                    &self.path,
                    format!("chunk '{name}' claims {} rows of 0 columns in a file of {} bytes", ci.n, self.p.file_size),
                ));
            }
            return Ok(Some(vec![String::new(); ci.n as usize]));
        }
        bytes.chunks_exact(ci.m as usize).map(|row| self.text(name, row)).collect::<Result<_>>().map(Some)
    }

    fn text(&self, name: &str, bytes: &[u8]) -> Result<String> {
        let end = bytes.iter().position(|&c| c == 0).unwrap_or(bytes.len());
        String::from_utf8(bytes[..end].to_vec())
            .map_err(|_| corrupt(&self.path, format!("chunk '{name}' is not valid UTF-8")))
    }
}

fn info(e: &IndexEntry) -> ChunkInfo {
    ChunkInfo { ty: GsdType::from_id(e.type_id).expect("validated type"), n: e.n, m: e.m, location: e.location as u64 }
}
