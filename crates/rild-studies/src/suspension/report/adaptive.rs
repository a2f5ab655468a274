//! Beyond the source: adaptive CFB and MCFB over the stop-and-go drive.

use std::collections::BTreeMap;

use super::super::drive::{Drive, stop_and_go};
use super::super::frequency::noncausal_response;
use super::super::laws::{AdaptiveMcfb, Law};
use super::super::scenario::SuspensionScenario;
use super::super::simulate::{ForceLaw, Realisation, Sensing, simulate};
use super::super::{Controller, Kind, Vehicle, force_law};
use super::{AdaptiveDrive, DriveFigure, summarise};
use crate::StudyError;

/// The adaptive CFB and adaptive MCFB of the scenario's `adaptive` settings on `vehicle`, as
/// the stop-and-go drive runs them.
pub fn adaptive_force_laws(
    s: &SuspensionScenario,
    vehicle: &Vehicle,
) -> Result<[(String, ForceLaw); 2], StudyError> {
    let a = &s.adaptive;
    let eta = s.loss_factor;
    let ks = vehicle.car.suspension_stiffness_n_per_m;
    let [f1, f2] = vehicle.modal_frequencies_hz();
    let control = |what: &'static str| move |source| StudyError::Control { component: what.into(), source };
    let adaptive_cfb = a
        .controller(eta, ks, f1, 1.0)
        .build::<f64, { super::super::laws::WINDOW_CAPACITY }>(s.dt_s)
        .map_err(control("adaptive.cfb"))?;
    let [[s1, u1], [s2, u2]] = vehicle.modes.mode_shapes;
    let adaptive_mcfb = AdaptiveMcfb::new(
        &vehicle.modes,
        eta * ks,
        [a.controller(1.0, 1.0, f1, s1 - u1), a.controller(1.0, 1.0, f2, s2 - u2)],
        s.dt_s,
    )
    .map_err(control("adaptive.mcfb"))?;
    let adaptive = |law: Law| ForceLaw {
        controller: Some(law),
        realisation: Realisation::Ideal,
        sensing: Sensing::TrueStates,
    };
    Ok([
        ("adaptive-cfb".into(), adaptive(Law::AdaptiveCfb(Box::new(adaptive_cfb)))),
        ("adaptive-mcfb".into(), adaptive(Law::AdaptiveMcfb(Box::new(adaptive_mcfb)))),
    ])
}

pub(super) fn adaptive_drive(
    s: &SuspensionScenario,
    vehicle: &Vehicle,
    tick: &mut dyn FnMut(&str),
) -> Result<(AdaptiveDrive, DriveFigure), StudyError> {
    let a = &s.adaptive;
    let drive: Drive = stop_and_go(a, s.dt_s)?;
    let road = &drive.road;
    let car = vehicle.parameters();
    let tire = (car.tire_stiffness_n_per_m, car.tire_damping_n_s_per_m);
    let eta = s.loss_factor;
    let ideal = noncausal_response(&vehicle.structure, tire, eta, road)?;
    tick("stop-and-go: noncausal");
    let dec = s.csv_decimation.max(1) * 10;
    let decimate = |x: &[f64]| x.iter().step_by(dec).copied().collect::<Vec<_>>();
    let mut figure = vec![
        ("time_s".to_owned(), (0..road.len()).step_by(dec).map(|k| k as f64 * s.dt_s).collect()),
        ("speed_kmh".to_owned(), decimate(&drive.speed_kmh)),
        ("class".to_owned(), decimate(&drive.class_index.iter().map(|i| *i as f64).collect::<Vec<_>>())),
        ("road_m".to_owned(), decimate(&road.displacement_m)),
        ("noncausal.deflection_m".to_owned(), decimate(&ideal.deflection_m)),
    ];
    let mut runs = vec![summarise("noncausal", "stop-and-go", None, &ideal, Some(&ideal))?];
    let mut laws: Vec<(String, ForceLaw)> = Vec::new();
    for name in ["passive", "cfb", "mcfb"] {
        let kind = match name {
            "passive" => Kind::Passive,
            "cfb" => Kind::Cfb,
            _ => Kind::Mcfb,
        };
        laws.push((name.to_owned(), force_law(s, vehicle, &Controller::new(name, kind, false))?));
    }
    laws.extend(adaptive_force_laws(s, vehicle)?);
    let mut mean_estimates_hz = BTreeMap::new();
    for (name, mut law) in laws {
        let r = simulate(&vehicle.structure, &car, road, &mut law)?;
        tick(&format!("stop-and-go: {name}"));
        runs.push(summarise(&name, "stop-and-go", None, &r, Some(&ideal))?);
        figure.push((format!("{name}.deflection_m"), decimate(&r.deflection_m)));
        if !r.estimates_hz.is_empty() {
            let moving: Vec<&[f64; 2]> = r
                .estimates_hz
                .iter()
                .zip(&drive.speed_kmh)
                .filter(|(_, v)| **v > 1.0)
                .map(|(e, _)| e)
                .collect();
            let mean = |j: usize| moving.iter().map(|e| e[j]).sum::<f64>() / moving.len().max(1) as f64;
            mean_estimates_hz.insert(name.clone(), [mean(0), mean(1)]);
            for j in 0..2 {
                let column: Vec<f64> = r.estimates_hz.iter().map(|e| e[j]).collect();
                if column.iter().any(|v| v.is_finite()) {
                    figure.push((format!("{name}.estimate{}_hz", j + 1), decimate(&column)));
                }
            }
        }
    }
    let duration_s = road.len() as f64 * s.dt_s;
    Ok((AdaptiveDrive { distance_m: drive.distance_m, duration_s, runs, mean_estimates_hz }, figure))
}
