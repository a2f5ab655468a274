//! Frequency-domain (noncausal) response of a linear structure with elements across its
//! links, under ground acceleration (theory.md §3–5).
//!
//! For `ω ≥ 0` the displacement solves `Z(ω) X = −M ι A_g` with
//! `Z(ω) = K − ω²M + iωC + Σ_e K_e(ω) b_e b_eᵀ` (`K_e` the element's added dynamic stiffness,
//! `b_e` its link pattern); negative frequencies are the complex conjugates, so a real FFT
//! pair is used. Two methods:
//!
//! - **direct**: a dense complex solve per bin (any element);
//! - **modal** (theory.md §4 method 2), when every element is frequency-independent for
//!   `ω > 0` (viscous, ideal RILD, springs): `A₊ = [[0, I], [−M⁻¹(K + iE), −M⁻¹C]]` is
//!   eigendecomposed once, `A₊ = VΛV⁻¹`, and each DOF's transfer is the residue sum
//!   `Σⱼ Rᵢⱼ/(iω − λⱼ)`, `Rᵢⱼ = Vᵢⱼ (V⁻¹B)ⱼ`, `B = [0; −ι]`: O(n) per DOF and bin. The
//!   eigendecomposition is verified against the direct solve at every `|λⱼ|` when the model is
//!   built; if it disagrees (defective or ill-conditioned `V`) the direct method is used.
//!
//! The DC bin is always solved directly with `sgn 0 = 0` (no RILD or Makris contribution; see
//! [`ElementKind::dynamic_stiffness`]). The Nyquist bin's imaginary part is dropped, as for
//! any real signal of even length.
//!
//! Zero padding ([`Padding`]): the record of `L` samples is padded to at least
//! `factor·L + decay_time_s/dt`, rounded up to an FFT-friendly length. The ideal RILD
//! response is noncausal (it starts before the excitation), so in a circular convolution it
//! wraps to the end of the padded buffer; the padding must hold both that precursor and the
//! decay after the record ends. The automatic decay time is `ln(10⁶)/σ_min`, where `σ_min`
//! is the smallest `|Re λ|` of the state matrix (with frequency-dependent elements frozen at
//! the first natural frequency): the slowest mode's amplitude falls by 10⁶ in that time.

use std::f64::consts::PI;

use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex;
use realfft::RealFftPlanner;

use crate::linalg::{solve_complex_in_place, to_row_major};
use crate::{AnalysisError, Element, ElementKind, Structure, StructureError};

type C64 = Complex<f64>;

/// One output signal of a response.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// Displacement of DOF `i` relative to the ground (m).
    Displacement(usize),
    /// Velocity of DOF `i` relative to the ground (m/s).
    Velocity(usize),
    /// Absolute acceleration of DOF `i`, relative acceleration plus `ιᵢ ẍ_g` (m/s²).
    AbsoluteAcceleration(usize),
    /// Drift across link `l`, `x_upper − x_lower` (m).
    Drift(usize),
    /// Force of element `e` (index into the model's elements), `K_e(ω)·drift` (N); for ideal
    /// RILD this is `ηk·(x̃ᵢ − x̃ᵢ₋₁)`.
    ElementForce(usize),
}

/// Zero padding of the record before the FFT.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Padding {
    /// Padded length as a multiple of the record length, before the decay time is added
    /// (≥ 1; theory.md §3 asks for at least 2).
    pub factor: f64,
    /// Extra trailing time (s); `None` chooses `ln(10⁶)/σ_min` from the model's eigenvalues.
    pub decay_time_s: Option<f64>,
}

impl Default for Padding {
    /// Factor 2 plus the automatic decay time.
    fn default() -> Self {
        Self { factor: 2.0, decay_time_s: None }
    }
}

/// Which per-bin method a model uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Dense complex solve per bin.
    Direct,
    /// Eigendecomposition of `A₊` once, residue sums per bin.
    Modal,
}

struct ModalForm {
    lambda: Vec<C64>,
    /// `n × 2n` row-major residues.
    residues: Vec<C64>,
}

/// All per-floor and per-element signals of one response, each `L` samples long (the record
/// length), on the record's time base `t = i·dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct AllOutputs {
    /// `displacement_m[dof][i]`, relative to the ground.
    pub displacement_m: Vec<Vec<f64>>,
    /// `velocity_m_per_s[dof][i]`, relative to the ground.
    pub velocity_m_per_s: Vec<Vec<f64>>,
    /// `absolute_acceleration_m_per_s2[dof][i]`.
    pub absolute_acceleration_m_per_s2: Vec<Vec<f64>>,
    /// `drift_m[link][i]`.
    pub drift_m: Vec<Vec<f64>>,
    /// `element_force_n[element][i]`.
    pub element_force_n: Vec<Vec<f64>>,
}

