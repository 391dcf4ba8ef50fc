//! Multi-panel layout helpers.

use crate::drawing::{Drawing, HAlign, TextStyle, VAlign};
use crate::geom::{pt, Rect};

/// Split `outer` into `rows` × `cols` equal cells separated by `gap` pixels, in reading
/// order (row by row, top to bottom).
pub fn grid(outer: Rect, rows: usize, cols: usize, gap: f64) -> Vec<Rect> {
    let (rows, cols) = (rows.max(1), cols.max(1));
    let w = (outer.width() - gap * (cols - 1) as f64) / cols as f64;
    let h = (outer.height() - gap * (rows - 1) as f64) / rows as f64;
    (0..rows)
        .flat_map(|r| (0..cols).map(move |c| (r, c)))
        .map(|(r, c)| {
            Rect::xywh(outer.x0 + c as f64 * (w + gap), outer.y0 + r as f64 * (h + gap), w.max(0.0), h.max(0.0))
        })
        .collect()
}

/// Panel letter such as "(a)" at the top-left corner of a panel cell, 12 pt.
pub fn panel_label(d: &mut Drawing, cell: Rect, label: &str) {
    let size = d.pt(12.0);
    d.text(pt(cell.x0 + d.pt(2.0), cell.y0 + d.pt(2.0)), label, TextStyle::new(size).align(HAlign::Left, VAlign::Top));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_cells_tile_the_area() {
        let cells = grid(Rect::new(0.0, 0.0, 100.0, 50.0), 2, 3, 5.0);
        assert_eq!(cells.len(), 6);
        assert_eq!(cells[0], Rect::xywh(0.0, 0.0, 30.0, 22.5));
        assert_eq!(cells[5], Rect::xywh(70.0, 27.5, 30.0, 22.5));
    }
}
