//! Fragilities from an IDA's curves: per limit state, each record's capacity (the intensity at
//! which its curve first passes the limit state), and per controller a lognormal fit by maximum
//! likelihood with right-censoring (curves that never passed).
//!
//! The intensity measure is the scaled record's PGA in g: the scale times the record file's own
//! peak (at its own sampling, before the study resamples it), over g₀ = 9.80665 m/s².

use serde::Serialize;

use super::Row;
use super::ida::{Curve, Ida, cell, passes, stopped};
use crate::StudyError;

/// What the outputs name as the intensity measure.
pub const INTENSITY_MEASURE: &str =
    "PGA of the scaled record in g (scale × the record file's peak |a_g| at its own sampling / 9.80665 m/s²)";

/// One record's capacity for one limit state under one controller.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Capacity {
    /// The limit state's name.
    pub limit_state: String,
    /// Record name or path.
    pub record: String,
    /// Controller name.
    pub controller: String,
    /// Scale at the capacity (linear interpolation of the column between the bracketing runs).
    pub scale: f64,
    /// The intensity at the capacity (g).
    pub pga_g: f64,
    /// The curve never passed the limit state: `pga_g` is its largest run's, a lower bound.
    pub censored: bool,
}

/// The lognormal fit of one controller under one limit state.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fit {
    /// The limit state's name.
    pub limit_state: String,
    /// Its column.
    pub column: String,
    /// Its threshold.
    pub value: f64,
    /// Controller name.
    pub controller: String,
    /// Capacities (one per record with a curve).
    pub n: usize,
    /// Of them, right-censored.
    pub n_censored: usize,
    /// Median capacity `exp(μ)` (g); `None` when not fitted (see `note`).
    pub median_pga_g: Option<f64>,
    /// Dispersion β (the standard deviation of ln capacity); `None` when not fitted.
    pub beta: Option<f64>,
    /// Why there is no fit, or empty.
    pub note: String,
}

/// Where `points` (`(scale, row)` sorted by scale) first pass `column > value`:
/// `(scale, censored)`. The capacity is interpolated linearly in the column between the run
/// before and the run passing (from zero response at zero scale below the first run). A run
/// that stopped with its column not above the value ended for another reason (a device's end
/// stops, a divergence limit) before this limit state was reached, so the capacity is only
/// known to exceed the last scale that ran through: right-censored there (at the stopped run's
/// own scale if it is the first). Never passed: the largest scale, censored.
pub fn capacity_scale(
    points: &[(f64, &Row)],
    column: &str,
    value: f64,
) -> Result<Option<(f64, bool)>, String> {
    let mut below = (0.0, 0.0);
    for &(scale, row) in points {
        if passes(row, column, value)? {
            let c = cell(row, column).unwrap_or(f64::NAN);
            if stopped(row) && !(c > value && c.is_finite()) {
                return Ok(Some((if below.0 > 0.0 { below.0 } else { scale }, true)));
            }
            let (s0, c0) = below;
            let t = if c > c0 { ((value - c0) / (c - c0)).clamp(0.0, 1.0) } else { 1.0 };
            return Ok(Some((s0 + t * (scale - s0), false)));
        }
        below = (scale, cell(row, column).unwrap_or(0.0));
    }
    Ok(points.last().map(|p| (p.0, true)))
}

