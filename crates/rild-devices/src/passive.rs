//! Passive elements (docs/devices.md §4, docs/theory.md §2 and §9): viscous dashpot, regularised
//! Coulomb friction, Maxwell element, ideal negative stiffness, curved-template negative
//! stiffness device (NSD) with friction, and inerter. All ignore the command input and
//! follow the resisting sign convention of [`Device`].

use rild_dsp::Process;
use serde::{Deserialize, Serialize};

use crate::error::{Check, Error};
use crate::{CommandUnit, Device, DeviceInput, Status};

macro_rules! passive_device {
    ($t:ty) => {
        impl Device for $t {
            fn command_unit(&self) -> CommandUnit {
                CommandUnit::None
            }
            fn status(&self) -> Status {
                self.status
            }
            fn clear_status(&mut self) {
                self.status = Status::default();
            }
            fn reset(&mut self) {
                self.reset_state();
                self.status = Status::default();
            }
        }
    };
}

/// Flags a non-finite input; returns `true` when the sample must be skipped.
#[inline]
fn reject(status: &mut Status, x: &DeviceInput) -> bool {
    if x.is_finite() {
        false
    } else {
        status.non_finite_input = true;
        true
    }
}

/// Viscous dashpot `F = c·v`. Stateless apart from the status flags.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscousConfig {
    /// Damping coefficient `c` (N·s/m, ≥ 0).
    pub damping_n_s_per_m: f64,
}

impl ViscousConfig {
    /// Validates and builds (`dt_s` is only checked: the element is algebraic).
    ///
    /// ```
    /// use rild_devices::{Device, DeviceInput, ViscousConfig};
    /// use rild_dsp::Process;
    /// let mut d = ViscousConfig { damping_n_s_per_m: 3134.0 }.build(0.0005).unwrap();
    /// assert_eq!(d.process(DeviceInput::motion(0.0, 0.5)), 1567.0);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<Viscous, Error> {
        let c = Check("viscous");
        c.positive("dt_s", dt_s)?;
        Ok(Viscous {
            c: c.non_negative("damping_n_s_per_m", self.damping_n_s_per_m)?,
            force: 0.0,
            status: Status::default(),
        })
    }
}

/// Built viscous dashpot; see [`ViscousConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscous {
    c: f64,
    force: f64,
    status: Status,
}

impl Viscous {
    fn reset_state(&mut self) {
        self.force = 0.0;
    }
}

impl Process<DeviceInput, f64> for Viscous {
    fn process(&mut self, x: DeviceInput) -> f64 {
        if !reject(&mut self.status, &x) {
            self.force = self.c * x.velocity_m_per_s;
        }
        self.force
    }
}
passive_device!(Viscous);

/// Coulomb friction `F = μN·sgn(v)`, regularised as `F = μN·tanh(v/v_ε)`.
///
/// The regularisation makes the element a smooth, strictly dissipative function of velocity
/// (`F·v ≥ 0`) that a fixed-step integrator can handle; within `|v| ≲ v_ε` it behaves like a
/// dashpot of coefficient `μN/v_ε`. Results converge to the discontinuous law as `v_ε → 0`
/// (tested: energy per cycle tends to `4 μN u₀`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoulombConfig {
    /// Friction force `μN` (N, ≥ 0).
    pub friction_force_n: f64,
    /// Regularisation velocity `v_ε` (m/s, > 0). Default 1 mm/s.
    #[serde(default = "default_regularisation")]
    pub regularisation_velocity_m_per_s: f64,
}

fn default_regularisation() -> f64 {
    1e-3
}

impl CoulombConfig {
    /// Validates and builds.
    ///
    /// ```
    /// use rild_devices::{CoulombConfig, DeviceInput};
    /// use rild_dsp::Process;
    /// let cfg = CoulombConfig { friction_force_n: 981.0, regularisation_velocity_m_per_s: 1e-3 };
    /// let mut d = cfg.build(0.0005).unwrap();
    /// assert!((d.process(DeviceInput::motion(0.0, 0.1)) - 981.0).abs() < 1e-6);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<Coulomb, Error> {
        let c = Check("coulomb");
        c.positive("dt_s", dt_s)?;
        Ok(Coulomb {
            force_n: c.non_negative("friction_force_n", self.friction_force_n)?,
            inv_v_eps: 1.0
                / c.positive("regularisation_velocity_m_per_s", self.regularisation_velocity_m_per_s)?,
            force: 0.0,
            status: Status::default(),
        })
    }
}

