//! Integration tests of colony-gsd: round trips, growth, kill safety, corrupt input, and
//! interop with the reference Python `gsd` package (scripts/setup-python.sh).

use std::path::{Path, PathBuf};
use std::process::Command;

use colony_gsd::hoomd::{self, HoomdFrame, LogArray};
use colony_gsd::{truncate_frames, GsdError, GsdReader, GsdType, GsdWriter};
use proptest::prelude::*;
use serde_json::{json, Value};

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

// ---------------------------------------------------------------- file-layer round trip

/// Rows of frame `i`'s chunks: varies with i, includes 0.
fn rows(i: u64, k: u64) -> u64 {
    (i * 3 + k) % 7
}

fn write_all_types(w: &mut GsdWriter, i: u64) {
    let v = |k: u64, j: u64| (i * 1000 + k * 100 + j) as f64;
    macro_rules! put {
        ($t:ty, $k:expr, $m:expr, $name:expr) => {{
            let n = rows(i, $k);
            let data: Vec<$t> = (0..n * $m).map(|j| v($k, j) as $t).collect();
            w.write_chunk($name, n, $m, &data).unwrap();
        }};
    }
    w.write_chunk("configuration/step", 1, 1, &[i]).unwrap();
    put!(u8, 1, 1, "t/u8");
    put!(u16, 2, 2, "t/u16");
    put!(u32, 3, 3, "t/u32");
    put!(u64, 4, 1, "t/u64");
    put!(i8, 5, 2, "t/i8");
    put!(i16, 6, 1, "t/i16");
    put!(i32, 7, 4, "t/i32");
    put!(i64, 8, 1, "t/i64");
    put!(f32, 9, 3, "t/f32");
    put!(f64, 10, 2, "t/f64");
    w.write_chars("t/text", &format!("frame {i} ünïcode")).unwrap();
    // a new ~50-byte name every frame: the 1,024-byte namelist must grow
    w.write_chunk(&format!("log/a_rather_long_chunk_name_for_frame_number_{i:04}"), 1, 1, &[i as f64]).unwrap();
}

fn check_all_types(r: &GsdReader, i: u64) {
    let v = |k: u64, j: u64| (i * 1000 + k * 100 + j) as f64;
    macro_rules! get {
        ($t:ty, $k:expr, $m:expr, $name:expr) => {{
            let n = rows(i, $k);
            let want: Vec<$t> = (0..n * $m).map(|j| v($k, j) as $t).collect();
            assert_eq!(r.read_chunk::<$t>(i, $name).unwrap(), Some(want), "frame {i} {}", $name);
            let ci = r.find_chunk(i, $name).unwrap();
            assert_eq!((ci.ty, ci.n, ci.m), (<$t as colony_gsd::GsdScalar>::TYPE, n, $m));
        }};
    }
    assert_eq!(r.read_chunk::<u64>(i, "configuration/step").unwrap(), Some(vec![i]));
    get!(u8, 1, 1, "t/u8");
    get!(u16, 2, 2, "t/u16");
    get!(u32, 3, 3, "t/u32");
    get!(u64, 4, 1, "t/u64");
    get!(i8, 5, 2, "t/i8");
    get!(i16, 6, 1, "t/i16");
    get!(i32, 7, 4, "t/i32");
    get!(i64, 8, 1, "t/i64");
    get!(f32, 9, 3, "t/f32");
    get!(f64, 10, 2, "t/f64");
    assert_eq!(r.read_chars(i, "t/text").unwrap(), Some(format!("frame {i} ünïcode")));
    let name = format!("log/a_rather_long_chunk_name_for_frame_number_{i:04}");
    assert_eq!(r.read_chunk::<f64>(i, &name).unwrap(), Some(vec![i as f64]));
}

fn header_u64(path: &Path, off: usize) -> u64 {
    let b = std::fs::read(path).unwrap();
    u64::from_le_bytes(b[off..off + 8].try_into().unwrap())
}

