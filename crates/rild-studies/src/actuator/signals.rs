//! An actuator run's signals from its recorder: the kept channels, the interface drift and
//! every floor's peaks.

use rild_rths::channel::Channel;
use rild_rths::recorder::Recorder;
use rild_structures::FloorPeaks;

use crate::case::Prepared;
use crate::signals::{Signal, Signals};

/// [`signals_of`](super::signals_of) from the recorder channels `kept` holds, in its order: the interface's
/// velocity, the accelerations of the floor above it and of the roof, the device force, the
/// desired force, target and achieved interface displacement, the controller's frequency (a
/// channel the recorder lacks gives an empty signal).
pub(crate) fn signals_with(r: &Recorder, p: &Prepared, kept: [Channel; 8], devices: f64) -> Signals {
    let (columns, floors, drift) = read_rows(r, p, &kept);
    let [velocity, floor, roof, mut force, mut desired, target, achieved, frequency]: [Vec<f64>; 8] =
        columns.try_into().unwrap_or_default();
    for f in force.iter_mut().chain(&mut desired) {
        *f *= devices;
    }
    let mut out = Signals::with_floors(floors);
    out.insert(Signal::Drift(p.link), drift);
    out.insert(Signal::DriftVelocity(p.link), velocity);
    out.insert(Signal::AbsoluteAcceleration(p.floor), floor);
    out.insert(Signal::AbsoluteAcceleration(p.roof), roof);
    out.insert(Signal::DeviceForce, force);
    out.insert(Signal::DesiredForce, desired);
    out.insert(Signal::TargetDisplacement, target);
    out.insert(Signal::AchievedDisplacement, achieved);
    out.insert(Signal::FrequencyEstimate, frequency);
    out
}

/// The kept columns, every floor's peaks and the interface drift.
type Read = (Vec<Vec<f64>>, Vec<FloorPeaks>, Vec<f64>);

/// [`Read`] from the recorder's rows in place, one pass (a link's DOF the recorder lacks reads
/// zero). The peaks are maxima, whatever the order they are taken in.
fn read_rows(r: &Recorder, p: &Prepared, kept: &[Channel; 8]) -> Read {
    use rild_dsp::metrics::running_peak;
    let s = &p.structure;
    // Per link: its upper displacement, upper acceleration and lower displacement (none: the
    // ground) in a row.
    let at: Vec<[Option<usize>; 3]> = s
        .links()
        .iter()
        .map(|l| {
            [
                r.position(Channel::Displacement(l.upper)),
                r.position(Channel::AbsoluteAcceleration(l.upper)),
                l.lower.and_then(|d| r.position(Channel::Displacement(d))),
            ]
        })
        .collect();
    let positions: Vec<Option<usize>> = kept.iter().map(|&c| r.position(c)).collect();
    let (rows, width) = r.rows();
    let samples = r.len();
    let mut columns: Vec<Vec<f64>> =
        positions.iter().map(|p| Vec::with_capacity(if p.is_some() { samples } else { 0 })).collect();
    let no_series: Vec<&[f64]> = vec![&[]; s.dof_count()];
    let mut floors: Vec<FloorPeaks> =
        (0..s.links().len()).map(|i| s.link_peaks(i, &no_series, &[])).collect();
    let mut drift = Vec::with_capacity(samples);
    // `max(1)`: a recorder of no channels has no rows either.
    for row in rows.chunks_exact(width.max(1)) {
        for (column, position) in columns.iter_mut().zip(&positions) {
            if let Some(i) = position {
                column.push(row[*i]);
            }
        }
        let value = |at: Option<usize>| at.map_or(0.0, |i| row[i]);
        for (l, (floor, &[upper, accel, lower])) in floors.iter_mut().zip(&at).enumerate() {
            let (x, d) = (value(upper), value(upper) - value(lower));
            floor.peak_displacement_m = running_peak(floor.peak_displacement_m, x.abs());
            floor.peak_drift_m = running_peak(floor.peak_drift_m, d.abs());
            floor.peak_abs_accel_m_per_s2 = running_peak(floor.peak_abs_accel_m_per_s2, value(accel).abs());
            if l == p.link {
                drift.push(d);
            }
        }
    }
    (columns, floors, drift)
}

