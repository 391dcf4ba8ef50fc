//! The active set (sleeping cells) of the implicit integrator: `[active_set]`, each cell's
//! sleep state and the rules that put it to sleep and wake it (docs/MODEL.md, "Active set
//! (sleeping cells)"). In a nutrient-limited colony only a rim layer grows and the jammed
//! interior hardly moves; a cell at rest long enough is frozen (a fixed body, like a wall,
//! for the cells that touch it) and the implicit solve covers only the awake cells and the
//! sleeping cells next to them, so its cost follows the growing layer rather than N.
//!
//! The rules, every speed the largest speed of a point of the cell's backbone:
//! - **falls asleep** after `steps` consecutive steps in which its motion speed
//!   |v| + |ω|·l/2 plus its growth speed g·f/2 (each tip's speed from growth) stayed below
//!   `speed`;
//! - **asleep**: position and orientation frozen, velocity 0; it keeps growing (its length is
//!   the model's, the growth stage grows it as any cell);
//! - **wakes** when (a) its growth speed g·f/2 reaches `speed` (the nutrient came back),
//!   (b) it has grown by more than `growth`·d0 since it fell asleep (a frozen cell's growth
//!   presses into its neighbours unrelaxed: this bounds that overlap error by growth·d0/2 per
//!   tip), (c) it is next to the awake cells and the force on it at the end of the step would
//!   move it, released alone for one step, faster than `speed` (δq = A_ii⁻¹·F_i, A_ii its own
//!   block of the Newton matrix: a new or deeper contact, a wall), (d) it touches an awake
//!   cell whose motion speed is at least `speed` (rapier's rule: a touching body moved), or
//!   (e) any cell was removed in the step (every cell wakes: conservative).
//!
//! Daughters are born awake. Everything is decided from the state, cell by cell in index
//! order, so it is deterministic and the same for any thread count.

use crate::colony::Colony;
pub use crate::sleep::Sleep;
use crate::strain::StrainError;
use serde::{Deserialize, Serialize};

/// The `[active_set]` table. Present: the implicit integrator lets cells at rest sleep.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActiveSet {
    /// the speed below which a cell is at rest (l0 per l0/g, i.e. in units of the mean
    /// growth rate g·l0; a free cell's tips move at g/2 ≈ 0.5)
    pub speed: f64,
    /// consecutive steps at rest before a cell falls asleep
    pub steps: u64,
    /// the most a sleeping cell grows before it wakes, in d0
    pub growth: f64,
}

impl Default for ActiveSet {
    fn default() -> ActiveSet {
        ActiveSet { speed: 0.01, steps: 10, growth: 0.01 }
    }
}

/// The keys of `[active_set]`, for `--help`: (name, unit, help).
pub const ACTIVE_SET_FIELDS: &[(&str, &str, &str)] = &[
    ("speed", "g·l0", "a cell whose backbone moves (|v| + |ω|·l/2 + its growth speed g·f/2) slower than this is at rest. Range > 0. Default 0.01"),
    ("steps", "steps", "a cell at rest this many consecutive steps falls asleep (frozen, a fixed body for its neighbours). Range [1, 4294967295]. Default 10"),
    ("growth", "d0", "a sleeping cell wakes once it has grown by this much since it fell asleep. Range (0, 1]. Default 0.01"),
];

fn invalid(field: impl Into<String>, value: impl std::fmt::Display, expected: impl Into<String>) -> StrainError {
    StrainError::Invalid { field: field.into(), value: value.to_string(), expected: expected.into() }
}

/// Parse `[active_set]` (every key optional, defaulted), naming `active_set.key` in errors;
/// ranges are [`validate`]'s.
pub fn from_toml(value: &toml::Value) -> Result<ActiveSet, StrainError> {
    let toml::Value::Table(t) = value else { return Err(invalid("active_set", value, "a table")) };
    let mut a = ActiveSet::default();
    for (key, v) in t {
        let field = format!("active_set.{key}");
        match (key.as_str(), v) {
            ("speed", toml::Value::Float(x)) => a.speed = *x,
            ("speed", toml::Value::Integer(i)) => a.speed = *i as f64,
            ("growth", toml::Value::Float(x)) => a.growth = *x,
            ("growth", toml::Value::Integer(i)) => a.growth = *i as f64,
            ("steps", toml::Value::Integer(i)) if *i >= 1 && *i <= u32::MAX as i64 => a.steps = *i as u64,
            ("steps", _) => return Err(invalid(field, v, "an integer in [1, 4294967295]")),
            ("speed" | "growth", _) => return Err(invalid(field, v, "a number")),
            _ => {
                let keys: Vec<&str> = ACTIVE_SET_FIELDS.iter().map(|f| f.0).collect();
                return Err(invalid(field, "(unknown key)", format!("one of: {}", keys.join(", "))));
            }
        }
    }
    Ok(a)
}