#[test]
fn round_trip_all_types_with_index_and_namelist_growth() {
    let d = tmp();
    let path = d.path().join("rt.gsd");
    let frames = 30;
    let mut w = GsdWriter::create(&path, "colony-test", "hoomd", (1, 4)).unwrap();
    for i in 0..frames {
        write_all_types(&mut w, i);
        w.end_frame().unwrap();
    }
    assert_eq!(w.frame_count(), frames);
    drop(w);
    let r = GsdReader::open(&path).unwrap();
    assert_eq!(r.frame_count(), frames);
    assert_eq!(
        (r.application(), r.schema(), r.schema_version(), r.gsd_version()),
        ("colony-test".into(), "hoomd".into(), (1, 4), (2, 1))
    );
    for i in 0..frames {
        check_all_types(&r, i);
        assert_eq!(r.frame_chunks(i).len(), 13);
    }
    assert_eq!(r.chunk_names().len(), 12 + frames as usize);
    // 30 frames x 13 chunks = 390 entries > 128: capacity doubled to 512
    assert_eq!(header_u64(&path, 16), 512, "index_allocated_entries");
    // 30 names of 51 bytes + short names > 1,024 bytes: namelist doubled to 2,048 bytes
    assert_eq!(header_u64(&path, 32) * 64, 2048, "namelist bytes");
    assert!(matches!(
        r.read_chunk::<f32>(0, "t/u8"),
        Err(GsdError::TypeMismatch { expected: GsdType::F32, found: GsdType::U8, .. })
    ));
    assert!(matches!(r.read_chunk::<u8>(frames, "t/u8"), Err(GsdError::FrameOutOfRange { .. })));
    assert_eq!(r.read_chunk::<u8>(0, "no/such").unwrap(), None);
    assert_eq!(r.find_chunk(0, "log/a_rather_long_chunk_name_for_frame_number_0001"), None);
}

#[test]
fn writer_rejects_bad_arguments_without_poisoning() {
    let d = tmp();
    let path = d.path().join("args.gsd");
    let mut w = GsdWriter::create(&path, "t", "hoomd", (1, 4)).unwrap();
    assert!(matches!(w.write_chunk("a", 2, 2, &[1u8; 3]), Err(GsdError::ShapeMismatch { .. })));
    assert!(matches!(w.write_chunk("", 1, 1, &[1u8]), Err(GsdError::InvalidArgument { .. })));
    assert!(matches!(w.write_chunk("a", 0, 0, &[0u8; 0]), Err(GsdError::InvalidArgument { .. })));
    assert!(matches!(w.end_frame(), Err(GsdError::InvalidArgument { .. })));
    w.write_chunk("a", 1, 1, &[1u8]).unwrap();
    assert!(matches!(w.write_chunk("a", 1, 1, &[2u8]), Err(GsdError::DuplicateChunk { frame: 0, .. })));
    w.end_frame().unwrap();
    assert_eq!(GsdReader::open(&path).unwrap().read_chunk::<u8>(0, "a").unwrap(), Some(vec![1]));
}

// ---------------------------------------------------------------- kill safety

fn small_frame(w: &mut GsdWriter, i: u64) {
    w.write_chunk("configuration/step", 1, 1, &[i]).unwrap();
    w.write_chunk("particles/position", i % 4, 3, &vec![i as f32; (i % 4 * 3) as usize]).unwrap();
    w.end_frame().unwrap();
}

fn check_small(path: &Path, count: u64) {
    let r = GsdReader::open(path).unwrap();
    assert_eq!(r.frame_count(), count);
    for i in 0..count {
        assert_eq!(r.read_chunk::<u64>(i, "configuration/step").unwrap(), Some(vec![i]));
        assert_eq!(r.read_chunk::<f32>(i, "particles/position").unwrap(), Some(vec![i as f32; (i % 4 * 3) as usize]));
    }
}

#[test]
fn drop_without_end_frame_leaves_committed_frames() {
    let d = tmp();
    let path = d.path().join("drop.gsd");
    let mut w = GsdWriter::create(&path, "t", "hoomd", (1, 4)).unwrap();
    for i in 0..5 {
        small_frame(&mut w, i);
    }
    w.write_chunk("configuration/step", 1, 1, &[99u64]).unwrap();
    w.write_chunk("log/new_name", 1, 1, &[1.0f64]).unwrap();
    drop(w);
    check_small(&path, 5);
    assert!(!GsdReader::open(&path).unwrap().chunk_names().contains(&"log/new_name"));
    let mut w = GsdWriter::open_append(&path).unwrap();
    assert_eq!(w.frame_count(), 5);
    for i in 5..8 {
        small_frame(&mut w, i);
    }
    drop(w);
    check_small(&path, 8);
}

