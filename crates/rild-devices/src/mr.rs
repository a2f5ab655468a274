//! Magnetorheological dampers of docs/devices.md §1 (small, voltage driven) and §2 (representative
//! 200 kN, current driven through a voltage-limited coil driver).

use rild_dsp::Process;
use serde::{Deserialize, Serialize};

use crate::error::{Check, Error};
use crate::linear::{Zoh, lag_coefficient};
use crate::{CommandUnit, Device, DeviceInput, Status};

/// Small long-stroke MR damper (docs/devices.md §1): Bingham element with smoothed friction,
/// `F = f_MR(V_eff)·tanh(v/v₀) + c₀ v`, `f_MR(V) = a₂V² + a₁V + a₀` (kN, from the
/// characterisation tests), with `V_eff` following the command voltage through a first-order
/// lag (coil and fluid), integrated exactly for a command held over each sample.
///
/// Command: coil voltage (V), admissible `[0, max_voltage_v]`; outside it is clipped and the
/// command flag raised. Stroke `±stroke_m`; beyond it the stroke flag is raised (the motion is
/// imposed by the test rig, so the model keeps computing the force).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SmallMrDamperConfig {
    /// `[a₀, a₁, a₂]` of `f_MR(V)` in kN, kN/V, kN/V². Default `[0.0489, 0.0072, 0.0001]`.
    pub force_coefficients_kn: [f64; 3],
    /// Time constant of the voltage-to-field lag (s, > 0). Default 3 ms ("responds very quickly").
    pub lag_time_constant_s: f64,
    /// Smoothing velocity `v₀` of the friction term (m/s, > 0). Default 10 mm/s.
    pub smoothing_velocity_m_per_s: f64,
    /// Viscous coefficient `c₀` (N·s/m, ≥ 0), added to the source's force law. Default 0: the
    /// source's Eq. 6.1 gives the damper's *total* force, nominally independent of velocity, and
    /// the tracking law (Eq. 6.2) inverts exactly that; a `c₀ > 0` is a force the law does not
    /// know of (docs/devices.md §1).
    pub viscous_damping_n_s_per_m: f64,
    /// Largest admissible command (V, > 0). Default 50 V.
    pub max_voltage_v: f64,
    /// Half stroke (m, > 0). Default 0.4 m.
    pub stroke_m: f64,
}

impl Default for SmallMrDamperConfig {
    fn default() -> Self {
        Self {
            force_coefficients_kn: [0.0489, 0.0072, 0.0001],
            lag_time_constant_s: 0.003,
            smoothing_velocity_m_per_s: 0.01,
            viscous_damping_n_s_per_m: 0.0,
            max_voltage_v: 50.0,
            stroke_m: 0.4,
        }
    }
}

impl SmallMrDamperConfig {
    /// Validates and builds for sample period `dt_s`.
    ///
    /// ```
    /// use rild_devices::{DeviceInput, SmallMrDamperConfig};
    /// use rild_dsp::Process;
    /// let mut d = SmallMrDamperConfig::default().build(0.0005).unwrap();
    /// let mut f = 0.0;
    /// for _ in 0..200 {
    ///     f = d.process(DeviceInput { displacement_m: 0.0, velocity_m_per_s: 0.3, command: 30.0 });
    /// }
    /// // f_MR(30 V) = 0.3549 kN (tanh(v/v₀) = 1 to 1e-13 at 0.3 m/s).
    /// assert!((f - 354.9).abs() < 0.5);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<SmallMrDamper, Error> {
        let c = Check("small_mr_damper");
        let dt = c.positive("dt_s", dt_s)?;
        let [a0, a1, a2] = self.force_coefficients_kn;
        c.non_negative("force_coefficients_kn[0]", a0)?;
        c.finite("force_coefficients_kn[1]", a1)?;
        c.finite("force_coefficients_kn[2]", a2)?;
        let v_max = c.positive("max_voltage_v", self.max_voltage_v)?;
        // f_MR must stay non-negative over the command range, or the element would generate energy.
        let f_max = a0 + a1 * v_max + a2 * v_max * v_max;
        let v_vertex = if a2 > 0.0 { (-a1 / (2.0 * a2)).clamp(0.0, v_max) } else { 0.0 };
        let f_vertex = a0 + a1 * v_vertex + a2 * v_vertex * v_vertex;
        if f_max < 0.0 || f_vertex < 0.0 {
            return Err(c.inconsistent(
                "force_coefficients_kn",
                f_max.min(f_vertex),
                "f_MR(V) must be ≥ 0 on [0, max_voltage_v]",
            ));
        }
        Ok(SmallMrDamper {
            coeff_n: [1e3 * a0, 1e3 * a1, 1e3 * a2],
            lag: lag_coefficient(c.positive("lag_time_constant_s", self.lag_time_constant_s)?, dt),
            inv_v0: 1.0 / c.positive("smoothing_velocity_m_per_s", self.smoothing_velocity_m_per_s)?,
            c0: c.non_negative("viscous_damping_n_s_per_m", self.viscous_damping_n_s_per_m)?,
            v_max,
            stroke: c.positive("stroke_m", self.stroke_m)?,
            v_eff: 0.0,
            force: 0.0,
            status: Status::default(),
        })
    }
}

