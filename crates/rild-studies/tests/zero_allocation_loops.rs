//! The loops the other zero-allocation binaries do not reach allocate nothing after
//! construction either: the quarter car's loop under every law of the suspension study (the
//! semi-active MR variants, the Kalman-sensed MCFB, the adaptive CFB and MCFB), the background
//! studies' numerical loop with the MHF, elastoplastic, Coulomb and CFB elements across one
//! SDOF, the OpenSees site's loop over an in-memory stand-in for the adapter element, and a
//! building loop run paced (`run_paced`, its latency report included) and run with the
//! observer the runner gives each case. A counting global allocator wraps the system one;
//! each run must leave the allocation, reallocation and deallocation counts unchanged.

mod counting;

use std::io::{Read, Write};
use std::sync::atomic::{AtomicUsize, Ordering};

use rild_devices::CoulombConfig;
use rild_rths::adapter::{AdapterClient, AdapterSettings, InterfaceRates};
use rild_rths::channel::Channel;
use rild_rths::fixed_step::{FixedStepLoop as _, Outcome, PROGRESS_INTERVAL, Pacing};
use rild_structures::{NoiseLevel, WhiteNoiseConfig};
use rild_studies::actuator::{self, ActuatorRthsConfig};
use rild_studies::background::elements::{Elastoplastic, Mhf, cfb, passive};
use rild_studies::background::{AnyLink, Sdof, time_loop};
use rild_studies::base_isolated::BaseIsolated;
use rild_studies::config::ControllerSpec;
use rild_studies::opensees_site::build_site;
use rild_studies::suspension::report::adaptive_force_laws;
use rild_studies::suspension::simulate::{QuarterCarLoop, RoadRecord};
use rild_studies::suspension::{
    Suspension, SuspensionScenario, Vehicle, controllers, force_law, kalman_mcfb,
};
use rild_study_kit::progress::CaseProgress;
use rild_study_kit::records::load_ground_motion;
use rild_study_kit::{Observer as _, Study as _, read_scenario};

fn main() {
    counting::run_test("the_quarter_car_loop_allocates_nothing", the_quarter_car_loop_allocates_nothing);
    counting::run_test(
        "the_background_numerical_loop_allocates_nothing",
        the_background_numerical_loop_allocates_nothing,
    );
    counting::run_test(
        "the_nonlinear_building_without_a_transfer_system_allocates_nothing",
        the_nonlinear_building_without_a_transfer_system_allocates_nothing,
    );
    counting::run_test(
        "the_opensees_site_loop_allocates_nothing_over_an_in_memory_stream",
        the_opensees_site_loop_allocates_nothing_over_an_in_memory_stream,
    );
    counting::run_test(
        "a_paced_run_and_a_run_with_the_runners_observer_allocate_nothing",
        a_paced_run_and_a_run_with_the_runners_observer_allocate_nothing,
    );
}

fn the_quarter_car_loop_allocates_nothing() {
    let s = SuspensionScenario::load(&Suspension::default_scenario()).unwrap();
    let v = Vehicle::load("quarter-car").unwrap();
    let noise = WhiteNoiseConfig {
        band_low_hz: 0.0,
        band_high_hz: 20.0,
        duration_s: 4.0,
        level: NoiseLevel::Rms(0.005),
        seed: 5,
    }
    .build(s.dt_s)
    .unwrap();
    let road = RoadRecord::periodic_from_displacement(s.dt_s, noise.samples);
    // Every controller of the study (finite criterion gains, so those two are listed too),
    // the Kalman-sensed MCFB and the two adaptive laws.
    let mut laws: Vec<(String, _)> = controllers(&s, (2000.0, 2000.0))
        .iter()
        .map(|c| (c.name.clone(), force_law(&s, &v, c).unwrap()))
        .collect();
    laws.push(("mcfb-kalman".into(), kalman_mcfb(&s, &v, 20.0).unwrap().0));
    laws.extend(adaptive_force_laws(&s, &v).unwrap());
    assert_eq!(laws.len(), 16);
    for (name, mut law) in laws {
        let adaptive = name.starts_with("adaptive");
        let mut run = QuarterCarLoop::new(&v.structure, v.parameters(), &road, &mut law).unwrap();
        counting::assert_allocation_free(&name, || run.run()).unwrap();
        let r = run.response();
        assert_eq!(r.force_n.len(), road.len(), "{name}");
        assert_eq!(r.estimates_hz.len(), if adaptive { road.len() } else { 0 }, "{name}");
        assert!(name == "passive" || r.force_n.iter().any(|f| f.abs() > 1.0), "{name}: the law acts");
    }
}

