//! The exact step of one oscillator as a linear map computed once per period:
//! `[u₁, v₁] = Φ [u₀, v₀] + g₀ a₀ + g₁ a₁` for `a_g` linear from `a₀` to `a₁` over the step.
//!
//! The closed form (Nigam & Jennings) builds the input coefficients from terms of size
//! `2ζ/(ω³Δt)` that cancel to the coefficient's `Δt²/6`: a relative error of about
//! `12ζ/(ωΔt)³` ulps, 2e-5 at `T = 10 s`, `Δt = 0.5 ms`. Below [`SERIES_BELOW`] the
//! coefficients therefore come from the power series of the same exact solution,
//! `Φ = Σ (AΔt)ᵏ/k!`, `g₀ = Σ (AΔt)ᵏ Δt (k+1)/(k+2)! b`, `g₁ = Σ (AΔt)ᵏ Δt/(k+2)! b`
//! (`A = [[0, 1], [−ω², −2ζω]]`, `b = [0, −1]`), whose terms shrink from the first; above it
//! the closed form's cancellation is below `12/0.125 ≈ 100` ulps.

/// `ωΔt` below which the coefficients are summed as a series.
pub(super) const SERIES_BELOW: f64 = 0.5;

/// Terms of the series: at `ωΔt < 0.5`, `‖AΔt‖ < 1.5` and `1.5³⁰/30! < 1e-18`.
const SERIES_TERMS: u32 = 30;

/// One oscillator's step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Step {
    /// `Φ` row-major.
    pub phi: [f64; 4],
    /// Coefficients of `a₀` on `(u, v)`.
    pub g0: [f64; 2],
    /// Coefficients of `a₁` on `(u, v)`.
    pub g1: [f64; 2],
    /// `ω`.
    pub omega: f64,
    /// Absolute acceleration `−ω² u − 2ζω v`: the coefficients `(−ω², −2ζω)`.
    pub accel: [f64; 2],
}

impl Step {
    pub fn new(period_s: f64, zeta: f64, dt: f64) -> Self {
        let omega = core::f64::consts::TAU / period_s;
        let (phi, g0, g1) =
            if omega * dt < SERIES_BELOW { series(omega, zeta, dt) } else { closed_form(omega, zeta, dt) };
        Self { phi, g0, g1, omega, accel: [-omega * omega, -2.0 * zeta * omega] }
    }

    /// `(u, v)` one step on, the input going from `a0` to `a1`.
    #[inline]
    pub fn advance(&self, (u, v): (f64, f64), a0: f64, a1: f64) -> (f64, f64) {
        let p = &self.phi;
        (
            p[0] * u + p[1] * v + self.g0[0] * a0 + self.g1[0] * a1,
            p[2] * u + p[3] * v + self.g0[1] * a0 + self.g1[1] * a1,
        )
    }

    /// `ü + a_g = −ω² u − 2ζω v`.
    #[inline]
    pub fn absolute_acceleration(&self, (u, v): (f64, f64)) -> f64 {
        self.accel[0] * u + self.accel[1] * v
    }
}

type Coefficients = ([f64; 4], [f64; 2], [f64; 2]);

fn series(omega: f64, zeta: f64, dt: f64) -> Coefficients {
    let a = [0.0, dt, -omega * omega * dt, -2.0 * zeta * omega * dt];
    // `P = (AΔt)ᵏ`, `f = 1/(k+2)!`.
    let mut p = [1.0, 0.0, 0.0, 1.0];
    let (mut phi, mut g0, mut g1) = ([0.0; 4], [0.0; 2], [0.0; 2]);
    let mut k_factorial = 1.0;
    for k in 0..SERIES_TERMS {
        let k = f64::from(k);
        let f = 1.0 / (k_factorial * (k + 1.0) * (k + 2.0));
        for (s, pk) in phi.iter_mut().zip(&p) {
            *s += pk / k_factorial;
        }
        // `P b` with `b = [0, −1]` is minus P's second column.
        let pb = [-p[1], -p[3]];
        for i in 0..2 {
            g0[i] += pb[i] * dt * (k + 1.0) * f;
            g1[i] += pb[i] * dt * f;
        }
        p = [
            p[0] * a[0] + p[1] * a[2],
            p[0] * a[1] + p[1] * a[3],
            p[2] * a[0] + p[3] * a[2],
            p[2] * a[1] + p[3] * a[3],
        ];
        k_factorial *= k + 1.0;
    }
    (phi, g0, g1)
}

