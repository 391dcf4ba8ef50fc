//! Colonies of rods drawn as spherocylinders.

use crate::colormap::{orientation_color, ColorMap};
use crate::drawing::{Capsules, Drawing};
use crate::geom::{pt, Point, Rect};
use crate::{Color, RenderError};

/// One rod in world units (l0): centre (x, y), orientation θ (radians from +x,
/// counter-clockwise), tip-to-tip length (caps included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RodShape {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub length: f64,
}

impl RodShape {
    /// Axis end points: centre ± ½ (length − d) (cos θ, sin θ); a rod shorter than its
    /// diameter degenerates to a disc.
    pub fn axis(&self, diameter: f64) -> (Point, Point) {
        let h = 0.5 * (self.length - diameter).max(0.0);
        let (s, c) = self.theta.sin_cos();
        (pt(self.x - h * c, self.y - h * s), pt(self.x + h * c, self.y + h * s))
    }
}

/// How rods are coloured.
#[derive(Debug, Clone, PartialEq)]
pub enum RodColors<'a> {
    /// All rods one colour.
    Uniform(Color),
    /// One colour per rod (e.g. allele, or τ_i through a [`crate::ScalarMap`]).
    PerRod(&'a [Color]),
    /// By nematic orientation θ mod π through a cyclic map.
    Orientation(ColorMap),
}

/// Rod outline drawn inside the rod's boundary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outline {
    /// None.
    None,
    /// Dark translucent outline when rods are at least 4 px wide, width 8 % of the diameter.
    Auto,
    /// Given colour and width in pixels.
    Fixed(Color, f64),
}

/// Equal-scale map from world coordinates (y up) to drawing pixels (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// World point shown at the pixel `center`.
    pub world_center: Point,
    /// Pixel position of `world_center`.
    pub center: Point,
    /// Pixels per world unit (l0).
    pub scale: f64,
}

impl View {
    /// Largest equal-scale view showing `world` (x0..x1, y0..y1 in l0) centred in `target`.
    pub fn fit(world: Rect, target: Rect) -> Result<View, RenderError> {
        let (w, h) = (world.width(), world.height());
        if !(w > 0.0 && h > 0.0 && w.is_finite() && h.is_finite()) {
            return Err(RenderError::InvalidArgument {
                what: "view world rectangle",
                why: format!("{w} × {h} is empty or not finite"),
            });
        }
        let scale = (target.width() / w).min(target.height() / h);
        Ok(View { world_center: world.center(), center: target.center(), scale })
    }

    /// Pixel position of a world point.
    pub fn to_px(&self, p: Point) -> Point {
        pt(
            self.center.x + (p.x - self.world_center.x) * self.scale,
            self.center.y - (p.y - self.world_center.y) * self.scale,
        )
    }
}

/// Bounding box of the rods (world units), including their caps.
pub fn colony_bounds(rods: &[RodShape], diameter: f64) -> Option<Rect> {
    let mut b: Option<Rect> = None;
    for r in rods {
        let (a, e) = r.axis(diameter);
        let q = Rect::new(a.x, a.y, e.x, e.y).inset(-0.5 * diameter, -0.5 * diameter, -0.5 * diameter, -0.5 * diameter);
        b = Some(match b {
            None => q,
            Some(o) => Rect::new(o.x0.min(q.x0), o.y0.min(q.y0), o.x1.max(q.x1), o.y1.max(q.y1)),
        });
    }
    b
}

/// Draw rods as anti-aliased spherocylinders of `diameter` (world units) with an automatic
/// outline. See [`draw_colony_styled`].
pub fn draw_colony(
    d: &mut Drawing,
    rods: &[RodShape],
    diameter: f64,
    colors: &RodColors,
    view: &View,
) -> Result<(), RenderError> {
    draw_colony_styled(d, rods, diameter, colors, view, Outline::Auto)
}

/// Draw rods as spherocylinders: each is the set of points within d/2 of its axis
/// (a rectangle of length l − d with semicircular caps, tip to tip l).
///
/// Errors: a non-positive or non-finite diameter, or `PerRod` colours whose count differs
/// from the number of rods.
pub fn draw_colony_styled(
    d: &mut Drawing,
    rods: &[RodShape],
    diameter: f64,
    colors: &RodColors,
    view: &View,
    outline: Outline,
) -> Result<(), RenderError> {
    if !(diameter.is_finite() && diameter > 0.0) {
        return Err(RenderError::InvalidArgument { what: "rod diameter", why: format!("{diameter} is not positive") });
    }
    let cols: Vec<Color> = match colors {
        RodColors::Uniform(c) => vec![*c],
        RodColors::PerRod(c) => {
            if c.len() != rods.len() {
                return Err(RenderError::LengthMismatch { what: "rod colours", expected: rods.len(), got: c.len() });
            }
            c.to_vec()
        }
        RodColors::Orientation(m) => rods.iter().map(|r| orientation_color(*m, r.theta)).collect(),
    };
    let axes = rods
        .iter()
        .map(|r| {
            let (a, b) = r.axis(diameter);
            let (pa, pb) = (view.to_px(a), view.to_px(b));
            [pa.x as f32, pa.y as f32, pb.x as f32, pb.y as f32]
        })
        .collect();
    let radius_px = 0.5 * diameter * view.scale;
    let outline = match outline {
        Outline::None => None,
        Outline::Auto if 2.0 * radius_px >= 4.0 => {
            Some((Color::rgba(0, 0, 0, 110), (0.16 * radius_px).clamp(0.75, 2.0) as f32))
        }
        Outline::Auto => None,
        Outline::Fixed(c, w) => Some((c, w as f32)),
    };
    d.capsules(Capsules { axes, radius: radius_px as f32, colors: cols, outline })
}
