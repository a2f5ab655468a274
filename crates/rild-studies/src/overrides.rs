//! Command-line overrides of any scenario field: `path=value`, where `path` is the field's
//! dotted path in the scenario file (`tracking_deadband_n`, `adaptive.sampling_range_s`,
//! `damper.field_time_constant_s`) and `value` is JSON (`5000`, `"cr"`, `[1, 2]`,
//! `{"polynomial": {"order": 2, "delay_ms": 12}}`); a bare word that is not JSON is taken as
//! a string (`integrator=cr`). The scenario is round-tripped through its serde form, so every
//! field the file can set can be overridden, with the file's own validation afterwards.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::StudyError;

/// One parsed `path=value` override.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// Dotted field path.
    pub path: String,
    /// The new value.
    pub value: serde_json::Value,
}

impl Override {
    /// Parses `path=value`.
    ///
    /// ```
    /// use rild_studies::overrides::Override;
    /// let o = Override::parse("adaptive.sampling_range_s=3.4").unwrap();
    /// assert_eq!(o.path, "adaptive.sampling_range_s");
    /// assert_eq!(o.value, serde_json::json!(3.4));
    /// assert_eq!(Override::parse("integrator=cr").unwrap().value, serde_json::json!("cr"));
    /// assert!(Override::parse("no equals sign").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self, StudyError> {
        let (path, value) = text.split_once('=').ok_or_else(|| bad(text, "expected path=value"))?;
        let path = path.trim();
        if path.is_empty() || path.split('.').any(str::is_empty) {
            return Err(bad(text, format!("`{path}` is not a dotted field path")));
        }
        let value = value.trim();
        let value =
            serde_json::from_str(value).unwrap_or_else(|_| serde_json::Value::String(value.to_owned()));
        Ok(Self { path: path.to_owned(), value })
    }
}

/// The dotted path of the first `null` (a non-finite number serialised) in `tree`.
fn first_null(tree: &serde_json::Value, at: &str) -> Option<String> {
    let join = |key: &str| if at.is_empty() { key.to_owned() } else { format!("{at}.{key}") };
    match tree {
        serde_json::Value::Null => Some(at.to_owned()),
        serde_json::Value::Object(map) => map.iter().find_map(|(k, v)| first_null(v, &join(k))),
        serde_json::Value::Array(items) => {
            items.iter().enumerate().find_map(|(i, v)| first_null(v, &join(&i.to_string())))
        }
        _ => None,
    }
}

fn bad(text: &str, message: impl std::fmt::Display) -> StudyError {
    StudyError::Scenario { path: "--set".into(), message: format!("`{text}`: {message}") }
}

/// Applies `overrides` in order to `config`. Unknown paths are refused with the fields that
/// exist at that level; a value of the wrong type is refused naming the path.
/// The scenario passes through JSON, which has no NaN or infinity: a scenario holding one
/// is refused here (the scenario's own validation would refuse it anyway).
pub fn apply<T: Serialize + DeserializeOwned + Clone>(
    config: &T,
    overrides: &[Override],
) -> Result<T, StudyError> {
    if overrides.is_empty() {
        return Ok(config.clone());
    }
    let mut tree = serde_json::to_value(config).map_err(|e| bad("scenario", e))?;
    if let Some(path) = first_null(&tree, "") {
        return Err(bad(
            &path,
            "is not a finite number (NaN or infinity), which `--set` cannot carry; fix it in the scenario first",
        ));
    }
    let mut applied = config.clone();
    for o in overrides {
        let mut node = &mut tree;
        let mut walked = String::new();
        for key in o.path.split('.') {
            let here = if walked.is_empty() { "the scenario".to_owned() } else { format!("`{walked}`") };
            let serde_json::Value::Object(map) = node else {
                return Err(bad(&o.path, format!("{here} has no fields")));
            };
            if !map.contains_key(key) {
                let known: Vec<&str> = map.keys().map(String::as_str).collect();
                return Err(bad(
                    &o.path,
                    format!("{here} has no field `{key}`; it has: {}", known.join(", ")),
                ));
            }
            if !walked.is_empty() {
                walked.push('.');
            }
            walked.push_str(key);
            node = &mut map[key];
        }
        *node = o.value.clone();
        // Read back after each override, so an error names the one at fault.
        applied = serde_json::from_value::<T>(tree.clone())
            .map_err(|e| bad(&format!("{}={}", o.path, o.value), e.to_string()))?;
    }
    Ok(applied)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::ActuatorRthsConfig;
    use crate::base_isolated::BaseIsolated;
    use crate::config::{read_scenario, scenario_to_ron};
    use crate::runner::Study as _;

    fn read_config() -> ActuatorRthsConfig {
        read_scenario(&BaseIsolated::default_scenario()).unwrap()
    }

    #[test]
    fn overrides_reach_nested_fields_and_keep_the_rest() {
        let base = read_config();
        let sets: Vec<Override> = [
            "tracking_deadband_n=5000",
            "adaptive.sampling_range_s=3.4",
            "integrator=cr",
            "controllers=[\"cfb\"]",
        ]
        .iter()
        .map(|s| Override::parse(s).unwrap())
        .collect();
        let c = apply(&base, &sets).unwrap();
        assert_eq!(c.tracking_deadband_n, 5000.0);
        assert_eq!(c.adaptive.sampling_range_s, 3.4);
        assert_eq!(c.integrator, "cr");
        assert_eq!(c.controllers.len(), 1);
        assert_eq!(c.damper, base.damper);
        assert_eq!(apply(&base, &[]).unwrap(), base);
    }

    #[test]
    fn the_printed_scenario_reads_back_to_the_same_configuration() {
        let base = read_config();
        let c = apply(&base, &[Override::parse("adaptive.sampling_range_s=3.4").unwrap()]).unwrap();
        let text = scenario_to_ron(&c).unwrap();
        assert!(text.contains("sampling_range_s: 3.4"), "{text}");
        let back: ActuatorRthsConfig = ron::from_str(&text).unwrap();
        assert_eq!(back, c);
    }

    #[test]
    fn bad_overrides_name_the_path() {
        let base = read_config();
        let err = |s: &str| apply(&base, &[Override::parse(s).unwrap()]).unwrap_err().to_string();
        let unknown = err("adaptive.sampling_rate=3");
        assert!(
            unknown.contains("no field `sampling_rate`") && unknown.contains("sampling_rate_hz"),
            "{unknown}"
        );
        let typed = err("dt_s=fast");
        assert!(typed.contains("dt_s") && typed.contains("fast"), "{typed}");
        let leaf = err("dt_s.x=1");
        assert!(leaf.contains("`dt_s` has no fields"), "{leaf}");
        let mut nan = base.clone();
        nan.records[0].scale = f64::NAN;
        let carried = apply(&nan, &[Override::parse("dt_s=0.001").unwrap()]).unwrap_err().to_string();
        assert!(carried.contains("records.0.scale") && carried.contains("not a finite number"), "{carried}");
    }
}
