//! Building the shake-table loop from a scenario: the specimen and the numerical substructure
//! split at the isolation link, the table and its controller, and the recorded signals.

use super::{
    AnyDevice, AnyElement, AnyTable, AnyTrackingLaw, Channel, ControlledDevice, ControlledStructure,
    ControllerSettings, ControllerSpec, ElementKind, Experiment, LinearElement, ModelConfig, PassiveDevice,
    Prepared, Recorder, ShakeTableLoop, ShakeTableRthsConfig, Signal, Signals, Structure, StructureFile,
    StudyError, TableTarget, table,
};

/// The specimen, and the numerical substructure below it with its interface label, split
/// from the whole structure at the isolation link.
struct Parts {
    specimen: Structure,
    substructure: Option<(Structure, String)>,
}

fn split(config: &ShakeTableRthsConfig, p: &Prepared) -> Result<Parts, StudyError> {
    if p.link == 0 {
        return Ok(Parts { specimen: p.structure.clone(), substructure: None });
    }
    let err = |source| StudyError::Structure { context: format!("structure {}", config.structure), source };
    let file = StructureFile::read(&Structure::resolve(&config.structure).map_err(err)?).map_err(err)?;
    let ModelConfig::ShearBuilding(building) = &file.model else {
        return Err(StudyError::Scenario {
            path: "structure".into(),
            message: format!(
                "{}: dynamic substructuring splits a story table; this model is not one",
                config.structure
            ),
        });
    };
    let n = building.stories.len();
    let part = |what: &str, range: std::ops::Range<usize>| {
        Structure::from_file(&StructureFile {
            name: format!("{} {what}", file.name),
            description: format!("{what} of {}", file.name),
            model: ModelConfig::ShearBuilding(building.rows(range)),
        })
        .map_err(err)
    };
    let interface = p.structure.dof_labels()[p.link - 1].clone();
    Ok(Parts {
        specimen: part("specimen", p.link..n)?,
        substructure: Some((part("substructure", 0..p.link)?, interface)),
    })
}

/// A device or element across the specimen's isolation story.
fn element(
    config: &ShakeTableRthsConfig,
    p: &Prepared,
    spec: &ControllerSpec,
    viscous_n_s_per_m: Option<f64>,
) -> Result<AnyElement, StudyError> {
    let dt = config.dt_s;
    let device_err = |source| StudyError::Device { component: "damper", source };
    let damper = || config.damper.build(dt).map(AnyDevice::SmallMr).map_err(device_err);
    let passive = |volts: f64| -> Result<AnyElement, StudyError> {
        Ok(AnyElement::Passive(PassiveDevice::new(damper()?, volts)?))
    };
    match spec {
        ControllerSpec::PassiveOn => passive(config.passive_on_voltage_v),
        ControllerSpec::PassiveOff => passive(0.0),
        ControllerSpec::ViscousMatched { .. } => {
            let c = viscous_n_s_per_m.unwrap_or(0.0);
            Ok(AnyElement::Linear(LinearElement::new(ElementKind::Viscous { damping_n_s_per_m: c })?))
        }
        _ => {
            let controller = settings(config).build(spec, p.stiffness_n_per_m)?;
            let law = config
                .tracking
                .build(dt)
                .map_err(|source| StudyError::Control { component: "tracking law".into(), source })?;
            Ok(AnyElement::Controlled(Box::new(ControlledDevice::new(
                damper()?,
                controller,
                AnyTrackingLaw::MrVoltageInverse(law),
            )?)))
        }
    }
}

pub(super) fn settings(config: &ShakeTableRthsConfig) -> ControllerSettings<'_> {
    ControllerSettings {
        dt_s: config.dt_s,
        loss_factor: config.shared().loss_factor,
        cfb_frequency_hz: config.cfb_frequency_hz,
        nominal_frequency_hz: config.nominal_frequency_hz,
        adaptive: &config.adaptive,
    }
}