#[test]
fn cut_anywhere_in_uncommitted_tail_keeps_committed_frames() {
    let d = tmp();
    let path = d.path().join("cut.gsd");
    let mut w = GsdWriter::create(&path, "t", "hoomd", (1, 4)).unwrap();
    for i in 0..4 {
        small_frame(&mut w, i);
    }
    let committed = std::fs::metadata(&path).unwrap().len();
    // > 8 MiB of pending data forces the writer to append it before end_frame
    w.write_chunk("configuration/step", 1, 1, &[4u64]).unwrap();
    w.write_chunk("particles/position", 800_000, 3, &vec![7.0f32; 2_400_000]).unwrap();
    drop(w);
    let full = std::fs::read(&path).unwrap();
    assert!(full.len() as u64 > committed + 9_000_000, "the tail reached the file");
    let offsets: Vec<u64> = (0..60).map(|k| committed + k * k * (full.len() as u64 - committed) / 3600).collect();
    for (k, &cut) in offsets.iter().enumerate() {
        std::fs::write(&path, &full[..cut as usize]).unwrap();
        check_small(&path, 4);
        if k % 10 == 0 {
            let mut w = GsdWriter::open_append(&path).unwrap();
            assert_eq!(w.frame_count(), 4);
            small_frame(&mut w, 4);
            drop(w);
            check_small(&path, 5);
            assert_eq!(std::fs::metadata(&path).unwrap().len(), {
                // the repair cut the garbage: the file is what 5 clean frames need
                let d2 = tmp();
                let p2 = d2.path().join("clean.gsd");
                let mut w2 = GsdWriter::create(&p2, "t", "hoomd", (1, 4)).unwrap();
                (0..5).for_each(|i| small_frame(&mut w2, i));
                std::fs::metadata(&p2).unwrap().len()
            });
        }
    }
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

#[test]
fn truncate_frames_drops_every_byte_of_dropped_frames() {
    let d = tmp();
    let path = d.path().join("trunc.gsd");
    let marker = |i: u64| (1.0e9 + i as f64 * 0.123).to_le_bytes();
    let write = |path: &Path, frames: u64| {
        let mut w = GsdWriter::create(path, "t", "hoomd", (1, 4)).unwrap();
        for i in 0..frames {
            w.write_chunk("configuration/step", 1, 1, &[i]).unwrap();
            w.write_chunk("log/marker", 1, 1, &[f64::from_le_bytes(marker(i))]).unwrap();
            // names first used in late frames, and 12 entries per frame: index relocates
            for j in 0..10 {
                w.write_chunk(&format!("log/introduced_in_frame_{}_{j}", i.min(40) / 10), 1, 1, &[j as u32]).unwrap();
            }
            w.end_frame().unwrap();
        }
    };
    for keep in [0u64, 1, 9, 10, 25, 47, 50, 80] {
        write(&path, 50);
        assert_eq!(truncate_frames(&path, keep).unwrap(), keep.min(50));
        let r = GsdReader::open(&path).unwrap();
        assert_eq!(r.frame_count(), keep.min(50));
        for i in 0..keep.min(50) {
            assert_eq!(r.read_chunk::<f64>(i, "log/marker").unwrap(), Some(vec![f64::from_le_bytes(marker(i))]));
        }
        let bytes = std::fs::read(&path).unwrap();
        for i in keep..50 {
            assert!(!contains(&bytes, &marker(i)), "keep {keep}: data of frame {i} remains");
        }
        for g in 0..5 {
            let name = format!("log/introduced_in_frame_{g}_0");
            assert_eq!(contains(&bytes, name.as_bytes()), g * 10 < keep, "keep {keep}: name {name}");
        }
        // resume after the cut
        let mut w = GsdWriter::open_append(&path).unwrap();
        assert_eq!(w.frame_count(), keep.min(50));
        w.write_chunk("configuration/step", 1, 1, &[12345u64]).unwrap();
        w.end_frame().unwrap();
        drop(w);
        let r = GsdReader::open(&path).unwrap();
        assert_eq!(r.read_chunk::<u64>(keep.min(50), "configuration/step").unwrap(), Some(vec![12345]));
    }
}

// ---------------------------------------------------------------- corrupt input

fn valid_file(dir: &Path) -> (PathBuf, Vec<u8>) {
    let path = dir.join("valid.gsd");
    let mut w = GsdWriter::create(&path, "t", "hoomd", (1, 4)).unwrap();
    for i in 0..3 {
        small_frame(&mut w, i);
    }
    drop(w);
    let b = std::fs::read(&path).unwrap();
    (path, b)
}

fn open_patched(path: &Path, bytes: &[u8], patch: impl FnOnce(&mut Vec<u8>)) -> Result<GsdReader, GsdError> {
    let mut b = bytes.to_vec();
    patch(&mut b);
    std::fs::write(path, &b).unwrap();
    GsdReader::open(path)
}

fn corrupt_what(r: Result<GsdReader, GsdError>) -> String {
    match r {
        Err(GsdError::Corrupt { what, .. }) => what,
        other => panic!("expected Corrupt, got {other:?}"),
    }
}

#[test]
fn corrupt_inputs_give_the_right_error() {
    let d = tmp();
    let (path, b) = valid_file(d.path());
    let entry0 = 256usize; // first index entry
    let e = open_patched(&path, &b, |b| b[0] ^= 1).unwrap_err();
    assert!(matches!(e, GsdError::BadMagic { .. }));
    assert!(e.to_string().contains("valid.gsd") && e.to_string().contains("0x65df65df65df65df"), "{e}");
    assert!(matches!(open_patched(&path, &b, |b| b.truncate(100)), Err(GsdError::BadMagic { .. })));
    let e = open_patched(&path, &b, |b| b[44..48].copy_from_slice(&0x0003_0000u32.to_le_bytes())).unwrap_err();
    assert!(matches!(e, GsdError::UnsupportedVersion { major: 3, minor: 0, .. }), "{e}");
    let w = corrupt_what(open_patched(&path, &b, |b| {
        b[entry0 + 16..entry0 + 24].copy_from_slice(&(10_000_000i64).to_le_bytes())
    }));
    assert!(w.contains("past the end of the file"), "{w}");
    let w = corrupt_what(open_patched(&path, &b, |b| b[entry0 + 30] = 12));
    assert!(w.contains("unknown type id 12"), "{w}");
    let w = corrupt_what(open_patched(&path, &b, |b| b[entry0 + 31] = 1));
    assert!(w.contains("flags"), "{w}");
    let w = corrupt_what(open_patched(&path, &b, |b| b[entry0 + 28] = 200));
    assert!(w.contains("name id 200"), "{w}");
    let w =
        corrupt_what(open_patched(&path, &b, |b| b[entry0 + 8..entry0 + 16].copy_from_slice(&u64::MAX.to_le_bytes())));
    assert!(w.contains("past the end"), "overflowing N: {w}");
    let w = corrupt_what(open_patched(&path, &b, |b| b[8..16].copy_from_slice(&(1u64 << 40).to_le_bytes())));
    assert!(w.contains("index block"), "{w}");
    let w = corrupt_what(open_patched(&path, &b, |b| b[16..24].copy_from_slice(&0u64.to_le_bytes())));
    assert!(w.contains("index_allocated_entries"), "{w}");
    let w = corrupt_what(open_patched(&path, &b, |b| b[4352 + 1023] = b'x'));
    assert!(w.contains("NUL"), "{w}");
    // second entry of frame 0 moved to frame 5 before frame 1's entries: out of order
    let w = corrupt_what(open_patched(&path, &b, |b| b[entry0 + 32..entry0 + 40].copy_from_slice(&5u64.to_le_bytes())));
    assert!(w.contains("out of order"), "{w}");
    assert!(GsdReader::open(d.path().join("missing.gsd")).is_err_and(|e| matches!(e, GsdError::Io { .. })));
}

/// Claims no data backs are bounded by the file (issue 17: a frame claiming N =
/// 4,294,967,295 in a 5 kB file made every reader allocate 17 GB and abort): a clean
/// error, at once, not an allocation.
#[test]
fn claimed_counts_beyond_the_file_are_errors_not_allocations() {
    let d = tmp();
    let path = d.path().join("claims.gsd");
    let mut w = GsdWriter::create(&path, "t", "hoomd", (1, 4)).unwrap();
    w.write_chunk("configuration/step", 1, 1, &[0u64]).unwrap();
    w.write_chunk("particles/N", 1, 1, &[u32::MAX]).unwrap();
    w.end_frame().unwrap();
    drop(w);
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size < 6000, "{size}");
    let r = GsdReader::open(&path).unwrap();
    assert_eq!(r.file_size(), size);
    let t = std::time::Instant::now();
    let e = hoomd::read_frame(&r, 0).unwrap_err();
    assert!(matches!(e, GsdError::Schema { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("particles/N = 4294967295") && msg.contains(&format!("{size} bytes")), "{msg}");
    assert!(t.elapsed().as_secs_f64() < 1.0);
    // a frame of defaults the file could hold still reads (the schema's fallback)
    let small = d.path().join("small.gsd");
    let mut w = GsdWriter::create(&small, "t", "hoomd", (1, 4)).unwrap();
    w.write_chunk("particles/N", 1, 1, &[1000u32]).unwrap();
    w.end_frame().unwrap();
    drop(w);
    let f = hoomd::read_frame(&GsdReader::open(&small).unwrap(), 0).unwrap();
    assert_eq!((f.position.len(), f.diameter[999]), (1000, 1.0));
    // a string chunk of N = 2⁶⁴ − 1 rows and M = 0 columns (no bytes, so within the file)
    let strings = d.path().join("strings.gsd");
    let mut w = GsdWriter::create(&strings, "t", "hoomd", (1, 4)).unwrap();
    w.write_strings("particles/types", &["A"]).unwrap();
    w.end_frame().unwrap();
    drop(w);
    let b = std::fs::read(&strings).unwrap();
    let r = open_patched(&strings, &b, |b| {
        b[256 + 8..256 + 16].copy_from_slice(&u64::MAX.to_le_bytes());
        b[256 + 24..256 + 28].copy_from_slice(&0u32.to_le_bytes());
    })
    .unwrap();
    let e = r.read_strings(0, "particles/types").unwrap_err();
    assert!(matches!(e, GsdError::Corrupt { .. }) && e.to_string().contains("rows of 0 columns"), "{e}");
    assert!(hoomd::read_frame(&r, 0).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, .. ProptestConfig::default() })]
    /// Random byte changes and truncation never panic; whatever opens can be read in full.
    #[test]
    fn fuzzed_files_never_panic(
        flips in proptest::collection::vec((0usize..6000, any::<u8>()), 0..8),
        cut in proptest::option::of(0usize..6000),
    ) {
        let d = tmp();
        let (path, mut b) = valid_file(d.path());
        for (pos, val) in flips {
            let n = b.len();
            b[pos % n] = val;
        }
        if let Some(c) = cut {
            b.truncate(c.min(b.len()));
        }
        std::fs::write(&path, &b).unwrap();
        if let Ok(r) = GsdReader::open(&path) {
            for f in 0..r.frame_count() {
                for name in r.chunk_names() {
                    let _ = r.read_bytes(f, name).unwrap();
                }
                let _ = hoomd::read_frame(&r, f);
            }
        }
    }
}

