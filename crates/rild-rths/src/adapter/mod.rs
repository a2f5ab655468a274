//! rild as the experimental site behind OpenSees' `adapter` element (docs/opensees.md).
//!
//! The adapter element (`SRC/element/adapter/Adapter.cpp`) is a TCP server inside an OpenSees
//! model: a linear spring of stiffness `k` between its basic displacements `d` and control
//! displacements `c` that a client sends each step, `q = k·(d − c)`, which it answers with the
//! displacements and forces it reached. rild is that client. To make the spring carry the
//! damper force `F` it sends `c = d₀ − F/k`, where `d₀` is the deformation the adapter
//! reported at the start of the step, so the adapter applies `F + k·(d − d₀)`; with a small
//! `k` that is the force held over the step, the explicit one-step coupling of rild's own
//! loops, and the adapter's reply (`−q`) lets the client check that it did.
//!
//! [`RemoteSubstructure`] puts the OpenSees model in the place of rild's numerical
//! substructure, so the whole actuator loop (controller, tracking law, compensator, actuator,
//! damper, sensors, recorder, interlocks) runs unchanged against it.

mod client;
mod remote;
pub mod wire;

pub use client::AdapterClient;
pub use remote::RemoteSubstructure;
pub use wire::ByteOrder;

/// Which basic degrees of freedom the adapter element has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LinkNodes {
    /// One node, one DOF (`-node j -dof 1`): the link's lower end is the fixed ground and the
    /// deformation is `u_j`. `-stif k`.
    #[default]
    One,
    /// Two nodes, one DOF each (`-node i j -dof 1 -dof 1`): the deformation is `u_j − u_i`.
    /// `-stif k -k -k k`.
    Two,
}

impl LinkNodes {
    /// Number of basic degrees of freedom.
    #[must_use]
    pub fn basic_dof(self) -> usize {
        match self {
            Self::One => 1,
            Self::Two => 2,
        }
    }
}

/// How the site derives the link's velocity and acceleration from the deformations the
/// adapter reports (it reports no rates).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterfaceRates {
    /// Backward differences, `v = Δd/Δt`, `a = Δv/Δt`: half a step and a step late, right for
    /// any integrator.
    #[default]
    BackwardDifference,
    /// The rates of OpenSees' `Newmark 0.5 0.25` (average acceleration), recovered exactly
    /// from its trapezoidal relations `Δd = Δt/2·(v₀ + v₁)`, `Δv = Δt/2·(a₀ + a₁)` from rest.
    /// Only for a model using that integrator and converging exactly within a step (a linear
    /// model with the `Linear` algorithm): the recursion keeps any error in `d`, alternating in
    /// sign, so a loose convergence test shows as noise of `2e/Δt` in `v` and `4e/Δt²` in `a`.
    NewmarkAverageAcceleration,
}

/// Where the adapter listens and how its element is set up. Units are in the names.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdapterSettings {
    /// Host OpenSees runs on.
    pub host: String,
    /// The element's `ipPort`.
    pub port: u16,
    /// The element's nodes.
    pub nodes: LinkNodes,
    /// The element's `-stif` value `k` (N/m): the same number must be in the OpenSees model.
    pub stiffness_n_per_m: f64,
    /// Byte order of the OpenSees host.
    pub byte_order: ByteOrder,
    /// How long to keep trying to connect (s): OpenSees listens only once its analysis starts.
    pub connect_timeout_s: f64,
    /// Longest a step's exchange may take (s), all its reads and writes together; a step that
    /// takes longer stops the run (and the element is told to stop).
    pub step_timeout_s: f64,
    /// How the link's velocity and acceleration are derived.
    #[serde(default)]
    pub rates: InterfaceRates,
}

impl Default for AdapterSettings {
    fn default() -> Self {
        Self {
            host: "127.0.0.1".to_owned(),
            port: 8090,
            nodes: LinkNodes::One,
            stiffness_n_per_m: 1000.0,
            byte_order: ByteOrder::Little,
            connect_timeout_s: 120.0,
            step_timeout_s: 30.0,
            rates: InterfaceRates::BackwardDifference,
        }
    }
}

/// Range of the adapter's stiffness the settings take (N/m): our bound, as for a structure's
/// stiffnesses; far outside any link, and it keeps `force / k` from overflowing for any force
/// a damper gives (a subnormal `k` such as 1e-320 made the control displacement infinite).
pub const MIN_STIFFNESS_N_PER_M: f64 = 1e-30;
/// See [`MIN_STIFFNESS_N_PER_M`].
pub const MAX_STIFFNESS_N_PER_M: f64 = 1e30;