/// Built small MR damper; see [`SmallMrDamperConfig`]. State: effective voltage `V_eff` (V).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmallMrDamper {
    coeff_n: [f64; 3],
    lag: f64,
    inv_v0: f64,
    c0: f64,
    v_max: f64,
    stroke: f64,
    v_eff: f64,
    force: f64,
    status: Status,
}

impl SmallMrDamper {
    /// Effective (lagged) voltage `V_eff` (V).
    pub fn effective_voltage_v(&self) -> f64 {
        self.v_eff
    }

    /// Yield force `f_MR(V)` (N) at a steady voltage `voltage_v`.
    pub fn yield_force_n(&self, voltage_v: f64) -> f64 {
        let [a0, a1, a2] = self.coeff_n;
        a0 + voltage_v * (a1 + voltage_v * a2)
    }
}

impl Process<DeviceInput, f64> for SmallMrDamper {
    fn process(&mut self, x: DeviceInput) -> f64 {
        if !x.is_finite() {
            self.status.non_finite_input = true;
            return self.force;
        }
        if x.displacement_m.abs() > self.stroke {
            self.status.stroke_exceeded = true;
        }
        let v_cmd = x.command.clamp(0.0, self.v_max);
        if v_cmd != x.command {
            self.status.command_out_of_range = true;
        }
        self.v_eff += self.lag * (v_cmd - self.v_eff);
        self.force = self.yield_force_n(self.v_eff) * (x.velocity_m_per_s * self.inv_v0).tanh()
            + self.c0 * x.velocity_m_per_s;
        self.force
    }
}

impl Device for SmallMrDamper {
    fn command_unit(&self) -> CommandUnit {
        CommandUnit::Volt
    }
    fn status(&self) -> Status {
        self.status
    }
    fn clear_status(&mut self) {
        self.status = Status::default();
    }
    fn reset(&mut self) {
        self.v_eff = 0.0;
        self.force = 0.0;
        self.status = Status::default();
    }
}

/// What the command of the [`LargeMrDamper`] means.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum CoilDrive {
    /// The command is the driver output voltage (V), clipped to `±driver_max_voltage_v`.
    /// This is what the over-driven / back-driven clipped-optimal law commands (`±v_max`, or
    /// the holding voltage `R·i`).
    #[default]
    Voltage,
    /// The command is a current set-point (A) in `[0, max_current_a]`; a nominal driver
    /// applies the holding voltage `R·i_ref`, so the current approaches the set-point with the
    /// coil time constant `L/R` (no over-drive). Plain clipped-optimal and passive laws use this.
    CurrentRegulated,
    /// The command is a force (N) that the damper produces without any lag, clipped to what
    /// it can produce at its velocity: between its zero-current and rated-current steady
    /// forces, which carry the velocity's (dissipative) sign. Not a device: the semi-active
    /// bound, the best any tracking law can do with this damper. Clipping raises no flag.
    LagFreeForce,
}