/// The closed-form step of a state `(u, v)` under `a_g` from `a0` to `a1`: the particular
/// solution of the linear input plus the free oscillation matching the rest. Evaluated on the
/// unit states and inputs it gives the map's coefficients.
pub(super) fn closed_form_step(
    omega: f64,
    zeta: f64,
    dt: f64,
    (u, v): (f64, f64),
    a0: f64,
    a1: f64,
) -> (f64, f64) {
    let omega_d = omega * (1.0 - zeta * zeta).sqrt();
    let decay = (-zeta * omega * dt).exp();
    let (c, s) = (decay * (omega_d * dt).cos(), decay * (omega_d * dt).sin());
    let w2 = omega * omega;
    let q = (a1 - a0) / dt;
    let up0 = -a0 / w2 + 2.0 * zeta * q / (w2 * omega);
    let vp = -q / w2;
    let a = u - up0;
    let b = (v - vp + zeta * omega * a) / omega_d;
    let u1 = up0 + vp * dt + a * c + b * s;
    let v1 = vp + (omega_d * b - zeta * omega * a) * c - (omega_d * a + zeta * omega * b) * s;
    (u1, v1)
}

fn closed_form(omega: f64, zeta: f64, dt: f64) -> Coefficients {
    let at = |state, a0, a1| closed_form_step(omega, zeta, dt, state, a0, a1);
    let (cu, cv) = (at((1.0, 0.0), 0.0, 0.0), at((0.0, 1.0), 0.0, 0.0));
    let (h0, h1) = (at((0.0, 0.0), 1.0, 0.0), at((0.0, 0.0), 0.0, 1.0));
    ([cu.0, cv.0, cu.1, cv.1], [h0.0, h0.1], [h1.0, h1.1])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On both sides of the switch the two ways agree to the closed form's cancellation,
    /// about `12ζ/(ωΔt)³` ulps of each coefficient's own size (taken ×10, plus 50 ulps for the
    /// rest of either sum).
    #[test]
    fn series_and_closed_form_agree_near_the_switch() {
        for zeta in [0.0, 0.05, 0.5, 0.999] {
            for x in [0.3 * SERIES_BELOW, 0.99 * SERIES_BELOW, SERIES_BELOW, 1.5 * SERIES_BELOW] {
                let (omega, dt) = (7.0, x / 7.0);
                let (s, c) = (series(omega, zeta, dt), closed_form(omega, zeta, dt));
                let ulps = f64::EPSILON * (50.0 + 120.0 / (x * x * x));
                // Sizes: Φ ~ [1, 1/ω, ω, 1]; a coefficient of u ~ Δt²/(1 + (ωΔt)²), of v ~ Δt/(1 + ωΔt).
                let phi_size = [1.0, 1.0 / omega, omega, 1.0];
                let g_size = [dt * dt / (1.0 + x * x), dt / (1.0 + x)];
                for i in 0..4 {
                    assert!((s.0[i] - c.0[i]).abs() <= ulps * phi_size[i], "ζ={zeta} ωΔt={x}: Φ[{i}]");
                }
                for i in 0..2 {
                    assert!((s.1[i] - c.1[i]).abs() <= ulps * g_size[i], "ζ={zeta} ωΔt={x}: g₀[{i}]");
                    assert!((s.2[i] - c.2[i]).abs() <= ulps * g_size[i], "ζ={zeta} ωΔt={x}: g₁[{i}]");
                }
            }
        }
    }

    /// A constant input at a long period and a short step (`ωΔt = 3e-4`, where the closed
    /// form's input coefficients are off by about 2e-5): stepped for 60 s the series' `u`
    /// settles on `−a/ω²` to 1e-7, the transient left (`e^{−ζω·60 s}` ≈ 7e-9) plus the
    /// rounding of `Φ` next to the identity (1 ulp over `(ωΔt)²/2`, 3e-9).
    #[test]
    fn static_gain_at_a_long_period_and_a_short_step() {
        let (period, zeta, dt) = (10.0, 0.5, 0.0005);
        let s = Step::new(period, zeta, dt);
        let omega = core::f64::consts::TAU / period;
        let exact = -1.0 / (omega * omega);
        let mut state = (0.0, 0.0);
        for _ in 0..120_000 {
            state = s.advance(state, 1.0, 1.0);
        }
        assert!((state.0 - exact).abs() < 1e-7 * exact.abs(), "{} vs {exact}", state.0);
    }
}