/// A linear structure plus elements, ready for frequency-domain responses.
pub struct FrequencyDomainModel {
    n: usize,
    links: Vec<(Option<usize>, usize, f64)>,
    influence: Vec<f64>,
    mass: Vec<f64>,
    damping: Vec<f64>,
    stiffness: Vec<f64>,
    rild: Vec<f64>,
    dispersive: Vec<(usize, ElementKind)>,
    elements: Vec<Element>,
    m_iota: Vec<f64>,
    modal: Option<ModalForm>,
    slowest_decay_rate_per_s: f64,
}

fn add_pattern(m: &mut [f64], n: usize, link: (Option<usize>, usize, f64), value: f64) {
    let (lo, up, _) = link;
    m[up * n + up] += value;
    if let Some(lo) = lo {
        m[lo * n + lo] += value;
        m[lo * n + up] -= value;
        m[up * n + lo] -= value;
    }
}

fn numerical(operation: &'static str, reason: impl std::fmt::Debug) -> AnalysisError {
    AnalysisError::Structure(StructureError::Numerical {
        structure: String::new(),
        operation,
        reason: format!("{reason:?}"),
    })
}

impl FrequencyDomainModel {
    /// Builds the model, choosing the modal method when the elements allow it.
    ///
    /// ```
    /// use rild_structures::{Element, ElementKind, FrequencyDomainModel, Method, Structure};
    /// let s = Structure::load("base-isolated-5story").unwrap();
    /// let rild = Element::new(&s, "0", ElementKind::Rild { loss_factor: 0.6 }).unwrap();
    /// let model = FrequencyDomainModel::new(&s, &[rild]).unwrap();
    /// assert_eq!(model.method(), Method::Modal);
    /// ```
    pub fn new(structure: &Structure, elements: &[Element]) -> Result<Self, AnalysisError> {
        let mut model = Self::assemble(structure, elements)?;
        if model.dispersive.is_empty() {
            model.build_modal()?;
        } else {
            model.slowest_decay_rate_per_s = model.frozen_decay_rate()?;
        }
        Ok(model)
    }

    /// Builds the model with the direct per-bin solve regardless of the elements (used to
    /// check the modal method).
    pub fn new_direct(structure: &Structure, elements: &[Element]) -> Result<Self, AnalysisError> {
        let mut model = Self::assemble(structure, elements)?;
        model.slowest_decay_rate_per_s = model.frozen_decay_rate()?;
        Ok(model)
    }

    fn assemble(structure: &Structure, elements: &[Element]) -> Result<Self, AnalysisError> {
        let n = structure.dof_count();
        let links: Vec<(Option<usize>, usize, f64)> =
            structure.links().iter().map(|l| (l.lower, l.upper, l.stiffness_n_per_m)).collect();
        let mass = to_row_major(structure.mass());
        let mut damping = to_row_major(structure.damping());
        let mut stiffness = to_row_major(structure.stiffness());
        let mut rild = vec![0.0; n * n];
        let mut dispersive = Vec::new();
        for (i, e) in elements.iter().enumerate() {
            let Some(&link) = links.get(e.link) else {
                return Err(AnalysisError::Unsupported(format!(
                    "element {i} refers to link {} but the structure has {}",
                    e.link,
                    links.len()
                )));
            };
            match e.kind {
                ElementKind::Viscous { damping_n_s_per_m } => {
                    add_pattern(&mut damping, n, link, damping_n_s_per_m);
                }
                ElementKind::Rild { loss_factor } => add_pattern(&mut rild, n, link, loss_factor * link.2),
                ElementKind::Spring { stiffness_n_per_m } => {
                    add_pattern(&mut stiffness, n, link, stiffness_n_per_m);
                }
                kind => dispersive.push((e.link, kind)),
            }
        }
        let m_iota =
            (0..n).map(|i| (0..n).map(|j| mass[i * n + j] * structure.influence()[j]).sum()).collect();
        Ok(Self {
            n,
            links,
            influence: structure.influence().to_vec(),
            mass,
            damping,
            stiffness,
            rild,
            dispersive,
            elements: elements.to_vec(),
            m_iota,
            modal: None,
            slowest_decay_rate_per_s: 0.0,
        })
    }

    /// The per-bin method in use.
    pub fn method(&self) -> Method {
        if self.modal.is_some() { Method::Modal } else { Method::Direct }
    }

    /// The elements, in the order given.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// Smallest `|Re λ|` (1/s) of the state matrix, which sets the automatic decay time.
    pub fn slowest_decay_rate_per_s(&self) -> f64 {
        self.slowest_decay_rate_per_s
    }

