//! The stop-and-go drive over a road whose class changes with distance (beyond the source).
//!
//! Speed: `cycles` times {ramp 0 → top, cruise, ramp top → 0, stand}; distance is the exact
//! integral of the piecewise-linear speed. Road: one ISO 8608 realisation of unit roughness
//! `h(x)` (waviness 2, the ISO band) scaled by `s(x) = √G_d(n₀)` of the class at `x`, the
//! classes taking equal shares of the distance and blending linearly over `transition_m`:
//! `z_r = s(x) h(x)`, `ż_r = v (s' h + s h')`.

use rild_structures::{ISO_8608_BAND_CYCLES_PER_M, RoadProfileConfig, Roughness};

use super::scenario::AdaptiveDriveSettings;
use super::simulate::RoadRecord;
use crate::StudyError;

/// The drive's input and what a figure needs to show it.
#[derive(Clone, Debug, PartialEq)]
pub struct Drive {
    /// The road under the wheel.
    pub road: RoadRecord,
    /// Speed (km/h) per sample.
    pub speed_kmh: Vec<f64>,
    /// Index into the settings' classes per sample.
    pub class_index: Vec<usize>,
    /// Distance driven (m).
    pub distance_m: f64,
}

/// Speed (m/s) at `t` within one cycle.
fn cycle_speed(s: &AdaptiveDriveSettings, t: f64) -> f64 {
    let top = s.top_speed_kmh / 3.6;
    let (a, c, b) = (s.accelerate_s, s.cruise_s, s.brake_s);
    if t < a {
        top * t / a
    } else if t < a + c {
        top
    } else if t < a + c + b {
        top * (1.0 - (t - a - c) / b)
    } else {
        0.0
    }
}

/// Builds the drive sampled every `dt_s`.
pub fn stop_and_go(s: &AdaptiveDriveSettings, dt_s: f64) -> Result<Drive, StudyError> {
    let period = s.accelerate_s + s.cruise_s + s.brake_s + s.stop_s;
    let steps = (s.cycles as f64 * period / dt_s).round() as usize + 1;
    let mut speed = Vec::with_capacity(steps);
    let mut distance = Vec::with_capacity(steps);
    let mut x = 0.0;
    for k in 0..steps {
        let t = k as f64 * dt_s;
        let v = cycle_speed(s, t % period);
        if k > 0 {
            // Trapezoid: exact for the piecewise-linear speed between its corners.
            x += 0.5 * (speed.last().copied().unwrap_or(0.0) + v) * dt_s;
        }
        speed.push(v);
        distance.push(x);
    }
    let total = x.max(1.0);
    let margin = 10.0;
    let profile = RoadProfileConfig {
        roughness: Roughness::Explicit(1.0),
        waviness: 2.0,
        length_m: total + margin,
        spacing_m: 0.05,
        band_low_cycles_per_m: ISO_8608_BAND_CYCLES_PER_M.0,
        band_high_cycles_per_m: ISO_8608_BAND_CYCLES_PER_M.1,
        seed: s.seed,
    }
    .generate()
    .map_err(|source| StudyError::Record { record: "adaptive drive road".into(), source })?;
    let classes = s.classes.len();
    let share = total / classes as f64;
    let scale = |i: usize| s.classes[i.min(classes - 1)].geometric_mean_m3().sqrt();
    // s(x) and s'(x): constant within a share, linear across each boundary's transition.
    let roughness = |x: f64| -> (f64, f64, usize) {
        let i = ((x / share) as usize).min(classes - 1);
        let half = 0.5 * s.transition_m;
        for boundary in [i, i + 1] {
            if boundary == 0 || boundary >= classes {
                continue;
            }
            let xb = boundary as f64 * share;
            if (x - xb).abs() < half {
                let (lo, hi) = (scale(boundary - 1), scale(boundary));
                let u = (x - xb + half) / s.transition_m;
                return (lo + (hi - lo) * u, (hi - lo) / s.transition_m, boundary);
            }
        }
        (scale(i), 0.0, i)
    };
    let mut z = Vec::with_capacity(steps);
    let mut zd = Vec::with_capacity(steps);
    let mut class_index = Vec::with_capacity(steps);
    for (&x, &v) in distance.iter().zip(&speed) {
        let (h, slope) = profile
            .elevation_and_slope_at(x)
            .map_err(|source| StudyError::Record { record: "adaptive drive road".into(), source })?;
        let (sc, sc_slope, i) = roughness(x);
        z.push(sc * h);
        zd.push(v * (sc_slope * h + sc * slope));
        class_index.push(i);
    }
    Ok(Drive {
        road: RoadRecord::new(dt_s, z, zd, false),
        speed_kmh: speed.iter().map(|v| v * 3.6).collect(),
        class_index,
        distance_m: total,
    })
}