/// Longest timeout the settings take (s): a bound that keeps every conversion to a
/// `Duration` and every deadline `Instant + timeout` in range.
pub const MAX_TIMEOUT_S: f64 = 1e6;

impl AdapterSettings {
    /// Checks the values before anything connects.
    pub fn validate(&self) -> Result<(), AdapterError> {
        let positive = |field: &'static str, value: f64, reason: &'static str| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(AdapterError::Settings { field, value, reason })
            }
        };
        positive(
            "stiffness_n_per_m",
            self.stiffness_n_per_m,
            "must be finite and positive (the adapter's -stif)",
        )?;
        if !(MIN_STIFFNESS_N_PER_M..=MAX_STIFFNESS_N_PER_M).contains(&self.stiffness_n_per_m) {
            return Err(AdapterError::Settings {
                field: "stiffness_n_per_m",
                value: self.stiffness_n_per_m,
                reason: "must lie within 1e-30..1e30 N/m (the adapter's -stif)",
            });
        }
        for (field, value) in
            [("connect_timeout_s", self.connect_timeout_s), ("step_timeout_s", self.step_timeout_s)]
        {
            positive(field, value, "must be finite and positive")?;
            if value > MAX_TIMEOUT_S {
                return Err(AdapterError::Settings {
                    field,
                    value,
                    reason: "must be at most 1e6 s (11.6 days)",
                });
            }
        }
        if self.port == 0 {
            return Err(AdapterError::Settings {
                field: "port",
                value: 0.0,
                reason: "must be the element's ipPort (1-65535)",
            });
        }
        Ok(())
    }
}

/// Why the exchange with the adapter failed. `step` counts exchanges from 1 (OpenSees' step).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AdapterError {
    /// A setting is out of range.
    #[error("adapter.{field} = {value}: {reason}")]
    Settings {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// Nothing accepted the connection in time.
    #[error("could not connect to the OpenSees adapter at {address} within {waited_s:.1} s: {source}")]
    Connect {
        /// `host:port`.
        address: String,
        /// Time spent trying (s).
        waited_s: f64,
        /// The last connection error.
        source: std::io::Error,
    },
    /// OpenSees closed the connection.
    #[error(
        "step {step}: OpenSees closed the connection after {received_bytes} of the reply's {expected_bytes} bytes"
    )]
    Closed {
        /// The step.
        step: usize,
        /// Bytes of the reply received before the end.
        received_bytes: usize,
        /// Bytes of a whole reply.
        expected_bytes: usize,
    },
    /// The connection broke (reset, broken pipe).
    #[error("step {step}: connection dropped while {during}: {source}")]
    Dropped {
        /// The step.
        step: usize,
        /// What the client was doing.
        during: &'static str,
        /// The socket error.
        source: std::io::Error,
    },
    /// The step's exchange took longer than the step timeout.
    #[error("step {step}: the exchange took longer than the step timeout of {timeout_s} s (while {during})")]
    Timeout {
        /// The step.
        step: usize,
        /// What the client was doing.
        during: &'static str,
        /// The timeout (s).
        timeout_s: f64,
    },
    /// Another socket error.
    #[error("step {step}: {during}: {source}")]
    Io {
        /// The step.
        step: usize,
        /// What the client was doing.
        during: &'static str,
        /// The socket error.
        source: std::io::Error,
    },
    /// A value in a message is NaN or infinite.
    #[error("step {step}: {field} = {value} is not finite")]
    NonFinite {
        /// The step.
        step: usize,
        /// Which value (`daqDisp`, `daqForce`, `commanded force`).
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// The adapter did not apply the force rild commanded: its `-stif` differs from the
    /// client's stiffness, or it is not a link of the declared nodes.
    #[error(
        "step {step}: the adapter applied {applied_n} N where {expected_n} N was commanded; its -stif must be \
         k = {stiffness_n_per_m} N/m (or k -k -k k for two nodes), as adapter.stiffness_n_per_m says"
    )]
    ForceMismatch {
        /// The step.
        step: usize,
        /// Force the adapter reported (N).
        applied_n: f64,
        /// Force it should have applied (N).
        expected_n: f64,
        /// The client's stiffness (N/m).
        stiffness_n_per_m: f64,
    },
}

impl AdapterError {
    /// The step the error happened at (0 before the first).
    #[must_use]
    pub fn step(&self) -> usize {
        match self {
            Self::Settings { .. } | Self::Connect { .. } => 0,
            Self::Closed { step, .. }
            | Self::Dropped { step, .. }
            | Self::Timeout { step, .. }
            | Self::Io { step, .. }
            | Self::NonFinite { step, .. }
            | Self::ForceMismatch { step, .. } => *step,
        }
    }
}