/// The loop type of a shake-table study.
pub type TableLoop = ShakeTableLoop<AnyTable, AnyElement>;

/// Builds the loop of one controller for `steps` samples (`viscous_n_s_per_m` is the
/// coefficient of a matched viscous damper).
pub fn build_loop(
    config: &ShakeTableRthsConfig,
    p: &Prepared,
    spec: &ControllerSpec,
    viscous_n_s_per_m: Option<f64>,
    steps: usize,
) -> Result<TableLoop, StudyError> {
    let dt = config.dt_s;
    let scheme = config.integrator;
    let parts = split(config, p)?;
    let specimen = ControlledStructure::new(
        &parts.specimen,
        scheme,
        dt,
        vec![(0, element(config, p, spec, viscous_n_s_per_m)?)],
    )?;
    let target = match &parts.substructure {
        None => TableTarget::Ground,
        Some((s, interface)) => TableTarget::Substructure(ControlledStructure::with_interface(
            s,
            scheme,
            dt,
            Vec::new(),
            interface,
        )?),
    };
    Ok(ShakeTableLoop::new(
        table(config)?,
        specimen,
        target,
        config.limits.interlocks(),
        config.table_limits,
        steps,
    )?)
}

/// The signals a study keeps from one run: the specimen's drift across the isolation story
/// (relative to the table), its velocity, the absolute accelerations of the floor above and of
/// the roof, the damper's and the desired force, the controller's frequency, the table's
/// target and achieved acceleration, and every floor's peaks (substructure floors relative to
/// the ground, specimen floors relative to the table plus the interface floor, so that the
/// isolation story's drift is the specimen's).
pub fn signals_of(r: &Recorder, p: &Prepared) -> Signals {
    let column = |c: Channel| r.column(c).unwrap_or_default();
    let s = &p.structure;
    let below = p.link;
    let interface = below.checked_sub(1).map(|d| column(Channel::Displacement(d)));
    let displacement = |d: usize| -> Vec<f64> {
        let x = column(Channel::Displacement(d));
        match (&interface, d >= below) {
            (Some(base), true) => x.iter().zip(base).map(|(x, b)| x + b).collect(),
            _ => x,
        }
    };
    let mut floors = Vec::with_capacity(s.links().len());
    for (i, link) in s.links().iter().enumerate() {
        let gathered: Vec<(usize, Vec<f64>)> =
            [Some(link.upper), link.lower].into_iter().flatten().map(|d| (d, displacement(d))).collect();
        let accel = column(Channel::AbsoluteAcceleration(link.upper));
        let mut dofs: Vec<&[f64]> = vec![&[]; s.dof_count()];
        for (d, x) in &gathered {
            dofs[*d] = x;
        }
        let mut accels: Vec<&[f64]> = vec![&[]; s.dof_count()];
        accels[link.upper] = &accel;
        floors.push(s.link_peaks(i, &dofs, &accels));
    }
    // The specimen's first element is the device; the substructure has none.
    let device = 0;
    let mut out = Signals::with_floors(floors);
    out.insert(Signal::Drift(p.link), column(Channel::Displacement(p.floor)));
    out.insert(Signal::DriftVelocity(p.link), column(Channel::Velocity(p.floor)));
    out.insert(Signal::AbsoluteAcceleration(p.floor), column(Channel::AbsoluteAcceleration(p.floor)));
    out.insert(Signal::AbsoluteAcceleration(p.roof), column(Channel::AbsoluteAcceleration(p.roof)));
    out.insert(Signal::DeviceForce, column(Channel::ElementForce(device)));
    if let Some(f) = r.column(Channel::ElementDesiredForce(device)) {
        out.insert(Signal::DesiredForce, f);
    }
    if let Some(w) = r.column(Channel::ElementFrequency(device)) {
        out.insert(Signal::FrequencyEstimate, w);
    }
    out.insert(Signal::TableTarget, column(Channel::TableTargetAcceleration));
    out.insert(Signal::TableAcceleration, column(Channel::TableAcceleration));
    out
}
