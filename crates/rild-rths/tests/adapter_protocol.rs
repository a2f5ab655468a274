//! The adapter client against a stand-in for OpenSees' `Adapter.cpp` on loopback: the server
//! below does what `Adapter::setupConnection` and `Adapter::getResistingForce` do (sizes `ID`,
//! then per step: read, answer a force request with `[daqDisp, daqForce]`, read the trial
//! response, apply `q = k·(d − c)`), with a prescribed deformation history in place of the
//! structure, so every number the client sees is known exactly.

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::thread::JoinHandle;
use std::time::Duration;

use rild_dsp::Process;
use rild_rths::adapter::{
    AdapterClient, AdapterError, AdapterSettings, InterfaceRates, LinkNodes, RemoteSubstructure,
};
use rild_rths::hybrid::{InterfaceTarget, SubstructureInput};

#[derive(Clone, Copy, PartialEq)]
enum Fault {
    None,
    /// Close after sending `bytes` of the reply at this OpenSees step.
    CloseMidReply {
        step: usize,
        bytes: usize,
    },
    /// Report a NaN displacement at this step.
    NanAt(usize),
    /// Use another stiffness than the client's.
    Stiffness(f64),
    /// Stop answering at this step.
    SilentAt(usize),
    /// Send this step's reply one byte every 0.4 s (each read makes progress, the step does
    /// not), stopping early once the client sends anything.
    TrickleAt(usize),
}

/// What the stand-in saw: per OpenSees step the applied `q` (upper node) and the control
/// force sent, and whether a termination message arrived.
#[derive(Debug, Default)]
struct Seen {
    applied_n: Vec<f64>,
    control_force_n: Vec<f64>,
    died: bool,
    /// Bytes of the trickled reply sent.
    trickled_bytes: usize,
}

fn read_doubles(s: &mut TcpStream, n: usize) -> Option<Vec<f64>> {
    let mut b = vec![0u8; 8 * n];
    s.read_exact(&mut b).ok()?;
    Some(b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect())
}

fn stand_in(
    listener: TcpListener,
    k: f64,
    nodes: usize,
    deformation: Vec<f64>,
    fault: Fault,
) -> JoinHandle<Seen> {
    std::thread::spawn(move || {
        let (mut s, _) = listener.accept().unwrap();
        let mut id = [0u8; 44];
        s.read_exact(&mut id).unwrap();
        let sizes: Vec<i32> = id.chunks_exact(4).map(|c| i32::from_le_bytes(c.try_into().unwrap())).collect();
        let n = i32::try_from(nodes).unwrap();
        for &v in &sizes[..10] {
            assert!(v == 0 || v == n, "wrong data size {v}");
        }
        assert_eq!((sizes[0], sizes[3], sizes[5], sizes[8]), (n, n, n, n));
        assert_eq!((sizes[1], sizes[2], sizes[4], sizes[6], sizes[7], sizes[9]), (0, 0, 0, 0, 0, 0));
        let size = sizes[10] as usize;
        assert!(size > 2 * nodes);
        let kb = match fault {
            Fault::Stiffness(other) => other,
            _ => k,
        };
        let mut seen = Seen::default();
        let (mut daq_d, mut daq_f) = (vec![0.0_f64; nodes], vec![0.0_f64; nodes]);
        for (step, x) in deformation.iter().enumerate().map(|(i, x)| (i + 1, *x)) {
            if fault == Fault::SilentAt(step) {
                std::thread::sleep(Duration::from_secs(3));
                return seen;
            }
            let Some(mut msg) = read_doubles(&mut s, size) else { return seen };
            if msg[0] == 10.0 {
                let mut reply = vec![0.0_f64; size];
                reply[..nodes].copy_from_slice(&daq_d);
                reply[nodes..2 * nodes].copy_from_slice(&daq_f);
                let bytes: Vec<u8> = reply.iter().flat_map(|v| v.to_le_bytes()).collect();
                if let Fault::CloseMidReply { step: at, bytes: n } = fault
                    && at == step
                {
                    s.write_all(&bytes[..n]).unwrap();
                    return seen;
                }
                if fault == Fault::TrickleAt(step) {
                    s.set_read_timeout(Some(Duration::from_millis(400))).unwrap();
                    for b in &bytes {
                        if s.write_all(std::slice::from_ref(b)).is_err() {
                            break;
                        }
                        seen.trickled_bytes += 1;
                        // Waits 0.4 s unless the client speaks (the termination) first.
                        if s.peek(&mut [0u8; 1]).is_ok() {
                            break;
                        }
                    }
                    s.set_read_timeout(None).unwrap();
                    if seen.trickled_bytes < bytes.len() {
                        while let Some(msg) = read_doubles(&mut s, size) {
                            seen.died |= msg[0] == 99.0;
                        }
                        return seen;
                    }
                }
                s.write_all(&bytes).unwrap();
                let Some(next) = read_doubles(&mut s, size) else { return seen };
                msg = next;
            }
            if msg[0] == 99.0 {
                seen.died = true;
                return seen;
            }
            assert_eq!(msg[0], 3.0, "expected setTrialResponse at step {step}");
            let ctrl = &msg[1..=nodes];
            seen.control_force_n.push(msg[2 * nodes]);
            let db: Vec<f64> =
                if nodes == 1 { vec![x] } else { vec![0.01 * step as f64, 0.01 * step as f64 + x] };
            let q: Vec<f64> = if nodes == 1 {
                vec![kb * (db[0] - ctrl[0])]
            } else {
                let dj = (db[1] - ctrl[1]) - (db[0] - ctrl[0]);
                vec![-kb * dj, kb * dj]
            };
            seen.applied_n.push(q[nodes - 1]);
            daq_d.copy_from_slice(&db);
            daq_f = q.iter().map(|v| -v).collect();
            if fault == Fault::NanAt(step) {
                daq_d[nodes - 1] = f64::NAN;
            }
        }
        // The client's termination, then the end of the connection.
        while let Some(msg) = read_doubles(&mut s, size) {
            seen.died |= msg[0] == 99.0;
        }
        seen
    })
}