fn the_background_numerical_loop_allocates_nothing() {
    let sdof = Sdof::load("damping-comparison-sdof").unwrap();
    let dt = 0.001;
    let mut ag = load_ground_motion("kobe-jma-ns", 0.3, dt).unwrap();
    ag.truncate(10_000);
    let weight = sdof.weight_n();
    let coulomb = CoulombConfig { friction_force_n: 0.02 * weight, regularisation_velocity_m_per_s: 0.01 }
        .build(dt)
        .unwrap();
    let elements = vec![
        AnyLink(Box::new(Mhf::new(0.1 * sdof.stiffness_n_per_m, 0.01).unwrap())),
        AnyLink(Box::new(Elastoplastic::new(0.05 * weight, 0.01).unwrap())),
        passive(coulomb).unwrap(),
        cfb(0.3, sdof.stiffness_n_per_m, sdof.natural_frequency_rad_s / std::f64::consts::TAU, dt).unwrap(),
    ];
    let mut sim = time_loop(&sdof, elements, ag.len(), dt).unwrap();
    let outcome =
        counting::assert_allocation_free("MHF, elastoplastic, Coulomb and CFB", || sim.run(&ag, |_| {}));
    assert_eq!(outcome, Outcome::Completed);
    assert_eq!(sim.recorder().len(), ag.len());
    for i in 0..4 {
        let force = sim.recorder().column(Channel::ElementForce(i)).unwrap();
        assert!(force.iter().any(|f| f.abs() > 1.0), "element {i} acts");
    }
}

/// The base-isolated building with yielding stories and no transfer system (issue 37): every
/// controller of its scenario, the Newmark–Newton step included, over full-scale Kobe's
/// strong part, where the lead core and the lower stories yield (tests/numerical_transfer.rs).
fn the_nonlinear_building_without_a_transfer_system_allocates_nothing() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenarios/base-isolated-numerical.ron");
    let config: ActuatorRthsConfig = read_scenario(&path).unwrap();
    let p = actuator::prepare(&config).unwrap();
    let mut ag = load_ground_motion("kobe-jma-ns", 1.0, config.dt_s).unwrap();
    ag.truncate((12.0 / config.dt_s) as usize);
    for spec in &config.controllers {
        let mut sim = actuator::build_numerical_loop(&config, &p, spec, ag.len()).unwrap();
        let outcome = counting::assert_allocation_free(spec.name(), || sim.run(&ag, |_| {}));
        assert_eq!(outcome, Outcome::Completed, "{}", spec.name());
        let force = sim.recorder().column(Channel::ElementForce(0)).unwrap();
        assert!(force.iter().any(|f| f.abs() > 1e3), "{}: the device acts", spec.name());
    }
}

/// Data size of the adapter's messages the stand-in can hold (doubles).
const STAND_IN_CAPACITY: usize = 256;

/// OpenSees' adapter element in memory, as `crates/rild-rths/tests/adapter_protocol.rs`
/// plays it on loopback: the sizes `ID`, then per step the trial response (action 3, the
/// control deformation `c`), the force request (action 10), answered by `[d, −q]` with
/// `q = k·(d − c)` at the prescribed deformation `d`; action 99 (the end) is accepted. Fixed buffers only,
/// so the stream itself allocates nothing.
struct StandIn {
    k: f64,
    dt_s: f64,
    size: usize,
    inbox: [u8; STAND_IN_CAPACITY * 8],
    filled: usize,
    outbox: [u8; STAND_IN_CAPACITY * 8],
    out_len: usize,
    out_pos: usize,
    steps: usize,
    reply: [f64; 2],
}

impl StandIn {
    fn new(k: f64, dt_s: f64) -> Self {
        Self {
            k,
            dt_s,
            size: 0,
            inbox: [0; STAND_IN_CAPACITY * 8],
            filled: 0,
            outbox: [0; STAND_IN_CAPACITY * 8],
            out_len: 0,
            out_pos: 0,
            steps: 0,
            reply: [0.0; 2],
        }
    }

    fn value(&self, i: usize) -> f64 {
        f64::from_le_bytes(self.inbox[8 * i..8 * i + 8].try_into().unwrap())
    }