/// speed finite > 0, steps in [1, u32::MAX], growth in (0, 1].
pub fn validate(a: &ActiveSet) -> Result<(), StrainError> {
    if !(a.speed.is_finite() && a.speed > 0.0) {
        return Err(invalid("active_set.speed", a.speed, "a finite number > 0"));
    }
    if !(1..=u32::MAX as u64).contains(&a.steps) {
        return Err(invalid("active_set.steps", a.steps, "an integer in [1, 4294967295]"));
    }
    if !(a.growth.is_finite() && a.growth > 0.0 && a.growth <= 1.0) {
        return Err(invalid("active_set.growth", a.growth, "a number in (0, 1]"));
    }
    Ok(())
}

/// The largest speed of a backbone point of a rod of length l moving at (vx, vy, ω).
#[inline]
pub fn motion_speed(vx: f64, vy: f64, omega: f64, length: f64) -> f64 {
    (vx * vx + vy * vy).sqrt() + 0.5 * omega.abs() * length
}

/// The speed of each tip from growth alone: (dl/dt)/2 = g·f/2.
#[inline]
pub fn growth_speed(c: &Colony, i: usize) -> f64 {
    0.5 * c.growth_rate[i] * c.growth_factor[i]
}

/// Whether any live cell is asleep.
pub fn any_asleep(c: &Colony, a: &ActiveSet) -> bool {
    c.sleep.iter().any(|s| s.asleep(a.steps))
}

/// How many live cells are awake (not asleep).
pub fn awake_count(c: &Colony, a: &ActiveSet) -> usize {
    c.sleep.iter().filter(|s| !s.asleep(a.steps)).count()
}

/// Wake every cell (rule (e): after a removal).
pub fn wake_all(c: &mut Colony) {
    for s in &mut c.sleep {
        *s = Sleep::default();
    }
}