fn settings(port: u16, nodes: LinkNodes, k: f64) -> AdapterSettings {
    AdapterSettings {
        port,
        nodes,
        stiffness_n_per_m: k,
        connect_timeout_s: 5.0,
        step_timeout_s: 1.0,
        ..AdapterSettings::default()
    }
}

fn deformation(steps: usize) -> Vec<f64> {
    (0..steps).map(|i| 0.05 * (0.3 * i as f64).sin()).collect()
}

fn force(k: usize) -> f64 {
    1.0e5 * (0.7 * k as f64).cos()
}

/// Runs `steps` steps against the stand-in; returns the substructure and what the server saw.
fn run(
    nodes: LinkNodes,
    k_client: f64,
    fault: Fault,
    steps: usize,
) -> (RemoteSubstructure<TcpStream>, Seen, Vec<f64>) {
    let (sub, seen, targets) =
        run_history(nodes, k_client, fault, deformation(steps), InterfaceRates::BackwardDifference);
    (sub, seen, targets.iter().map(|t| t.displacement_m).collect())
}

/// Runs one step per sample of `history` (the deformation OpenSees reports after each of its
/// steps) with the link's rates derived as `rates` says.
fn run_history(
    nodes: LinkNodes,
    k_client: f64,
    fault: Fault,
    history: Vec<f64>,
    rates: InterfaceRates,
) -> (RemoteSubstructure<TcpStream>, Seen, Vec<InterfaceTarget>) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = listener.local_addr().unwrap().port();
    let k_server = 1000.0;
    let steps = history.len();
    let server = stand_in(listener, k_server, nodes.basic_dof(), history, fault);
    let client = AdapterClient::connect(&settings(port, nodes, k_client)).unwrap();
    let dt = DT_S;
    let mut sub = RemoteSubstructure::new(client, dt, steps).with_rates(rates);
    let mut targets = Vec::new();
    for k in 0..steps {
        targets.push(
            sub.process(SubstructureInput { ground_acceleration_m_per_s2: 0.0, specimen_force_n: force(k) }),
        );
    }
    sub.client().shutdown();
    (sub, server.join().unwrap(), targets)
}

const DT_S: f64 = 0.0005;

/// A trajectory of OpenSees' `Newmark 0.5 0.25` from rest under a prescribed acceleration:
/// displacement, velocity and acceleration after each step.
fn newmark_trajectory(steps: usize) -> Vec<(f64, f64, f64)> {
    let accel = |j: usize| 3.0 * (0.02 * j as f64).sin() + 1.5 * (0.31 * j as f64).cos() - 1.5;
    let (mut d, mut v, mut a) = (0.0, 0.0, accel(0));
    (1..=steps)
        .map(|j| {
            let a1 = accel(j);
            d += DT_S * v + DT_S * DT_S / 4.0 * (a + a1);
            v += DT_S / 2.0 * (a + a1);
            a = a1;
            (d, v, a)
        })
        .collect()
}

