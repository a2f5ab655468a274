//! Ground-motion records: readers for the shared text format, PEER NGA `.AT2` and K-NET
//! ASCII, named fixtures, and processing (scaling, resampling, baseline correction,
//! Butterworth high-pass).

use std::path::{Path, PathBuf};

use rild_dsp::Butterworth;

use crate::RecordError;

/// Standard gravity (m/s²) used to convert records given in g.
pub const G0_M_PER_S2: f64 = 9.80665;

/// A uniformly sampled ground acceleration.
#[derive(Clone, Debug, PartialEq)]
pub struct GroundMotion {
    /// Name (fixture name, file name or the record's own title).
    pub name: String,
    /// Sample period (s).
    pub dt_s: f64,
    /// Acceleration samples (m/s²), the first at `t = 0`.
    pub acceleration_m_per_s2: Vec<f64>,
}

/// Admissible sample step of a record file (s): 1 µs (1 MHz, beyond any accelerograph or
/// laboratory controller) to 1 s (slower than any strong-motion record, whose content reaches
/// 10–25 Hz). Outside it the header is a typo, and a step of `1e-300` would size buffers by
/// `duration/dt`.
pub const RECORD_DT_RANGE_S: (f64, f64) = (1e-6, 1.0);

fn check_record_dt(file: &Path, line: usize, key: &str, dt: f64) -> Result<(), RecordError> {
    let (lo, hi) = RECORD_DT_RANGE_S;
    if !(lo..=hi).contains(&dt) {
        return Err(format_err(
            file,
            line,
            format!(
                "{key} = {dt:e} s is outside the physical range [{lo:e}, {hi:e}] s of a record's sample step"
            ),
        ));
    }
    Ok(())
}

/// Range-checks a header's sample count before anything is sized by it: each value takes at
/// least two bytes (a digit and a separator), so a file of `text_len` bytes holds at most
/// `text_len / 2 + 1` values; and the values must fit the memory budget.
fn check_count(
    file: &Path,
    line: usize,
    key: &str,
    token: &str,
    text_len: usize,
) -> Result<usize, RecordError> {
    let count: u128 =
        token.parse().map_err(|_| format_err(file, line, format!("{key}: `{token}` is not a count")))?;
    let most = text_len as u128 / 2 + 1;
    if count > most {
        return Err(format_err(
            file,
            line,
            format!("{key} = {count}, but a file of {text_len} bytes holds at most {most} values"),
        ));
    }
    crate::budget::check(crate::budget::bytes_of::<f64>(count), || {
        format!("{}: {key} = {count} samples", file.display())
    })?;
    usize::try_from(count).map_err(|_| format_err(file, line, format!("{key} = {count} is too large")))
}

/// Largest absolute ground acceleration a record may hold (m/s²): about 100 g, some 25 times the
/// strongest motions recorded (near 4 g). Far beyond it the squares of a response overflow and a
/// run ends "complete" with infinite or null statistics, so a sample past it is refused where it
/// is read (file and line) and a scale that carries a record past it where it is applied.
pub const RECORD_MAX_ABS_M_PER_S2: f64 = 1e3;

/// Refuses a sample (already in m/s²) beyond [`RECORD_MAX_ABS_M_PER_S2`], quoting it as written.
fn check_sample(file: &Path, line: usize, what: &str, token: &str, a: f64) -> Result<f64, RecordError> {
    if a.abs() > RECORD_MAX_ABS_M_PER_S2 {
        return Err(format_err(
            file,
            line,
            format!(
                "{what}: `{token}` is {a:e} m/s², beyond the {RECORD_MAX_ABS_M_PER_S2} m/s² (about 100 g) a record may hold"
            ),
        ));
    }
    Ok(a)
}

/// The lines of a record file whatever its line endings: LF, CRLF or CR alone (old Mac
/// editors, some logger exports). `str::lines` splits at LF only, so a CR-only file was one
/// line and its header "missing". Like `str::lines`, a final terminator ends no empty line.
fn lines_any_ending(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = Some(text);
    std::iter::from_fn(move || {
        let s = rest?;
        if let Some(i) = s.find(['\r', '\n']) {
            let terminator = if s[i..].starts_with("\r\n") { 2 } else { 1 };
            rest = Some(&s[i + terminator..]);
            Some(&s[..i])
        } else {
            rest = None;
            (!s.is_empty()).then_some(s)
        }
    })
}