/// Maximum-likelihood `(μ, β)` of a normal sample `y` with right-censored `censored` values
/// (each known only to exceed its value), by expectation–maximisation, which increases the
/// likelihood at every step. `Err` with the reason when there are fewer than two uncensored
/// values or they do not spread.
pub fn fit_normal_censored(y: &[f64], censored: &[f64]) -> Result<(f64, f64), String> {
    if y.len() < 2 {
        return Err(format!(
            "{} uncensored capacities ({} censored): a fit needs at least 2",
            y.len(),
            censored.len()
        ));
    }
    let n = (y.len() + censored.len()) as f64;
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let var = y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / y.len() as f64;
    if !(var.is_finite() && var > 0.0) {
        return Err(format!("the {} uncensored capacities are equal: no dispersion to fit", y.len()));
    }
    let (mut mu, mut sigma) = (mean, var.sqrt());
    let (sum_y, sum_y2) = (y.iter().sum::<f64>(), y.iter().map(|v| v * v).sum::<f64>());
    for _ in 0..100_000 {
        if censored.is_empty() {
            break;
        }
        let (mut s1, mut s2) = (sum_y, sum_y2);
        for &c in censored {
            let z = (c - mu) / sigma;
            let lambda = normal_pdf(z) / normal_sf(z);
            // E[Y | Y > c] and E[Y² | Y > c] of N(μ, σ²).
            s1 += mu + sigma * lambda;
            s2 += mu * mu + sigma * sigma + sigma * lambda * (c + mu);
        }
        let next_mu = s1 / n;
        let next_sigma = (s2 / n - next_mu * next_mu).max(0.0).sqrt();
        let change = (next_mu - mu).abs() + (next_sigma - sigma).abs();
        (mu, sigma) = (next_mu, next_sigma);
        if change < 1e-13 * (1.0 + mu.abs()) {
            break;
        }
    }
    if mu.is_finite() && sigma.is_finite() && sigma > 0.0 {
        Ok((mu, sigma))
    } else {
        Err(format!("the censored fit did not converge (μ = {mu}, β = {sigma})"))
    }
}

/// The log-likelihood of `(μ, σ)` for [`fit_normal_censored`]'s data.
pub fn log_likelihood(y: &[f64], censored: &[f64], mu: f64, sigma: f64) -> f64 {
    let density: f64 = y.iter().map(|v| normal_pdf((v - mu) / sigma).ln() - sigma.ln()).sum();
    density + censored.iter().map(|c| normal_sf((c - mu) / sigma).ln()).sum::<f64>()
}