/// Representative 200 kN MR damper (docs/devices.md §2). **Representative, not identified**: no
/// identified parameter set of this device is at hand; the defaults are chosen to match its
/// published envelope (≈ 18 kN at 0 A and ≈ 200 kN at 2.5 A, both at 0.1 m/s; ±292 mm stroke;
/// 0–2.5 A coil) with a typical large-damper shape and time constants.
///
/// Model, per sample (`Δt`), command held over the sample:
/// - coil: `L di/dt = v − R i`, `|v| ≤ v_max` (driver limit);
/// - magnetic and fluid lag: `τ_f di_f/dt = i − i_f`; the coil and lag pair is integrated
///   exactly (ZOH of the 2-state linear system);
/// - normalised field `h = r(ī)/r(i_max)`, `r(i) = i/(i + i_s)`, `ī = min(|i_f|, i_max)`: a
///   saturating field curve (rational rather than `tanh`, so that the step evaluates one
///   `tanh`, not two) that stops growing at the rated current;
/// - mechanics (hyperbolic-tangent model): `F = c(h) v + α(h) tanh(v/v_y)`, with
///   `c = c_off + (c_on − c_off) h`, `α = α_off + (α_on − α_off) h`: a sharp pre-yield rise
///   of slope `α/v_y + c` and a nearly flat post-yield branch of slope `c`.
///
/// Flags: stroke beyond `±stroke_m`; command clipped, or coil current above 1.1·`max_current_a`
/// (an over-drive held too long).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LargeMrDamperConfig {
    /// Command meaning. Default [`CoilDrive::Voltage`].
    pub drive: CoilDrive,
    /// Coil resistance `R` (Ω, > 0). Default 4 Ω (holding voltage 10 V at 2.5 A).
    pub coil_resistance_ohm: f64,
    /// Coil inductance `L` (H, > 0). Default 0.16 H (`L/R` = 40 ms).
    pub coil_inductance_h: f64,
    /// Driver voltage limit `v_max` (V, ≥ `R·i_max`). Default 40 V (4× the holding voltage).
    pub driver_max_voltage_v: f64,
    /// Rated coil current `i_max` (A, > 0). Default 2.5 A.
    pub max_current_a: f64,
    /// Magnetic and fluid lag `τ_f` (s, > 0). Default 15 ms.
    pub field_time_constant_s: f64,
    /// Saturation current `i_s` of the field curve (A, > 0): half the asymptotic field at
    /// `i = i_s`. Default 1.0 A.
    pub saturation_current_a: f64,
    /// Yield force at zero field `α_off` (N, ≥ 0). Default 14 kN.
    pub yield_force_off_n: f64,
    /// Yield force at rated current `α_on` (N, ≥ `α_off`). Default 180 kN.
    pub yield_force_on_n: f64,
    /// Post-yield damping at zero field `c_off` (N·s/m, ≥ 0). Default 40 kN·s/m.
    pub viscous_damping_off_n_s_per_m: f64,
    /// Post-yield damping at rated current `c_on` (N·s/m, ≥ `c_off`). Default 200 kN·s/m.
    pub viscous_damping_on_n_s_per_m: f64,
    /// Pre-yield velocity scale `v_y` (m/s, > 0). Default 20 mm/s.
    pub yield_velocity_m_per_s: f64,
    /// Half stroke (m, > 0). Default 0.292 m.
    pub stroke_m: f64,
}

impl Default for LargeMrDamperConfig {
    fn default() -> Self {
        Self {
            drive: CoilDrive::Voltage,
            coil_resistance_ohm: 4.0,
            coil_inductance_h: 0.16,
            driver_max_voltage_v: 40.0,
            max_current_a: 2.5,
            field_time_constant_s: 0.015,
            saturation_current_a: 1.0,
            yield_force_off_n: 14.0e3,
            yield_force_on_n: 180.0e3,
            viscous_damping_off_n_s_per_m: 40.0e3,
            viscous_damping_on_n_s_per_m: 200.0e3,
            yield_velocity_m_per_s: 0.02,
            stroke_m: 0.292,
        }
    }
}