fn format_err(file: &Path, line: usize, message: impl Into<String>) -> RecordError {
    RecordError::Format { file: file.to_path_buf(), line, message: message.into() }
}

/// The file's text (`input::read_text` drops a byte-order mark for every input).
fn read_text(path: &Path) -> Result<String, RecordError> {
    crate::input::read_text(path).map_err(|source| RecordError::Io { file: path.to_path_buf(), source })
}

fn parse_num(file: &Path, line: usize, token: &str, what: &str) -> Result<f64, RecordError> {
    match token.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format_err(file, line, format!("{what}: `{token}` is not a finite number"))),
    }
}

/// Names of the records shipped in `fixtures/ground-motions/` (file stems), sorted.
pub fn record_names() -> Vec<String> {
    crate::model::list_names(&crate::fixtures_dir().join("ground-motions"), "txt")
}

impl GroundMotion {
    /// Loads a shipped record by name (`kobe-jma-ns`, `hachinohe-ns`, …; see
    /// [`record_names`]) or any file by path: `.AT2` files as PEER NGA, files whose first
    /// line starts with `Origin Time` as K-NET ASCII, anything else as the shared text format.
    ///
    /// ```
    /// let r = rild_structures::GroundMotion::load("hachinohe-ns").unwrap();
    /// assert_eq!((r.dt_s, r.acceleration_m_per_s2.len()), (0.01, 3601));
    /// ```
    pub fn load(name_or_path: &str) -> Result<Self, RecordError> {
        let as_path = Path::new(name_or_path);
        // Anything there but a folder (a FIFO, a device, a symbolic link loop) is read as a
        // file, which refuses it naming what it is.
        if as_path.is_file() || std::fs::symlink_metadata(as_path).is_ok_and(|m| !m.is_dir()) {
            return Self::read(as_path);
        }
        // A directory, or something that looks like a path (a separator or an extension) but
        // is not there, is a file error, not an unknown fixture name.
        let io = |kind, message: &str| RecordError::Io {
            file: as_path.to_path_buf(),
            source: std::io::Error::new(kind, message.to_owned()),
        };
        if as_path.is_dir() {
            return Err(io(std::io::ErrorKind::IsADirectory, "is a directory, not a record file"));
        }
        if name_or_path.contains(['/', '\\']) || as_path.extension().is_some() {
            return Err(io(std::io::ErrorKind::NotFound, "no such record file"));
        }
        let path = crate::fixtures_dir().join("ground-motions").join(format!("{name_or_path}.txt"));
        if path.is_file() {
            let mut r = Self::read_shared(&path)?;
            r.name = name_or_path.to_string();
            Ok(r)
        } else {
            Err(RecordError::UnknownName {
                name: name_or_path.to_string(),
                available: record_names().join(", "),
            })
        }
    }

