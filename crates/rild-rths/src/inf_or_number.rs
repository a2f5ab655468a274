//! Deserialising the fields whose documented value `inf` means "off" or "to the end" (the
//! interlock limits, the fault durations) from a number or from the word `inf`: a scenario
//! file writes RON's float `inf`, while `--set limits.divergence_m=inf` and a sweep's `set`
//! pass through JSON, which has no infinity and carries the word as a string.

use core::fmt;

use serde::de::{self, Deserializer, Visitor};

/// A number, or `"inf"` (also `"+inf"`, `"infinity"`, any case) for `f64::INFINITY`; any
/// other string is refused naming what is accepted.
///
/// ```
/// #[derive(serde::Deserialize)]
/// struct Limit {
///     #[serde(deserialize_with = "rild_rths::inf_or_number::deserialize")]
///     value: f64,
/// }
/// let from_json: Limit = serde_json::from_str(r#"{"value": "inf"}"#).unwrap();
/// assert_eq!(from_json.value, f64::INFINITY);
/// let from_number: Limit = serde_json::from_str(r#"{"value": 2}"#).unwrap();
/// assert_eq!(from_number.value, 2.0);
/// assert!(serde_json::from_str::<Limit>(r#"{"value": "off"}"#).is_err());
/// ```
pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<f64, D::Error> {
    deserializer.deserialize_any(InfOrNumber)
}

struct InfOrNumber;

impl Visitor<'_> for InfOrNumber {
    type Value = f64;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a number or `inf`")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        Ok(v)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        #[allow(clippy::cast_precision_loss, reason = "a limit or a duration, rounded like any float")]
        Ok(v as f64)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
        #[allow(clippy::cast_precision_loss, reason = "a limit or a duration, rounded like any float")]
        Ok(v as f64)
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
        match v.trim().to_ascii_lowercase().as_str() {
            "inf" | "+inf" | "infinity" | "+infinity" => Ok(f64::INFINITY),
            _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
        }
    }
}
