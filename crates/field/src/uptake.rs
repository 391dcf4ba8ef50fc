/// The uptake law: the nutrient a unit area takes up per unit time, u = q(x)·f(c), with q ≥ 0 the local
/// capacity (cells' area density × their maximal rate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Uptake {
    /// f(c) = c: first order (the Monod law far below saturation, q standing for q_max/K)
    Linear,
    /// f(c) = c/(K + c): Monod (Michaelis–Menten) with half-saturation concentration K
    Monod { half_saturation: f64 },
}

impl Uptake {
    /// f(c) and f'(c) for c ≥ 0.
    #[inline]
    pub fn rate(&self, c: f64) -> (f64, f64) {
        match *self {
            Uptake::Linear => (c, 1.0),
            Uptake::Monod { half_saturation: k } => (c / (k + c), k / ((k + c) * (k + c))),
        }
    }
}
