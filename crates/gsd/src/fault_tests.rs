//! Crash injection: the writer, `open_append` and `truncate_frames` are interrupted at every
//! write/sync/truncate (optionally tearing the write to a prefix); the file must then show
//! exactly the committed frames, intact, and resume correctly.

use std::path::Path;

use crate::io::{Fault, RawFile};
use crate::repair::repair;
use crate::{GsdReader, GsdWriter, Result};

const FRAMES: u64 = 14;
/// Fast syncs, no crash.
const NO_FAULT: Fault = Fault { ops_left: u64::MAX, tear: false };

/// Deterministic content of frame `i`: a step, a position array whose N varies (0 included),
/// and a new long log name every third frame so the 64-byte namelist must grow.
fn frame_chunks(i: u64) -> Vec<(String, Vec<f64>)> {
    let n = (i * 7 + 3) % 6;
    let mut v = vec![
        ("configuration/step".to_string(), vec![i as f64 * 10.0]),
        ("particles/position".to_string(), (0..n * 3).map(|k| i as f64 + k as f64 * 0.25).collect()),
    ];
    for j in 0..=i / 3 {
        v.push((format!("log/quantity_with_a_long_name_{j}"), vec![j as f64 - i as f64]));
    }
    v
}

fn write_frame(w: &mut GsdWriter, i: u64) -> Result<()> {
    for (name, vals) in frame_chunks(i) {
        let m = if name == "particles/position" { 3 } else { 1 };
        w.write_chunk(&name, vals.len() as u64 / m, m as u32, &vals)?;
    }
    w.end_frame()
}

fn check_frames(path: &Path, count: u64) {
    let r = GsdReader::open(path).unwrap_or_else(|e| panic!("reopen failed: {e}"));
    assert_eq!(r.frame_count(), count);
    for i in 0..count {
        let want = frame_chunks(i);
        assert_eq!(r.frame_chunks(i).len(), want.len(), "frame {i} chunk count");
        for (name, vals) in want {
            assert_eq!(r.read_chunk::<f64>(i, &name).unwrap(), Some(vals), "frame {i} {name}");
        }
    }
    // every listed name is used by some committed chunk (no leftovers from a crash)
    for name in r.chunk_names() {
        assert!((0..count).any(|i| r.find_chunk(i, name).is_some()), "{name}");
    }
}

fn new_writer(path: &Path) -> GsdWriter {
    // index of 4 entries and a 64-byte namelist: both must grow during FRAMES frames
    let mut w = GsdWriter::create_with_layout(path, "fault", "test", (0, 1), 4, 64).unwrap();
    w.raw_mut().skip_sync = true;
    w
}

/// Crash the writer after `ops` operations; returns (frames committed by `end_frame`, crashed?).
fn crashed_run(path: &Path, ops: u64, tear: bool) -> (u64, bool) {
    let mut w = new_writer(path);
    w.raw_mut().fault = Some(Fault { ops_left: ops, tear });
    for i in 0..FRAMES {
        if write_frame(&mut w, i).is_err() {
            assert!(matches!(write_frame(&mut w, i), Err(crate::GsdError::Poisoned { .. })));
            return (i, true);
        }
    }
    (FRAMES, false)
}

fn resume_and_finish(path: &Path) {
    let mut w = GsdWriter::open_append_with_fault(path, NO_FAULT).unwrap();
    let start = w.frame_count();
    for i in start..FRAMES {
        write_frame(&mut w, i).unwrap();
    }
    drop(w);
    check_frames(path, FRAMES);
}

#[test]
fn writer_crash_at_every_operation_keeps_committed_frames() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("crash.gsd");
    for tear in [false, true] {
        let mut ops = 0;
        loop {
            let (ok, crashed) = crashed_run(&path, ops, tear);
            if !crashed {
                check_frames(&path, FRAMES);
                assert!(ops > FRAMES * 8, "the scenario exercised {ops} operations");
                break;
            }
            // Crashing at the final sync of end_frame happens after the commit point.
            let seen = GsdReader::open(&path).unwrap().frame_count();
            assert!(seen == ok || seen == ok + 1, "ops {ops}: committed {ok}, reader sees {seen}");
            check_frames(&path, seen);
            resume_and_finish(&path);
            ops += 1;
        }
    }
}

/// Operations a full scenario performs after `create`.
fn total_ops(path: &Path) -> u64 {
    let mut w = new_writer(path);
    w.raw_mut().fault = Some(NO_FAULT);
    for i in 0..FRAMES {
        write_frame(&mut w, i).unwrap();
    }
    u64::MAX - w.raw_mut().fault.unwrap().ops_left
}

#[test]
fn open_append_repair_survives_its_own_crash() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("crash2.gsd");
    // crashed writer states at several points, then a crash inside the repair at every op
    let total = total_ops(&path);
    for first in (5..total).step_by(7) {
        let mut repair_ops = 0;
        loop {
            let (ok, crashed) = crashed_run(&path, first, true);
            assert!(crashed);
            let seen = GsdReader::open(&path).unwrap().frame_count();
            assert!(seen == ok || seen == ok + 1);
            let r = GsdWriter::open_append_with_fault(&path, Fault { ops_left: repair_ops, tear: true });
            check_frames(&path, seen);
            if r.is_ok() {
                drop(r);
                resume_and_finish(&path);
                break;
            }
            resume_and_finish(&path);
            repair_ops += 1;
        }
    }
}

#[test]
fn truncate_frames_crash_at_every_operation() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("trunc.gsd");
    for keep in [0, 1, 3, 9, 13] {
        for tear in [false, true] {
            let mut ops = 0;
            loop {
                let mut w = new_writer(&path);
                for i in 0..FRAMES {
                    write_frame(&mut w, i).unwrap();
                }
                drop(w);
                let file = std::fs::OpenOptions::new().read(true).write(true).open(&path).unwrap();
                let mut raw = RawFile::new(file, &path);
                raw.skip_sync = true;
                raw.fault = Some(Fault { ops_left: ops, tear });
                let res = repair(&mut raw, keep);
                drop(raw);
                let seen = GsdReader::open(&path).unwrap().frame_count();
                if res.is_ok() {
                    check_frames(&path, keep);
                    break;
                }
                assert!(seen == keep || seen == FRAMES, "keep {keep} ops {ops}: sees {seen}");
                check_frames(&path, seen);
                ops += 1;
            }
        }
    }
}
