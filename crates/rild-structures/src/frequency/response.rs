//! Time histories through a real FFT pair: forward transform of the padded record, the DOF
//! displacement spectra bin by bin (modal or direct), each output's gain, inverse transform.

use std::f64::consts::PI;
use std::sync::{Arc, Mutex, PoisonError};

use faer::Mat;
use rild_dsp::{ComplexToReal, RealFftPlans, RealToComplex};

use super::{C64, FrequencyDomainModel, Output, Padding};
use crate::AnalysisError;

/// A forward and an inverse real FFT plan of one length.
type Plans = (Arc<dyn RealToComplex<f64>>, Arc<dyn ComplexToReal<f64>>);

/// The plans of `nfft`. The last length's plans are kept: a study solves several groups of
/// outputs of one record, and planning a transform of a million points (its twiddle factors)
/// costs about as much as running it. Only one length is kept, so a sweep over many records
/// holds no more than one set of twiddles.
fn plans(nfft: usize) -> Plans {
    static LAST: Mutex<Option<(usize, Plans)>> = Mutex::new(None);
    let mut last = LAST.lock().unwrap_or_else(PoisonError::into_inner);
    match &*last {
        Some((n, plans)) if *n == nfft => plans.clone(),
        _ => {
            let mut planner = RealFftPlans::new();
            let plans = (planner.forward(nfft), planner.inverse(nfft));
            *last = Some((nfft, plans.clone()));
            plans
        }
    }
}

impl FrequencyDomainModel {
    /// Time histories of `outputs` under the ground acceleration `ground_m_per_s2` sampled
    /// at `dt_s`, each as long as the record. See the module documentation for padding.
    ///
    /// # Panics
    ///
    /// Never: the only `expect` concerns the contiguity of freshly allocated faer columns.
    ///
    /// ```
    /// use rild_structures::{FrequencyDomainModel, Output, Padding, Structure};
    /// let s = Structure::load("isolated-specimen-sdof").unwrap();
    /// let model = FrequencyDomainModel::new(&s, &[]).unwrap();
    /// let ag = vec![0.0, 1.0, 0.0, 0.0];
    /// let y = model.response(&ag, 0.01, &[Output::Displacement(0)], &Padding::default()).unwrap();
    /// assert_eq!(y[0].len(), 4);
    /// ```
    pub fn response(
        &self,
        ground_m_per_s2: &[f64],
        dt_s: f64,
        outputs: &[Output],
        padding: &Padding,
    ) -> Result<Vec<Vec<f64>>, AnalysisError> {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(AnalysisError::Parameter {
                parameter: "dt_s",
                value: dt_s,
                reason: "must be finite and positive",
            });
        }
        if ground_m_per_s2.is_empty() {
            return Err(AnalysisError::Signal("the ground acceleration record is empty".into()));
        }
        if let Some(i) = ground_m_per_s2.iter().position(|a| !a.is_finite()) {
            return Err(AnalysisError::Signal(format!(
                "ground acceleration sample {i} is {}",
                ground_m_per_s2[i]
            )));
        }
        for &o in outputs {
            self.check_output(o)?;
        }
        let len = ground_m_per_s2.len();
        let nfft = self.padded_length(len, dt_s, padding)?;
        let bins = nfft / 2 + 1;
        let dw = 2.0 * PI / (nfft as f64 * dt_s);

        let (forward, inverse) = plans(nfft);
        let mut time = vec![0.0; nfft];
        time[..len].copy_from_slice(ground_m_per_s2);
        let mut ag = forward.make_output_vec();
        let mut scratch = forward.make_scratch_vec();
        forward
            .process_with_scratch(&mut time, &mut ag, &mut scratch)
            .map_err(|e| AnalysisError::Signal(format!("forward FFT: {e}")))?;

