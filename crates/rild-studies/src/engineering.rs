//! What a structural engineer reads from a run (docs/studies.md, "Energy, envelopes and floor
//! spectra"): the energy balance, the envelopes over height, the base shear and the floor
//! response spectra, streamed from a run's per-DOF histories block by block so that no second
//! copy of them is held. The numerics are rild-structures' ([`EnergyAccumulator`], story
//! shears) and rild-dsp's ([`SpectrumAccumulator`]); this module decides what feeds them.

use rild_dsp::metrics::running_peak;
use rild_dsp::offline::{SpectrumAccumulator, log_periods};
use rild_structures::{EnergyAccumulator, Structure, WorkRule};
use serde::Serialize;

/// Periods every floor spectrum also holds exactly (s).
pub const QUOTED_PERIODS_S: [f64; 4] = [0.5, 1.0, 2.0, 4.0];

/// The default damping ratio of the floor spectra (fraction of critical), a scenario's
/// `spectrum_damping_ratio` when it gives none.
pub(crate) fn five_percent() -> f64 {
    0.05
}

/// Refuses a floor spectra damping ratio outside `0..=0.999`, by the scenario field's name.
pub(crate) fn check_spectrum_damping_ratio(ratio: f64) -> Result<(), crate::StudyError> {
    if (0.0..=0.999).contains(&ratio) {
        Ok(())
    } else {
        Err(crate::StudyError::parameter(
            "spectrum_damping_ratio",
            ratio,
            "must be 0 to 0.999 (fraction of critical)",
        ))
    }
}

/// The energy balance of one run (J); see [`rild_structures::EnergyTerms`].
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Energy {
    /// Relative input energy `−∫ ẋᵀM ι ẍ_g dt`.
    pub input_j: f64,
    /// Energy dissipated by the structure's own damping `∫ ẋᵀC ẋ dt`.
    pub inherent_damping_j: f64,
    /// Energy each device dissipated, `∫ F ḋ dt` on the device's own motion (for an RTHS the
    /// specimen's force times the device count on the actuator's velocity).
    pub devices_j: Vec<f64>,
    /// Kinetic plus strain energy stored at the end.
    pub stored_end_j: f64,
    /// RTHS only: energy the interface added to the structure, `Σ E_device − W`, where `W` is
    /// the work the numerical substructure did on the interface (the fed-back force held over
    /// each step times the step's drift). Positive: the coupling injects energy (a lagging
    /// actuator); negative: it removes energy. `null` where there is no coupling.
    pub coupling_j: Option<f64>,
    /// Nonlinear stories only (docs/models.md I): their work beyond the elastic part the
    /// stiffness matrix holds, a term of the balance; left out of the JSON for a linear structure.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nonlinear_stories_j: Option<f64>,
    /// `(input + coupling − inherent − Σ devices − nonlinear stories − Δstored) / input`: how
    /// well the terms close.
    pub balance_error: f64,
}

/// Peaks over time, story by story and floor by floor, from the base up.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Envelopes {
    /// Peak drift of each story (m).
    pub story_drift_m: Vec<f64>,
    /// Peak drift over the story height (fraction); `null` where the fixture gives no height.
    pub story_drift_ratio: Vec<Option<f64>>,
    /// Peak absolute acceleration of each floor (m/s²).
    pub floor_accel_m_per_s2: Vec<f64>,
    /// Peak shear of each story: the inertia forces of every floor above it (N).
    pub story_shear_n: Vec<f64>,
    /// Each story's drift at the record's last sample (m, signed): the permanent set of a
    /// yielding story plus whatever motion is left (no free-vibration tail is added). Only for
    /// a structure with nonlinear stories.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_story_drift_m: Option<Vec<f64>>,
    /// `residual_story_drift_m` over the story height (fraction, magnitude); `null` where the
    /// fixture gives no height.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_story_drift_ratio: Option<Vec<Option<f64>>>,
}

/// Peak base shear and its coefficient.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct BaseShear {
    /// Peak shear of the lowest story (N).
    pub peak_n: f64,
    /// `peak_n / W`, `W = g·ιᵀM ι` (fraction of the weight).
    pub coefficient: f64,
}