// ---------------------------------------------------------------- hoomd schema

fn colony_frame(i: usize) -> HoomdFrame {
    let n = [2usize, 5, 0, 9, 9, 13][i % 6];
    let th = |k: usize| 0.3 * k as f32 + 0.1 * i as f32;
    HoomdFrame {
        step: 1000 * i as u64,
        box_: [40.0 + i as f32, 30.0, 0.0, 0.0, 0.0, 0.0],
        dimensions: 2,
        types: vec!["rod".into()],
        typeid: vec![0; n],
        position: (0..n).map(|k| [k as f32 * 0.5 - 2.0, (i * k) as f32 * 0.01, 0.0]).collect(),
        orientation: (0..n).map(|k| [(th(k) / 2.0).cos(), 0.0, 0.0, (th(k) / 2.0).sin()]).collect(),
        diameter: vec![0.1; n],
        log_particles: vec![
            ("cell_id".into(), LogArray::U64 { m: 1, data: (0..n as u64).map(|k| k + 100 * i as u64).collect() }),
            ("length".into(), LogArray::F32 { m: 1, data: (0..n).map(|k| 0.5 + 0.01 * k as f32).collect() }),
            ("age".into(), LogArray::F64 { m: 1, data: (0..n).map(|k| k as f64 / 3.0).collect() }),
            ("lineage".into(), LogArray::I64 { m: 2, data: (0..2 * n as i64).map(|k| -k).collect() }),
            ("generation".into(), LogArray::U32 { m: 1, data: (0..n as u32).map(|k| k % 3).collect() }),
        ],
        log_scalars: vec![
            ("colony/area".into(), LogArray::F64 { m: 1, data: vec![1.25 * i as f64] }),
            ("colony/n_divisions".into(), LogArray::U32 { m: 1, data: vec![i as u32] }),
            ("label".into(), LogArray::Text(format!("frame {i}"))),
        ],
    }
}