        // DOFs whose displacement spectra the outputs need.
        let mut needed = vec![false; self.n];
        for &o in outputs {
            for (i, c) in self.output_form(o, 1.0).0 {
                if c != 0.0 {
                    needed[i] = true;
                }
            }
        }
        let dofs: Vec<usize> = (0..self.n).filter(|&i| needed[i]).collect();
        // Everything below, sized before it is allocated: the DOF spectra, the time and
        // spectrum buffers and FFT scratch, and the outputs.
        let bytes = (bins as u128 * 16)
            .saturating_mul(dofs.len() as u128 + 4)
            .saturating_add(nfft as u128 * 8 * 3)
            .saturating_add((len as u128 * 8).saturating_mul(outputs.len() as u128));
        crate::budget::check(bytes, || {
            format!(
                "the frequency-domain response of {} DOFs over {bins} bins (FFT length {nfft} for {len} samples) with {} outputs",
                dofs.len(),
                outputs.len()
            )
        })?;
        let n = self.n as f64;
        let per_bin = if self.modal.is_some() { 8.0 * 2.0 * n * dofs.len() as f64 } else { 2.7 * n.powi(3) };
        crate::budget::check_work(bins as f64 * per_bin, || {
            format!("the frequency-domain response of {} DOFs over {bins} bins", self.n)
        })?;
        let mut slot = vec![usize::MAX; self.n];
        for (s, &i) in dofs.iter().enumerate() {
            slot[i] = s;
        }
        // Column s holds the displacement spectrum of DOF dofs[s].
        let mut spectra = Mat::<C64>::zeros(bins, dofs.len());

        // DC bin: direct solve with sgn 0 = 0.
        let x0 = self.direct_transfer(0.0)?;
        for (s, &i) in dofs.iter().enumerate() {
            spectra[(0, s)] = x0[i] * ag[0];
        }
        if let Some(form) = &self.modal {
            Self::modal_spectra(form, &dofs, &ag, dw, &mut spectra);
        } else {
            let mut a = vec![C64::new(0.0, 0.0); self.n * self.n];
            let mut x = vec![C64::new(0.0, 0.0); self.n];
            for k in 1..bins {
                self.direct_into(k as f64 * dw, &mut a, &mut x)?;
                for (s, &i) in dofs.iter().enumerate() {
                    spectra[(k, s)] = x[i] * ag[k];
                }
            }
        }

        let scale = 1.0 / nfft as f64;
        let column = |i: usize| {
            spectra.col(slot[i]).try_as_col_major().expect("owned columns are contiguous").as_slice()
        };
        // The forward transform's time buffer is reused for every inverse one.
        let (mut y, mut scratch) = (inverse.make_input_vec(), inverse.make_scratch_vec());
        let mut result = Vec::with_capacity(outputs.len());
        for &o in outputs {
            let (weights, _, feed) = self.output_form(o, 0.0);
            // Combine the (at most two) DOF spectra, then apply the output's gain per bin.
            let first = column(weights[0].0);
            if weights[1].1 == 0.0 {
                y.copy_from_slice(first);
            } else {
                let second = column(weights[1].0);
                for ((yk, a), b) in y.iter_mut().zip(first).zip(second) {
                    *yk = a - b;
                }
            }
            self.apply_gain(o, &mut y, &ag, dw, feed);
            y[0].im = 0.0;
            if nfft % 2 == 0 {
                y[bins - 1].im = 0.0;
            }
            inverse
                .process_with_scratch(&mut y, &mut time, &mut scratch)
                .map_err(|e| AnalysisError::Signal(format!("inverse FFT: {e}")))?;
            result.push(time[..len].iter().map(|v| v * scale).collect());
        }
        Ok(result)
    }

    /// Multiplies the displacement-like spectrum `y` by output `o`'s gain, bin by bin.
    fn apply_gain(&self, o: Output, y: &mut [C64], ag: &[C64], dw: f64, feed: f64) {
        match o {
            Output::Displacement(_) | Output::Drift(_) => {}
            Output::Velocity(_) => {
                for (k, yk) in y.iter_mut().enumerate() {
                    *yk *= C64::new(0.0, k as f64 * dw);
                }
            }
            Output::AbsoluteAcceleration(_) => {
                for (k, (yk, a)) in y.iter_mut().zip(ag).enumerate() {
                    let w = k as f64 * dw;
                    *yk = *yk * (-w * w) + a * feed;
                }
            }
            Output::ElementForce(e) => {
                let el = self.elements[e];
                let k_link = self.links[el.link].2;
                for (k, yk) in y.iter_mut().enumerate() {
                    *yk *= el.kind.dynamic_stiffness(k as f64 * dw, k_link);
                }
            }
        }
    }
}