#[cfg(test)]
mod tests {
    use rild_rths::fixed_step::FixedStepLoop as _;
    use rild_study_kit::{Study as _, read_scenario};

    use rild_rths::channel::Channel;
    use rild_rths::recorder::Recorder;
    use rild_structures::FloorPeaks;

    use super::{Read, read_rows};
    use crate::actuator::{self, ActuatorRthsConfig};
    use crate::base_isolated::BaseIsolated;
    use crate::case::Prepared;

    /// [`Read`] from column blocks gathered out of the recorder, with the structure's own
    /// `link_peaks` and `across_link` (the way the signals were read before the rows): the
    /// independent reading the rows are checked against.
    fn read_blocks(r: &Recorder, p: &Prepared, kept: &[Channel; 8]) -> Read {
        let s = &p.structure;
        // Each link's upper displacement, upper acceleration and lower displacement, after the kept
        // ones (a link to the ground repeats its upper displacement there, unread).
        let mut wanted = kept.to_vec();
        for link in s.links() {
            wanted.push(Channel::Displacement(link.upper));
            wanted.push(Channel::AbsoluteAcceleration(link.upper));
            wanted.push(Channel::Displacement(link.lower.unwrap_or(link.upper)));
        }
        let mut columns: Vec<Vec<f64>> = kept.iter().map(|_| Vec::with_capacity(r.len())).collect();
        // Every floor named, with zero peaks (an empty record keeps these); each block's peaks, all
        // absolute values, raise them.
        let no_series: Vec<&[f64]> = vec![&[]; s.dof_count()];
        let mut floors: Vec<FloorPeaks> =
            (0..s.links().len()).map(|i| s.link_peaks(i, &no_series, &[])).collect();
        let mut drift = Vec::with_capacity(r.len());
        r.for_each_block(&wanted, |block| {
            let (kept_block, links_block) = block.split_at(kept.len());
            for (column, samples) in columns.iter_mut().zip(kept_block) {
                column.extend_from_slice(samples);
            }
            for (i, (link, series)) in s.links().iter().zip(links_block.chunks_exact(3)).enumerate() {
                // Only this link's DOFs are filled in; the other slots stay empty.
                let mut dofs = no_series.clone();
                dofs[link.upper] = series[0];
                if let Some(d) = link.lower {
                    dofs[d] = series[2];
                }
                let mut accels = no_series.clone();
                accels[link.upper] = series[1];
                let peaks = s.link_peaks(i, &dofs, &accels);
                let floor = &mut floors[i];
                floor.peak_displacement_m = floor.peak_displacement_m.max(peaks.peak_displacement_m);
                floor.peak_drift_m = floor.peak_drift_m.max(peaks.peak_drift_m);
                floor.peak_abs_accel_m_per_s2 =
                    floor.peak_abs_accel_m_per_s2.max(peaks.peak_abs_accel_m_per_s2);
                if i == p.link {
                    drift.extend(s.across_link(i, &dofs));
                }
            }
        });
        (columns, floors, drift)
    }

    /// The rows read in place give what the gathered column blocks give, bit for bit: 5 s of
    /// Kobe under adaptive V-D (over several of the blocks' 1,024 rows).
    #[test]
    fn rows_in_place_read_as_the_blocks() {
        let config: ActuatorRthsConfig = read_scenario(&BaseIsolated::default_scenario()).unwrap();
        let p = actuator::prepare(&config).unwrap();
        let mut ground =
            rild_study_kit::records::load_ground_motion("kobe-jma-ns", 0.3, config.dt_s).unwrap();
        ground.truncate(10_000);
        let spec = crate::config::ControllerSpec::parse("adaptive-vd", &config.controllers).unwrap();
        let mut sim = actuator::build_loop(&config, &p, &spec, ground.len()).unwrap();
        let _ = sim.run(&ground, |_| {});
        let r = sim.into_recorder();
        let kept = actuator::kept_channels(&p);
        let rows = read_rows(&r, &p, &kept);
        assert_eq!(rows.2.len(), 10_000);
        assert!(rows.1.iter().all(|f| f.peak_drift_m > 0.0));
        assert_eq!(rows, read_blocks(&r, &p, &kept));
    }
}