#[test]
fn hoomd_round_trip_and_schema_rules() {
    let d = tmp();
    let path = d.path().join("h.gsd");
    let mut w = GsdWriter::create(&path, "colony", hoomd::SCHEMA, hoomd::SCHEMA_VERSION).unwrap();
    let frames: Vec<_> = (0..6).map(colony_frame).collect();
    for (i, f) in frames.iter().enumerate() {
        hoomd::write_frame(&mut w, f, i == 0).unwrap();
    }
    let mut extra = colony_frame(6);
    extra.log_scalars.push(("late".into(), LogArray::F64 { m: 1, data: vec![1.0] }));
    assert!(matches!(hoomd::write_frame(&mut w, &extra, false), Err(GsdError::Schema { .. })));
    let mut bad = colony_frame(6);
    bad.diameter.pop();
    assert!(matches!(hoomd::write_frame(&mut w, &bad, false), Err(GsdError::Schema { .. })));
    drop(w);
    let r = GsdReader::open(&path).unwrap();
    assert_eq!(r.frame_count(), 6);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(&hoomd::read_frame(&r, i as u64).unwrap(), f, "frame {i}");
        // entries of a frame are sorted by id
        let ids: Vec<_> = r
            .frame_chunks(i as u64)
            .iter()
            .map(|(n, _)| r.chunk_names().iter().position(|x| x == n).unwrap())
            .collect();
        assert!(ids.windows(2).all(|p| p[0] < p[1]));
    }
    assert!(r.find_chunk(1, "particles/types").is_none() && r.find_chunk(0, "particles/types").is_some());
}

