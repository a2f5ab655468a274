//! The shake-table loop: with a perfect table it reproduces the numerical loop on the same
//! specimen (shake-table test) and on the whole building (dynamic substructuring); the table
//! controllers track their target; the interlocks stop it and say why.

use rild_control::{CfbConfig, MrVoltageInverseConfig};
use rild_devices::{DoubleIntegratorTrackerConfig, ShakeTableConfig, SmallMrDamperConfig};
use rild_rths::channel::Channel;
use rild_rths::compensator::ModelBasedFeedForward;
use rild_rths::components::{AnyController, AnyDevice, AnyElement, AnyTrackingLaw};
use rild_rths::controlled::ControlledStructure;
use rild_rths::element::ControlledDevice;
use rild_rths::fixed_step::{FixedStepLoop as _, Outcome};
use rild_rths::interlock::{Limit, Limits};
use rild_rths::numerical::NumericalLoop;
use rild_rths::shake_table::{ShakeTableLoop, TableLimits, TableTarget};
use rild_rths::table::{CompensatedTracker, ControlledTable, PerfectTable, TableSystem, TrackerController};
use rild_structures::{
    Element, GroundMotion, ModelConfig, Scheme, SdofConfig, SdofDamping, SdofStiffness, StoryRow, Structure,
    StructureFile, fixtures_dir,
};

const SPECIMEN_MASS_KG: f64 = 5000.0;
const SPECIMEN_STIFFNESS_N_PER_M: f64 = 12_300.0;

/// docs/models.md A with its damping as a coefficient, so a shear-building row can repeat it.
fn specimen_damping() -> f64 {
    2.0 * 0.024 * (SPECIMEN_STIFFNESS_N_PER_M * SPECIMEN_MASS_KG).sqrt()
}

fn specimen() -> Structure {
    Structure::from_file(&StructureFile {
        name: "specimen".into(),
        description: String::new(),
        model: ModelConfig::Sdof(SdofConfig {
            mass_kg: SPECIMEN_MASS_KG,
            stiffness: SdofStiffness::NPerM(SPECIMEN_STIFFNESS_N_PER_M),
            damping: SdofDamping::NSPerM(specimen_damping()),
        }),
    })
    .unwrap()
}

/// The small MR damper under CFB (η = 0.4, 0.25 Hz, clipped) and its voltage inverse.
fn mr_element(dt: f64) -> AnyElement {
    let cfb = CfbConfig {
        loss_factor: 0.4,
        stiffness_n_per_m: SPECIMEN_STIFFNESS_N_PER_M,
        frequency_hz: 0.25,
        clip_to_dissipative: true,
    };
    AnyElement::Controlled(Box::new(
        ControlledDevice::new(
            AnyDevice::SmallMr(SmallMrDamperConfig::default().build(dt).unwrap()),
            AnyController::Cfb(cfb.build(dt).unwrap()),
            AnyTrackingLaw::MrVoltageInverse(MrVoltageInverseConfig::default().build(dt).unwrap()),
        )
        .unwrap(),
    ))
}

fn kobe(scale: f64, dt: f64, seconds: f64) -> Vec<f64> {
    let mut a =
        GroundMotion::load("kobe-jma-ns").unwrap().scaled(scale).resampled(dt).unwrap().acceleration_m_per_s2;
    a.truncate((seconds / dt) as usize);
    a
}

