//! The numerical loop against independent references (the noncausal frequency-domain solver
//! of rild-structures), its coupling contract, and its interlocks.

use std::f64::consts::PI;

use rild_control::{CfbConfig, CommandUnit, ConstantCommandConfig};
use rild_devices::{SmallMrDamperConfig, ViscousConfig};
use rild_dsp::Process;
use rild_rths::channel::Channel;
use rild_rths::components::{AnyController, AnyDevice, AnyElement, AnyTrackingLaw};
use rild_rths::controlled::ControlledStructure;
use rild_rths::element::{
    ControlledDevice, ElementOutput, IdealActuator, LinkElement, LinkMotion, PassiveDevice,
};
use rild_rths::fixed_step::{FixedStepLoop as _, Outcome};
use rild_rths::interlock::{Limit, Limits};
use rild_rths::numerical::NumericalLoop;
use rild_structures::{Element, ElementKind, FrequencyDomainModel, Output, Padding, Scheme, Structure};

fn sdof(m: f64, w: f64, zeta: f64) -> Structure {
    Structure::sdof(m, w, zeta).unwrap()
}

/// A smooth, band-limited pulse (energy between about 1 and 8 rad/s), zero at both ends.
fn signal(t: f64) -> f64 {
    (-(t - 2.0).powi(2) / 0.5).exp() * ((7.0 * t).sin() + 0.5 * (2.0 * t).cos())
}