/// Built regularised Coulomb element; see [`CoulombConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coulomb {
    force_n: f64,
    inv_v_eps: f64,
    force: f64,
    status: Status,
}

impl Coulomb {
    fn reset_state(&mut self) {
        self.force = 0.0;
    }
}

impl Process<DeviceInput, f64> for Coulomb {
    fn process(&mut self, x: DeviceInput) -> f64 {
        if !reject(&mut self.status, &x) {
            self.force = self.force_n * (x.velocity_m_per_s * self.inv_v_eps).tanh();
        }
        self.force
    }
}
passive_device!(Coulomb);

/// How the Maxwell element is discretised. Both give `F[n] = e·F[n−1] + g·(x[n] − x[n−1])`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum MaxwellDiscretisation {
    /// Exact for displacement varying linearly within each sample: `e = exp(−Δt/τ)`,
    /// `g = c_M (1 − e)/Δt`, `τ = c_M/k_M`.
    #[default]
    ExactPiecewiseLinear,
    /// Bilinear transform pre-warped at the element's corner `k_M/c_M`: `t = tan(Δt/(2τ))`,
    /// `e = (1 − t)/(1 + t)`, `g = k_M/(1 + t)`. With `k_N = −ηk`, `k_M = 2ηk`, `c_M = 2ηk/ω_f`
    /// in parallel this is algebraically the pre-warped all-pass of docs/theory.md §6.
    PrewarpedBilinear,
}

/// Maxwell element: spring `k_M` in series with dashpot `c_M`.
///
/// State: the force `F = k_M (x − x_d) = c_M ẋ_d` (equivalently the dashpot displacement
/// `x_d`) and the previous displacement. Continuous law `Ḟ = k_M ẋ − F/τ`, `τ = c_M/k_M`.
/// Starts relaxed (`F = 0`) at `x = 0`. Uses only the displacement input.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaxwellConfig {
    /// Spring stiffness `k_M` (N/m, > 0).
    pub stiffness_n_per_m: f64,
    /// Dashpot coefficient `c_M` (N·s/m, > 0).
    pub damping_n_s_per_m: f64,
    /// Discretisation; default exact for piecewise-linear displacement.
    #[serde(default)]
    pub discretisation: MaxwellDiscretisation,
}

impl MaxwellConfig {
    /// The docs/theory.md §9 element that, with [`NegativeStiffnessConfig`] `k_N = −ηk` in
    /// parallel, realises the CFB force: `k_M = 2ηk`, `c_M = 2ηk/ω_f`.
    ///
    /// ```
    /// let m = rild_devices::MaxwellConfig::cfb_equivalent(4910.0, 1.5708);
    /// assert_eq!(m.stiffness_n_per_m, 9820.0);
    /// ```
    pub fn cfb_equivalent(eta_k_n_per_m: f64, omega_f_rad_s: f64) -> Self {
        Self {
            stiffness_n_per_m: 2.0 * eta_k_n_per_m,
            damping_n_s_per_m: 2.0 * eta_k_n_per_m / omega_f_rad_s,
            discretisation: MaxwellDiscretisation::default(),
        }
    }