#[test]
fn newmark_rates_recover_the_integrators_velocity_and_acceleration_and_differences_lag() {
    let steps = 400;
    let truth = newmark_trajectory(steps);
    let history: Vec<f64> = truth.iter().map(|s| s.0).collect();
    let (sub, _, exact) = run_history(
        LinkNodes::One,
        1000.0,
        Fault::None,
        history.clone(),
        InterfaceRates::NewmarkAverageAcceleration,
    );
    assert!(sub.error().is_none(), "{:?}", sub.error());
    let (v_peak, a_peak) =
        truth.iter().fold((0.0_f64, 0.0_f64), |m, s| (m.0.max(s.1.abs()), m.1.max(s.2.abs())));
    assert!(v_peak > 1e-3 && a_peak > 1.0, "a trajectory that moves: {v_peak} {a_peak}");
    // The recursion is exact arithmetic on the trapezoidal relations; rounding of d (~1e-17 m)
    // is amplified by 2/Δt in v and 4/Δt² in a, hence the bounds.
    for (j, (t, s)) in exact.iter().zip(&truth).take(steps - 1).enumerate() {
        assert!((t.displacement_m - s.0).abs() < 1e-15, "step {j}");
        assert!(
            (t.velocity_m_per_s - s.1).abs() < 1e-9 * v_peak,
            "step {j}: v {} vs {}",
            t.velocity_m_per_s,
            s.1
        );
        assert!(
            (t.acceleration_m_per_s2 - s.2).abs() < 1e-5 * a_peak,
            "step {j}: a {} vs {}",
            t.acceleration_m_per_s2,
            s.2
        );
    }
    // The last step has no reply and repeats the previous target.
    assert_eq!(exact[steps - 1], exact[steps - 2]);
    // Backward differences are the same numbers half a step (v) and a step (a) late: their
    // error is of the order of Δt/2·a and Δt·ȧ, far above the recursion's.
    let (_, _, lagged) =
        run_history(LinkNodes::One, 1000.0, Fault::None, history, InterfaceRates::BackwardDifference);
    let worst_v = lagged
        .iter()
        .zip(&truth)
        .take(steps - 1)
        .fold(0.0_f64, |m, (t, s)| m.max((t.velocity_m_per_s - s.1).abs()));
    assert!(worst_v > 1e-4 * v_peak, "backward differences lag: {worst_v}");
}

#[test]
fn the_adapter_applies_the_commanded_force_and_the_client_gets_each_steps_deformation() {
    for nodes in [LinkNodes::One, LinkNodes::Two] {
        let steps = 40;
        let (sub, seen, targets) = run(nodes, 1000.0, Fault::None, steps);
        assert!(sub.error().is_none(), "{:?}", sub.error());
        let d = deformation(steps);
        assert_eq!(seen.applied_n.len(), steps);
        for j in 0..steps {
            // OpenSees step j+1 applies F_j + k·(d_{j+1} − d_j), d the reported deformation.
            let before = if j == 0 { 0.0 } else { d[j - 1] };
            let expected = force(j) + 1000.0 * (d[j] - before);
            assert!(
                (seen.applied_n[j] - expected).abs() < 1e-6,
                "step {j}: {} vs {expected}",
                seen.applied_n[j]
            );
            assert!((seen.control_force_n[j] - force(j)).abs() < 1e-9);
        }
        // The client sees OpenSees step j+1's deformation at its step j; the last repeats.
        for j in 0..steps - 1 {
            assert!((targets[j] - d[j]).abs() < 1e-12, "step {j}");
            assert!((sub.applied_force_n()[j] - seen.applied_n[j]).abs() < 1e-6);
        }
        assert_eq!(targets[steps - 1], targets[steps - 2]);
        assert_eq!(sub.steps_done(), steps);
        assert!(seen.died, "a finished client sends the termination message");
        assert!(sub.round_trip_ns()[..steps - 1].iter().all(|&ns| ns > 0));
    }
}

