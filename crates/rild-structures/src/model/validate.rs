//! Validation of fixture numbers and unit strings; every error names the file, the field
//! path and the value.

use std::path::Path;

use crate::StructureError;

/// Checks values read from `file`.
pub(crate) struct Validator<'a> {
    pub(crate) file: &'a Path,
}

impl Validator<'_> {
    pub(crate) fn err(&self, field: &str, value: &impl ToString, reason: &str) -> StructureError {
        StructureError::Invalid {
            file: self.file.to_path_buf(),
            field: field.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }

    pub(crate) fn positive(&self, field: &str, value: f64) -> Result<f64, StructureError> {
        if !value.is_finite() {
            Err(self.err(field, &value, "must be finite"))
        } else if value <= 0.0 {
            Err(self.err(field, &value, "must be positive"))
        } else {
            self.representable(field, value)
        }
    }

    pub(super) fn non_negative(&self, field: &str, value: f64) -> Result<f64, StructureError> {
        if !value.is_finite() {
            Err(self.err(field, &value, "must be finite"))
        } else if value < 0.0 {
            Err(self.err(field, &value, "must not be negative"))
        } else {
            self.representable(field, value)
        }
    }

    pub(super) fn finite(&self, field: &str, value: f64) -> Result<f64, StructureError> {
        if value.is_finite() {
            self.representable(field, value)
        } else {
            Err(self.err(field, &value, "must be finite"))
        }
    }

    /// Refuses a non-zero magnitude outside [`MAGNITUDE_RANGE`], printed in exponent form:
    /// the modal analysis multiplies masses and stiffnesses (and their square roots), so a
    /// structure whose values or units overflow there would end in the solver's symptom
    /// (a Cholesky pivot, no convergence, damping ratios of inf) instead of its field.
    pub(super) fn representable(&self, field: &str, value: f64) -> Result<f64, StructureError> {
        let (lo, hi) = MAGNITUDE_RANGE;
        if value == 0.0 || (lo..=hi).contains(&value.abs()) {
            Ok(value)
        } else {
            Err(self.err(
                field,
                &format!("{value:e}"),
                &format!("must lie within {lo:e} to {hi:e} in magnitude (SI units, after the unit factor)"),
            ))
        }
    }

    /// Parses `"[factor] base"` against a table of base units and SI factors.
    pub(super) fn unit(&self, field: &str, text: &str, table: &[(&str, f64)]) -> Result<f64, StructureError> {
        let accepted = || {
            let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
            format!("expected an optional factor (1e5 or 10^5) and one of {}", names.join(", "))
        };
        let tokens: Vec<&str> = text.split_whitespace().collect();
        let (factor, base) = match tokens.as_slice() {
            [base] => (1.0, *base),
            [factor, base] => {
                let f = if let Some(exp) = factor.strip_prefix("10^") {
                    exp.parse::<i32>().ok().map(|e| 10f64.powi(e))
                } else {
                    factor.parse::<f64>().ok()
                };
                match f {
                    Some(f) if f.is_finite() && f > 0.0 => (f, *base),
                    _ => return Err(self.err(field, &format!("{text:?}"), &accepted())),
                }
            }
            _ => return Err(self.err(field, &format!("{text:?}"), &accepted())),
        };
        let base = base.replace('·', "*");
        table
            .iter()
            .find(|(n, _)| *n == base)
            .map(|(_, si)| factor * si)
            .ok_or_else(|| self.err(field, &format!("{text:?}"), &accepted()))
    }
}

/// The magnitudes a structure's masses, stiffnesses and damping may have in SI units: far
/// beyond any structure or specimen (a gram to a mountain's mass), and far enough inside
/// `f64` that their products and square roots in the modal analysis stay finite and normal.
pub(super) const MAGNITUDE_RANGE: (f64, f64) = (1e-30, 1e30);

// Base units of the story-table columns and their SI factors.
pub(super) const MASS_UNITS: &[(&str, f64)] = &[("kg", 1.0), ("t", 1e3)];
pub(super) const STIFFNESS_UNITS: &[(&str, f64)] = &[("N/m", 1.0), ("kN/m", 1e3), ("MN/m", 1e6)];
pub(super) const DAMPING_UNITS: &[(&str, f64)] = &[("N*s/m", 1.0), ("kN*s/m", 1e3), ("MN*s/m", 1e6)];