    /// Validates and builds for sample period `dt_s`.
    ///
    /// ```
    /// use rild_devices::{DeviceInput, MaxwellConfig, MaxwellDiscretisation};
    /// use rild_dsp::Process;
    /// let cfg = MaxwellConfig {
    ///     stiffness_n_per_m: 1000.0,
    ///     damping_n_s_per_m: 10.0,
    ///     discretisation: MaxwellDiscretisation::ExactPiecewiseLinear,
    /// };
    /// let mut m = cfg.build(0.001).unwrap();
    /// // A ramp at 1 m/s: F → c_M·v = 10 N after a few τ = 10 ms.
    /// let f = (1..=200).map(|i| m.process(DeviceInput::motion(f64::from(i) * 1e-3, 1.0))).last().unwrap();
    /// assert!((f - 10.0).abs() < 1e-6);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<Maxwell, Error> {
        let c = Check("maxwell");
        let dt = c.positive("dt_s", dt_s)?;
        let k = c.positive("stiffness_n_per_m", self.stiffness_n_per_m)?;
        let cm = c.positive("damping_n_s_per_m", self.damping_n_s_per_m)?;
        let ratio = dt * k / cm;
        let (e, g) = match self.discretisation {
            MaxwellDiscretisation::ExactPiecewiseLinear => {
                let one_minus_e = -(-ratio).exp_m1();
                (1.0 - one_minus_e, cm * one_minus_e / dt)
            }
            MaxwellDiscretisation::PrewarpedBilinear => {
                if ratio >= core::f64::consts::PI {
                    return Err(c.inconsistent(
                        "damping_n_s_per_m",
                        cm,
                        "corner k_M/c_M must lie below the Nyquist frequency π/Δt for the bilinear design",
                    ));
                }
                let t = (0.5 * ratio).tan();
                ((1.0 - t) / (1.0 + t), k / (1.0 + t))
            }
        };
        Ok(Maxwell { e, g, stiffness: k, x_prev: 0.0, force: 0.0, status: Status::default() })
    }
}

/// Built Maxwell element; see [`MaxwellConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Maxwell {
    e: f64,
    g: f64,
    stiffness: f64,
    x_prev: f64,
    force: f64,
    status: Status,
}

impl Maxwell {
    fn reset_state(&mut self) {
        self.x_prev = 0.0;
        self.force = 0.0;
    }

    /// Energy stored in the spring, `F²/(2 k_M)` (J).
    pub fn stored_energy_j(&self) -> f64 {
        0.5 * self.force * self.force / self.stiffness
    }

    /// The update coefficients `(e, g)` of `F[n] = e·F[n−1] + g·(x[n] − x[n−1])`.
    pub fn coefficients(&self) -> (f64, f64) {
        (self.e, self.g)
    }
}

impl Process<DeviceInput, f64> for Maxwell {
    fn process(&mut self, x: DeviceInput) -> f64 {
        if !reject(&mut self.status, &x) {
            self.force = self.e * self.force + self.g * (x.displacement_m - self.x_prev);
            self.x_prev = x.displacement_m;
        }
        self.force
    }
}
passive_device!(Maxwell);

/// Ideal linear negative stiffness `F = k_N·x`, `k_N < 0` (it pushes away from the origin).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NegativeStiffnessConfig {
    /// Stiffness `k_N` (N/m, < 0).
    pub stiffness_n_per_m: f64,
}

impl NegativeStiffnessConfig {
    /// Validates (`k_N` finite and strictly negative) and builds.
    ///
    /// ```
    /// use rild_devices::{DeviceInput, NegativeStiffnessConfig};
    /// use rild_dsp::Process;
    /// let mut n = NegativeStiffnessConfig { stiffness_n_per_m: -4910.0 }.build(0.0005).unwrap();
    /// assert_eq!(n.process(DeviceInput::motion(0.1, 0.0)), -491.0);
    /// assert!(NegativeStiffnessConfig { stiffness_n_per_m: 1.0 }.build(0.0005).is_err());
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<NegativeStiffness, Error> {
        let c = Check("negative_stiffness");
        c.positive("dt_s", dt_s)?;
        let k = c.finite("stiffness_n_per_m", self.stiffness_n_per_m)?;
        if k >= 0.0 {
            return Err(c.inconsistent("stiffness_n_per_m", k, "must be strictly negative"));
        }
        Ok(NegativeStiffness { k, force: 0.0, status: Status::default() })
    }
}

/// Built ideal negative stiffness; see [`NegativeStiffnessConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NegativeStiffness {
    k: f64,
    force: f64,
    status: Status,
}

impl NegativeStiffness {
    fn reset_state(&mut self) {
        self.force = 0.0;
    }
}

impl Process<DeviceInput, f64> for NegativeStiffness {
    fn process(&mut self, x: DeviceInput) -> f64 {
        if !reject(&mut self.status, &x) {
            self.force = self.k * x.displacement_m;
        }
        self.force
    }
}
passive_device!(NegativeStiffness);

