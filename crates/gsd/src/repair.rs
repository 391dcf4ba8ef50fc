//! Cleaning up in place after a killed writer, for `GsdWriter::open_append` (docs/GSD.md, "Resuming").

use crate::error::{GsdError, Result};
use crate::io::RawFile;
use crate::layout::{encode_names, split_version, ENTRY_SIZE, HEADER_SIZE, NAME_UNIT};
use crate::reader::{parse, Parsed};

/// One relocatable block (index or namelist) and its new content.
struct Block {
    is_index: bool,
    cur: u64,
    content: Vec<u8>,
}

impl Block {
    fn len(&self) -> u64 {
        self.content.len() as u64
    }
}

fn overlaps(a: u64, alen: u64, b: u64, blen: u64) -> bool {
    a < b + blen && b < a + alen
}

/// Write `content` at `at` unless the file already holds exactly those bytes there.
fn write_if_changed(raw: &mut RawFile, at: u64, content: &[u8], file_size: u64) -> Result<bool> {
    if at + content.len() as u64 <= file_size {
        let mut cur = vec![0u8; content.len()];
        raw.pread(at, &mut cur)?;
        if cur == content {
            return Ok(false);
        }
    }
    raw.pwrite(at, content)?;
    Ok(true)
}

/// Keep frames `< keep`; rewrite index and namelist; move them down to the end of the kept data
/// if they lie beyond it; truncate. Each step leaves a valid file (see docs/GSD.md).
pub(crate) fn repair(raw: &mut RawFile, keep: u64) -> Result<()> {
    let p: Parsed = parse(&raw.file, &raw.path)?;
    if p.v1 {
        let (major, minor) = split_version(p.header.gsd_version);
        return Err(GsdError::UnsupportedVersion {
            path: raw.path.clone(),
            major,
            minor,
            expected: "appending and truncating need file layer 2.x",
        });
    }
    let kept: Vec<_> = p.entries.iter().copied().filter(|e| e.frame < keep).collect();
    let n_names = kept.iter().map(|e| e.id as usize + 1).max().unwrap_or(0);
    let data_end = kept.iter().map(Parsed::data_end).max().unwrap_or(0).max(HEADER_SIZE);

    let mut index = vec![0u8; (p.header.index_allocated_entries * ENTRY_SIZE) as usize];
    for (slot, e) in index.chunks_exact_mut(ENTRY_SIZE as usize).zip(&kept) {
        slot.copy_from_slice(&e.encode());
    }
    let mut names = encode_names(&p.names[..n_names]);
    names.resize((p.header.namelist_allocated_entries * NAME_UNIT) as usize, 0);
    let mut blocks = [
        Block { is_index: true, cur: p.header.index_location, content: index },
        Block { is_index: false, cur: p.header.namelist_location, content: names },
    ];

    // Commit point of the truncation: the live index loses the dropped entries in place.
    let mut changed = false;
    for b in &blocks {
        changed |= write_if_changed(raw, b.cur, &b.content, p.file_size)?;
    }
    if changed {
        raw.sync()?;
    }

    // Blocks ending after the kept data move down to it, in their current order.
    let mut high: Vec<usize> = (0..2).filter(|&i| blocks[i].cur + blocks[i].len() > data_end).collect();
    high.sort_by_key(|&i| blocks[i].cur);
    let mut targets = [0u64; 2];
    let mut end = data_end;
    for &i in &high {
        targets[i] = end;
        end += blocks[i].len();
    }
    let mut header = p.header.clone();
    let set_loc = |header: &mut crate::layout::Header, b: &Block, at: u64| {
        if b.is_index {
            header.index_location = at;
        } else {
            header.namelist_location = at;
        }
    };
    if high.iter().any(|&i| targets[i] != blocks[i].cur) {
        let clash = high.iter().any(|&a| {
            high.iter().any(|&b| {
                !(a == b && targets[a] == blocks[a].cur)
                    && overlaps(targets[a], blocks[a].len(), blocks[b].cur, blocks[b].len())
            })
        });
        if clash {
            // Stage copies past everything so the final copies cannot overwrite live blocks.
            let mut at = p.file_size.max(end);
            for &i in &high {
                raw.pwrite(at, &blocks[i].content)?;
                set_loc(&mut header, &blocks[i], at);
                blocks[i].cur = at;
                at += blocks[i].len();
            }
            raw.sync()?;
            raw.pwrite(0, &header.encode())?;
            raw.sync()?;
        }
        for &i in &high {
            raw.pwrite(targets[i], &blocks[i].content)?;
            set_loc(&mut header, &blocks[i], targets[i]);
        }
        raw.sync()?;
        raw.pwrite(0, &header.encode())?;
        raw.sync()?;
    }
    if raw.len()? != end {
        raw.set_len(end)?;
        raw.sync()?;
    }
    // Stale copies of moved blocks below the cut may still hold entries or names of dropped
    // frames: zero every byte that nothing references any more.
    let mut used: Vec<(u64, u64)> = kept.iter().map(|e| (e.location as u64, Parsed::data_end(e))).collect();
    used.push((0, HEADER_SIZE));
    used.push((header.index_location, header.index_location + header.index_allocated_entries * ENTRY_SIZE));
    used.push((header.namelist_location, header.namelist_location + header.namelist_allocated_entries * NAME_UNIT));
    used.sort_unstable();
    let mut pos = 0;
    let mut zeroed = false;
    for (start, stop) in used.into_iter().chain([(end, end)]) {
        if start > pos {
            let mut gap = vec![0u8; (start - pos) as usize];
            raw.pread(pos, &mut gap)?;
            if gap.iter().any(|&c| c != 0) {
                gap.fill(0);
                raw.pwrite(pos, &gap)?;
                zeroed = true;
            }
        }
        pos = pos.max(stop);
    }
    if zeroed {
        raw.sync()?;
    }
    Ok(())
}