#[test]
fn hoomd_read_frame_falls_back_to_frame0_only_when_allowed() {
    let d = tmp();
    let path = d.path().join("fb.gsd");
    let mut w = GsdWriter::create(&path, "t", "hoomd", (1, 4)).unwrap();
    hoomd::write_frame(&mut w, &colony_frame(1), true).unwrap(); // N = 5
                                                                 // frame 1: N = 5, only step and N; frame 2: N = 3, only step and N
    for n in [5u32, 3] {
        w.write_chunk("configuration/step", 1, 1, &[7u64]).unwrap();
        w.write_chunk("particles/N", 1, 1, &[n]).unwrap();
        w.end_frame().unwrap();
    }
    drop(w);
    let r = GsdReader::open(&path).unwrap();
    let f0 = hoomd::read_frame(&r, 0).unwrap();
    let f1 = hoomd::read_frame(&r, 1).unwrap();
    assert_eq!((f1.position.clone(), f1.box_, f1.types.clone()), (f0.position.clone(), f0.box_, f0.types.clone()));
    assert_eq!(f1.log_particles, f0.log_particles);
    assert_eq!(f1.log_scalars, f0.log_scalars);
    let f2 = hoomd::read_frame(&r, 2).unwrap();
    assert_eq!(f2.position, vec![[0.0; 3]; 3], "N differs: default");
    assert_eq!(f2.orientation, vec![[1.0, 0.0, 0.0, 0.0]; 3]);
    assert_eq!(f2.diameter, vec![1.0; 3]);
    assert!(f2.log_particles.is_empty(), "per-particle logs of another N are not used");
    assert_eq!(f2.log_scalars, f0.log_scalars, "scalar logs fall back to frame 0");
    assert_eq!((f2.box_, f2.dimensions, f2.step), (f0.box_, 2, 7));
}

// ---------------------------------------------------------------- Python gsd interop

fn python() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let py =
        std::env::var_os("COLONY_TEST_PYTHON").map(PathBuf::from).unwrap_or_else(|| root.join(".venv-test/bin/python"));
    assert!(
        py.exists(),
        "Python interpreter {} not found: run scripts/setup-python.sh (or set COLONY_TEST_PYTHON)",
        py.display()
    );
    py
}