impl LargeMrDamperConfig {
    /// Validates and builds for sample period `dt_s`.
    ///
    /// ```
    /// use rild_devices::{CoilDrive, DeviceInput, LargeMrDamperConfig};
    /// use rild_dsp::Process;
    /// let cfg = LargeMrDamperConfig { drive: CoilDrive::CurrentRegulated, ..Default::default() };
    /// let mut d = cfg.build(0.0005).unwrap();
    /// let mut f = 0.0;
    /// for _ in 0..4000 {
    ///     f = d.process(DeviceInput { displacement_m: 0.0, velocity_m_per_s: 0.1, command: 2.5 });
    /// }
    /// assert!((f - 200e3).abs() < 2e3);
    /// ```
    pub fn build(&self, dt_s: f64) -> Result<LargeMrDamper, Error> {
        let c = Check("large_mr_damper");
        let dt = c.positive("dt_s", dt_s)?;
        let r = c.positive("coil_resistance_ohm", self.coil_resistance_ohm)?;
        let l = c.positive("coil_inductance_h", self.coil_inductance_h)?;
        let i_max = c.positive("max_current_a", self.max_current_a)?;
        let v_max = c.positive("driver_max_voltage_v", self.driver_max_voltage_v)?;
        if v_max < r * i_max {
            return Err(c.inconsistent(
                "driver_max_voltage_v",
                v_max,
                "the driver cannot hold the rated current: must be ≥ coil_resistance_ohm · max_current_a",
            ));
        }
        let tf = c.positive("field_time_constant_s", self.field_time_constant_s)?;
        let i_s = c.positive("saturation_current_a", self.saturation_current_a)?;
        let a_off = c.non_negative("yield_force_off_n", self.yield_force_off_n)?;
        let a_on = c.in_range("yield_force_on_n", self.yield_force_on_n, a_off, f64::INFINITY)?;
        let c_off = c.non_negative("viscous_damping_off_n_s_per_m", self.viscous_damping_off_n_s_per_m)?;
        let c_on = c.in_range(
            "viscous_damping_on_n_s_per_m",
            self.viscous_damping_on_n_s_per_m,
            c_off,
            f64::INFINITY,
        )?;
        let v_y = c.positive("yield_velocity_m_per_s", self.yield_velocity_m_per_s)?;
        // States [i, i_f], input v: di/dt = (v − R i)/L, di_f/dt = (i − i_f)/τ_f.
        let zoh = Zoh::new(&[[-r / l, 0.0], [1.0 / tf, -1.0 / tf]], &[[1.0 / l], [0.0]], dt)
            .ok_or_else(|| c.inconsistent("dt_s", dt, "coil discretisation is not finite"))?;
        Ok(LargeMrDamper {
            zoh,
            drive: self.drive,
            r,
            v_max,
            i_max,
            i_s,
            inv_h_max: (i_max + i_s) / i_max,
            a_off,
            a_span: a_on - a_off,
            c_off,
            c_span: c_on - c_off,
            inv_v_y: 1.0 / v_y,
            stroke: c.positive("stroke_m", self.stroke_m)?,
            current: [0.0; 2],
            voltage: 0.0,
            force: 0.0,
            status: Status::default(),
        })
    }
}

/// Built 200 kN MR damper; see [`LargeMrDamperConfig`]. State: coil current `i` and field
/// current `i_f` (A).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LargeMrDamper {
    zoh: Zoh<2, 1>,
    drive: CoilDrive,
    r: f64,
    v_max: f64,
    i_max: f64,
    i_s: f64,
    inv_h_max: f64,
    a_off: f64,
    a_span: f64,
    c_off: f64,
    c_span: f64,
    inv_v_y: f64,
    stroke: f64,
    current: [f64; 2],
    voltage: f64,
    force: f64,
    status: Status,
}

impl LargeMrDamper {
    /// Coil current `i` (A).
    pub fn current_a(&self) -> f64 {
        self.current[0]
    }

    /// Field (lagged) current `i_f` (A).
    pub fn field_current_a(&self) -> f64 {
        self.current[1]
    }

    /// Voltage the driver applied over the last sample (V).
    pub fn driver_voltage_v(&self) -> f64 {
        self.voltage
    }