fn nrmse(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

fn column<T: TableSystem>(sim: &ShakeTableLoop<T, AnyElement>, c: Channel) -> Vec<f64> {
    rild_rths::fixed_step::FixedStepLoop::recorder(sim).column(c).unwrap()
}

#[test]
fn a_perfect_table_reproduces_the_numerical_loop_on_the_same_specimen() {
    let dt = 1e-3;
    let ag = kobe(0.3, dt, 30.0);
    let s = specimen();
    let build = || ControlledStructure::new(&s, Scheme::Zoh, dt, vec![(0, mr_element(dt))]).unwrap();
    let mut numerical = NumericalLoop::new(build(), Limits::OFF, ag.len());
    assert_eq!(numerical.run(&ag, |_| {}), Outcome::Completed);
    let table = PerfectTable::new(dt).unwrap();
    let mut shake =
        ShakeTableLoop::new(table, build(), TableTarget::Ground, Limits::OFF, TableLimits::OFF, ag.len())
            .unwrap();
    assert_eq!(shake.run(&ag, |_| {}), Outcome::Completed);
    let reference = numerical.recorder();
    // The same operations in the same order: bit-identical.
    for c in [
        Channel::Displacement(0),
        Channel::Velocity(0),
        Channel::AbsoluteAcceleration(0),
        Channel::ElementForce(0),
        Channel::ElementDesiredForce(0),
        Channel::ElementCommand(0),
    ] {
        assert_eq!(column(&shake, c), reference.column(c).unwrap(), "{c:?}");
    }
    assert_eq!(column(&shake, Channel::TableAcceleration), ag);
    // Base shear against the specimen's own story force: m ẍ_abs = −(k x + c v + F).
    let (x, v, f, shear) = (
        column(&shake, Channel::Displacement(0)),
        column(&shake, Channel::Velocity(0)),
        column(&shake, Channel::ElementForce(0)),
        column(&shake, Channel::BaseShear),
    );
    let peak = shear.iter().fold(0.0_f64, |p, s| p.max(s.abs()));
    for k in 0..ag.len() {
        let story = SPECIMEN_STIFFNESS_N_PER_M * x[k] + specimen_damping() * v[k] + f[k];
        assert!((shear[k] + story).abs() < 1e-9 * peak, "sample {k}: {} vs {}", shear[k], -story);
    }
    assert!(f.iter().any(|f| f.abs() > 100.0), "the damper must have worked");
}

/// The base-isolated building with `extra` rows on top (each `(mass kg, stiffness N/m, damping
/// N·s/m)`), or its rows `range` alone.
fn building(extra: &[(f64, f64, f64)], range: Option<std::ops::Range<usize>>) -> Structure {
    let file = StructureFile::read(&fixtures_dir().join("structures/base-isolated-5story.ron")).unwrap();
    let ModelConfig::ShearBuilding(mut b) = file.model else { panic!("a shear building") };
    // The fixture's units are kg, kN/m and kN·s/m, with its damping column scaled by 3.
    for &(m, k, c) in extra {
        b.stories.push(StoryRow { mass: m, stiffness: k / 1e3, damping: c / 1e3 });
        b.damping_scale.push(1.0);
        // A stated height per story, as the fixture gives (the value does not enter the dynamics).
        if !b.story_height_m.is_empty() {
            b.story_height_m.push(3.5);
        }
    }
    if let Some(rows) = range {
        b = b.rows(rows);
    }
    Structure::from_file(&StructureFile {
        name: "building".into(),
        description: String::new(),
        model: ModelConfig::ShearBuilding(b),
    })
    .unwrap()
}

fn cfb_at_isolation(s: &Structure, dt: f64) -> (usize, AnyElement) {
    let e = Element::parse(s, "cfb:story=0:eta=0.3:freq_hz=0.25").unwrap();
    (e.link, AnyElement::from_element(s, &e, dt).unwrap())
}

/// The MR specimen on the roof of the base-isolated building: substructured on a perfect table
/// against the numerical loop on the whole 7-DOF building. Returns the NRMSE of the roof
/// displacement, of the specimen's drift and of the damper force.
fn light_specimen_errors(dt: f64) -> [f64; 3] {
    let ag = kobe(0.3, dt, 40.0);
    let whole = building(&[(SPECIMEN_MASS_KG, SPECIMEN_STIFFNESS_N_PER_M, specimen_damping())], None);
    let elements = vec![cfb_at_isolation(&whole, dt), (6, mr_element(dt))];
    let mut reference = NumericalLoop::new(
        ControlledStructure::new(&whole, Scheme::Zoh, dt, elements).unwrap(),
        Limits::OFF,
        ag.len(),
    );
    assert_eq!(reference.run(&ag, |_| {}), Outcome::Completed);
    let r = reference.recorder();
    let lower = Structure::load("base-isolated-5story").unwrap();
    let sub =
        ControlledStructure::with_interface(&lower, Scheme::Zoh, dt, vec![cfb_at_isolation(&lower, dt)], "5")
            .unwrap();
    let spec = ControlledStructure::new(&specimen(), Scheme::Zoh, dt, vec![(0, mr_element(dt))]).unwrap();
    let target = TableTarget::Substructure(sub);
    let mut sim = ShakeTableLoop::new(
        PerfectTable::new(dt).unwrap(),
        spec,
        target,
        Limits::OFF,
        TableLimits::OFF,
        ag.len(),
    )
    .unwrap();
    assert_eq!(sim.run(&ag, |_| {}), Outcome::Completed);
    let (x5, x6) = (r.column(Channel::Displacement(5)).unwrap(), r.column(Channel::Displacement(6)).unwrap());
    let drift: Vec<f64> = x6.iter().zip(&x5).map(|(a, b)| a - b).collect();
    [
        nrmse(&column(&sim, Channel::Displacement(5)), &x5),
        nrmse(&column(&sim, Channel::Displacement(sim.specimen_dof(0))), &drift),
        nrmse(
            &column(&sim, Channel::ElementForce(sim.specimen_element(0))),
            &r.column(Channel::ElementForce(1)).unwrap(),
        ),
    ]
}

#[test]
fn substructuring_on_a_perfect_table_matches_the_whole_building() {
    let coarse = light_specimen_errors(1e-3);
    let fine = light_specimen_errors(5e-4);
    println!(
        "substructured vs whole building NRMSE [roof, specimen drift, damper force]: {coarse:?} (1 ms), {fine:?} (0.5 ms)"
    );
    // The specimen rides on the roof acceleration of t_k held over the step (a Δt/2 delay of its
    // base motion, phase ωΔt/2 ≈ 1.6e-3 rad at the 0.25 Hz isolation mode with Δt = 1 ms), and
    // the roof receives the base shear one step late; both are first-order in Δt.
    for (i, (c, f)) in coarse.iter().zip(&fine).enumerate() {
        assert!(*c < 2e-3, "quantity {i}: {c}");
        let ratio = f / c;
        assert!((0.35..0.65).contains(&ratio), "quantity {i}: first order expected, ratio {ratio}");
    }
}

/// Floors 4 and 5 of the base-isolated building (two floors, twice the interface floor's mass;
/// their story stiffnesses times `stiffness_factor`) on a perfect table, floors 0–3 numerical.
/// Returns the outcome, the recorder's length and the isolation displacement.
fn upper_floors_on_the_table(dt: f64, stiffness_factor: f64) -> (Outcome, usize, Vec<f64>) {
    let ag = kobe(0.3, dt, 30.0);
    let lower = building(&[], Some(0..4));
    let mut upper_file =
        StructureFile::read(&fixtures_dir().join("structures/base-isolated-5story.ron")).unwrap();
    if let ModelConfig::ShearBuilding(b) = &mut upper_file.model {
        *b = b.rows(4..6);
        b.stories.iter_mut().for_each(|r| r.stiffness *= stiffness_factor);
    }
    let upper = Structure::from_file(&upper_file).unwrap();
    let sub =
        ControlledStructure::with_interface(&lower, Scheme::Zoh, dt, vec![cfb_at_isolation(&lower, dt)], "3")
            .unwrap();
    let spec = ControlledStructure::<AnyElement>::new(&upper, Scheme::Zoh, dt, vec![]).unwrap();
    let limits = Limits { divergence_m: 2.0, ..Limits::OFF };
    let mut sim = ShakeTableLoop::new(
        PerfectTable::new(dt).unwrap(),
        spec,
        TableTarget::Substructure(sub),
        limits,
        TableLimits::OFF,
        ag.len(),
    )
    .unwrap();
    let outcome = sim.run(&ag, |_| {});
    let len = rild_rths::fixed_step::FixedStepLoop::recorder(&sim).len();
    (outcome, len, column(&sim, Channel::Displacement(0)))
}

/// The isolation displacement of [`upper_floors_on_the_table`] against the whole building's.
fn upper_floors_error(dt: f64) -> f64 {
    let whole = Structure::load("base-isolated-5story").unwrap();
    let ag = kobe(0.3, dt, 30.0);
    let mut reference = NumericalLoop::new(
        ControlledStructure::new(&whole, Scheme::Zoh, dt, vec![cfb_at_isolation(&whole, dt)]).unwrap(),
        Limits::OFF,
        ag.len(),
    );
    assert_eq!(reference.run(&ag, |_| {}), Outcome::Completed);
    let (outcome, _, isolation) = upper_floors_on_the_table(dt, 1.0);
    assert_eq!(outcome, Outcome::Completed);
    nrmse(&isolation, &reference.recorder().column(Channel::Displacement(0)).unwrap())
}

#[test]
fn a_specimen_heavier_than_the_interface_floor_matches_the_whole_building() {
    // The base shear is the specimen's first-story force, a function of its state: no
    // instantaneous inertia is fed back, so the mass ratio 2 is harmless. The one-step lag's
    // negative damping k_sΔt (0.3e6 N·s/m at 1 ms, 40 % of the story's damping) and the held
    // base motion make the error first order in Δt.
    let (coarse, fine) = (upper_floors_error(1e-3), upper_floors_error(5e-4));
    println!(
        "floors 4–5 on the table, floors 0–3 numerical: isolation displacement NRMSE {coarse:.2e} (1 ms), {fine:.2e} (0.5 ms)"
    );
    assert!(coarse < 5e-3, "{coarse}");
    let ratio = fine / coarse;
    assert!((0.35..0.65).contains(&ratio), "first order expected, ratio {ratio}");
}

#[test]
fn a_stiff_specimen_destabilises_the_lagged_coupling_and_the_interlock_stops_it() {
    // Ten times stiffer stories above the interface: the one-step-late base shear's negative
    // damping k_sΔt ≈ 3.0e6 N·s/m at 1 ms exceeds the story's 0.78e6 N·s/m, and the loop
    // diverges until the divergence interlock stops it, keeping every sample up to the trip.
    let (outcome, len, _) = upper_floors_on_the_table(1e-3, 10.0);
    let Outcome::Stopped(trip) = outcome else { panic!("the lagged coupling should diverge") };
    assert_eq!(trip.limit, Limit::Divergence, "{trip}");
    assert_eq!(trip.time_s, (len - 1) as f64 * 1e-3, "{trip}");
    println!("stiff specimen at 1 ms: {trip}");
    // At 0.1 ms the negative damping (3.0e5 N·s/m) is below the story's: stable.
    let (outcome, _, _) = upper_floors_on_the_table(1e-4, 10.0);
    assert_eq!(outcome, Outcome::Completed);
}

/// The specimen on the servo-hydraulic table with `controller`; returns the NRMSE of the achieved
/// table acceleration against the target, and the run's outcome.
fn real_table<C: rild_rths::table::TableController>(
    controller: C,
    dt: f64,
    limits: TableLimits,
) -> (Outcome, f64) {
    let ag = kobe(0.3, dt, 30.0);
    let table = ControlledTable::new(controller, ShakeTableConfig::default().build(dt).unwrap());
    let spec = ControlledStructure::new(&specimen(), Scheme::Zoh, dt, vec![(0, mr_element(dt))]).unwrap();
    let mut sim =
        ShakeTableLoop::new(table, spec, TableTarget::Ground, Limits::OFF, limits, ag.len()).unwrap();
    let outcome = sim.run(&ag, |_| {});
    let achieved = column(&sim, Channel::TableAcceleration);
    let target = column(&sim, Channel::TableTargetAcceleration);
    (outcome, nrmse(&achieved, &target))
}

#[test]
fn the_inverse_table_model_tracks_better_than_the_bare_double_integrator() {
    let dt = 1e-3;
    let tracker = || DoubleIntegratorTrackerConfig::default().build(dt).unwrap();
    let (outcome, bare) = real_table(TrackerController(tracker()), dt, TableLimits::OFF);
    assert_eq!(outcome, Outcome::Completed);
    // Below its oil-column resonance the table follows its command like K/(s + K) (valve flow
    // ≈ K·error, K = 30 s⁻¹) behind a 5 ms delay: the inverse is u = x + (1/K + τ_d)·ẋ, and a
    // little displacement feedback removes what the model misses.
    let inverse =
        ModelBasedFeedForward::from_coefficients([1.0, 1.0 / 30.0 + 0.005, 0.0, 0.0], 0.5, dt).unwrap();
    let (outcome, compensated) =
        real_table(CompensatedTracker::new(tracker(), inverse), dt, TableLimits::OFF);
    assert_eq!(outcome, Outcome::Completed);
    println!(
        "table acceleration NRMSE vs target: double integrator {bare:.3}, inverse model + feedback {compensated:.3}"
    );
    assert!(compensated < 0.5 * bare, "{compensated} vs {bare}");
}

#[test]
fn table_interlocks_stop_the_run_and_name_the_limit_value_and_time() {
    let dt = 1e-3;
    let tracker = || TrackerController(DoubleIntegratorTrackerConfig::default().build(dt).unwrap());
    let cases = [
        ("stroke", TableLimits { stroke_m: 0.02, ..TableLimits::OFF }, Limit::TableStroke),
        ("velocity", TableLimits { velocity_m_per_s: 0.1, ..TableLimits::OFF }, Limit::TableVelocity),
        (
            "acceleration",
            TableLimits { acceleration_m_per_s2: 1.0, ..TableLimits::OFF },
            Limit::TableAcceleration,
        ),
    ];
    for (name, limits, limit) in cases {
        let (outcome, _) = real_table(tracker(), dt, limits);
        let Outcome::Stopped(trip) = outcome else { panic!("{name}: not tripped") };
        assert_eq!(trip.limit, limit, "{name}: {trip}");
        assert!(trip.value.abs() > trip.threshold && trip.time_s > 0.0, "{name}: {trip}");
        println!("{name}: {trip}");
    }
    // The table model's own stroke: its end stops at ±2 cm.
    let ag = kobe(0.3, dt, 30.0);
    let plant = ShakeTableConfig { stroke_m: 0.02, ..Default::default() }.build(dt).unwrap();
    let spec = ControlledStructure::new(&specimen(), Scheme::Zoh, dt, vec![(0, mr_element(dt))]).unwrap();
    let mut sim = ShakeTableLoop::new(
        ControlledTable::new(tracker(), plant),
        spec,
        TableTarget::Ground,
        Limits::OFF,
        TableLimits::OFF,
        ag.len(),
    )
    .unwrap();
    let Outcome::Stopped(trip) = sim.run(&ag, |_| {}) else { panic!("model stroke: not tripped") };
    assert_eq!((trip.limit, trip.signal), (Limit::TableStroke, "table model stroke flag"), "{trip}");
    assert_eq!(trip.time_s, (rild_rths::fixed_step::FixedStepLoop::recorder(&sim).len() - 1) as f64 * dt);
    println!("model stroke: {trip}");
    // A substructure without an interface DOF is refused, naming what is missing.
    let lower = Structure::load("base-isolated-5story").unwrap();
    let sub = ControlledStructure::<AnyElement>::new(&lower, Scheme::Zoh, dt, vec![]).unwrap();
    let spec = ControlledStructure::new(&specimen(), Scheme::Zoh, dt, vec![]).unwrap();
    let target = TableTarget::Substructure(sub);
    let err =
        ShakeTableLoop::new(PerfectTable::new(dt).unwrap(), spec, target, Limits::OFF, TableLimits::OFF, 1)
            .err()
            .expect("refused")
            .to_string();
    assert!(err.contains("interface DOF"), "{err}");
}
