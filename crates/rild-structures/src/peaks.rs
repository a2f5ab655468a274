//! Story drifts and per-floor peaks from DOF time histories: what every structural study
//! reports, computed once here from the structure's links.

use serde::Serialize;

use crate::Structure;

/// Peaks of one floor over a response.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FloorPeaks {
    /// Floor label as in the fixture.
    pub floor: String,
    /// Peak displacement relative to the ground (m).
    pub peak_displacement_m: f64,
    /// Peak drift of the story below this floor (m).
    pub peak_drift_m: f64,
    /// Peak absolute acceleration (m/s²).
    pub peak_abs_accel_m_per_s2: f64,
}

impl Structure {
    /// The value across link `link`, `y_upper − y_lower` (the ground counts as zero), at every
    /// sample of the per-DOF series `dof_series` (displacements give drifts, velocities drift
    /// velocities). Series of unequal length are read over the shortest; an index out of
    /// range gives an empty series.
    ///
    /// ```
    /// let s = rild_structures::Structure::load("base-isolated-5story").unwrap();
    /// let x: Vec<Vec<f64>> = (0..6).map(|i| vec![i as f64, 2.0 * i as f64]).collect();
    /// let x: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
    /// assert_eq!(s.across_link(0, &x), [0.0, 0.0]); // isolation story: base mat over ground
    /// assert_eq!(s.across_link(3, &x), [1.0, 2.0]);
    /// ```
    pub fn across_link(&self, link: usize, dof_series: &[&[f64]]) -> Vec<f64> {
        let Some(l) = self.links().get(link) else { return Vec::new() };
        let Some(upper) = dof_series.get(l.upper) else { return Vec::new() };
        match l.lower.and_then(|i| dof_series.get(i)) {
            Some(lower) => upper.iter().zip(lower.iter()).map(|(u, d)| u - d).collect(),
            None if l.lower.is_none() => upper.to_vec(),
            None => Vec::new(),
        }
    }

    /// Peak displacement, story drift and absolute acceleration of every floor that has a link
    /// below it, from the per-DOF displacement and absolute-acceleration series.
    ///
    /// ```
    /// let s = rild_structures::Structure::load("isolated-specimen-sdof").unwrap();
    /// let peaks = s.floor_peaks(&[&[0.1, -0.3]], &[&[2.0, -1.0]]);
    /// assert_eq!(peaks[0].peak_drift_m, 0.3);
    /// assert_eq!(peaks[0].peak_abs_accel_m_per_s2, 2.0);
    /// ```
    pub fn floor_peaks(
        &self,
        displacement_m: &[&[f64]],
        absolute_acceleration_m_per_s2: &[&[f64]],
    ) -> Vec<FloorPeaks> {
        (0..self.links().len())
            .map(|link| self.link_peaks(link, displacement_m, absolute_acceleration_m_per_s2))
            .collect()
    }

    /// The peaks of the floor above link `link` (see [`Structure::floor_peaks`]); only the
    /// series of that link's two DOFs are read, so the others may be empty.
    pub fn link_peaks(
        &self,
        link: usize,
        displacement_m: &[&[f64]],
        absolute_acceleration_m_per_s2: &[&[f64]],
    ) -> FloorPeaks {
        let peak = |y: Option<&&[f64]>| y.and_then(|y| rild_dsp::peak(y).ok()).unwrap_or(0.0);
        let upper = self.links().get(link).map_or(usize::MAX, |l| l.upper);
        let drift = self.across_link(link, displacement_m);
        FloorPeaks {
            floor: self.dof_labels().get(upper).cloned().unwrap_or_default(),
            peak_displacement_m: peak(displacement_m.get(upper)),
            peak_drift_m: peak(Some(&drift.as_slice())),
            peak_abs_accel_m_per_s2: peak(absolute_acceleration_m_per_s2.get(upper)),
        }
    }
}