    fn handle(&mut self) {
        match self.value(0) {
            3.0 => {
                self.steps += 1;
                let t = self.steps as f64 * self.dt_s;
                let d = 0.01 * (std::f64::consts::TAU * 0.5 * t).sin();
                let q = self.k * (d - self.value(1));
                self.reply = [d, -q];
            }
            10.0 => {
                self.outbox[..8 * self.size].fill(0);
                self.outbox[..8].copy_from_slice(&self.reply[0].to_le_bytes());
                self.outbox[8..16].copy_from_slice(&self.reply[1].to_le_bytes());
                (self.out_len, self.out_pos) = (8 * self.size, 0);
            }
            99.0 => {}
            other => panic!("unexpected action {other}"),
        }
    }
}

impl Write for StandIn {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        for &b in buf {
            self.inbox[self.filled] = b;
            self.filled += 1;
            if self.size == 0 && self.filled == 44 {
                // The sizes `ID`: eleven i32, the data size last.
                self.size =
                    usize::try_from(i32::from_le_bytes(self.inbox[40..44].try_into().unwrap())).unwrap();
                assert!((3..=STAND_IN_CAPACITY).contains(&self.size), "data size {}", self.size);
                self.filled = 0;
            } else if self.size > 0 && self.filled == 8 * self.size {
                self.handle();
                self.filled = 0;
            }
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl Read for StandIn {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = buf.len().min(self.out_len - self.out_pos);
        buf[..n].copy_from_slice(&self.outbox[self.out_pos..self.out_pos + n]);
        self.out_pos += n;
        Ok(n)
    }
}

fn the_opensees_site_loop_allocates_nothing_over_an_in_memory_stream() {
    let config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    let p = actuator::prepare(&config).unwrap();
    let steps = (4.0 / config.dt_s) as usize;
    let ground = vec![0.0; steps];
    let k = 1.0e7;
    let settings = AdapterSettings { stiffness_n_per_m: k, ..AdapterSettings::default() };
    for spec in [ControllerSpec::Cfb, ControllerSpec::PassiveOn] {
        let client = AdapterClient::new(StandIn::new(k, config.dt_s), &settings).unwrap();
        let mut sim =
            build_site(&config, &p, &spec, client, InterfaceRates::BackwardDifference, steps).unwrap();
        let name = format!("opensees site {}", spec.name());
        let outcome = counting::assert_allocation_free(&name, || sim.run(&ground, |_| {}));
        assert_eq!(outcome, Outcome::Completed, "{name}");
        let sub = &sim.components().substructure;
        assert!(sub.error().is_none(), "{name}: {:?}", sub.error());
        assert_eq!(sub.steps_done(), steps, "{name}");
        assert_eq!(sub.client().exchanges(), steps, "{name}");
        let force = sim.recorder().column(Channel::SpecimenForce).unwrap();
        assert!(force.iter().any(|f| f.abs() > 1e3), "{name}: the damper works");
    }
}

fn a_paced_run_and_a_run_with_the_runners_observer_allocate_nothing() {
    let config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
    let p = actuator::prepare(&config).unwrap();
    let spec = ControllerSpec::AdaptiveVd;
    // Paced, spinning on the clock: 1 s of record; the latency slots are the caller's.
    let mut ag = load_ground_motion("kobe-jma-ns", 0.3, config.dt_s).unwrap();
    ag.truncate((1.0 / config.dt_s) as usize);
    let mut sim = actuator::build_loop(&config, &p, &spec, ag.len()).unwrap();
    let mut latencies = vec![0_u64; ag.len()];
    let (outcome, report) =
        counting::assert_allocation_free("run_paced", || sim.run_paced(&ag, &mut latencies, Pacing::Spin));
    assert_eq!(outcome, Outcome::Completed);
    assert_eq!((report.steps, sim.recorder().len()), (ag.len(), ag.len()));
    assert!(report.max_ns > 0);
    // As fast as possible with the observer the runner gives each case, past one progress
    // report after the first (the loop reports every `PROGRESS_INTERVAL` samples).
    let mut ag = load_ground_motion("kobe-jma-ns", 0.3, config.dt_s).unwrap();
    ag.resize(PROGRESS_INTERVAL + 100, 0.0);
    let mut sim = actuator::build_loop(&config, &p, &spec, ag.len()).unwrap();
    let total = AtomicUsize::new(0);
    let observer = CaseProgress::new(&total);
    let outcome = counting::assert_allocation_free("run with the case observer", || {
        sim.run(&ag, |k| observer.case_progress(k))
    });
    assert_eq!(outcome, Outcome::Completed);
    assert_eq!(total.load(Ordering::Relaxed), PROGRESS_INTERVAL, "the observer saw the progress");
}
