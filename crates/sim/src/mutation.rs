//! Mutation: at each division every daughter may switch strain (docs/MODEL.md, "Mutation").
//!
//! The matrix M (`mutation` in the config) is per division and per daughter: M[i][j], j ≠ i, is
//! the probability that a daughter of a strain-i mother is born of strain j; she stays of strain
//! i with the remainder 1 − Σ_{j≠i} M[i][j]. The draw is the counter-based generator keyed by
//! (seed, daughter id, mutation), so it does not depend on the order of divisions, the thread
//! count or a resume.

use crate::rng::{uniform, Purpose};
use crate::strain::StrainError;

fn invalid(field: impl Into<String>, value: impl std::fmt::Display, expected: impl Into<String>) -> StrainError {
    StrainError::Invalid { field: field.into(), value: value.to_string(), expected: expected.into() }
}

/// Parse the TOML value of `mutation` (an array of rows of numbers), naming `mutation[i][j]`
/// in errors; ranges are [`validate`]'s.
pub fn from_toml(value: &toml::Value) -> Result<Vec<Vec<f64>>, StrainError> {
    let rows_expected = "an array of rows of probabilities, one row and one column per strain";
    let toml::Value::Array(rows) = value else { return Err(invalid("mutation", value, rows_expected)) };
    let mut out = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let toml::Value::Array(cells) = row else {
            return Err(invalid(format!("mutation[{i}]"), row, "a row (an array of numbers)"));
        };
        let mut r = Vec::with_capacity(cells.len());
        for (j, v) in cells.iter().enumerate() {
            r.push(match v {
                toml::Value::Float(x) => *x,
                toml::Value::Integer(k) => *k as f64,
                _ => return Err(invalid(format!("mutation[{i}][{j}]"), v, "a number")),
            });
        }
        out.push(r);
    }
    Ok(out)
}

/// Check the matrix against the number of strains: square, entries in [0, 1], diagonal 0 (staying
/// is the remainder), every row summing to ≤ 1. An empty matrix is valid (no mutation).
pub fn validate(matrix: &[Vec<f64>], strains: usize, has_table: bool) -> Result<(), StrainError> {
    if matrix.is_empty() {
        return Ok(());
    }
    if !has_table || strains < 2 {
        return Err(invalid(
            "mutation",
            format!("{} rows", matrix.len()),
            "no matrix without a strain table of at least two strains ([[strains]]): there is nothing to mutate to",
        ));
    }
    if matrix.len() != strains {
        return Err(invalid("mutation", format!("{} rows", matrix.len()), format!("{strains} rows, one per strain")));
    }
    for (i, row) in matrix.iter().enumerate() {
        if row.len() != strains {
            return Err(invalid(
                format!("mutation[{i}]"),
                format!("{} entries", row.len()),
                format!("{strains} entries, one per strain"),
            ));
        }
        for (j, &p) in row.iter().enumerate() {
            if !(p.is_finite() && (0.0..=1.0).contains(&p)) {
                return Err(invalid(format!("mutation[{i}][{j}]"), p, "a probability in [0, 1]"));
            }
            if i == j && p != 0.0 {
                return Err(invalid(
                    format!("mutation[{i}][{i}]"),
                    p,
                    "0: staying of the mother's strain is the remainder of the row",
                ));
            }
        }
        let sum: f64 = row.iter().sum();
        if sum > 1.0 {
            return Err(invalid(format!("mutation[{i}]"), format!("a row summing to {sum}"), "a sum ≤ 1"));
        }
    }
    Ok(())
}

/// The strain of a newborn with id `id` whose mother is of strain `mother`: strain j with
/// probability M[mother][j] (j ≠ mother, taken in index order from one uniform number), else the
/// mother's. Without a matrix no number is drawn.
pub fn daughter_strain(seed: u64, id: u64, mother: u32, matrix: &[Vec<f64>]) -> u32 {
    let Some(row) = matrix.get(mother as usize) else { return mother };
    let u = uniform(seed, id, Purpose::Mutation, 0);
    let mut cumulative = 0.0;
    for (j, &p) in row.iter().enumerate() {
        cumulative += p;
        if p > 0.0 && u < cumulative {
            return j as u32;
        }
    }
    mother
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, strains: usize) -> Result<Vec<Vec<f64>>, StrainError> {
        let t: toml::Table = text.parse().unwrap();
        let m = from_toml(&t["mutation"])?;
        validate(&m, strains, true)?;
        Ok(m)
    }

    #[test]
    fn each_invalid_entry_is_named() {
        assert_eq!(parse("mutation = [[0, 0.5], [1, 0]]", 2).unwrap(), vec![vec![0.0, 0.5], vec![1.0, 0.0]]);
        for (text, n, field, needle) in [
            ("mutation = 1", 2, "`mutation`", "an array of rows"),
            ("mutation = [1, 2]", 2, "`mutation[0]`", "a row"),
            ("mutation = [[0, \"x\"], [0, 0]]", 2, "`mutation[0][1]`", "a number"),
            ("mutation = [[0, 0.1]]", 2, "`mutation`", "2 rows"),
            ("mutation = [[0, 0.1], [0]]", 2, "`mutation[1]`", "2 entries"),
            ("mutation = [[0, -0.1], [0, 0]]", 2, "`mutation[0][1]`", "[0, 1]"),
            ("mutation = [[0, nan], [0, 0]]", 2, "`mutation[0][1]`", "[0, 1]"),
            ("mutation = [[0.1, 0.1], [0, 0]]", 2, "`mutation[0][0]`", "remainder"),
            ("mutation = [[0, 0.6, 0.5], [0, 0, 0], [0, 0, 0]]", 3, "`mutation[0]`", "≤ 1"),
        ] {
            let e = parse(text, n).unwrap_err().to_string();
            assert!(e.contains(field) && e.contains(needle), "{text}: {e}");
        }
        let e = validate(&[vec![0.0]], 1, false).unwrap_err().to_string();
        assert!(e.contains("`mutation`") && e.contains("strain table"), "{e}");
    }

    #[test]
    fn a_daughter_switches_with_the_row_probabilities() {
        let m = vec![vec![0.0, 1.0, 0.0], vec![0.0, 0.0, 0.0], vec![0.25, 0.25, 0.0]];
        assert!((0..1000).all(|id| daughter_strain(1, id, 0, &m) == 1));
        assert!((0..1000).all(|id| daughter_strain(1, id, 1, &m) == 1));
        assert!((0..1000).all(|id| daughter_strain(1, id, 2, &[]) == 2));
        let to: Vec<u32> = (0..4000).map(|id| daughter_strain(1, id, 2, &m)).collect();
        let count = |s| to.iter().filter(|&&x| x == s).count();
        // each 1000 ± 4·27
        assert!(count(0).abs_diff(1000) < 110 && count(1).abs_diff(1000) < 110, "{} {}", count(0), count(1));
    }
}