    /// Reads a file, choosing the format as [`GroundMotion::load`] does.
    pub fn read(path: &Path) -> Result<Self, RecordError> {
        let text = read_text(path)?;
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("at2")) {
            Self::parse_at2(&text, path)
        } else if text.trim_start().starts_with("Origin Time") {
            Self::parse_knet(&text, path)
        } else {
            Self::parse_shared(&text, path)
        }
    }

    /// Reads the shared text format (header lines `# key: value` with at least `dt_s` and
    /// `npts`, then `time acceleration` rows in s and m/s², time `= i·dt_s`).
    pub fn read_shared(path: &Path) -> Result<Self, RecordError> {
        Self::parse_shared(&read_text(path)?, path)
    }

    /// Parses the shared text format; `file` is used in error messages.
    pub fn parse_shared(text: &str, file: &Path) -> Result<Self, RecordError> {
        let mut dt = None;
        let mut npts = None;
        let mut name = file.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let mut samples = Vec::new();
        for (i, line) in lines_any_ending(text).enumerate() {
            let ln = i + 1;
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            if let Some(header) = line.strip_prefix('#') {
                if let Some((key, value)) = header.split_once(':') {
                    let first = value.split_whitespace().next().unwrap_or("");
                    match key.trim() {
                        "dt_s" => {
                            let v = parse_num(file, ln, first, "dt_s")?;
                            check_record_dt(file, ln, "dt_s", v)?;
                            dt = Some((v, ln));
                        }
                        "npts" => npts = Some(check_count(file, ln, "npts", first, text.len())?),
                        "name" => name = value.trim().to_string(),
                        _ => {}
                    }
                }
                continue;
            }
            let (Some(dt), Some(_)) = (dt, npts) else {
                return Err(format_err(
                    file,
                    ln,
                    format!(
                        "data before the header fields {} were given",
                        missing(dt.is_none(), npts.is_none())
                    ),
                ));
            };
            let mut tokens = line.split_whitespace();
            let (Some(t), Some(a), None) = (tokens.next(), tokens.next(), tokens.next()) else {
                return Err(format_err(file, ln, format!("expected `time acceleration`, got `{line}`")));
            };
            let t = parse_num(file, ln, t, "time")?;
            let a = check_sample(file, ln, "acceleration", a, parse_num(file, ln, a, "acceleration")?)?;
            let expected = samples.len() as f64 * dt.0;
            // Times are printed with 4 decimals: a sample off its grid by more than the print
            // resolution means the file is not uniformly sampled.
            if (t - expected).abs() > 0.6e-4 + 1e-9 * expected {
                return Err(format_err(
                    file,
                    ln,
                    format!("non-uniform time step: time {t} s, expected {expected} s (dt_s {})", dt.0),
                ));
            }
            samples.push(a);
        }
        let (Some((dt, _)), Some(npts)) = (dt, npts) else {
            return Err(format_err(
                file,
                0,
                format!("missing header field {}", missing(dt.is_none(), npts.is_none())),
            ));
        };
        if samples.len() != npts {
            return Err(format_err(
                file,
                0,
                format!("header says npts {npts} but the file has {} rows", samples.len()),
            ));
        }
        Ok(Self { name, dt_s: dt, acceleration_m_per_s2: samples })
    }

    /// Parses a PEER NGA `.AT2` file: four header lines (title; event, date, station,
    /// component; `ACCELERATION TIME SERIES IN UNITS OF G`; `NPTS=  n, DT=  dt SEC`, or the
    /// older `n  dt  NPTS, DT` form), then the values in g, any number per line. Converted
    /// with [`G0_M_PER_S2`].
    pub fn parse_at2(text: &str, file: &Path) -> Result<Self, RecordError> {
        let lines: Vec<&str> = lines_any_ending(text).collect();
        if lines.len() < 4 {
            return Err(format_err(file, lines.len(), "an AT2 file has four header lines before the data"));
        }
        if !lines[2].to_ascii_uppercase().contains("UNITS OF G") {
            return Err(format_err(
                file,
                3,
                format!("expected `... IN UNITS OF G`, got `{}`", lines[2].trim()),
            ));
        }
        let (npts, dt) = parse_at2_npts_dt(lines[3]).ok_or_else(|| {
            format_err(file, 4, format!("expected `NPTS= n, DT= dt SEC`, got `{}`", lines[3].trim()))
        })?;
        let dt = parse_num(file, 4, &dt, "DT")?;
        let npts = check_count(file, 4, "NPTS", &npts, text.len())?;
        check_record_dt(file, 4, "DT", dt)?;
        let mut samples = Vec::with_capacity(npts);
        for (i, line) in lines.iter().enumerate().skip(4) {
            for token in line.split_whitespace() {
                let a = parse_num(file, i + 1, token, "acceleration (g)")? * G0_M_PER_S2;
                if !a.is_finite() {
                    return Err(format_err(
                        file,
                        i + 1,
                        format!("acceleration (g): `{token}` overflows when converted to m/s²"),
                    ));
                }
                samples.push(check_sample(file, i + 1, "acceleration (g)", token, a)?);
            }
        }
        if samples.len() != npts {
            return Err(format_err(
                file,
                0,
                format!("NPTS is {npts} but the file has {} values", samples.len()),
            ));
        }
        let name = lines[1].trim().to_string();
        Ok(Self { name, dt_s: dt, acceleration_m_per_s2: samples })
    }

    /// Parses a K-NET ASCII file: 17 header lines `Key   value` (`Sampling Freq(Hz)` as
    /// `100Hz`, `Duration Time(s)`, `Scale Factor` as `3920(gal)/6182761`, `Memo.` last), then
    /// integer counts, any number per line. Counts × scale factor gives gal; the whole-record
    /// mean is removed (the K-NET convention) and gal is converted to m/s². The count must be
    /// `frequency × duration`.
    pub fn parse_knet(text: &str, file: &Path) -> Result<Self, RecordError> {
        let lines: Vec<&str> = lines_any_ending(text).collect();
        let header_end = lines
            .iter()
            .position(|l| l.starts_with("Memo."))
            .ok_or_else(|| format_err(file, 0, "missing header field `Memo.` (end of the K-NET header)"))?;
        let field = |key: &str| -> Result<(usize, &str), RecordError> {
            lines[..header_end]
                .iter()
                .enumerate()
                .find(|(_, l)| l.starts_with(key))
                .map(|(i, l)| (i + 1, l[key.len()..].trim()))
                .ok_or_else(|| format_err(file, 0, format!("missing header field `{key}`")))
        };
        let (ln, freq) = field("Sampling Freq(Hz)")?;
        let freq = parse_num(file, ln, freq.trim_end_matches("Hz"), "Sampling Freq(Hz)")?;
        let (ln, duration) = field("Duration Time(s)")?;
        let duration = parse_num(file, ln, duration, "Duration Time(s)")?;
        let (ln, scale) = field("Scale Factor")?;
        let (num, den) = scale.split_once("(gal)/").ok_or_else(|| {
            format_err(file, ln, format!("Scale Factor: expected `N(gal)/D`, got `{scale}`"))
        })?;
        let scale = parse_num(file, ln, num, "Scale Factor numerator")?
            / parse_num(file, ln, den, "Scale Factor denominator")?;
        if !(scale.is_finite() && scale != 0.0) {
            return Err(format_err(
                file,
                ln,
                format!("Scale Factor: `{num}(gal)/{den}` is {scale}; it must be finite and non-zero"),
            ));
        }
        if freq <= 0.0 {
            return Err(format_err(file, 0, format!("Sampling Freq(Hz) must be positive, got {freq}")));
        }
        check_record_dt(file, 0, "1 / Sampling Freq(Hz)", 1.0 / freq)?;
        let station = field("Station Code").map(|(_, s)| s.to_string()).unwrap_or_default();
        let dir = field("Dir.").map(|(_, s)| s.to_string()).unwrap_or_default();
        let mut gal = Vec::new();
        for (i, line) in lines.iter().enumerate().skip(header_end + 1) {
            for token in line.split_whitespace() {
                let c = token
                    .parse::<i64>()
                    .map_err(|_| format_err(file, i + 1, format!("count: `{token}` is not an integer")))?;
                let g = c as f64 * scale;
                if !g.is_finite() {
                    return Err(format_err(
                        file,
                        i + 1,
                        format!("count `{token}` times the Scale Factor {scale} overflows"),
                    ));
                }
                // Removing the mean below keeps each sample within twice the bound.
                gal.push(100.0 * check_sample(file, i + 1, "count × Scale Factor", token, g / 100.0)?);
            }
        }
        let expected = (freq * duration).round() as usize;
        if gal.len() != expected {
            return Err(format_err(
                file,
                0,
                format!("{freq} Hz × {duration} s means {expected} samples but the file has {}", gal.len()),
            ));
        }
        let mean = gal.iter().sum::<f64>() / gal.len() as f64;
        Ok(Self {
            name: format!("{station} {dir}").trim().to_string(),
            dt_s: 1.0 / freq,
            acceleration_m_per_s2: gal.iter().map(|g| (g - mean) / 100.0).collect(),
        })
    }

    /// Duration `(n − 1)·dt` (s).
    pub fn duration_s(&self) -> f64 {
        self.acceleration_m_per_s2.len().saturating_sub(1) as f64 * self.dt_s
    }

    /// Peak absolute acceleration (m/s²).
    pub fn pga_m_per_s2(&self) -> f64 {
        self.acceleration_m_per_s2.iter().fold(0.0, |a, &b| a.max(b.abs()))
    }

    /// The record multiplied by `factor` ("30 % Kobe" is `scaled(0.3)`).
    #[must_use]
    pub fn scaled(mut self, factor: f64) -> Self {
        self.acceleration_m_per_s2.iter_mut().for_each(|a| *a *= factor);
        self
    }

    /// The record multiplied by `scale`, refused when `scale` is not finite or carries a sample
    /// past [`RECORD_MAX_ABS_M_PER_S2`] (a scale of 1e300 gave a "complete" run with null
    /// statistics); `parameter` names the scale in the error (`--scale`, `records[2].scale`).
    pub fn scaled_within_bound(self, scale: f64, parameter: &str) -> Result<Self, RecordError> {
        let scaled = self.scaled(scale);
        let beyond = |a: &f64| !(a.abs() <= RECORD_MAX_ABS_M_PER_S2);
        if let Some(sample) =
            scaled.acceleration_m_per_s2.iter().position(beyond).or((!scale.is_finite()).then_some(0))
        {
            return Err(RecordError::Scaled {
                record: scaled.name,
                parameter: parameter.to_owned(),
                scale,
                sample,
                value: scaled.acceleration_m_per_s2.get(sample).copied().unwrap_or(f64::NAN),
            });
        }
        Ok(scaled)
    }

    /// Resampled to `dt_s` by **linear interpolation** between samples (what a table
    /// controller's or Simulink's lookup does), over the same duration. Linear interpolation
    /// attenuates content near the original Nyquist frequency (by `sinc²(f·dt_old)`, 3 % at
    /// 5 Hz for a 0.02 s record) and adds no content above it.
    pub fn resampled(&self, dt_s: f64) -> Result<Self, RecordError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(RecordError::Parameter {
                parameter: "dt_s",
                value: dt_s,
                reason: "must be finite and positive",
            });
        }
        let a = &self.acceleration_m_per_s2;
        if a.len() < 2 {
            return Ok(Self { dt_s, ..self.clone() });
        }
        let count = crate::budget::samples_for(self.duration_s(), dt_s);
        crate::budget::check(crate::budget::bytes_of::<f64>(count), || {
            format!(
                "resampling `{}` ({} s) to dt_s = {dt_s} s: {count} samples",
                self.name,
                self.duration_s()
            )
        })?;
        if count < 2 {
            return Err(RecordError::Parameter {
                parameter: "dt_s",
                value: dt_s,
                reason: "is longer than the record: the resampled record would be a single sample",
            });
        }
        let count = usize::try_from(count).unwrap_or(usize::MAX);
        let samples = (0..count)
            .map(|i| {
                let raw = i as f64 * dt_s / self.dt_s;
                // Snap positions within rounding of an original sample onto it exactly.
                let nearest = round_non_negative(raw);
                let pos = if (raw - nearest).abs() < 1e-9 * raw.max(1.0) { nearest } else { raw };
                // `pos ≥ 0`, so the cast's truncation is its floor (without a libm call).
                let j = (pos as usize).min(a.len() - 2);
                let frac = pos - j as f64;
                a[j] + (a[j + 1] - a[j]) * frac
            })
            .collect();
        Ok(Self { name: self.name.clone(), dt_s, acceleration_m_per_s2: samples })
    }

    /// Baseline correction: subtracts the linear acceleration baseline `p + q t` for which the
    /// ground, integrated from rest by the trapezoid rule, ends at rest where it started (zero
    /// final velocity and displacement). Removes the drift of records that were not
    /// baseline-corrected; a record with fewer than three samples is returned unchanged.
    #[must_use]
    pub fn baseline_corrected(&self) -> Self {
        let dt = self.dt_s;
        let a = &self.acceleration_m_per_s2;
        if a.len() < 3 {
            return self.clone();
        }
        let end = |f: &dyn Fn(usize) -> f64| {
            let (mut v, mut d) = (0.0, 0.0);
            for i in 1..a.len() {
                let v_new = v + 0.5 * dt * (f(i - 1) + f(i));
                d += 0.5 * dt * (v + v_new);
                v = v_new;
            }
            (v, d)
        };
        let (va, da) = end(&|i| a[i]);
        let (v1, d1) = end(&|_| 1.0);
        let (vt, dt_) = end(&|i| i as f64 * dt);
        let det = v1 * dt_ - vt * d1;
        let p = (va * dt_ - vt * da) / det;
        let q = (v1 * da - d1 * va) / det;
        let samples = a.iter().enumerate().map(|(i, x)| x - p - q * i as f64 * dt).collect();
        Self { name: self.name.clone(), dt_s: dt, acceleration_m_per_s2: samples }
    }

    /// Butterworth high-pass of `order` at `cutoff_hz` (rild-dsp biquads designed by the
    /// bilinear transform pre-warped at the cut-off): causal, as a shake-table controller
    /// applies it (docs/theory.md §10: order 2 at 0.25 Hz).
    pub fn highpassed_causal(&self, order: usize, cutoff_hz: f64) -> Result<Self, RecordError> {
        let sections: Vec<_> =
            Butterworth::<f64>::highpass(order, cutoff_hz, self.dt_s)?.sections().collect();
        let samples = rild_dsp::filter_sections(&sections, &self.acceleration_m_per_s2);
        Ok(Self { name: self.name.clone(), dt_s: self.dt_s, acceleration_m_per_s2: samples })
    }

    /// Zero-phase Butterworth high-pass for analysis (forward and backward pass: magnitude
    /// squared, no delay).
    pub fn highpassed_zero_phase(&self, order: usize, cutoff_hz: f64) -> Result<Self, RecordError> {
        let sections: Vec<_> =
            Butterworth::<f64>::highpass(order, cutoff_hz, self.dt_s)?.sections().collect();
        let samples = rild_dsp::filtfilt(&sections, &self.acceleration_m_per_s2)?;
        Ok(Self { name: self.name.clone(), dt_s: self.dt_s, acceleration_m_per_s2: samples })
    }

    /// Final velocity and displacement (m/s, m) integrated from rest by the trapezoid rule.
    pub fn integrated_end(&self) -> (f64, f64) {
        let a = &self.acceleration_m_per_s2;
        let (mut v, mut d) = (0.0, 0.0);
        for i in 1..a.len() {
            let v_new = v + 0.5 * self.dt_s * (a[i - 1] + a[i]);
            d += 0.5 * self.dt_s * (v + v_new);
            v = v_new;
        }
        (v, d)
    }
}

