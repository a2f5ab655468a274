//! The client end of OpenSees' `adapter` element: connect, send the sizes, then per step send
//! the trial response and a force request and read the adapter's reply. Allocation-free after
//! [`AdapterClient::new`]; every failure is an [`AdapterError`] naming the step.

use std::io::{ErrorKind, Read, Write};
use std::net::{TcpStream, ToSocketAddrs};
use std::time::{Duration, Instant};

use super::wire::{self, ByteOrder, MAX_DATA_SIZE, action};
use super::{AdapterError, AdapterSettings, LinkNodes};

/// Relative tolerance of the check that OpenSees applied the force rild commanded: the adapter
/// forms `k·(d − c)` with `c = d₀ − F/k`, which rounds at a few ulps of `|F| + k·|c|`; a wrong
/// `-stif` or a model that moves the other node is off by far more.
const FORCE_CHECK_RELATIVE: f64 = 1e-9;
/// Absolute part of that tolerance (N).
const FORCE_CHECK_ABSOLUTE_N: f64 = 1e-6;

/// How far past its deadline a step may run, as a fraction of the step timeout: the socket's
/// read timeout is lowered to the time left only when that is this much shorter than the
/// timeout in force, so that an ordinary step makes no extra system call.
const DEADLINE_SLACK: f64 = 0.1;

/// Sets a stream's read timeout (the socket's own for a `TcpStream`).
type SetReadTimeout<S> = fn(&S, Duration) -> std::io::Result<()>;

/// A connected client. `S` is the stream (a `TcpStream` in use; any `Read + Write` in tests).
///
/// The step timeout bounds a whole step, not each read: every exchange has a deadline, checked
/// after each read and write, and a `TcpStream`'s read timeout is lowered to the time left, so
/// a peer that trickles its reply a byte at a time trips the step within
/// `(1 + DEADLINE_SLACK)` times the timeout.
#[derive(Debug)]
pub struct AdapterClient<S> {
    stream: S,
    order: ByteOrder,
    nodes: LinkNodes,
    stiffness_n_per_m: f64,
    data_size: usize,
    step_timeout_s: f64,
    step_timeout: Duration,
    /// The end of the current step; `None` when too far off to represent.
    deadline: Option<Instant>,
    set_read_timeout: Option<SetReadTimeout<S>>,
    read_timeout: Duration,
    /// Last acquired basic displacements (m): `[u]` or `[u_i, u_j]`.
    basic_m: [f64; 2],
    /// Force OpenSees reported for the last step (N, resisting, upper node).
    applied_force_n: f64,
    exchanges: usize,
    message: [f64; MAX_DATA_SIZE],
    bytes: [u8; MAX_DATA_SIZE * 8],
}

impl AdapterClient<TcpStream> {
    /// Connects to the adapter at `settings.host:settings.port`, retrying while nothing listens
    /// yet (OpenSees opens the socket at the analysis' first step) for up to
    /// `connect_timeout_s`, then sends the sizes.
    pub fn connect(settings: &AdapterSettings) -> Result<Self, AdapterError> {
        settings.validate()?;
        let address = format!("{}:{}", settings.host, settings.port);
        let resolved: Vec<_> = address
            .to_socket_addrs()
            .map_err(|source| AdapterError::Connect { address: address.clone(), waited_s: 0.0, source })?
            .collect();
        let start = Instant::now();
        let limit = Duration::from_secs_f64(settings.connect_timeout_s);
        let stream = loop {
            let mut last = std::io::Error::new(ErrorKind::AddrNotAvailable, "no address");
            let mut connected = None;
            for a in &resolved {
                let left = limit.saturating_sub(start.elapsed()).max(Duration::from_millis(10));
                match TcpStream::connect_timeout(a, left.min(Duration::from_secs(1))) {
                    Ok(s) => {
                        connected = Some(s);
                        break;
                    }
                    Err(e) => last = e,
                }
            }
            if let Some(s) = connected {
                break s;
            }
            if start.elapsed() >= limit {
                return Err(AdapterError::Connect {
                    address,
                    waited_s: start.elapsed().as_secs_f64(),
                    source: last,
                });
            }
            std::thread::sleep(Duration::from_millis(50));
        };
        let io = |source| AdapterError::Io { step: 0, during: "configuring the socket", source };
        stream.set_nodelay(true).map_err(io)?;
        let timeout = Some(Duration::from_secs_f64(settings.step_timeout_s));
        stream.set_read_timeout(timeout).map_err(io)?;
        stream.set_write_timeout(timeout).map_err(io)?;
        let mut client = Self::new(stream, settings)?;
        client.set_read_timeout = Some(|s, d| s.set_read_timeout(Some(d)));
        Ok(client)
    }