/// Pseudo-acceleration spectra of every floor's absolute acceleration.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FloorSpectra {
    /// Oscillator periods (s): 60 log-spaced from 0.05 to 10 s plus 0.5, 1, 2 and 4 s and the
    /// structure's first-mode period.
    pub periods_s: Vec<f64>,
    /// The structure's first undamped mode period (s), one of `periods_s` (the period a sweep
    /// row quotes the roof's spectral acceleration at).
    pub first_mode_period_s: f64,
    /// Oscillator damping ratio (fraction of critical).
    pub damping_ratio: f64,
    /// Sampling interval of the floor accelerations the spectra are exact for (s): every
    /// `csv_decimation`-th loop sample, the series the time-history CSVs hold.
    pub sample_interval_s: f64,
    /// Floor labels, base first (the order of `psa_m_per_s2`).
    pub floors: Vec<String>,
    /// `ω²·max|u|` per floor, per period (m/s²).
    pub psa_m_per_s2: Vec<Vec<f64>>,
}

/// Cumulative energy terms over time, on the decimated time base of the figures.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnergyHistory {
    /// Input (J).
    pub input_j: Vec<f64>,
    /// Inherent damping (J).
    pub inherent_damping_j: Vec<f64>,
    /// Work on the device links, all devices (J).
    pub devices_j: Vec<f64>,
    /// Stored (J).
    pub stored_j: Vec<f64>,
    /// Work of the interface's error forces (J), where a run reports it over time (the
    /// shake-table runs); empty otherwise.
    pub coupling_j: Vec<f64>,
}

/// Everything of one run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Engineering {
    /// The balance.
    pub energy: Energy,
    /// The envelopes.
    pub envelopes: Envelopes,
    /// The base shear.
    pub base_shear: BaseShear,
    /// The floor spectra.
    pub floor_spectra: FloorSpectra,
    /// The cumulative terms (for the figure; not in `summary.json`).
    pub history: EnergyHistory,
}

impl Engineering {
    /// What a linear response to the ground motion times `scale` (> 0) holds, from this one's:
    /// peaks, envelopes, shears and spectra scale by `scale`, energies by `scale²`, the balance
    /// error not at all (the reference cache, `crate::reference`).
    #[must_use]
    pub fn scaled(&self, scale: f64) -> Self {
        let (s, s2) = (scale, scale * scale);
        let times = |v: &[f64], k: f64| v.iter().map(|x| x * k).collect::<Vec<f64>>();
        let e = &self.energy;
        let env = &self.envelopes;
        let h = &self.history;
        Self {
            energy: Energy {
                input_j: e.input_j * s2,
                inherent_damping_j: e.inherent_damping_j * s2,
                devices_j: times(&e.devices_j, s2),
                stored_end_j: e.stored_end_j * s2,
                coupling_j: e.coupling_j.map(|c| c * s2),
                nonlinear_stories_j: e.nonlinear_stories_j.map(|w| w * s2),
                balance_error: e.balance_error,
            },
            envelopes: Envelopes {
                story_drift_m: times(&env.story_drift_m, s),
                story_drift_ratio: env.story_drift_ratio.iter().map(|r| r.map(|r| r * s)).collect(),
                floor_accel_m_per_s2: times(&env.floor_accel_m_per_s2, s),
                story_shear_n: times(&env.story_shear_n, s),
                residual_story_drift_m: env.residual_story_drift_m.as_ref().map(|r| times(r, s)),
                residual_story_drift_ratio: env
                    .residual_story_drift_ratio
                    .as_ref()
                    .map(|r| r.iter().map(|r| r.map(|r| r * s)).collect()),
            },
            base_shear: BaseShear {
                peak_n: self.base_shear.peak_n * s,
                coefficient: self.base_shear.coefficient * s,
            },
            floor_spectra: FloorSpectra {
                psa_m_per_s2: self.floor_spectra.psa_m_per_s2.iter().map(|p| times(p, s)).collect(),
                ..self.floor_spectra.clone()
            },
            history: EnergyHistory {
                input_j: times(&h.input_j, s2),
                inherent_damping_j: times(&h.inherent_damping_j, s2),
                devices_j: times(&h.devices_j, s2),
                stored_j: times(&h.stored_j, s2),
                coupling_j: times(&h.coupling_j, s2),
            },
        }
    }
}