fn normal_pdf(z: f64) -> f64 {
    (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// `P(Z > z)`, accurate in the upper tail (erfc, not 1 − Φ).
fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

/// The lognormal CDF with median `median` and dispersion `beta` at `x` > 0.
pub fn lognormal_cdf(x: f64, median: f64, beta: f64) -> f64 {
    if x <= 0.0 { 0.0 } else { 1.0 - normal_sf((x / median).ln() / beta) }
}

/// Capacities and fits of every limit state: `pga_g_at_unit_scale` gives each record's PGA at
/// scale 1 (g).
pub fn analyse(
    ida: &Ida,
    curves: &[Curve],
    pga_g_at_unit_scale: &dyn Fn(&str) -> Result<f64, StudyError>,
) -> Result<(Vec<Capacity>, Vec<Fit>), StudyError> {
    let mut capacities = Vec::new();
    let mut fits = Vec::new();
    for state in &ida.limit_states {
        for controller in &ida.controllers {
            let (mut y, mut censored) = (Vec::new(), Vec::new());
            for curve in curves.iter().filter(|c| &c.controller == controller) {
                let points = sorted_points(curve);
                let at = capacity_scale(&points, &state.column, state.value).map_err(|e| {
                    StudyError::Scenario {
                        path: "sweep".into(),
                        message: format!("ida.limit_states {}: {e}", state.name),
                    }
                })?;
                let Some((scale, is_censored)) = at else { continue };
                let pga_g = scale * pga_g_at_unit_scale(&curve.record)?;
                if is_censored {
                    censored.push(pga_g.ln());
                } else {
                    y.push(pga_g.ln());
                }
                capacities.push(Capacity {
                    limit_state: state.name.clone(),
                    record: curve.record.clone(),
                    controller: controller.clone(),
                    scale,
                    pga_g,
                    censored: is_censored,
                });
            }
            let fit = fit_normal_censored(&y, &censored);
            fits.push(Fit {
                limit_state: state.name.clone(),
                column: state.column.clone(),
                value: state.value,
                controller: controller.clone(),
                n: y.len() + censored.len(),
                n_censored: censored.len(),
                median_pga_g: fit.as_ref().ok().map(|f| f.0.exp()),
                beta: fit.as_ref().ok().map(|f| f.1),
                note: fit.err().unwrap_or_default(),
            });
        }
    }
    Ok((capacities, fits))
}

/// A curve's done runs sorted by scale.
pub fn sorted_points(curve: &Curve) -> Vec<(f64, &Row)> {
    let mut points: Vec<(f64, &Row)> = curve.done.iter().map(|(p, r)| (p.run.scale, r)).collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn without_censoring_the_fit_is_the_mean_and_population_std() {
        let y = [-1.2, -0.7, -0.9, -0.2, -1.6];
        let (mu, beta) = fit_normal_censored(&y, &[]).unwrap();
        let mean = y.iter().sum::<f64>() / 5.0;
        let std = (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 5.0).sqrt();
        assert_eq!((mu, beta), (mean, std));
        assert!(fit_normal_censored(&[0.3], &[0.1, 0.2]).unwrap_err().contains("1 uncensored"));
        assert!(fit_normal_censored(&[0.3, 0.3], &[]).unwrap_err().contains("equal"));
    }

    /// The censored fit maximises the likelihood: no point of a fine grid around it does better,
    /// and the grid's best point lies within a grid step of it.
    #[test]
    fn with_censoring_the_fit_is_the_maximum_of_the_likelihood_on_a_grid() {
        let y = [-1.2, -0.7, -0.9, -0.2, -1.6, -0.5];
        let censored = [-0.3, -0.1, 0.0];
        let (mu, beta) = fit_normal_censored(&y, &censored).unwrap();
        let best = log_likelihood(&y, &censored, mu, beta);
        let h = 2e-3;
        let mut grid_best = (f64::NEG_INFINITY, 0.0, 0.0);
        for i in -300..=300 {
            for j in -200..=200 {
                let (m, s) = (mu + f64::from(i) * h, beta + f64::from(j) * h);
                if s <= 0.0 {
                    continue;
                }
                let l = log_likelihood(&y, &censored, m, s);
                assert!(l <= best + 1e-12, "grid point ({m}, {s}) beats the fit: {l} > {best}");
                if l > grid_best.0 {
                    grid_best = (l, m, s);
                }
            }
        }
        assert!(
            (grid_best.1 - mu).abs() <= h && (grid_best.2 - beta).abs() <= h,
            "{grid_best:?} vs ({mu}, {beta})"
        );
        // Censoring at the top moves the median up from the uncensored mean.
        assert!(mu > y.iter().sum::<f64>() / 6.0);
    }

    #[test]
    fn the_capacity_is_interpolated_between_the_bracketing_runs() {
        let row = |drift: f64, stop: &str| {
            vec![("d".to_owned(), json!(drift)), ("stopped".to_owned(), json!(stop))]
        };
        let (a, b, c) = (row(0.01, ""), row(0.03, ""), row(0.02, "interlock"));
        // 0.02 is halfway from 0.01 (scale 0.2) to 0.03 (scale 0.4).
        assert_eq!(
            capacity_scale(&[(0.2, &a), (0.4, &b)], "d", 0.02).unwrap(),
            Some((0.30000000000000004, false))
        );
        // Below the first run: from zero at zero scale.
        assert_eq!(capacity_scale(&[(0.2, &a)], "d", 0.005).unwrap(), Some((0.1, false)));
        // A run stopped below the value ended first: censored at the last scale that ran through.
        assert_eq!(capacity_scale(&[(0.2, &a), (0.5, &c)], "d", 0.025).unwrap(), Some((0.2, true)));
        // Stopped above it, the stop is the crossing, interpolated as any other.
        assert_eq!(capacity_scale(&[(0.2, &a), (0.5, &c)], "d", 0.015).unwrap(), Some((0.35, false)));
        // Never passed: censored at the largest run.
        assert_eq!(capacity_scale(&[(0.2, &a), (0.4, &b)], "d", 0.05).unwrap(), Some((0.4, true)));
        assert!(capacity_scale(&[(0.2, &a)], "nope", 0.05).unwrap_err().contains("`nope`"));
    }
}