    /// Closes both directions (what OpenSees sees as the end of the connection).
    pub fn shutdown(&self) {
        let _ = self.stream.shutdown(std::net::Shutdown::Both);
    }
}

impl<S: Read + Write> AdapterClient<S> {
    /// Sends the sizes `ID` over an open stream (timeouts are the stream's own).
    pub fn new(mut stream: S, settings: &AdapterSettings) -> Result<Self, AdapterError> {
        settings.validate()?;
        let (sizes, data_size) = wire::sizes(settings.nodes.basic_dof());
        stream
            .write_all(&wire::encode_sizes(&sizes, settings.byte_order))
            .map_err(|source| AdapterError::Io { step: 0, during: "sending the sizes", source })?;
        Ok(Self {
            stream,
            order: settings.byte_order,
            nodes: settings.nodes,
            stiffness_n_per_m: settings.stiffness_n_per_m,
            data_size,
            step_timeout_s: settings.step_timeout_s,
            // In range: the settings were validated (at most `MAX_TIMEOUT_S`).
            step_timeout: Duration::from_secs_f64(settings.step_timeout_s),
            deadline: None,
            set_read_timeout: None,
            read_timeout: Duration::from_secs_f64(settings.step_timeout_s),
            basic_m: [0.0; 2],
            applied_force_n: 0.0,
            exchanges: 0,
            message: [0.0; MAX_DATA_SIZE],
            bytes: [0; MAX_DATA_SIZE * 8],
        })
    }

    /// Deformation of the link (m) the adapter last reported: `u`, or `u_j − u_i`.
    #[must_use]
    pub fn deformation_m(&self) -> f64 {
        match self.nodes {
            LinkNodes::One => self.basic_m[0],
            LinkNodes::Two => self.basic_m[1] - self.basic_m[0],
        }
    }

    /// Force (N) OpenSees reported its adapter applied over the last step, resisting
    /// convention on the upper node.
    #[must_use]
    pub fn applied_force_n(&self) -> f64 {
        self.applied_force_n
    }

    /// Steps exchanged so far.
    #[must_use]
    pub fn exchanges(&self) -> usize {
        self.exchanges
    }

    /// One step: sends the trial response that makes the adapter apply `force_n` at the
    /// deformation it last reported (plus `k` times the step's change of deformation), asks
    /// for the force, and reads the reply: the deformation at the end of the step (m).
    pub fn exchange(&mut self, force_n: f64) -> Result<f64, AdapterError> {
        let step = self.exchanges + 1;
        self.deadline = Instant::now().checked_add(self.step_timeout);
        let control = self.send_trial(force_n, step)?;
        self.send_action(action::GET_FORCE, step, "sending the force request")?;
        self.read_reply(step)?;
        let n = self.nodes.basic_dof();
        let (displacement, force) = self.message[..2 * n].split_at(n);
        for (field, v) in
            displacement.iter().map(|v| ("daqDisp", *v)).chain(force.iter().map(|v| ("daqForce", *v)))
        {
            if !v.is_finite() {
                return Err(AdapterError::NonFinite { step, field, value: v });
            }
        }
        self.basic_m[..n].copy_from_slice(displacement);
        // The adapter reports −q; q on the upper node is the force it applied.
        let applied = -force[n - 1];
        let other_end = if n == 2 { force[0] + force[1] } else { 0.0 };
        let expected = self.stiffness_n_per_m * (self.deformation_m() - control);
        let tolerance = FORCE_CHECK_RELATIVE * (force_n.abs() + (self.stiffness_n_per_m * control).abs())
            + FORCE_CHECK_ABSOLUTE_N;
        if (applied - expected).abs() > tolerance || other_end.abs() > tolerance {
            return Err(AdapterError::ForceMismatch {
                step,
                applied_n: applied,
                expected_n: expected,
                stiffness_n_per_m: self.stiffness_n_per_m,
            });
        }
        self.applied_force_n = applied;
        self.exchanges = step;
        Ok(self.deformation_m())
    }

    /// The last step: the trial response for `force_n` without a force request (OpenSees would
    /// answer it only when a further step starts), then the termination message twice, as
    /// OpenFresco's clients do; an OpenSees that runs on reads it and stops.
    pub fn finish(&mut self, force_n: f64) -> Result<(), AdapterError> {
        let step = self.exchanges + 1;
        self.deadline = Instant::now().checked_add(self.step_timeout);
        self.send_trial(force_n, step)?;
        self.exchanges = step;
        self.die();
        Ok(())
    }