/// Curved-template negative stiffness device (docs/theory.md §9).
///
/// A spring of stiffness `k_s`, pre-compressed by `ΔL` at the origin, presses a roller on a
/// template of height `f(x) = h cos(πx/L)`. Compression `c(x) = ΔL − f(0) + f(x)`, slope
/// angle `α = atan f'(x)`. The roller's statics (vertical spring force `k_s c`, normal
/// reaction `N`, friction `μN` along the template, `s = tanh(v/v_ε)` for its direction) give
/// `N = k_s c/(cos α − μ s sin α)` and the force (resisting convention)
/// `F = N (sin α + μ s cos α) = k_s c (f' + μ s)/(1 − μ s f')`, which is
/// `k_s c f' + μ s k_s c (1 + f'²) + O(μ²)`. Without friction it is conservative with
/// potential `U = k_s c²/2`. Requires `μ h π/L < 1`: beyond it the roller self-locks on the
/// template's steepest slope (the denominator reaches zero). Valid for `|x| ≤ stroke_m` (default `L`, where the template ends);
/// beyond that the stroke flag is raised and the formula is still evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TemplateNsdConfig {
    /// Spring stiffness `k_s` (N/m, > 0). Default 8 kN/m.
    pub spring_stiffness_n_per_m: f64,
    /// Spring pre-compression at the origin `ΔL` (m, > 0). Default 0.6 m.
    pub precompression_m: f64,
    /// Template height amplitude `h` (m, > 0, ≤ ΔL/2 so the spring stays compressed). Default 0.3 m.
    pub template_height_m: f64,
    /// Template half-wavelength `L` (m, > 0). Default 1.7 m.
    pub template_half_period_m: f64,
    /// Friction coefficient `μ` (≥ 0). Default 0.
    pub friction_coefficient: f64,
    /// Friction regularisation velocity `v_ε` (m/s, > 0). Default 1 mm/s.
    pub regularisation_velocity_m_per_s: f64,
    /// Valid stroke (m, > 0). Default 1.7 m.
    pub stroke_m: f64,
}

impl Default for TemplateNsdConfig {
    fn default() -> Self {
        Self {
            spring_stiffness_n_per_m: 8000.0,
            precompression_m: 0.6,
            template_height_m: 0.3,
            template_half_period_m: 1.7,
            friction_coefficient: 0.0,
            regularisation_velocity_m_per_s: 1e-3,
            stroke_m: 1.7,
        }
    }
}

impl TemplateNsdConfig {
    /// Validates and builds.
    ///
    /// ```
    /// use rild_devices::{DeviceInput, TemplateNsdConfig};
    /// use rild_dsp::Process;
    /// let mut nsd = TemplateNsdConfig::default().build(0.0005).unwrap();
    /// let f = nsd.process(DeviceInput::motion(1e-4, 0.0));
    /// assert!((f / 1e-4 + 4918.4).abs() < 1.0); // slope ≈ −4.92 kN/m
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<TemplateNsd, Error> {
        let c = Check("template_nsd");
        c.positive("dt_s", dt_s)?;
        let ks = c.positive("spring_stiffness_n_per_m", self.spring_stiffness_n_per_m)?;
        let dl = c.positive("precompression_m", self.precompression_m)?;
        let h = c.positive("template_height_m", self.template_height_m)?;
        if 2.0 * h > dl {
            return Err(c.inconsistent(
                "template_height_m",
                h,
                "must be at most precompression_m/2, or the spring loses contact inside the template",
            ));
        }
        let l = c.positive("template_half_period_m", self.template_half_period_m)?;
        let mu = c.non_negative("friction_coefficient", self.friction_coefficient)?;
        if mu * h * core::f64::consts::PI / l >= 1.0 {
            return Err(c.inconsistent(
                "friction_coefficient",
                mu,
                "must be below L/(π h), or the roller self-locks where the template is steepest",
            ));
        }
        Ok(TemplateNsd {
            ks,
            c0: dl - h,
            h,
            wavenumber: core::f64::consts::PI / l,
            mu,
            inv_v_eps: 1.0
                / c.positive("regularisation_velocity_m_per_s", self.regularisation_velocity_m_per_s)?,
            stroke: c.positive("stroke_m", self.stroke_m)?,
            force: 0.0,
            status: Status::default(),
        })
    }
}