/// One block of a run's histories, sample-aligned: the ground acceleration, every DOF's
/// displacement, velocity and absolute acceleration, and each device link's force as the
/// structure felt it.
pub struct Block<'a> {
    /// Ground acceleration (m/s²).
    pub ground: &'a [f64],
    /// Per DOF displacement relative to the ground (m).
    pub displacement: &'a [&'a [f64]],
    /// Per DOF velocity relative to the ground (m/s).
    pub velocity: &'a [&'a [f64]],
    /// Per DOF absolute acceleration (m/s²).
    pub acceleration: &'a [&'a [f64]],
    /// Per device link, its resisting force (N).
    pub forces: &'a [&'a [f64]],
    /// The coupling's work up to each sample (J), for the figure; empty where the run has
    /// none over time.
    pub coupling: &'a [f64],
}

/// One sample's displacement, velocity, acceleration, device forces, and the inertia forces
/// of each DOF and every DOF above it.
type Scratch = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

/// The floor spectra of an [`Accumulator`]: each floor's oscillators, fed every `every`-th
/// sample of the absolute accelerations.
#[derive(Clone, Debug, Default)]
pub struct SpectraFeed {
    spectra: Vec<SpectrumAccumulator>,
    every: usize,
    /// Samples pushed so far, at the loop's rate.
    samples: usize,
    /// One floor's acceleration at the spectra's rate, one block's worth.
    decimated: Vec<f64>,
}

impl SpectraFeed {
    /// The next `len` samples of each floor's absolute acceleration (m/s², base first; a floor
    /// left out is not fed).
    pub fn push(&mut self, acceleration: &[&[f64]], len: usize) {
        let (every, phase) = (self.every.max(1), self.phase());
        for (spectrum, a) in self.spectra.iter_mut().zip(acceleration) {
            self.decimated.clear();
            self.decimated.extend(a.iter().skip(phase).step_by(every));
            spectrum.push(&self.decimated);
        }
        self.samples += len;
    }

    /// The next `rows.len() / width` samples from row-major rows (one recorder row per sample,
    /// `width` values each), floor `i`'s acceleration at `floors[i]` (`None`: not fed, as in
    /// [`Self::push`]): only the samples on the spectra's time base are read.
    pub fn push_rows(&mut self, rows: &[f64], width: usize, floors: &[Option<usize>]) {
        let len = rows.len().checked_div(width).unwrap_or(0);
        let (every, phase) = (self.every.max(1), self.phase());
        for (spectrum, &at) in self.spectra.iter_mut().zip(floors) {
            self.decimated.clear();
            if let Some(at) = at {
                self.decimated.extend(
                    (phase..len).step_by(every).map(|k| rows.get(k * width + at).copied().unwrap_or(0.0)),
                );
            }
            spectrum.push(&self.decimated);
        }
        self.samples += len;
    }

    /// The offset of the next block's first sample on the spectra's time base.
    fn phase(&self) -> usize {
        let every = self.every.max(1);
        (every - self.samples % every) % every
    }
}

/// Where a recorder row holds each DOF's displacement, velocity and absolute acceleration
/// (`None`: not recorded, read as zero), for [`Accumulator::push_row`].
#[derive(Clone, Debug, Default)]
pub struct DofPositions {
    /// Displacement of DOF `i`.
    pub displacement: Vec<Option<usize>>,
    /// Velocity of DOF `i`.
    pub velocity: Vec<Option<usize>>,
    /// Absolute acceleration of DOF `i`.
    pub acceleration: Vec<Option<usize>>,
}

