//! Frequency-domain (noncausal) response of a linear structure with elements across its
//! links, under ground acceleration (docs/theory.md §3–5).
//!
//! For `ω ≥ 0` the displacement solves `Z(ω) X = −M ι A_g` with
//! `Z(ω) = K − ω²M + iωC + Σ_e K_e(ω) b_e b_eᵀ` (`K_e` the element's added dynamic stiffness,
//! `b_e` its link pattern); negative frequencies are the complex conjugates, so a real FFT
//! pair is used. Two methods:
//!
//! - **direct**: a dense complex solve per bin (any element);
//! - **modal** (docs/theory.md §4 method 2), when every element is frequency-independent for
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

mod direct;
mod modal;
mod outputs;
mod padding;
mod response;
#[cfg(test)]
mod tests;
mod transfer;

use num_complex::Complex;

use crate::linalg::to_row_major;
use crate::{AnalysisError, Element, ElementKind, Structure, StructureError};
use modal::ModalForm;
pub use outputs::{AllOutputs, Output};
pub use padding::{Padding, fft_friendly_length};

type C64 = Complex<f64>;

/// Which per-bin method a model uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Dense complex solve per bin.
    Direct,
    /// Eigendecomposition of `A₊` once, residue sums per bin.
    Modal,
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
        let n = structure.dof_count() as f64;
        // The eigendecomposition of the 2n×2n A₊ (≈ 10·(2n)³) and its self-check, 4n dense
        // complex solves of ≈ (8/3)·n³ each.
        crate::budget::check_work(80.0 * n.powi(3) + 10.7 * n.powi(4), || {
            format!(
                "the modal form of `{}` ({} DOFs) and its self-check",
                structure.name(),
                structure.dof_count()
            )
        })?;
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
}