/// Built template NSD; see [`TemplateNsdConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TemplateNsd {
    ks: f64,
    c0: f64,
    h: f64,
    wavenumber: f64,
    mu: f64,
    inv_v_eps: f64,
    stroke: f64,
    force: f64,
    status: Status,
}

impl TemplateNsd {
    fn reset_state(&mut self) {
        self.force = 0.0;
    }

    /// Spring compression `c(x)` (m) and template slope `f'(x)`.
    fn geometry(&self, x: f64) -> (f64, f64) {
        let (s, co) = (self.wavenumber * x).sin_cos();
        (self.c0 + self.h * co, -self.h * self.wavenumber * s)
    }

    /// Friction-free force `k_s c(x) f'(x)` (N) at displacement `x_m`.
    pub fn elastic_force_n(&self, x_m: f64) -> f64 {
        let (c, fp) = self.geometry(x_m);
        self.ks * c * fp
    }

    /// Tangent stiffness of the friction-free force, `k_s (f'² + c f'')` (N/m).
    pub fn tangent_stiffness_n_per_m(&self, x_m: f64) -> f64 {
        let (c, fp) = self.geometry(x_m);
        let fpp = -self.h * self.wavenumber * self.wavenumber * (self.wavenumber * x_m).cos();
        self.ks * (fp * fp + c * fpp)
    }

    /// Potential energy `k_s c(x)²/2` (J), relative to nothing: differences are the stored work.
    pub fn potential_energy_j(&self, x_m: f64) -> f64 {
        let (c, _) = self.geometry(x_m);
        0.5 * self.ks * c * c
    }
}

impl Process<DeviceInput, f64> for TemplateNsd {
    fn process(&mut self, x: DeviceInput) -> f64 {
        if reject(&mut self.status, &x) {
            return self.force;
        }
        if x.displacement_m.abs() > self.stroke {
            self.status.stroke_exceeded = true;
        }
        let (c, fp) = self.geometry(x.displacement_m);
        // N (sin α + μ s cos α) with N = k_s c/(cos α − μ s sin α), divided through by cos α;
        // at μ = 0 this is k_s c f' to the bit.
        let mu_s = self.mu * (x.velocity_m_per_s * self.inv_v_eps).tanh();
        self.force = self.ks * c * (fp + mu_s) / (1.0 - mu_s * fp);
        self.force
    }
}
passive_device!(TemplateNsd);

/// Inerter `F = b·ẍ`, with the acceleration taken as the backward difference of the velocity
/// input, `(v[n] − v[n−1])/Δt` (first order; exact for velocity varying linearly within each
/// sample, where it is the mean acceleration over the sample). Starts at rest (`v = 0`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InerterConfig {
    /// Inertance `b` (kg, ≥ 0).
    pub inertance_kg: f64,
}

impl InerterConfig {
    /// Validates and builds for sample period `dt_s`.
    ///
    /// ```
    /// use rild_devices::{DeviceInput, InerterConfig};
    /// use rild_dsp::Process;
    /// let mut b = InerterConfig { inertance_kg: 100.0 }.build(0.01).unwrap();
    /// assert!((b.process(DeviceInput::motion(0.0, 0.1)) - 1000.0).abs() < 1e-9);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<Inerter, Error> {
        let c = Check("inerter");
        let dt = c.positive("dt_s", dt_s)?;
        Ok(Inerter {
            b_over_dt: c.non_negative("inertance_kg", self.inertance_kg)? / dt,
            v_prev: 0.0,
            force: 0.0,
            status: Status::default(),
        })
    }
}

/// Built inerter; see [`InerterConfig`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inerter {
    b_over_dt: f64,
    v_prev: f64,
    force: f64,
    status: Status,
}

impl Inerter {
    fn reset_state(&mut self) {
        self.v_prev = 0.0;
        self.force = 0.0;
    }
}

impl Process<DeviceInput, f64> for Inerter {
    fn process(&mut self, x: DeviceInput) -> f64 {
        if !reject(&mut self.status, &x) {
            self.force = self.b_over_dt * (x.velocity_m_per_s - self.v_prev);
            self.v_prev = x.velocity_m_per_s;
        }
        self.force
    }
}
passive_device!(Inerter);