/// Streams blocks into an [`Engineering`].
pub struct Accumulator<'s> {
    structure: &'s Structure,
    /// `M` row-major, for the story shears.
    mass: Vec<f64>,
    /// `M`'s diagonal where every off-diagonal term is zero (a lumped mass).
    lumped_mass: Option<Vec<f64>>,
    /// Each link's `(upper, lower)` DOF.
    links: Vec<(usize, Option<usize>)>,
    energy: EnergyAccumulator,
    spectra: SpectraFeed,
    periods: Vec<f64>,
    first_mode_period_s: f64,
    damping_ratio: f64,
    drift: Vec<f64>,
    /// Each story's drift at the latest sample.
    last_drift: Vec<f64>,
    accel: Vec<f64>,
    shear: Vec<f64>,
    scratch: Scratch,
    history_every: usize,
    spectrum_dt_s: f64,
    samples: usize,
    history: EnergyHistory,
}

impl<'s> Accumulator<'s> {
    /// For `structure` sampled every `dt_s`, devices across `device_links`, the work summed by
    /// `rule`, spectra at `damping_ratio`; the cumulative terms kept and the floor spectra fed
    /// every `history_every` samples (the rate of the time-history CSVs: the spectra cost 64
    /// oscillators per floor per sample, several times the loop's own step at its rate).
    pub fn new(
        structure: &'s Structure,
        device_links: &[usize],
        rule: WorkRule,
        dt_s: f64,
        damping_ratio: f64,
        history_every: usize,
    ) -> Result<Self, crate::StudyError> {
        let first_mode_period_s = first_mode_period_s(structure)?;
        let mut exact = QUOTED_PERIODS_S.to_vec();
        exact.push(first_mode_period_s);
        let periods = log_periods(60, 0.05, 10.0, &exact);
        let n = structure.dof_count();
        let history_every = history_every.max(1);
        let spectrum_dt_s = dt_s * history_every as f64;
        let spectrum = SpectrumAccumulator::new(spectrum_dt_s, &periods, damping_ratio).map_err(|e| {
            crate::StudyError::parameter("spectrum_damping_ratio", damping_ratio, e.to_string())
        })?;
        let links = structure.links().len();
        let mass: Vec<f64> = (0..n * n).map(|k| structure.mass()[(k / n, k % n)]).collect();
        let lumped = (0..n * n).all(|k| k / n == k % n || mass[k] == 0.0);
        Ok(Self {
            structure,
            lumped_mass: lumped.then(|| (0..n).map(|i| mass[i * n + i]).collect()),
            mass,
            links: structure.links().iter().map(|l| (l.upper, l.lower)).collect(),
            // A loop's response stepped the stories' laws; the frequency-domain one is linear.
            energy: if rule == WorkRule::Held {
                EnergyAccumulator::new(structure, device_links, rule, dt_s).with_nonlinear_stories(structure)
            } else {
                EnergyAccumulator::new(structure, device_links, rule, dt_s)
            },
            spectra: SpectraFeed {
                spectra: vec![spectrum; n],
                every: history_every,
                ..SpectraFeed::default()
            },
            periods,
            first_mode_period_s,
            damping_ratio,
            drift: vec![0.0; links],
            last_drift: vec![0.0; links],
            accel: vec![0.0; n],
            shear: vec![0.0; links],
            scratch: (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; device_links.len()], vec![0.0; n]),
            history_every,
            spectrum_dt_s,
            samples: 0,
            history: EnergyHistory::default(),
        })
    }

    /// Device `index`'s work summed by the trapezoidal rule under [`WorkRule::Held`]
    /// ([`EnergyAccumulator::with_continuous_device`]): a linear element the integrator folds
    /// into its damping.
    #[must_use]
    pub fn with_continuous_device(mut self, index: usize) -> Self {
        self.energy = self.energy.with_continuous_device(index);
        self
    }

    /// The next block.
    pub fn push(&mut self, b: &Block<'_>) {
        self.spectra.push(b.acceleration, b.ground.len());
        self.push_without_spectra(b);
    }

    /// Takes the floor spectra out, to be fed on another thread ([`SpectraFeed::push`],
    /// [`SpectraFeed::push_rows`]) while [`Self::push_without_spectra`] or [`Self::push_row`]
    /// feeds the rest; [`Self::rejoin_spectra`] puts them back before
    /// [`Self::finish`]: 64 oscillators per floor at the CSV rate, a large share of the work.
    pub fn split_spectra(&mut self) -> SpectraFeed {
        std::mem::take(&mut self.spectra)
    }

    /// Puts back what [`Self::split_spectra`] took.
    pub fn rejoin_spectra(&mut self, spectra: SpectraFeed) {
        self.spectra = spectra;
    }

    /// [`Self::push`] but for the floor spectra.
    pub fn push_without_spectra(&mut self, b: &Block<'_>) {
        let at = |series: &[&[f64]], dof: usize, k: usize| {
            series.get(dof).and_then(|s| s.get(k)).copied().unwrap_or(0.0)
        };
        let n = self.accel.len();
        for k in 0..b.ground.len() {
            let (x, v, a, f, _) = &mut self.scratch;
            for i in 0..n {
                x[i] = at(b.displacement, i, k);
                v[i] = at(b.velocity, i, k);
                a[i] = at(b.acceleration, i, k);
            }
            for (j, fj) in f.iter_mut().enumerate() {
                *fj = at(b.forces, j, k);
            }
            self.step(b.ground[k], b.coupling.get(k).copied());
        }
    }

    /// One sample from one recorder row, but for the floor spectra: the ground acceleration,
    /// every DOF's displacement, velocity and absolute acceleration where `dofs` places them in
    /// `row` (one not recorded reads zero, as in a [`Block`]) and each device link's force.
    pub fn push_row(&mut self, ground: f64, row: &[f64], dofs: &DofPositions, forces: &[f64]) {
        let read = |into: &mut [f64], at: &[Option<usize>]| {
            for (value, at) in into.iter_mut().zip(at) {
                *value = at.and_then(|i| row.get(i)).copied().unwrap_or(0.0);
            }
        };
        let (x, v, a, f, _) = &mut self.scratch;
        read(x, &dofs.displacement);
        read(v, &dofs.velocity);
        read(a, &dofs.acceleration);
        let m = forces.len().min(f.len());
        f[..m].copy_from_slice(&forces[..m]);
        f[m..].fill(0.0);
        self.step(ground, None);
    }

    /// The sample in the scratch vectors, with the coupling's work up to it where the run
    /// reports it over time.
    fn step(&mut self, ground: f64, coupling: Option<f64>) {
        let n = self.accel.len();
        let (x, v, a, f, above) = &mut self.scratch;
        for (peak, a) in self.accel.iter_mut().zip(a.iter()) {
            *peak = running_peak(*peak, a.abs());
        }
        self.energy.push(ground, x, v, f);
        // `Structure::story_shears`' sums in its order; with a lumped mass each row's sum is its
        // one diagonal product (the zero products add nothing to a finite sum).
        let mut sum = 0.0;
        match &self.lumped_mass {
            Some(m) => {
                for j in (0..n).rev() {
                    sum += m[j] * a[j];
                    above[j] = sum;
                }
            }
            None => {
                for j in (0..n).rev() {
                    sum +=
                        self.mass[j * n..(j + 1) * n].iter().zip(a.iter()).map(|(m, a)| m * a).sum::<f64>();
                    above[j] = sum;
                }
            }
        }
        for (l, &(upper, lower)) in self.links.iter().enumerate() {
            let d = x[upper] - lower.map_or(0.0, |i| x[i]);
            self.drift[l] = running_peak(self.drift[l], d.abs());
            self.last_drift[l] = d;
            self.shear[l] = running_peak(self.shear[l], above[upper].abs());
        }
        if self.samples.is_multiple_of(self.history_every) {
            let t = self.energy.terms();
            self.history.input_j.push(t.input_j);
            self.history.inherent_damping_j.push(t.inherent_damping_j);
            self.history.devices_j.push(t.devices_j.iter().sum());
            self.history.stored_j.push(t.stored_end_j - t.stored_start_j);
            if let Some(c) = coupling {
                self.history.coupling_j.push(c);
            }
        }
        self.samples += 1;
    }

    /// The result: `devices_j` the energy each device dissipated on its own motion, where it
    /// differs from the work the structure did on its link (an RTHS interface; `None`: the
    /// same, no coupling).
    pub fn finish(self, devices_j: Option<Vec<f64>>) -> Engineering {
        let t = self.energy.terms();
        let structural: f64 = t.devices_j.iter().sum();
        let balance_error = t.balance_error();
        let (devices, coupling) = match devices_j {
            Some(d) => {
                let c = d.iter().sum::<f64>() - structural;
                (d, Some(c))
            }
            None => (t.devices_j.clone(), None),
        };
        self.assemble(&t, devices, coupling, balance_error)
    }

    /// The result when the structure's motion is not the solution of its own equations alone:
    /// error forces (a table's tracking error, a substructure's delayed interface force) did
    /// `coupling_j` of work on it, which enters the balance
    /// `(input + coupling − inherent − Σ devices − Δstored) / input`.
    pub fn finish_with_coupling(self, coupling_j: f64) -> Engineering {
        let t = self.energy.terms();
        let balance_error = t.balance_error_with_coupling(coupling_j);
        let devices = t.devices_j.clone();
        self.assemble(&t, devices, Some(coupling_j), balance_error)
    }

    fn assemble(
        self,
        t: &rild_structures::EnergyTerms,
        devices: Vec<f64>,
        coupling: Option<f64>,
        balance_error: f64,
    ) -> Engineering {
        let s = self.structure;
        let story_drift_ratio =
            self.drift.iter().enumerate().map(|(l, d)| s.story_height_m(l).map(|h| d / h)).collect();
        let base = self.shear.first().copied().unwrap_or(0.0);
        let residual_ratio: Vec<Option<f64>> = self
            .last_drift
            .iter()
            .enumerate()
            .map(|(l, d)| s.story_height_m(l).map(|h| d.abs() / h))
            .collect();
        let nonlinear = s.is_nonlinear();
        Engineering {
            energy: Energy {
                input_j: t.input_j,
                inherent_damping_j: t.inherent_damping_j,
                devices_j: devices,
                stored_end_j: t.stored_end_j,
                coupling_j: coupling,
                nonlinear_stories_j: s.is_nonlinear().then_some(t.stories_j),
                balance_error,
            },
            envelopes: Envelopes {
                story_drift_m: self.drift,
                story_drift_ratio,
                floor_accel_m_per_s2: self.accel,
                story_shear_n: self.shear,
                residual_story_drift_m: nonlinear.then_some(self.last_drift),
                residual_story_drift_ratio: nonlinear.then_some(residual_ratio),
            },
            base_shear: BaseShear { peak_n: base, coefficient: base / s.weight_n() },
            floor_spectra: FloorSpectra {
                periods_s: self.periods,
                first_mode_period_s: self.first_mode_period_s,
                damping_ratio: self.damping_ratio,
                sample_interval_s: self.spectrum_dt_s,
                floors: s.dof_labels().to_vec(),
                psa_m_per_s2: self
                    .spectra
                    .spectra
                    .iter()
                    .map(|a| a.spectrum().pseudo_acceleration_m_per_s2)
                    .collect(),
            },
            history: self.history,
        }
    }
}

/// The period of `structure`'s first undamped mode (s): of its own mass and stiffness, with
/// the device links' stiffness and without any device.
fn first_mode_period_s(structure: &Structure) -> Result<f64, crate::StudyError> {
    let modal = structure.modal().map_err(|source| crate::StudyError::Structure {
        context: "first-mode period of the floor spectra".into(),
        source,
    })?;
    match modal.frequencies_hz.first() {
        Some(&f) if f > 0.0 && f.is_finite() => Ok(1.0 / f),
        other => Err(crate::StudyError::parameter(
            "structure",
            other.copied().unwrap_or(f64::NAN),
            "the first mode has no positive finite frequency (Hz), so the floor spectra have no first-mode period",
        )),
    }
}

/// A floor's pseudo-acceleration at `period_s` (one of [`QUOTED_PERIODS_S`] or the first-mode
/// period; the spectra hold those periods exactly).
pub fn psa_at(spectra: &FloorSpectra, floor: usize, period_s: f64) -> Option<f64> {
    let k = spectra.periods_s.iter().position(|p| (*p - period_s).abs() <= 1e-12 * period_s.abs())?;
    spectra.psa_m_per_s2.get(floor)?.get(k).copied()
}