    /// Holding voltage `R·i` (V) that keeps the coil at `current_a` in steady state.
    pub fn holding_voltage_v(&self, current_a: f64) -> f64 {
        self.r * current_a
    }

    /// Driver voltage limit `v_max` (V).
    pub fn max_voltage_v(&self) -> f64 {
        self.v_max
    }

    /// Rated current `i_max` (A).
    pub fn max_current_a(&self) -> f64 {
        self.i_max
    }

    /// Largest tangent damping `∂F/∂v` the model can present (at `v = 0`, rated current), in
    /// N·s/m: what an actuator's interface damping should be set near for a stable coupling.
    pub fn max_tangent_damping_n_s_per_m(&self) -> f64 {
        (self.a_off + self.a_span) * self.inv_v_y + self.c_off + self.c_span
    }

    /// Steady force (N) at constant velocity `velocity_m_per_s` and constant field current `current_a`.
    pub fn steady_force_n(&self, velocity_m_per_s: f64, current_a: f64) -> f64 {
        let i = current_a.abs().min(self.i_max);
        let h = i / (i + self.i_s) * self.inv_h_max;
        (self.c_off + self.c_span * h) * velocity_m_per_s
            + (self.a_off + self.a_span * h) * (velocity_m_per_s * self.inv_v_y).tanh()
    }
}

impl Process<DeviceInput, f64> for LargeMrDamper {
    fn process(&mut self, x: DeviceInput) -> f64 {
        if !x.is_finite() {
            self.status.non_finite_input = true;
            return self.force;
        }
        if x.displacement_m.abs() > self.stroke {
            self.status.stroke_exceeded = true;
        }
        let v = match self.drive {
            CoilDrive::LagFreeForce => return self.lag_free_force(x),
            CoilDrive::Voltage => {
                let v = x.command.clamp(-self.v_max, self.v_max);
                self.status.command_out_of_range |= v != x.command;
                v
            }
            CoilDrive::CurrentRegulated => {
                let i_ref = x.command.clamp(0.0, self.i_max);
                self.status.command_out_of_range |= i_ref != x.command;
                self.r * i_ref
            }
        };
        self.voltage = v;
        self.current = self.zoh.step(&self.current, &[v]);
        if self.current[0].abs() > 1.1 * self.i_max {
            self.status.command_out_of_range = true;
        }
        self.force = self.steady_force_n(x.velocity_m_per_s, self.current[1]);
        self.force
    }
}

impl LargeMrDamper {
    /// [`CoilDrive::LagFreeForce`]: the commanded force clipped to the steady band at this
    /// velocity; the coil and field currents are set to the current that gives it.
    fn lag_free_force(&mut self, x: DeviceInput) -> f64 {
        let v = x.velocity_m_per_s;
        let off = self.steady_force_n(v, 0.0);
        let on = self.steady_force_n(v, self.i_max);
        let (low, high) = if off <= on { (off, on) } else { (on, off) };
        self.force = x.command.max(low).min(high);
        let span = (on - off).abs();
        let h = if span > 0.0 { ((self.force.abs() - off.abs()) / span).clamp(0.0, 1.0) } else { 0.0 };
        // Invert h = r(i)/r(i_max), r(i) = i/(i + i_s).
        let r = h / self.inv_h_max;
        let i = self.i_s * r / (1.0 - r);
        self.current = [i, i];
        self.voltage = self.r * i;
        self.force
    }
}

impl Device for LargeMrDamper {
    fn command_unit(&self) -> CommandUnit {
        match self.drive {
            CoilDrive::Voltage => CommandUnit::Volt,
            CoilDrive::CurrentRegulated => CommandUnit::Ampere,
            CoilDrive::LagFreeForce => CommandUnit::Newton,
        }
    }
    fn status(&self) -> Status {
        self.status
    }
    fn clear_status(&mut self) {
        self.status = Status::default();
    }
    fn reset(&mut self) {
        self.current = [0.0; 2];
        self.voltage = 0.0;
        self.force = 0.0;
        self.status = Status::default();
    }
}