fn missing(dt: bool, npts: bool) -> &'static str {
    match (dt, npts) {
        (true, true) => "`dt_s` and `npts`",
        (true, false) => "`dt_s`",
        _ => "`npts`",
    }
}

/// `(npts, dt)` tokens of an AT2 fourth line in either of its two common layouts.
fn parse_at2_npts_dt(line: &str) -> Option<(String, String)> {
    let upper = line.to_ascii_uppercase();
    if upper.contains("NPTS=") {
        let after = |key: &str| {
            let i = upper.find(key)? + key.len();
            let rest = line[i..].trim_start();
            let end = rest.find(|c: char| c == ',' || c.is_whitespace()).unwrap_or(rest.len());
            Some(rest[..end].to_string())
        };
        Some((after("NPTS=")?, after("DT=")?))
    } else {
        let mut t = line.split_whitespace();
        Some((t.next()?.to_string(), t.next()?.to_string()))
    }
}

/// `x.round()` for `0 ≤ x < 2⁵²` (a resampling position), without `f64::round`'s libm call:
/// truncation is exact there, so is the remainder, and a remainder of ½ rounds up as `round`
/// does.
fn round_non_negative(x: f64) -> f64 {
    let whole = x as u64 as f64;
    if x - whole >= 0.5 { whole + 1.0 } else { whole }
}

/// Path of the shipped ground-motion fixtures (with `SOURCES.md`).
pub fn ground_motion_dir() -> PathBuf {
    crate::fixtures_dir().join("ground-motions")
}

#[cfg(test)]
mod tests;
