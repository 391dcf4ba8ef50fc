//! 8-bit sRGB colours with straight (non-premultiplied) alpha.

/// An sRGB colour with straight alpha, 8 bits per channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Color {
    pub r: u8,
    pub g: u8,
    pub b: u8,
    pub a: u8,
}

impl Color {
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    pub const TRANSPARENT: Color = Color { r: 0, g: 0, b: 0, a: 0 };
    /// Light grey used for grids and frames of insets.
    pub const GREY: Color = Color::rgb(128, 128, 128);

    /// Opaque colour from 8-bit channels.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b, a: 255 }
    }

    /// Colour from 8-bit channels and alpha.
    pub const fn rgba(r: u8, g: u8, b: u8, a: u8) -> Color {
        Color { r, g, b, a }
    }

    /// Opaque colour from components in [0, 1] (clamped), rounded to the nearest 8-bit value.
    ///
    /// # Example
    /// ```
    /// use colony_render::Color;
    /// assert_eq!(Color::from_unit(1.0, 0.5, 0.0), Color::rgb(255, 128, 0));
    /// ```
    pub fn from_unit(r: f32, g: f32, b: f32) -> Color {
        let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
        Color::rgb(q(r), q(g), q(b))
    }

    /// The same colour with alpha replaced by `alpha` in [0, 1].
    pub fn with_alpha(self, alpha: f32) -> Color {
        Color { a: (alpha.clamp(0.0, 1.0) * 255.0).round() as u8, ..self }
    }

    /// `#rrggbb` (alpha is written separately as an SVG opacity).
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }

    /// Alpha as a fraction in [0, 1].
    pub fn alpha_f32(self) -> f32 {
        self.a as f32 / 255.0
    }
}

/// A small qualitative palette for line plots: the "tab10"-like colours of
/// matplotlib's default cycle (Tableau 10), chosen to be distinguishable.
pub const PALETTE: [Color; 8] = [
    Color::rgb(31, 119, 180),
    Color::rgb(255, 127, 14),
    Color::rgb(44, 160, 44),
    Color::rgb(214, 39, 40),
    Color::rgb(148, 103, 189),
    Color::rgb(140, 86, 75),
    Color::rgb(227, 119, 194),
    Color::rgb(127, 127, 127),
];

/// Colour number `i` of [`PALETTE`], cycling.
pub fn palette(i: usize) -> Color {
    PALETTE[i % PALETTE.len()]
}

/// Two-allele colours of Fig. 6 of the study: blue and yellow.
pub const ALLELE_BLUE: Color = Color::rgb(40, 90, 200);
pub const ALLELE_YELLOW: Color = Color::rgb(240, 200, 30);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_and_unit_conversion() {
        assert_eq!(Color::rgb(1, 171, 255).hex(), "#01abff");
        assert_eq!(Color::from_unit(-1.0, 2.0, 0.2), Color::rgb(0, 255, 51));
        assert_eq!(Color::BLACK.with_alpha(0.5).a, 128);
        assert_eq!(palette(9), PALETTE[1]);
    }
}
