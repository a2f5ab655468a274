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
    /// use rild_study_kit::overrides::Override;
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
        let mut value =
            serde_json::from_str(value).unwrap_or_else(|_| serde_json::Value::String(value.to_owned()));
        integral_numbers_as_integers(&mut value);
        Ok(Self { path: path.to_owned(), value })
    }

    /// The override as one canonical `path=value` text: the parsed value printed back, so two
    /// spellings of one value (`0.5`, `0.50`, ` 0.5 `; `1e3`, `1000`; `[1,2]`, `[1, 2]`) give one
    /// text and two different values never do. A string is printed bare when the bare word
    /// reads back as that string (`integrator=cr`), quoted otherwise (`x="20"` is not `x=20`).
    ///
    /// ```
    /// use rild_study_kit::overrides::Override;
    /// let canonical = |t: &str| Override::parse(t).unwrap().canonical();
    /// assert_eq!(canonical(" dt_s = 0.0010 "), "dt_s=0.001");
    /// assert_eq!(canonical("csv_decimation=1e1"), canonical("csv_decimation=10"));
    /// assert_eq!(canonical(r#"integrator="cr""#), "integrator=cr");
    /// assert_ne!(canonical(r#"x="20""#), canonical("x=20"));
    /// ```
    #[must_use]
    pub fn canonical(&self) -> String {
        let value = match &self.value {
            serde_json::Value::String(s)
                if Self::parse(&format!("x={s}")).is_ok_and(|o| o.value == self.value) =>
            {
                s.clone()
            }
            other => other.to_string(),
        };
        format!("{}={value}", self.path)
    }
}

/// Largest magnitude below which every integer is exactly an f64 (2⁵³).
const EXACT_INTEGER_LIMIT: f64 = 9_007_199_254_740_992.0;

/// Rewrites each number of `value` that is a whole float within ±2⁵³ (`1e3`, `10.0`) as the
/// integer it equals, so `1e3` and `1000` are one value, and an integer field takes `1e3`; a
/// float field reads either the same. Past 2⁵³ a float stays a float (its integer is not the
/// text's).
fn integral_numbers_as_integers(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Number(n) if !(n.is_i64() || n.is_u64()) => {
            if let Some(x) = n.as_f64()
                && x.fract() == 0.0
                && x.abs() < EXACT_INTEGER_LIMIT
            {
                // Exact: a whole float below 2⁵³ converts without rounding.
                #[allow(clippy::cast_possible_truncation, reason = "|x| < 2^53 and whole: exact")]
                let whole = x as i64;
                *n = serde_json::Number::from(whole);
            }
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(integral_numbers_as_integers),
        serde_json::Value::Object(fields) => fields.values_mut().for_each(integral_numbers_as_integers),
        _ => {}
    }
}

fn bad(text: &str, message: impl std::fmt::Display) -> StudyError {
    StudyError::Scenario { path: "--set".into(), message: format!("`{text}`: {message}") }
}

/// Applies `overrides` in order to `config`. Unknown paths are refused with the fields that
/// exist at that level; a value of the wrong type is refused naming the path.
/// The scenario passes through JSON, which has no NaN or infinity: an infinity of the
/// scenario (a limit or a fault duration that is off) is carried as the word `inf`, which
/// those fields read back; a NaN, or an infinity in a field that does not take the word, is
/// refused here (the scenario's own validation would refuse it anyway); an unset optional
/// field (`None`) passes.
pub fn apply<T: Serialize + DeserializeOwned + Clone>(
    config: &T,
    overrides: &[Override],
) -> Result<T, StudyError> {
    if overrides.is_empty() {
        return Ok(config.clone());
    }
    let mut tree = serde_json::to_value(config).map_err(|e| bad("scenario", e))?;
    restore_infinities::<T>(config, &mut tree)?;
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

/// JSON writes a non-finite number as `null`, as it writes `None`, so a tree holding one does
/// not read back, and the failed read names its path. Each such `null` that is `inf` in the
/// scenario's RON form becomes the word `inf`; anything else is refused naming the path.
fn restore_infinities<T: Serialize + DeserializeOwned>(
    config: &T,
    tree: &mut serde_json::Value,
) -> Result<(), StudyError> {
    let refuse = |path: &str| {
        bad(
            path,
            "is not a finite number (NaN or infinity), which `--set` cannot carry; fix it in the scenario first",
        )
    };
    let Err(mut error) = serde_path_to_error::deserialize::<_, T>(tree.clone()) else { return Ok(()) };
    let text = ron::to_string(config).map_err(|e| bad("scenario", e))?;
    let ron_tree: ron::Value = ron::from_str(&text).map_err(|_| refuse(&error.path().to_string()))?;
    // One pass per restored field; a field restored twice did not take the word.
    let mut restored = Vec::new();
    loop {
        let path = error.path().to_string();
        if restored.contains(&path) {
            return Err(refuse(&path));
        }
        let (Some(json), Some(ron::Value::Number(n))) = walk(tree, &ron_tree, error.path()) else {
            return Err(refuse(&path));
        };
        if !(json.is_null() && n.into_f64() == f64::INFINITY) {
            return Err(refuse(&path));
        }
        *json = serde_json::Value::String("inf".to_owned());
        restored.push(path);
        let Err(next) = serde_path_to_error::deserialize::<_, T>(tree.clone()) else { return Ok(()) };
        error = next;
    }
}

/// The JSON and the RON node at `path` (RON's values drop enum variant names, so a variant
/// step only descends in the JSON tree).
fn walk<'a, 'b>(
    json: &'a mut serde_json::Value,
    ron: &'b ron::Value,
    path: &serde_path_to_error::Path,
) -> (Option<&'a mut serde_json::Value>, Option<&'b ron::Value>) {
    use serde_path_to_error::Segment;
    let (mut json, mut ron) = (Some(json), Some(ron));
    for segment in path {
        while let Some(ron::Value::Option(Some(inner))) = ron {
            ron = Some(inner);
        }
        (json, ron) = match segment {
            Segment::Map { key } => (
                json.and_then(|j| j.get_mut(key)),
                match ron {
                    Some(ron::Value::Map(m)) => m.get(&ron::Value::String(key.clone())),
                    _ => None,
                },
            ),
            Segment::Seq { index } => (
                json.and_then(|j| j.get_mut(*index)),
                match ron {
                    Some(ron::Value::Seq(s)) => s.get(*index),
                    _ => None,
                },
            ),
            Segment::Enum { variant } => (json.and_then(|j| j.get_mut(variant)), ron),
            Segment::Unknown => (None, None),
        };
    }
    (json, ron)
}