fn nrmse(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

/// Runs `elements` on `s` under `ag` and returns the recorder's displacement of DOF 0.
fn displacement<E: LinkElement>(s: &Structure, dt: f64, elements: Vec<(usize, E)>, ag: &[f64]) -> Vec<f64> {
    let structure = ControlledStructure::new(s, Scheme::Zoh, dt, elements).unwrap();
    let mut sim = NumericalLoop::new(structure, Limits::OFF, ag.len());
    assert_eq!(sim.run(ag, |_| {}), Outcome::Completed);
    sim.recorder().column(Channel::Displacement(0)).unwrap()
}

/// Viscous SDOF, 0.8 Hz, 10 % damping from the element alone, under the pulse: the frequency
/// solver's displacement against the loop's, with the dashpot (a) folded into the integrator and
/// (b) as a `rild_devices::Viscous` device stepped explicitly.
fn viscous_errors(dt: f64) -> (f64, f64) {
    let (m, w) = (5000.0, 2.0 * PI * 0.8);
    let s = sdof(m, w, 0.0);
    let c = 2.0 * 0.1 * m * w;
    let len = (6.0 / dt) as usize;
    let ag: Vec<f64> = (0..len).map(|i| signal(i as f64 * dt)).collect();
    let kind = ElementKind::Viscous { damping_n_s_per_m: c };
    let model = FrequencyDomainModel::new(&s, &[Element { link: 0, kind }]).unwrap();
    let reference =
        model.response(&ag, dt, &[Output::Displacement(0)], &Padding::default()).unwrap().remove(0);
    // The integrator holds each input over its step, which delays a sampled signal by Δt/2;
    // feeding the mid-step value removes that delay (to O((ωΔt)²)), so what remains is the
    // element's own coupling.
    let mid: Vec<f64> = (0..len).map(|i| signal((i as f64 + 0.5) * dt)).collect();
    let folded = displacement(
        &s,
        dt,
        vec![(0, AnyElement::from_element(&s, &Element { link: 0, kind }, dt).unwrap())],
        &mid,
    );
    let device = PassiveDevice::new(ViscousConfig { damping_n_s_per_m: c }.build(dt).unwrap(), 0.0).unwrap();
    let explicit = displacement(&s, dt, vec![(0, device)], &mid);
    (nrmse(&folded, &reference), nrmse(&explicit, &reference))
}

#[test]
fn viscous_sdof_matches_the_frequency_domain_solver() {
    let (folded, explicit) = viscous_errors(2e-3);
    let (_, explicit_half) = viscous_errors(1e-3);
    println!(
        "viscous SDOF NRMSE vs frequency domain: folded {folded:.2e}, explicit {explicit:.2e} (Δt = 2 ms), {explicit_half:.2e} (1 ms)"
    );
    // Folded: the hold's O((ωΔt)²/24) ≈ 1e-5 at 7 rad/s, 2 ms (the rild-structures bound).
    assert!(folded < 1e-4, "folded {folded}");
    // Explicit: the force c·v_k is held over [t_k, t_{k+1}), i.e. it lags by Δt/2 on average:
    // c·v(t − Δt/2) ≈ c·v − (cΔt/2)·a adds a stiffness cΔtω²/2, relative to the dynamic
    // stiffness at resonance (c·ω) an error of ωΔt/2 ≈ 5e-3 at ω ≈ 5 rad/s. It is first order:
    // halving Δt halves it.
    let bound = 5.0 * 2e-3 / 2.0;
    assert!(explicit < 1.5 * bound, "explicit {explicit} vs ωΔt/2 = {bound}");
    assert!(explicit > folded * 10.0, "the lag must dominate: {explicit} vs {folded}");
    let ratio = explicit_half / explicit;
    assert!((0.4..0.6).contains(&ratio), "first-order convergence expected, ratio {ratio}");
}

#[test]
fn cfb_ideal_actuator_matches_the_frequency_domain_solver() {
    // CFB across the SDOF at 2 kHz: the loop's ideal actuator with rild-control's Cfb against
    // the frequency solver's K_CFB(ω). Not exact because (1) the digital all-pass is the
    // pre-warped bilinear map, exact in phase only at ω_f (warping ~(ωΔt)²/12 elsewhere), and
    // (2) the force computed from x_k is held over a step, a Δt/2 lag: phase error ωΔt/2 ≈ 4e-4
    // rad at 0.25 Hz, and the sampled input's own Δt/2 hold delay. rild-structures' own
    // all-pass-in-the-integrator test bounds the same comparison by 5e-3.
    let (m, w, eta, dt) = (5000.0, 2.0 * PI * 0.25, 0.4, 5e-4);
    let s = sdof(m, w, 0.0);
    let len = 40_000;
    let ag: Vec<f64> = (0..len).map(|i| signal(i as f64 * dt)).collect();
    let cfb = Element { link: 0, kind: ElementKind::Cfb { loss_factor: eta, filter_frequency_rad_s: w } };
    let model = FrequencyDomainModel::new(&s, &[cfb]).unwrap();
    let padding = Padding { factor: 2.0, decay_time_s: Some(60.0) };
    let outputs = [Output::Displacement(0), Output::ElementForce(0)];
    let reference = model.response(&ag, dt, &outputs, &padding).unwrap();
    let element = AnyElement::from_element(&s, &cfb, dt).unwrap();
    let structure = ControlledStructure::new(&s, Scheme::Zoh, dt, vec![(0, element)]).unwrap();
    let mut sim = NumericalLoop::new(structure, Limits::OFF, len);
    assert_eq!(sim.run(&ag, |_| {}), Outcome::Completed);
    let x = sim.recorder().column(Channel::Displacement(0)).unwrap();
    let f = sim.recorder().column(Channel::ElementForce(0)).unwrap();
    let (ex, ef) = (nrmse(&x, &reference[0]), nrmse(&f, &reference[1]));
    println!("CFB SDOF NRMSE vs frequency domain: displacement {ex:.2e}, force {ef:.2e}");
    assert!(ex < 5e-3 && ef < 5e-3, "displacement {ex}, force {ef}");
}

/// A zero-force element that remembers the motion it was given, to check what elements read.
#[derive(Default)]
struct Probe(Vec<LinkMotion>);

impl Process<LinkMotion, ElementOutput> for Probe {
    fn process(&mut self, m: LinkMotion) -> ElementOutput {
        self.0.push(m);
        ElementOutput::force(0.0)
    }
}

impl LinkElement for Probe {
    fn reset(&mut self) {}
}

#[test]
fn elements_read_the_current_state_and_the_held_acceleration() {
    let dt = 1e-3;
    let s = Structure::load("base-isolated-5story").unwrap();
    let ag: Vec<f64> = (0..3000).map(|i| signal(f64::from(i) * dt)).collect();
    let structure = ControlledStructure::new(&s, Scheme::Zoh, dt, vec![(1, Probe::default())]).unwrap();
    let mut sim = NumericalLoop::new(structure, Limits::OFF, ag.len());
    sim.run(&ag, |_| {});
    let r = sim.recorder();
    let col = |c| r.column(c).unwrap();
    let (x0, x1, v0, v1, a0, a1) = (
        col(Channel::Displacement(0)),
        col(Channel::Displacement(1)),
        col(Channel::Velocity(0)),
        col(Channel::Velocity(1)),
        col(Channel::AbsoluteAcceleration(0)),
        col(Channel::AbsoluteAcceleration(1)),
    );
    let seen = &sim.structure().elements()[0].0;
    let peak = a1.iter().fold(0.0_f64, |p, a| p.max(a.abs()));
    for k in 1..ag.len() {
        assert_eq!(seen[k].drift_m, x1[k] - x0[k]);
        assert_eq!(seen[k].drift_velocity_m_per_s, v1[k] - v0[k]);
        // With no element force, the held relative acceleration differs from the recorded
        // absolute one only by the ground acceleration of the previous step (ι = 1).
        let held = (a1[k] - ag[k - 1]) - (a0[k] - ag[k - 1]);
        assert!((seen[k].drift_acceleration_m_per_s2 - held).abs() < 1e-9 * peak, "step {k}");
    }
}

fn mr_element(dt: f64, stroke_m: f64) -> AnyElement {
    let damper = SmallMrDamperConfig { stroke_m, ..Default::default() }.build(dt).unwrap();
    let law = ConstantCommandConfig { command: 10.0, unit: CommandUnit::Volts }.build(dt).unwrap();
    let cfb = CfbConfig {
        loss_factor: 0.4,
        stiffness_n_per_m: 12_300.0,
        frequency_hz: 0.25,
        clip_to_dissipative: true,
    };
    AnyElement::Controlled(Box::new(
        ControlledDevice::new(
            AnyDevice::SmallMr(damper),
            AnyController::Cfb(cfb.build(dt).unwrap()),
            AnyTrackingLaw::Constant(law),
        )
        .unwrap(),
    ))
}

fn specimen_run(limits: Limits, stroke_m: f64, ag: &[f64]) -> (Outcome, usize) {
    let dt = 1e-3;
    let s = Structure::load("isolated-specimen-sdof").unwrap();
    let structure =
        ControlledStructure::new(&s, Scheme::Zoh, dt, vec![(0, mr_element(dt, stroke_m))]).unwrap();
    let mut sim = NumericalLoop::new(structure, limits, ag.len());
    let outcome = sim.run(ag, |_| {});
    (outcome, sim.recorder().len())
}

#[test]
fn interlocks_stop_the_run_and_name_the_limit_value_and_time() {
    let dt = 1e-3;
    // Resonant forcing: the drift grows by about 5 cm/s against the damper's friction and
    // reaches ±0.27 m in 5 s, inside the damper's ±0.4 m stroke.
    let ag: Vec<f64> = (0..5000).map(|i| 0.2 * (2.0 * PI * 0.25 * f64::from(i) * dt).sin()).collect();
    let (completed, len) = specimen_run(Limits::OFF, 0.4, &ag);
    assert_eq!((completed, len), (Outcome::Completed, ag.len()));
    let cases: [(&str, Limits, f64, Limit, &str); 3] = [
        (
            "divergence",
            Limits { divergence_m: 0.05, ..Limits::OFF },
            0.4,
            Limit::Divergence,
            "structure displacement",
        ),
        (
            "stroke limit",
            Limits { specimen_stroke_m: 0.05, ..Limits::OFF },
            0.4,
            Limit::DeviceStroke(0),
            "element drift",
        ),
        ("model stroke", Limits::OFF, 0.05, Limit::DeviceStroke(0), "device model stroke flag"),
    ];
    for (name, limits, stroke, limit, signal) in cases {
        let (outcome, recorded) = specimen_run(limits, stroke, &ag);
        let Outcome::Stopped(trip) = outcome else { panic!("{name}: not tripped") };
        assert_eq!((trip.limit, trip.signal), (limit, signal), "{name}: {trip}");
        assert!(trip.value.abs() > 0.05 && trip.value.abs() < 0.06, "{name}: {trip}");
        assert_eq!(trip.time_s, (recorded - 1) as f64 * dt, "{name}: the trip sample is the last recorded");
        let text = trip.to_string();
        assert!(text.contains(&format!("t = {:.4} s", trip.time_s)), "{text}");
        println!("{name}: {text}");
    }
    let mut bad = ag.clone();
    bad[1234] = f64::NAN;
    let (outcome, recorded) = specimen_run(Limits::OFF, 0.4, &bad);
    let Outcome::Stopped(trip) = outcome else { panic!("NaN not tripped") };
    assert_eq!((trip.limit, trip.signal, recorded), (Limit::NonFinite, "ground acceleration", 1235));
    println!("non-finite: {trip}");
}

#[test]
fn an_ideal_actuator_and_a_device_report_their_channels() {
    let dt = 1e-3;
    let s = Structure::load("isolated-specimen-sdof").unwrap();
    let cfb = CfbConfig {
        loss_factor: 0.4,
        stiffness_n_per_m: 12_300.0,
        frequency_hz: 0.25,
        clip_to_dissipative: false,
    };
    let elements = vec![
        (0, mr_element(dt, 0.4)),
        (0, AnyElement::Actuator(IdealActuator::new(AnyController::Cfb(cfb.build(dt).unwrap())))),
    ];
    let structure = ControlledStructure::new(&s, Scheme::Zoh, dt, elements).unwrap();
    let sim = NumericalLoop::new(structure, Limits::OFF, 1);
    let names: Vec<&str> = sim.recorder().names().iter().map(String::as_str).collect();
    assert_eq!(
        names,
        [
            "time_s",
            "ground_accel_m_per_s2",
            "x_1_m",
            "v_1_m_per_s",
            "a_abs_1_m_per_s2",
            "element_0_force_n",
            "element_0_desired_force_n",
            "element_0_command",
            "element_1_force_n",
        ]
    );
}