    /// `A₊` with frequency-dependent elements frozen at `omega` (real part into `K`,
    /// imaginary part into `E`), as a complex faer matrix.
    fn state_matrix_plus(&self, omega: f64) -> Mat<C64> {
        let n = self.n;
        let mut k_total = vec![C64::new(0.0, 0.0); n * n];
        for ((kt, &k), &e) in k_total.iter_mut().zip(&self.stiffness).zip(&self.rild) {
            *kt = C64::new(k, e);
        }
        for &(l, kind) in &self.dispersive {
            let z = kind.dynamic_stiffness(omega, self.links[l].2);
            let mut re = vec![0.0; n * n];
            let mut im = vec![0.0; n * n];
            add_pattern(&mut re, n, self.links[l], z.re);
            add_pattern(&mut im, n, self.links[l], z.im);
            for i in 0..n * n {
                k_total[i] += C64::new(re[i], im[i]);
            }
        }
        let m = Mat::from_fn(n, n, |i, j| C64::new(self.mass[i * n + j], 0.0));
        let lu = m.partial_piv_lu();
        let mk = lu.solve(Mat::from_fn(n, n, |i, j| k_total[i * n + j]));
        let mc = lu.solve(Mat::from_fn(n, n, |i, j| C64::new(self.damping[i * n + j], 0.0)));
        Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => C64::new(0.0, 0.0),
            (true, false) => C64::new(f64::from(u8::from(j - n == i)), 0.0),
            (false, true) => -mk[(i - n, j)],
            (false, false) => -mc[(i - n, j - n)],
        })
    }

    fn decay_rate(lambda: &[C64]) -> f64 {
        lambda.iter().map(|l| l.re.abs()).fold(f64::INFINITY, f64::min)
    }

    fn frozen_decay_rate(&self) -> Result<f64, AnalysisError> {
        let n = self.n;
        let m = Mat::from_fn(n, n, |i, j| self.mass[i * n + j]);
        let k = Mat::from_fn(n, n, |i, j| self.stiffness[i * n + j]);
        let (w2, _) = crate::generalized_eigen(&m, &k)?;
        let w1 = w2.iter().copied().find(|&w| w > 0.0).map_or(1.0, f64::sqrt);
        let a = self.state_matrix_plus(w1);
        let lambda = a.eigenvalues().map_err(|e| numerical("eigenvalues of A₊", e))?;
        Ok(Self::decay_rate(&lambda))
    }

    fn build_modal(&mut self) -> Result<(), AnalysisError> {
        let n = self.n;
        let a = self.state_matrix_plus(0.0);
        let evd = a.eigen().map_err(|e| numerical("eigendecomposition of A₊", e))?;
        let v = evd.U().to_owned();
        let lambda: Vec<C64> = (0..2 * n).map(|j| evd.S()[j]).collect();
        let b = Mat::from_fn(2 * n, 1, |i, _| {
            if i < n { C64::new(0.0, 0.0) } else { C64::new(-self.influence[i - n], 0.0) }
        });
        let beta = v.partial_piv_lu().solve(&b);
        let residues = (0..n)
            .flat_map(|i| (0..2 * n).map(move |j| (i, j)))
            .map(|(i, j)| v[(i, j)] * beta[(j, 0)])
            .collect();
        self.slowest_decay_rate_per_s = Self::decay_rate(&lambda);
        let form = ModalForm { lambda, residues };
        // Self-check against the direct solve at every modal frequency and in between.
        let mut worst = 0.0_f64;
        let mut checks: Vec<f64> = form.lambda.iter().map(|l| l.norm()).filter(|w| *w > 0.0).collect();
        checks.extend(checks.clone().iter().map(|w| 1.37 * w));
        for &w in &checks {
            let direct = self.direct_transfer(w)?;
            let scale = direct.iter().fold(0.0_f64, |s, z| s.max(z.norm()));
            for (i, d) in direct.iter().enumerate() {
                let m = Self::modal_row(&form, i, n, w);
                worst = worst.max((m - d).norm() / scale);
            }
        }
        if worst < 1e-8 {
            self.modal = Some(form);
        }
        Ok(())
    }

    fn modal_row(form: &ModalForm, dof: usize, n: usize, w: f64) -> C64 {
        let s = C64::new(0.0, w);
        (0..2 * n).map(|j| form.residues[dof * 2 * n + j] / (s - form.lambda[j])).sum()
    }

    /// Direct solve of `Z(ω) X = −M ι` for `ω ≥ 0`: displacement per unit ground
    /// acceleration (m per m/s²) of every DOF.
    fn direct_transfer(&self, w: f64) -> Result<Vec<C64>, AnalysisError> {
        let n = self.n;
        let mut a = vec![C64::new(0.0, 0.0); n * n];
        let mut x = vec![C64::new(0.0, 0.0); n];
        self.direct_into(w, &mut a, &mut x)?;
        Ok(x)
    }

    fn direct_into(&self, w: f64, a: &mut [C64], x: &mut [C64]) -> Result<(), AnalysisError> {
        let n = self.n;
        let sgn = if w > 0.0 { 1.0 } else { 0.0 };
        for (i, ai) in a.iter_mut().enumerate() {
            *ai =
                C64::new(self.stiffness[i] - w * w * self.mass[i], w * self.damping[i] + sgn * self.rild[i]);
        }
        for &(l, kind) in &self.dispersive {
            let z = kind.dynamic_stiffness(w, self.links[l].2);
            let (lo, up, _) = self.links[l];
            a[up * n + up] += z;
            if let Some(lo) = lo {
                a[lo * n + lo] += z;
                a[lo * n + up] -= z;
                a[up * n + lo] -= z;
            }
        }
        for (xi, &mi) in x.iter_mut().zip(&self.m_iota) {
            *xi = C64::new(-mi, 0.0);
        }
        solve_complex_in_place(a, x).map_err(|(row, pivot)| AnalysisError::Singular {
            what: format!("dynamic stiffness Z(ω) at ω = {w} rad/s"),
            row,
            pivot,
        })
    }

    /// Displacement per unit ground acceleration (s²) of every DOF at `omega_rad_s`
    /// (either sign; negative frequencies are conjugates).
    pub fn displacement_transfer(&self, omega_rad_s: f64) -> Result<Vec<C64>, AnalysisError> {
        let w = omega_rad_s.abs();
        let mut x = match &self.modal {
            Some(form) if w > 0.0 => (0..self.n).map(|i| Self::modal_row(form, i, self.n, w)).collect(),
            _ => self.direct_transfer(w)?,
        };
        if omega_rad_s < 0.0 {
            for z in &mut x {
                *z = z.conj();
            }
        }
        Ok(x)
    }

    fn check_output(&self, output: Output) -> Result<(), AnalysisError> {
        let (index, count, what) = match output {
            Output::Displacement(i) | Output::Velocity(i) | Output::AbsoluteAcceleration(i) => {
                (i, self.n, "DOF")
            }
            Output::Drift(l) => (l, self.links.len(), "link"),
            Output::ElementForce(e) => (e, self.elements.len(), "element"),
        };
        if index < count {
            Ok(())
        } else {
            Err(AnalysisError::Unsupported(format!(
                "output {output:?}: {what} index {index} out of range (< {count})"
            )))
        }
    }

    /// `(DOF weights, factor g(ω), feed-through of A_g)` such that
    /// `Y = g(ω)·Σ wᵢ Xᵢ + a·A_g`.
    fn output_form(&self, output: Output, w: f64) -> ([(usize, f64); 2], C64, f64) {
        let link = |l: usize| {
            let (lo, up, _) = self.links[l];
            [(up, 1.0), (lo.unwrap_or(up), if lo.is_some() { -1.0 } else { 0.0 })]
        };
        match output {
            Output::Displacement(i) => ([(i, 1.0), (i, 0.0)], C64::new(1.0, 0.0), 0.0),
            Output::Velocity(i) => ([(i, 1.0), (i, 0.0)], C64::new(0.0, w), 0.0),
            Output::AbsoluteAcceleration(i) => {
                ([(i, 1.0), (i, 0.0)], C64::new(-w * w, 0.0), self.influence[i])
            }
            Output::Drift(l) => (link(l), C64::new(1.0, 0.0), 0.0),
            Output::ElementForce(e) => {
                let el = self.elements[e];
                (link(el.link), el.kind.dynamic_stiffness(w, self.links[el.link].2), 0.0)
            }
        }
    }

    /// Transfer function of `output` per unit ground acceleration at each of `omegas_rad_s`
    /// (for plots: take `norm()` and `arg()`). Units: output unit per m/s².
    ///
    /// ```
    /// use rild_structures::{FrequencyDomainModel, Output, Structure};
    /// let s = Structure::load("damping-comparison-sdof").unwrap();
    /// let model = FrequencyDomainModel::new_direct(&s, &[]).unwrap();
    /// let h = model.transfer(Output::Displacement(0), &[0.0]).unwrap();
    /// assert!((h[0].re + 5000.0 / s.stiffness()[(0, 0)]).abs() < 1e-12); // static: −m/k
    /// ```
    pub fn transfer(&self, output: Output, omegas_rad_s: &[f64]) -> Result<Vec<C64>, AnalysisError> {
        self.check_output(output)?;
        omegas_rad_s
            .iter()
            .map(|&omega| {
                let w = omega.abs();
                let x = self.displacement_transfer(w)?;
                let (weights, g, a) = self.output_form(output, w);
                let y = g * weights.iter().map(|&(i, c)| x[i] * c).sum::<C64>() + a;
                Ok(if omega < 0.0 { y.conj() } else { y })
            })
            .collect()
    }

    /// FFT length used for a record of `samples` samples at `dt_s` with `padding`.
    pub fn padded_length(
        &self,
        samples: usize,
        dt_s: f64,
        padding: &Padding,
    ) -> Result<usize, AnalysisError> {
        if !(padding.factor.is_finite() && padding.factor >= 1.0) {
            return Err(AnalysisError::Parameter {
                parameter: "padding.factor",
                value: padding.factor,
                reason: "must be at least 1",
            });
        }
        let decay = match padding.decay_time_s {
            Some(t) if t.is_finite() && t >= 0.0 => t,
            Some(t) => {
                return Err(AnalysisError::Parameter {
                    parameter: "padding.decay_time_s",
                    value: t,
                    reason: "must be finite and non-negative",
                });
            }
            None => {
                let s = self.slowest_decay_rate_per_s;
                if !(s.is_finite() && s > 1e-9) {
                    return Err(AnalysisError::Parameter {
                        parameter: "slowest_decay_rate_per_s",
                        value: s,
                        reason: "a mode is (nearly) undamped: give padding.decay_time_s explicitly",
                    });
                }
                1e6_f64.ln() / s
            }
        };
        let required = (padding.factor * samples as f64 + decay / dt_s).ceil() as usize;
        Ok(fft_friendly_length(required.max(samples).max(2)))
    }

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

        let mut planner = RealFftPlanner::<f64>::new();
        let forward = planner.plan_fft_forward(nfft);
        let inverse = planner.plan_fft_inverse(nfft);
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

        let mut y = inverse.make_input_vec();
        let mut scratch = inverse.make_scratch_vec();
        let scale = 1.0 / nfft as f64;
        let mut result = Vec::with_capacity(outputs.len());
        let column = |i: usize| {
            spectra.col(slot[i]).try_as_col_major().expect("owned columns are contiguous").as_slice()
        };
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
            match o {
                Output::Displacement(_) | Output::Drift(_) => {}
                Output::Velocity(_) => {
                    for (k, yk) in y.iter_mut().enumerate() {
                        *yk *= C64::new(0.0, k as f64 * dw);
                    }
                }
                Output::AbsoluteAcceleration(_) => {
                    for (k, (yk, a)) in y.iter_mut().zip(&ag).enumerate() {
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

    /// Residue sums over all bins `k ≥ 1` as one complex matrix product per block of bins,
    /// `S[k, i] = Σⱼ D[k, j] R[i, j]` with `D[k, j] = A_g(ω_k)/(iω_k − λⱼ)`; faer's matmul
    /// picks the SIMD width at run time, which plain loops in this crate cannot (no `unsafe`).
    fn modal_spectra(form: &ModalForm, dofs: &[usize], ag: &[C64], dw: f64, spectra: &mut Mat<C64>) {
        const BLOCK: usize = 2048;
        let modes = form.lambda.len();
        let bins = ag.len();
        let rt = Mat::from_fn(modes, dofs.len(), |j, s| form.residues[dofs[s] * modes + j]);
        let mut d = Mat::<C64>::zeros(BLOCK, modes);
        let mut w = [0.0; BLOCK];
        let mut k0 = 1;
        while k0 < bins {
            let len = BLOCK.min(bins - k0);
            for (b, wb) in w[..len].iter_mut().enumerate() {
                *wb = (k0 + b) as f64 * dw;
            }
            let a = &ag[k0..k0 + len];
            for (j, l) in form.lambda.iter().enumerate() {
                let col =
                    d.col_mut(j).try_as_col_major_mut().expect("owned columns are contiguous").as_slice_mut();
                // A_g/(iω − λ) = A_g (u − iv)/(u² + v²) with u = −Re λ, v = ω − Im λ.
                let u = -l.re;
                for ((slot, &wb), ab) in col[..len].iter_mut().zip(&w[..len]).zip(a) {
                    let v = wb - l.im;
                    let inv = 1.0 / (u * u + v * v);
                    *slot = C64::new((u * ab.re + v * ab.im) * inv, (u * ab.im - v * ab.re) * inv);
                }
            }
            faer::linalg::matmul::matmul(
                spectra.as_mut().subrows_mut(k0, len),
                faer::Accum::Replace,
                d.as_ref().subrows(0, len),
                rt.as_ref(),
                C64::new(1.0, 0.0),
                faer::Par::Seq,
            );
            k0 += len;
        }
    }

    /// Every per-floor signal and every element force (see [`AllOutputs`]).
    pub fn response_all(
        &self,
        ground_m_per_s2: &[f64],
        dt_s: f64,
        padding: &Padding,
    ) -> Result<AllOutputs, AnalysisError> {
        let n = self.n;
        let mut outputs: Vec<Output> = Vec::new();
        outputs.extend((0..n).map(Output::Displacement));
        outputs.extend((0..n).map(Output::Velocity));
        outputs.extend((0..n).map(Output::AbsoluteAcceleration));
        outputs.extend((0..self.links.len()).map(Output::Drift));
        outputs.extend((0..self.elements.len()).map(Output::ElementForce));
        let mut r = self.response(ground_m_per_s2, dt_s, &outputs, padding)?.into_iter();
        let mut take = |count: usize| (&mut r).take(count).collect::<Vec<_>>();
        Ok(AllOutputs {
            displacement_m: take(n),
            velocity_m_per_s: take(n),
            absolute_acceleration_m_per_s2: take(n),
            drift_m: take(self.links.len()),
            element_force_n: take(self.elements.len()),
        })
    }
}

/// Smallest even `N ≥ n` whose prime factors are 2, 3, 5 and 7 (fast mixed-radix FFT sizes).
///
/// ```
/// assert_eq!(rild_structures::fft_friendly_length(1_000_001), 1_000_188); // 2²·3⁶·7³
/// ```
pub fn fft_friendly_length(n: usize) -> usize {
    let smooth = |mut m: usize| {
        for p in [2, 3, 5, 7] {
            while m.is_multiple_of(p) {
                m /= p;
            }
        }
        m == 1
    };
    let mut m = n.max(2);
    loop {
        if m.is_multiple_of(2) && smooth(m) {
            return m;
        }
        m += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Naive DFT (O(N²)), sign `e^{−iωt}` forward; the independent reference of these tests.
    fn dft(x: &[C64], inverse: bool) -> Vec<C64> {
        let n = x.len();
        let sign = if inverse { 1.0 } else { -1.0 };
        (0..n)
            .map(|k| {
                let mut s = C64::new(0.0, 0.0);
                for (t, v) in x.iter().enumerate() {
                    let ang = sign * 2.0 * PI * ((k * t) % n) as f64 / n as f64;
                    s += v * C64::from_polar(1.0, ang);
                }
                if inverse { s / n as f64 } else { s }
            })
            .collect()
    }

    fn pulse_record(len: usize, dt: f64) -> Vec<f64> {
        // A smooth, broadband, two-sided pulse train: exercises every bin.
        (0..len)
            .map(|i| {
                let t = i as f64 * dt;
                (-(t - 0.6).powi(2) / 0.01).exp() * (12.0 * t).sin()
                    - 0.5 * (-(t - 1.1).powi(2) / 0.004).exp()
            })
            .collect()
    }

    /// Ground acceleration as the second difference of a compact displacement pulse, so the
    /// ground ends at rest where it started (zero final velocity and displacement), as a
    /// baseline-corrected record does.
    fn zero_drift_record(len: usize, dt: f64) -> Vec<f64> {
        let d = |i: usize| {
            let t = i as f64 * dt;
            let mid = 0.3 * len as f64 * dt;
            (-(t - mid).powi(2) / 1.0).exp() * (3.0 * t).sin()
        };
        (0..len).map(|i| if i == 0 { 0.0 } else { (d(i + 1) - 2.0 * d(i) + d(i - 1)) / (dt * dt) }).collect()
    }

    fn sdof(m: f64, k: f64, c: f64) -> Structure {
        let file = crate::StructureFile {
            name: "sdof".into(),
            description: String::new(),
            model: crate::ModelConfig::Sdof(crate::SdofConfig {
                mass_kg: m,
                stiffness: crate::SdofStiffness::NPerM(k),
                damping: crate::SdofDamping::NSPerM(c),
            }),
        };
        Structure::from_file(&file).unwrap()
    }

    fn max_abs(x: &[f64]) -> f64 {
        x.iter().fold(0.0_f64, |a, &b| a.max(b.abs()))
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()))
    }

    #[test]
    fn noncausal_sdof_matches_direct_evaluation_of_theory_section_3() {
        let (m, k, eta, dt) = (2.0, 2.0 * (2.0 * PI * 1.5_f64).powi(2), 0.4, 0.01);
        let s = sdof(m, k, 0.0);
        let model = FrequencyDomainModel::new(
            &s,
            &[Element { link: 0, kind: ElementKind::Rild { loss_factor: eta } }],
        )
        .unwrap();
        assert_eq!(model.method(), Method::Modal);
        let ag = pulse_record(200, dt);
        let outputs = [
            Output::Displacement(0),
            Output::Velocity(0),
            Output::AbsoluteAcceleration(0),
            Output::ElementForce(0),
        ];
        let padding = Padding::default();
        let got = model.response(&ag, dt, &outputs, &padding).unwrap();

        // Reference: full complex DFT over the same padded length, H on every bin with
        // sgn(ω) for negative frequencies, exactly as written in theory.md §3.
        let nfft = model.padded_length(ag.len(), dt, &padding).unwrap();
        let mut x: Vec<C64> = ag.iter().map(|&a| C64::new(a, 0.0)).collect();
        x.resize(nfft, C64::new(0.0, 0.0));
        let spec = dft(&x, false);
        let omega = |kk: usize| {
            let kk = kk as f64;
            let nn = nfft as f64;
            2.0 * PI / (nn * dt) * if kk <= nn / 2.0 { kk } else { kk - nn }
        };
        let reference = |h: &dyn Fn(f64) -> C64| -> Vec<f64> {
            let y: Vec<C64> = spec.iter().enumerate().map(|(kk, a)| h(omega(kk)) * a).collect();
            dft(&y, true)[..ag.len()].iter().map(|z| z.re).collect()
        };
        let sgn = |w: f64| {
            if w > 0.0 {
                1.0
            } else if w < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        let d = |w: f64| C64::new(k - m * w * w, eta * k * sgn(w));
        let hd = move |w: f64| -m / d(w);
        let refs = [
            reference(&hd),
            reference(&|w| C64::new(0.0, w) * hd(w)),
            reference(&|w| C64::new(k, eta * k * sgn(w)) / d(w)),
            reference(&|w| C64::new(0.0, eta * k * sgn(w)) * hd(w)),
        ];
        for (g, r) in got.iter().zip(&refs) {
            // Two FFT paths of ~1e3 points in f64: agreement to 1e-9 of the peak.
            let err = max_diff(g, r) / max_abs(r);
            assert!(err < 1e-9, "relative error {err}");
        }
        // Sign convention: the RILD force dissipates energy, ∫ f ẋ dt > 0 (a sign error in x̃
        // would make it negative damping).
        let energy: f64 = got[3].iter().zip(&got[1]).map(|(f, v)| f * v * dt).sum();
        assert!(energy > 0.0, "dissipated energy {energy}");
    }

    #[test]
    fn modal_method_matches_direct_solve_on_buildings() {
        for (name, story) in [("base-isolated-5story", "0"), ("inter-story-isolated-14story", "10")] {
            let s = Structure::load(name).unwrap();
            let l = s.link_index(story).unwrap();
            let elements = [
                Element { link: l, kind: ElementKind::Rild { loss_factor: 0.6 } },
                Element { link: 1, kind: ElementKind::Viscous { damping_n_s_per_m: 1e5 } },
            ];
            let modal = FrequencyDomainModel::new(&s, &elements).unwrap();
            let direct = FrequencyDomainModel::new_direct(&s, &elements).unwrap();
            assert_eq!((modal.method(), direct.method()), (Method::Modal, Method::Direct));
            let dt = 0.02;
            let ag = pulse_record(150, dt);
            let n = s.dof_count();
            let mut outputs: Vec<Output> =
                (0..n).flat_map(|i| [Output::Displacement(i), Output::AbsoluteAcceleration(i)]).collect();
            outputs.extend([Output::Drift(l), Output::ElementForce(0), Output::ElementForce(1)]);
            let padding = Padding { factor: 2.0, decay_time_s: Some(20.0) };
            let a = modal.response(&ag, dt, &outputs, &padding).unwrap();
            let b = direct.response(&ag, dt, &outputs, &padding).unwrap();
            for (o, (x, y)) in outputs.iter().zip(a.iter().zip(&b)) {
                // Eigendecomposition vs elimination: both backward stable; 1e-8 of the peak
                // allows for the conditioning of V on the 15-DOF model.
                let err = max_diff(x, y) / max_abs(y);
                assert!(err < 1e-8, "{name} {o:?}: relative error {err}");
            }
        }
    }

    #[test]
    fn padding_convergence() {
        let s = Structure::load("base-isolated-5story").unwrap();
        let model = FrequencyDomainModel::new(
            &s,
            &[Element { link: 0, kind: ElementKind::Rild { loss_factor: 0.6 } }],
        )
        .unwrap();
        // The ideal RILD's sgn(ω) jumps at DC, so the response to a record with a net ground
        // velocity change decays only algebraically (the Hilbert kernel 1/πt); with the ground
        // returning to rest, A_g(ω) ~ ω² near DC and the default padding converges.
        let dt = 0.02;
        let ag = zero_drift_record(500, dt);
        let outputs = [Output::Drift(0), Output::AbsoluteAcceleration(5), Output::ElementForce(0)];
        let base = model.response(&ag, dt, &outputs, &Padding::default()).unwrap();
        let more = model.response(&ag, dt, &outputs, &Padding { factor: 4.0, decay_time_s: None }).unwrap();
        let less =
            model.response(&ag, dt, &outputs, &Padding { factor: 1.0, decay_time_s: Some(0.0) }).unwrap();
        for ((b, m), l) in base.iter().zip(&more).zip(&less) {
            // Automatic decay time leaves 1e-6 of the slowest mode: the default must agree
            // with twice the padding to that level, while no padding must visibly differ.
            let err = max_diff(b, m) / max_abs(m);
            assert!(err < 1e-5, "default vs 4x padding: {err}");
            assert!(max_diff(l, m) / max_abs(m) > 1e-3, "no padding should show wrap-around");
        }
    }

    #[test]
    fn cfb_equals_negative_spring_plus_maxwell_in_the_frequency_domain() {
        // theory.md §9: the passive network reproduces the CFB structure.
        let (m, k, eta) = (5000.0_f64, 12_337.0, 0.4);
        let wn = (k / m).sqrt();
        let s = sdof(m, k, 0.0);
        let cfb =
            [Element { link: 0, kind: ElementKind::Cfb { loss_factor: eta, filter_frequency_rad_s: wn } }];
        let passive = [
            Element { link: 0, kind: ElementKind::Spring { stiffness_n_per_m: -eta * k } },
            Element {
                link: 0,
                kind: ElementKind::Maxwell {
                    stiffness_n_per_m: 2.0 * eta * k,
                    damping_n_s_per_m: 2.0 * eta * k / wn,
                },
            },
        ];
        let dt = 0.02;
        let ag = pulse_record(300, dt);
        let padding = Padding { factor: 2.0, decay_time_s: Some(60.0) };
        let a = FrequencyDomainModel::new(&s, &cfb).unwrap();
        let b = FrequencyDomainModel::new(&s, &passive).unwrap();
        let outs = [Output::Displacement(0), Output::AbsoluteAcceleration(0)];
        let ya = a.response(&ag, dt, &outs, &padding).unwrap();
        let yb = b.response(&ag, dt, &outs, &padding).unwrap();
        for (x, y) in ya.iter().zip(&yb) {
            assert!(max_diff(x, y) / max_abs(y) < 1e-12, "{}", max_diff(x, y) / max_abs(y));
        }
        // Total element force is the same too: CFB force = spring + Maxwell force.
        let fa = a.response(&ag, dt, &[Output::ElementForce(0)], &padding).unwrap();
        let fb = b.response(&ag, dt, &[Output::ElementForce(0), Output::ElementForce(1)], &padding).unwrap();
        let sum: Vec<f64> = fb[0].iter().zip(&fb[1]).map(|(p, q)| p + q).collect();
        assert!(max_diff(&fa[0], &sum) / max_abs(&sum) < 1e-12);
    }

    #[test]
    fn rild_eta_equals_viscous_two_zeta_at_resonance_and_makris_dc_is_static() {
        let (m, k, zeta) = (5000.0_f64, 12_337.0, 0.2);
        let wn = (k / m).sqrt();
        let s = sdof(m, k, 0.0);
        let rild = FrequencyDomainModel::new(
            &s,
            &[Element { link: 0, kind: ElementKind::Rild { loss_factor: 2.0 * zeta } }],
        )
        .unwrap();
        let visc = FrequencyDomainModel::new(
            &s,
            &[Element { link: 0, kind: ElementKind::Viscous { damping_n_s_per_m: 2.0 * zeta * m * wn } }],
        )
        .unwrap();
        let a = rild.transfer(Output::Displacement(0), &[wn]).unwrap()[0].norm();
        let b = visc.transfer(Output::Displacement(0), &[wn]).unwrap()[0].norm();
        assert!((a - b).abs() < 1e-12 * b, "{a} vs {b}");
        let makris = FrequencyDomainModel::new(
            &s,
            &[Element { link: 0, kind: ElementKind::Makris { loss_factor: 0.4, epsilon_rad_s: wn } }],
        )
        .unwrap();
        let h = makris.transfer(Output::Displacement(0), &[0.0, 1e-3, wn]).unwrap();
        assert!((h[0].re + m / k).abs() < 1e-15 && h[0].im == 0.0);
        assert!(h.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
    }

    #[test]
    fn bad_inputs_are_rejected() {
        let s = sdof(1.0, 1.0, 0.1);
        let model = FrequencyDomainModel::new(&s, &[]).unwrap();
        let p = Padding::default();
        assert!(matches!(
            model.response(&[1.0], 0.0, &[], &p),
            Err(AnalysisError::Parameter { parameter: "dt_s", .. })
        ));
        assert!(matches!(model.response(&[], 0.1, &[], &p), Err(AnalysisError::Signal(_))));
        assert!(matches!(model.response(&[f64::NAN], 0.1, &[], &p), Err(AnalysisError::Signal(_))));
        assert!(model.response(&[1.0], 0.1, &[Output::Displacement(3)], &p).is_err());
        let undamped = FrequencyDomainModel::new(&sdof(1.0, 1.0, 0.0), &[]).unwrap();
        let e = undamped.response(&[1.0], 0.1, &[Output::Displacement(0)], &p).unwrap_err();
        assert!(e.to_string().contains("decay_time_s"), "{e}");
    }
}