#[test]
fn a_connection_dropped_mid_reply_stops_at_that_step_and_keeps_the_steps_before() {
    let (sub, seen, targets) = run(LinkNodes::One, 1000.0, Fault::CloseMidReply { step: 6, bytes: 8 }, 20);
    let err = sub.error().expect("an error");
    assert!(matches!(err, AdapterError::Closed { step: 5, received_bytes: 8, expected_bytes: 24 }), "{err}");
    assert!(err.to_string().contains("step 5"), "{err}");
    assert_eq!(sub.steps_done(), 4);
    assert_eq!(seen.applied_n.len(), 5);
    assert!(targets[..4].iter().all(|x| x.is_finite()));
    assert!(targets[4..].iter().all(|x| x.is_nan()));
}

#[test]
fn a_non_finite_value_from_opensees_is_an_error_naming_the_field() {
    let (sub, _, _) = run(LinkNodes::One, 1000.0, Fault::NanAt(3), 10);
    let err = sub.error().expect("an error");
    assert!(matches!(err, AdapterError::NonFinite { step: 3, field: "daqDisp", .. }), "{err}");
}

#[test]
fn a_different_stiffness_in_the_model_is_caught_at_the_first_step_and_opensees_is_told_to_stop() {
    let (sub, seen, _) = run(LinkNodes::One, 1000.0, Fault::Stiffness(1010.0), 10);
    let err = sub.error().expect("an error");
    assert!(matches!(err, AdapterError::ForceMismatch { step: 1, .. }), "{err}");
    assert!(err.to_string().contains("-stif"), "{err}");
    assert!(seen.died);
}

#[test]
fn a_silent_opensees_times_out() {
    // The stand-in stays silent for 3 s and then closes; with the 1 s step timeout the client
    // reports a timeout (a closed connection would be another error).
    let (sub, _, _) = run(LinkNodes::One, 1000.0, Fault::SilentAt(4), 10);
    let err = sub.error().expect("an error");
    assert!(matches!(err, AdapterError::Timeout { step: 3, .. }), "{err}");
}

#[test]
fn a_reply_trickled_a_byte_at_a_time_trips_the_step_timeout_and_opensees_is_told_to_stop() {
    // 24 bytes at 0.4 s each would take 9.6 s: every read makes progress, the step does not
    // end within its 1 s.
    let (sub, seen, targets) = run(LinkNodes::One, 1000.0, Fault::TrickleAt(4), 10);
    let err = sub.error().expect("an error");
    assert!(matches!(err, AdapterError::Timeout { step: 3, .. }), "{err}");
    assert!(err.to_string().contains("step timeout of 1 s"), "{err}");
    assert!(seen.trickled_bytes < 24, "the step ended before the reply: {}", seen.trickled_bytes);
    assert!(seen.died, "the termination message went to the element");
    assert!(targets[2..].iter().all(|x| x.is_nan()));
}

#[test]
fn timeouts_too_large_for_a_duration_are_refused_not_a_panic() {
    for value in [1e300, f64::INFINITY, f64::NAN, -1.0, 0.0, 1.0e6 + 1.0] {
        for field in ["connect_timeout_s", "step_timeout_s"] {
            let mut s = settings(1, LinkNodes::One, 1000.0);
            if field == "step_timeout_s" {
                s.step_timeout_s = value;
            } else {
                s.connect_timeout_s = value;
            }
            let err = AdapterClient::connect(&s).unwrap_err().to_string();
            assert!(err.contains(field), "{value}: {err}");
        }
    }
    let mut s = settings(1, LinkNodes::One, 1000.0);
    s.step_timeout_s = 1.0e6;
    assert!(s.validate().is_ok());
}

#[test]
fn nothing_listening_is_a_connect_error_after_the_timeout() {
    let port = {
        let l = TcpListener::bind("127.0.0.1:0").unwrap();
        l.local_addr().unwrap().port()
    };
    let mut s = settings(port, LinkNodes::One, 1000.0);
    s.connect_timeout_s = 0.3;
    let err = AdapterClient::connect(&s).unwrap_err();
    assert!(matches!(err, AdapterError::Connect { .. }), "{err}");
    assert!(err.to_string().contains(&format!("127.0.0.1:{port}")), "{err}");
}

#[test]
fn settings_out_of_range_name_the_field() {
    let mut s = settings(1, LinkNodes::One, -1.0);
    let err = s.validate().unwrap_err();
    assert!(err.to_string().contains("stiffness_n_per_m = -1"), "{err}");
    s.stiffness_n_per_m = 1.0;
    s.step_timeout_s = f64::NAN;
    assert!(s.validate().unwrap_err().to_string().contains("step_timeout_s"));
}