fn run_py(args: &[&str]) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/check_gsd.py");
    let out = Command::new(python()).arg(script).args(args).output().expect("running python");
    assert!(
        out.status.success(),
        "check_gsd.py {args:?} failed:\n{}\n{}\nIf gsd/numpy are missing, run scripts/setup-python.sh",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn log_json(v: &LogArray, rows: u64) -> Value {
    let (dtype, data): (&str, Vec<Value>) = match v {
        LogArray::U32 { data, .. } => ("uint32", data.iter().map(|&x| json!(x)).collect()),
        LogArray::U64 { data, .. } => ("uint64", data.iter().map(|&x| json!(x)).collect()),
        LogArray::I64 { data, .. } => ("int64", data.iter().map(|&x| json!(x)).collect()),
        LogArray::F32 { data, .. } => ("float32", data.iter().map(|&x| json!(x as f64)).collect()),
        LogArray::F64 { data, .. } => ("float64", data.iter().map(|&x| json!(x)).collect()),
        LogArray::Text(s) => return json!({"dtype": "str", "shape": [], "data": s}),
        other => panic!("not used in this test: {other:?}"),
    };
    // gsd.fl returns M == 1 chunks as 1-D arrays
    let shape = if v.m() == 1 { json!([rows]) } else { json!([rows, v.m()]) };
    json!({"dtype": dtype, "shape": shape, "data": data})
}

fn frame_json(f: &HoomdFrame) -> Value {
    let flat = |v: Vec<f32>| v.into_iter().map(|x| x as f64).collect::<Vec<_>>();
    let mut logs = serde_json::Map::new();
    for (k, v) in &f.log_particles {
        logs.insert(format!("particles/{k}"), log_json(v, f.n() as u64));
    }
    for (k, v) in &f.log_scalars {
        logs.insert(k.clone(), log_json(v, v.rows()));
    }
    json!({
        "step": f.step, "box": flat(f.box_.to_vec()), "dimensions": f.dimensions, "types": f.types,
        "typeid": f.typeid, "position": flat(f.position.iter().flatten().copied().collect()),
        "orientation": flat(f.orientation.iter().flatten().copied().collect()),
        "diameter": flat(f.diameter.clone()), "logs": logs,
    })
}

#[test]
fn python_gsd_reads_our_hoomd_files() {
    let d = tmp();
    let path = d.path().join("ours.gsd");
    let mut w = GsdWriter::create(&path, "colony", hoomd::SCHEMA, hoomd::SCHEMA_VERSION).unwrap();
    // 7 frames, truncate to 4, resume and write 3 more (different data): exercises the repair path
    for i in 0..7 {
        hoomd::write_frame(&mut w, &colony_frame(i), i == 0).unwrap();
    }
    drop(w);
    truncate_frames(&path, 4).unwrap();
    let mut w = GsdWriter::open_append(&path).unwrap();
    let mut frames: Vec<HoomdFrame> = (0..4).map(colony_frame).collect();
    for i in 4..7 {
        let mut f = colony_frame(i + 10);
        f.step = 1000 * i as u64 + 1;
        hoomd::write_frame(&mut w, &f, false).unwrap();
        frames.push(f);
    }
    drop(w);
    let r = GsdReader::open(&path).unwrap();
    let names: Vec<&str> = r.chunk_names();
    let expected = json!({
        "application": "colony", "schema_version": [1, 4], "chunk_names": names,
        "frames": frames.iter().map(frame_json).collect::<Vec<_>>(),
    });
    let exp_path = d.path().join("expected.json");
    std::fs::write(&exp_path, serde_json::to_string(&expected).unwrap()).unwrap();
    run_py(&["check", path.to_str().unwrap(), exp_path.to_str().unwrap()]);
}

#[test]
fn we_read_files_written_by_python_gsd() {
    let d = tmp();
    let path = d.path().join("theirs.gsd");
    let exp_path = d.path().join("theirs.json");
    run_py(&["write", path.to_str().unwrap(), exp_path.to_str().unwrap()]);
    let exp: Value = serde_json::from_str(&std::fs::read_to_string(&exp_path).unwrap()).unwrap();
    let r = GsdReader::open(&path).unwrap();
    let frames = exp["frames"].as_array().unwrap();
    assert_eq!(r.frame_count(), frames.len() as u64);
    assert!(r.find_chunk(1, "particles/position").is_none(), "gsd.hoomd omitted it (equal to frame 0)");
    let f32s = |v: &Value| v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap() as f32).collect::<Vec<_>>();
    for (i, e) in frames.iter().enumerate() {
        let f = hoomd::read_frame(&r, i as u64).unwrap();
        assert_eq!(f.step, e["step"].as_u64().unwrap());
        assert_eq!(f.box_.to_vec(), f32s(&e["box"]));
        assert_eq!(f.dimensions, 2);
        assert_eq!(f.types, vec!["rod", "B"]);
        let typeid: Vec<u32> = e["typeid"].as_array().unwrap().iter().map(|x| x.as_u64().unwrap() as u32).collect();
        assert_eq!(f.typeid, typeid, "frame {i}");
        assert_eq!(f.position.iter().flatten().copied().collect::<Vec<_>>(), f32s(&e["position"]), "frame {i}");
        assert_eq!(f.orientation.iter().flatten().copied().collect::<Vec<_>>(), f32s(&e["orientation"]));
        assert_eq!(f.diameter, f32s(&e["diameter"]));
        let logs = e["logs"].as_object().unwrap();
        let got: std::collections::BTreeMap<String, &LogArray> = f
            .log_particles
            .iter()
            .map(|(k, v)| (format!("particles/{k}"), v))
            .chain(f.log_scalars.iter().map(|(k, v)| (k.clone(), v)))
            .collect();
        assert_eq!(got.len(), logs.len(), "frame {i} logs {:?}", got.keys());
        for (k, le) in logs {
            let data = &le["data"];
            let nums = || data.as_array().unwrap();
            match (le["dtype"].as_str().unwrap(), got[k]) {
                ("float64", LogArray::F64 { data: d, .. }) => {
                    assert_eq!(*d, nums().iter().map(|x| x.as_f64().unwrap()).collect::<Vec<_>>())
                }
                ("uint64", LogArray::U64 { data: d, .. }) => {
                    assert_eq!(*d, nums().iter().map(|x| x.as_u64().unwrap()).collect::<Vec<_>>())
                }
                ("int64", LogArray::I64 { m: 2, data: d }) => {
                    assert_eq!(*d, nums().iter().map(|x| x.as_i64().unwrap()).collect::<Vec<_>>())
                }
                ("int32", LogArray::I32 { data: d, .. }) => {
                    assert_eq!(*d, nums().iter().map(|x| x.as_i64().unwrap() as i32).collect::<Vec<_>>())
                }
                ("str", LogArray::Text(s)) => assert_eq!(s, data.as_str().unwrap()),
                (t, v) => panic!("frame {i} log {k}: expected {t}, got {v:?}"),
            }
        }
    }
}