    /// Best-effort termination message (twice), for ends that are not a clean finish:
    /// OpenSees' socket reads retry forever on a closed connection, so a client that only
    /// closes would leave it spinning.
    pub fn die(&mut self) {
        let step = self.exchanges + 1;
        for _ in 0..2 {
            let _ = self.send_action(action::DIE, step, "sending the termination");
        }
        let _ = self.stream.flush();
    }

    /// Sends the trial response; returns the control deformation `c_j − c_i` it set.
    fn send_trial(&mut self, force_n: f64, step: usize) -> Result<f64, AdapterError> {
        if !force_n.is_finite() {
            return Err(AdapterError::NonFinite { step, field: "commanded force", value: force_n });
        }
        let k = self.stiffness_n_per_m;
        self.message = [0.0; MAX_DATA_SIZE];
        self.message[0] = action::SET_TRIAL_RESPONSE;
        let control = self.deformation_m() - force_n / k;
        match self.nodes {
            LinkNodes::One => {
                // [action, ctrlDisp, ctrlForce]
                self.message[1] = control;
                self.message[2] = force_n;
            }
            LinkNodes::Two => {
                // [action, ctrlDisp_i, ctrlDisp_j, ctrlForce_i, ctrlForce_j]
                self.message[1] = self.basic_m[0];
                self.message[2] = self.basic_m[1] - force_n / k;
                self.message[3] = -force_n;
                self.message[4] = force_n;
            }
        }
        // A force huge against `k` overflows the control displacement: never sent as ±inf.
        if let Some(&value) = self.message[1..self.data_size].iter().find(|v| !v.is_finite()) {
            return Err(AdapterError::NonFinite {
                step,
                field: "control displacement (force / stiffness)",
                value,
            });
        }
        self.write_message(step, "sending the trial response")?;
        Ok(control)
    }

    fn send_action(&mut self, code: f64, step: usize, during: &'static str) -> Result<(), AdapterError> {
        self.message = [0.0; MAX_DATA_SIZE];
        self.message[0] = code;
        self.write_message(step, during)
    }

    fn write_message(&mut self, step: usize, during: &'static str) -> Result<(), AdapterError> {
        let len = self.data_size * 8;
        wire::encode(&self.message[..self.data_size], self.order, &mut self.bytes[..len]);
        self.stream.write_all(&self.bytes[..len]).map_err(|source| self.classify(step, during, source))?;
        self.check_deadline(step, during).map(|_| ())
    }

    /// The time left of the step, or the timeout error once it is past.
    fn check_deadline(&self, step: usize, during: &'static str) -> Result<Duration, AdapterError> {
        let Some(deadline) = self.deadline else { return Ok(self.step_timeout) };
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(AdapterError::Timeout { step, during, timeout_s: self.step_timeout_s });
        }
        Ok(left)
    }

    /// Bounds the next read by the time left of the step: lowers the stream's read timeout when
    /// the time left is markedly shorter, and restores the full timeout at a later step.
    fn bound_next_read(&mut self, step: usize) -> Result<(), AdapterError> {
        let left = self.check_deadline(step, "reading the reply")?;
        let Some(set) = self.set_read_timeout else { return Ok(()) };
        let wanted = if left + self.step_timeout.mul_f64(DEADLINE_SLACK) < self.read_timeout {
            left
        } else if left > self.read_timeout {
            self.step_timeout
        } else {
            return Ok(());
        };
        set(&self.stream, wanted).map_err(|source| AdapterError::Io {
            step,
            during: "setting the read timeout",
            source,
        })?;
        self.read_timeout = wanted;
        Ok(())
    }

    /// Reads one reply of `dataSize` doubles into `message`.
    fn read_reply(&mut self, step: usize) -> Result<(), AdapterError> {
        let len = self.data_size * 8;
        let mut filled = 0;
        while filled < len {
            self.bound_next_read(step)?;
            match self.stream.read(&mut self.bytes[filled..len]) {
                Ok(0) => {
                    return Err(AdapterError::Closed { step, received_bytes: filled, expected_bytes: len });
                }
                Ok(got) => filled += got,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(source) => return Err(self.classify(step, "reading the reply", source)),
            }
        }
        wire::decode(&self.bytes[..len], self.order, &mut self.message[..self.data_size]);
        Ok(())
    }

    fn classify(&self, step: usize, during: &'static str, source: std::io::Error) -> AdapterError {
        match source.kind() {
            ErrorKind::WouldBlock | ErrorKind::TimedOut => {
                AdapterError::Timeout { step, during, timeout_s: self.step_timeout_s }
            }
            ErrorKind::UnexpectedEof
            | ErrorKind::ConnectionReset
            | ErrorKind::BrokenPipe
            | ErrorKind::ConnectionAborted => AdapterError::Dropped { step, during, source },
            _ => AdapterError::Io { step, during, source },
        }
    }
}