/// After a step (velocities of the step in the colony): count each awake cell's steps at rest
/// and put it to sleep at `steps` (velocity set to 0: it is frozen from the next step on);
/// wake each sleeping cell by rules (a), (b), and (c)/(d) where `woken[i]` (empty: none).
pub fn update(c: &mut Colony, a: &ActiveSet, d0: f64, woken: &[bool]) {
    for i in 0..c.len() {
        let growth = growth_speed(c, i);
        let s = c.sleep[i];
        if s.asleep(a.steps) {
            let grown = c.length[i] - s.length > a.growth * d0;
            if woken.get(i).copied().unwrap_or(false) || growth >= a.speed || grown {
                c.sleep[i] = Sleep::default();
            }
            continue;
        }
        let v = motion_speed(c.vx[i], c.vy[i], c.omega[i], c.length[i]) + growth;
        if v < a.speed {
            c.sleep[i].rest = s.rest + 1;
            if u64::from(c.sleep[i].rest) >= a.steps {
                c.sleep[i].length = c.length[i];
                (c.vx[i], c.vy[i], c.omega[i]) = (0.0, 0.0, 0.0);
            }
        } else {
            c.sleep[i].rest = 0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<ActiveSet, StrainError> {
        let t: toml::Table = text.parse().unwrap();
        let a = from_toml(&t["active_set"])?;
        validate(&a)?;
        Ok(a)
    }

    #[test]
    fn the_table_parses_with_defaults() {
        assert_eq!(parse("[active_set]").unwrap(), ActiveSet::default());
        let a = parse("[active_set]\nspeed = 1\nsteps = 3\ngrowth = 0.1").unwrap();
        assert_eq!(a, ActiveSet { speed: 1.0, steps: 3, growth: 0.1 });
    }

    #[test]
    fn each_bad_table_names_its_key() {
        for (text, field, needle) in [
            ("active_set = 3", "`active_set`", "a table"),
            ("[active_set]\nspeed = \"a\"", "`active_set.speed`", "a number"),
            ("[active_set]\nspeed = 0", "`active_set.speed`", "> 0"),
            ("[active_set]\nspeed = nan", "`active_set.speed`", "finite"),
            ("[active_set]\nsteps = 0", "`active_set.steps`", "[1, 4294967295]"),
            ("[active_set]\nsteps = 2.5", "`active_set.steps`", "[1, 4294967295]"),
            ("[active_set]\nsteps = 5000000000", "`active_set.steps`", "[1, 4294967295]"),
            ("[active_set]\ngrowth = 2", "`active_set.growth`", "(0, 1]"),
            ("[active_set]\nsped = 1", "`active_set.sped`", "one of: speed"),
        ] {
            let e = parse(text).unwrap_err().to_string();
            assert!(e.contains(field) && e.contains(needle), "{text}: {e}");
        }
    }

    /// The backbone speed of a rigid motion: the fastest point of a rod of length l turning at
    /// ω about its centre while translating is a tip, |v| + |ω|·l/2 (independent answer: the
    /// speeds of 1001 backbone points, v + ω × r, at their largest).
    #[test]
    fn the_motion_speed_is_the_fastest_backbone_point() {
        let (vx, vy, om, l) = (0.3, -0.4, 2.0, 0.8);
        let brute = (0..=1000)
            .map(|k| {
                let s = (k as f64 / 1000.0 - 0.5) * l;
                // the rod along x: r = (s, 0), ω × r = (0, ω s)
                (vx * vx + (vy + om * s) * (vy + om * s)).sqrt()
            })
            .fold(0.0, f64::max);
        // along x the rotation adds to vy only: the largest is ≤ |v| + |ω| l/2 (triangle
        // inequality), equal when v ⟂ rod; here v has a component along the rod
        assert!(brute <= motion_speed(vx, vy, om, l) + 1e-12);
        let brute_perp = (0..=1000).map(|k| (0.5 + 2.0 * (k as f64 / 1000.0 - 0.5) * l).abs()).fold(0.0, f64::max);
        assert!((brute_perp - motion_speed(0.0, 0.5, 2.0, l)).abs() < 1e-12);
    }

    fn colony(n: usize) -> Colony {
        let mut c = Colony::default();
        for i in 0..n {
            c.push(i as f64, 0.0, 0.0, 0.6, 1.0, i as u64);
            c.growth_factor[i] = 1e-4;
        }
        c
    }

    /// A cell at rest falls asleep after exactly `steps` steps, its velocity zeroed; a step
    /// above the speed restarts the count; each wake rule wakes it.
    #[test]
    fn cells_fall_asleep_after_steps_at_rest_and_each_rule_wakes_them() {
        let a = ActiveSet { speed: 0.01, steps: 3, growth: 0.05 };
        let d0 = 0.1;
        let mut c = colony(4);
        c.vx[1] = 0.02; // moving: never at rest
        c.vx[2] = 0.004; // at rest (0.004 + growth 5e-5 < 0.01)
        for step in 1..=3 {
            update(&mut c, &a, d0, &[]);
            assert_eq!(c.sleep[0].rest, step);
            assert_eq!(c.sleep[1].rest, 0);
            assert_eq!(c.sleep[0].asleep(a.steps), step == 3);
        }
        assert!(c.sleep[2].asleep(a.steps) && c.vx[2] == 0.0 && c.sleep[2].length == 0.6);
        // a step in motion restarts the count of an awake cell
        c.sleep[3].rest = 2;
        c.vy[3] = 0.5;
        update(&mut c, &a, d0, &[]);
        assert_eq!(c.sleep[3].rest, 0);
        // asleep cells stay asleep without a reason to wake (even with a velocity left in the arrays)
        update(&mut c, &a, d0, &[]);
        assert!(c.sleep[0].asleep(a.steps) && c.sleep[2].asleep(a.steps));
        // (a) growth speed reaches `speed`: g·f/2 = 0.01
        c.growth_factor[0] = 0.02;
        // (b) grown by more than growth·d0 = 0.005 since asleep
        c.length[2] = 0.6 + 0.0051;
        update(&mut c, &a, d0, &[]);
        assert!(!c.sleep[0].asleep(a.steps) && !c.sleep[2].asleep(a.steps));
        // (c)/(d): woken by the solver's flags
        let mut c = colony(2);
        for _ in 0..3 {
            update(&mut c, &a, d0, &[]);
        }
        assert!(c.sleep[1].asleep(a.steps));
        c.length[1] = 0.6 + 0.0049; // below (b)
        update(&mut c, &a, d0, &[false, true]);
        assert!(c.sleep[0].asleep(a.steps) && !c.sleep[1].asleep(a.steps));
        wake_all(&mut c);
        assert!(!any_asleep(&c, &a));
    }
}