#[test]
fn truncated_and_continued_files_equal_uninterrupted_ones_byte_for_byte() {
    let d = tmp();
    // frame i: a step, a variable-size chunk, empty chunks, and names first used late (namelist and
    // index both grow several times)
    let frame = |w: &mut GsdWriter, i: u64| {
        w.write_chunk("configuration/step", 1, 1, &[i]).unwrap();
        let n = 1 + (i * 7919) % 13;
        w.write_chunk("particles/position", n, 3, &vec![i as f32; 3 * n as usize]).unwrap();
        w.write_chunk("log/empty_a", 0, 1, &[] as &[u32]).unwrap();
        w.write_chunk(&format!("log/late_{}", i / 3), 0, 2, &[] as &[f64]).unwrap();
        w.write_chunk(&format!("log/{}_{}", "x".repeat(40), i / 4), 1, 1, &[i as u8]).unwrap();
        w.write_chars("log/text", &format!("frame {i}")).unwrap();
        w.end_frame().unwrap();
    };
    let whole = d.path().join("whole.gsd");
    let mut w = GsdWriter::create(&whole, "colony test", "hoomd", (1, 4)).unwrap();
    (0..60).for_each(|i| frame(&mut w, i));
    drop(w);
    let want = std::fs::read(&whole).unwrap();
    let path = d.path().join("resumed.gsd");
    for keep in [0u64, 1, 2, 9, 21, 22, 40, 59, 60] {
        let mut w = GsdWriter::create(&path, "colony test", "hoomd", (1, 4)).unwrap();
        (0..keep + 5).for_each(|i| frame(&mut w, i));
        // killed mid-frame: data appended, never indexed
        w.write_chunk("configuration/step", 1, 1, &[99u64]).unwrap();
        w.write_chunk("log/never_committed", 3000, 1, &vec![7u8; 3000]).unwrap();
        drop(w);
        use std::io::Write;
        std::fs::OpenOptions::new().append(true).open(&path).unwrap().write_all(&[0xAB; 999]).unwrap();
        let mut w = GsdWriter::open_truncated(&path, keep).unwrap();
        assert_eq!(w.frame_count(), keep);
        (keep..60).for_each(|i| frame(&mut w, i));
        drop(w);
        assert!(std::fs::read(&path).unwrap() == want, "keep {keep}: bytes differ from the uninterrupted file");
        // and truncate_frames leaves the uninterrupted file's prefix
        let mut w = GsdWriter::create(&path, "colony test", "hoomd", (1, 4)).unwrap();
        (0..keep).for_each(|i| frame(&mut w, i));
        drop(w);
        let prefix = std::fs::read(&path).unwrap();
        std::fs::copy(&whole, &path).unwrap();
        assert_eq!(truncate_frames(&path, keep).unwrap(), keep);
        assert!(std::fs::read(&path).unwrap() == prefix, "keep {keep}: truncate_frames");
        assert!(!d.path().join(".resumed.gsd.rebuild").exists());
    }
}
