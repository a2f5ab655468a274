//! Damping elements across a link, as dynamic stiffnesses (docs/theory.md §2, §5, §9), and the
//! device `SPEC` grammar of the command line.

use std::f64::consts::PI;

use num_complex::Complex;

use crate::{AnalysisError, Structure};

/// What an element is. Every variant's force across its link is `K_add(ω)·drift(ω)`, with
/// `K_add` from [`ElementKind::dynamic_stiffness`]; loss-factor elements use the link's
/// stiffness `k` (the `k` of `ηk`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ElementKind {
    /// Viscous dashpot, `K_add = iωc`.
    Viscous {
        /// Coefficient (N·s/m).
        damping_n_s_per_m: f64,
    },
    /// Ideal (noncausal) RILD, `K_add = iηk·sgn ω`. Frequency-domain only.
    Rild {
        /// Loss factor `η`.
        loss_factor: f64,
    },
    /// Biot model, `K_add = k[(η/π) ln(1 + (ω/ε)²) + i(2η/π) atan(ω/ε)]`. Frequency-domain only.
    Biot {
        /// Loss factor `η`.
        loss_factor: f64,
        /// Lowest relaxation frequency `ε` (rad/s).
        epsilon_rad_s: f64,
    },
    /// Makris causal hysteretic element, `K_add = k[(2η/π) ln(|ω|/ε) + iη sgn ω]`, taken as 0
    /// at `ω = 0` (see [`ElementKind::dynamic_stiffness`]). Frequency-domain only.
    Makris {
        /// Loss factor `η`.
        loss_factor: f64,
        /// Reference frequency `ε` (rad/s), `ω_n` in the study.
        epsilon_rad_s: f64,
    },
    /// Causal filter-based RILD, `K_add = ηk (iω − ω_f)/(iω + ω_f)`.
    Cfb {
        /// Loss factor `η`.
        loss_factor: f64,
        /// All-pass tuning frequency `ω_f` (rad/s).
        filter_frequency_rad_s: f64,
    },
    /// Linear spring (negative for a negative-stiffness device), `K_add = k_s`.
    Spring {
        /// Stiffness (N/m).
        stiffness_n_per_m: f64,
    },
    /// Maxwell element (spring in series with dashpot), `K_add = iω k_M /(iω + k_M/c_M)`.
    Maxwell {
        /// Spring `k_M` (N/m).
        stiffness_n_per_m: f64,
        /// Dashpot `c_M` (N·s/m).
        damping_n_s_per_m: f64,
    },
    /// Inerter (force `b·ẍ` of the drift), `K_add = −bω²`. Frequency-domain here (rild-devices
    /// has the time-domain element).
    Inerter {
        /// Inertance `b` (kg).
        inertance_kg: f64,
    },
}

/// An element placed across link `link` (index into [`Structure::links`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Element {
    /// Link index.
    pub link: usize,
    /// What the element is.
    pub kind: ElementKind,
}

impl ElementKind {
    /// Added dynamic stiffness `K_add(ω)` (N/m) for `ω ≥ 0` (negative `ω` gives the complex
    /// conjugate of `K_add(|ω|)`), with `k` the link stiffness (N/m). Force = `K_add · drift`.
    ///
    /// DC bin: RILD and Makris contribute nothing at `ω = 0` (`sgn 0 = 0`; Makris' `ln(|ω|/ε)`
    /// is unbounded there, and a static deflection meets only the structure's own `k`), Biot
    /// gives 0, CFB gives `−ηk` (the all-pass is −1 at DC), viscous and Maxwell 0.
    ///
    /// ```
    /// use rild_structures::ElementKind;
    /// let rild = ElementKind::Rild { loss_factor: 0.5 };
    /// assert_eq!(rild.dynamic_stiffness(3.0, 100.0).im, 50.0);
    /// assert_eq!(rild.dynamic_stiffness(-3.0, 100.0).im, -50.0);
    /// ```
    pub fn dynamic_stiffness(&self, omega_rad_s: f64, k: f64) -> Complex<f64> {
        if omega_rad_s < 0.0 {
            return self.dynamic_stiffness(-omega_rad_s, k).conj();
        }
        let w = omega_rad_s;
        match *self {
            Self::Viscous { damping_n_s_per_m } => Complex::new(0.0, w * damping_n_s_per_m),
            Self::Rild { loss_factor } => {
                if w == 0.0 {
                    Complex::new(0.0, 0.0)
                } else {
                    Complex::new(0.0, loss_factor * k)
                }
            }
            Self::Biot { loss_factor, epsilon_rad_s } => {
                let r = w / epsilon_rad_s;
                k * Complex::new(loss_factor / PI * (1.0 + r * r).ln(), 2.0 * loss_factor / PI * r.atan())
            }
            Self::Makris { loss_factor, epsilon_rad_s } => {
                if w == 0.0 {
                    Complex::new(0.0, 0.0)
                } else {
                    k * Complex::new(2.0 * loss_factor / PI * (w / epsilon_rad_s).ln(), loss_factor)
                }
            }
            Self::Cfb { loss_factor, filter_frequency_rad_s } => {
                loss_factor * k * rild_dsp::allpass_continuous_response(filter_frequency_rad_s, w)
            }
            Self::Spring { stiffness_n_per_m } => Complex::new(stiffness_n_per_m, 0.0),
            Self::Maxwell { stiffness_n_per_m, damping_n_s_per_m } => {
                let s = Complex::new(0.0, w);
                s * stiffness_n_per_m / (s + stiffness_n_per_m / damping_n_s_per_m)
            }
            Self::Inerter { inertance_kg } => Complex::new(-inertance_kg * w * w, 0.0),
        }
    }

    /// Whether the element has no causal time-domain realization here (RILD, Biot, Makris).
    pub fn is_frequency_domain_only(&self) -> bool {
        matches!(self, Self::Rild { .. } | Self::Biot { .. } | Self::Makris { .. })
    }

    /// Short name used in output column names (`rild`, `viscous`, …).
    pub fn name(&self) -> &'static str {
        match self {
            Self::Viscous { .. } => "viscous",
            Self::Rild { .. } => "rild",
            Self::Biot { .. } => "biot",
            Self::Makris { .. } => "makris",
            Self::Cfb { .. } => "cfb",
            Self::Spring { .. } => "spring",
            Self::Maxwell { .. } => "maxwell",
            Self::Inerter { .. } => "inerter",
        }
    }

    fn validate(&self) -> Result<(), AnalysisError> {
        let check = |parameter: &'static str, value: f64, positive: bool| {
            let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
            if ok {
                Ok(())
            } else {
                Err(AnalysisError::Parameter {
                    parameter,
                    value,
                    reason: if positive {
                        "must be finite and positive"
                    } else {
                        "must be finite and non-negative"
                    },
                })
            }
        };
        // A loss factor is of order one (the source's dampers stay below 2); far beyond it the
        // element's complex stiffness dwarfs the structure's and the frequency-domain solve
        // fails on an overflowing pivot, which would name a frequency instead of `η`.
        let loss = |loss_factor: f64| {
            check("loss_factor", loss_factor, false)?;
            if loss_factor > MAX_LOSS_FACTOR {
                return Err(AnalysisError::Parameter {
                    parameter: "loss_factor",
                    value: loss_factor,
                    reason: "must be at most 100 (a damper's loss factor is of order 1)",
                });
            }
            Ok(())
        };
        match *self {
            Self::Viscous { damping_n_s_per_m } => check("damping_n_s_per_m", damping_n_s_per_m, false),
            Self::Rild { loss_factor } => loss(loss_factor),
            Self::Biot { loss_factor, epsilon_rad_s } | Self::Makris { loss_factor, epsilon_rad_s } => {
                loss(loss_factor)?;
                check("epsilon_rad_s", epsilon_rad_s, true)
            }
            Self::Cfb { loss_factor, filter_frequency_rad_s } => {
                loss(loss_factor)?;
                check("filter_frequency_rad_s", filter_frequency_rad_s, true)
            }
            Self::Spring { stiffness_n_per_m } => {
                if stiffness_n_per_m.is_finite() {
                    Ok(())
                } else {
                    Err(AnalysisError::Parameter {
                        parameter: "stiffness_n_per_m",
                        value: stiffness_n_per_m,
                        reason: "must be finite",
                    })
                }
            }
            Self::Maxwell { stiffness_n_per_m, damping_n_s_per_m } => {
                check("stiffness_n_per_m", stiffness_n_per_m, true)?;
                check("damping_n_s_per_m", damping_n_s_per_m, true)
            }
            Self::Inerter { inertance_kg } => check("inertance_kg", inertance_kg, false),
        }
    }
}

/// Largest loss factor an element accepts.
pub const MAX_LOSS_FACTOR: f64 = 100.0;

impl Element {
    /// Places `kind` across the link labelled `story` of `structure`, validating parameters.
    ///
    /// ```
    /// use rild_structures::{Element, ElementKind, Structure};
    /// let s = Structure::load("base-isolated-5story").unwrap();
    /// let e = Element::new(&s, "0", ElementKind::Rild { loss_factor: 0.6 }).unwrap();
    /// assert_eq!(e.link, 0);
    /// ```
    pub fn new(structure: &Structure, story: &str, kind: ElementKind) -> Result<Self, AnalysisError> {
        kind.validate()?;
        Ok(Self { link: structure.link_index(story)?, kind })
    }

    /// Parses a device `SPEC` of the command line:
    /// `viscous:story=I:c=N_S_PER_M`, `rild:story=I:eta=E`, `cfb:story=I:eta=E:freq_hz=F`,
    /// `biot:story=I:eta=E:eps=RAD_S`, `makris:story=I:eta=E:eps=RAD_S`. `I` is the story
    /// label as numbered in the fixture.
    ///
    /// ```
    /// use rild_structures::{Element, ElementKind, Structure};
    /// let s = Structure::load("base-isolated-5story").unwrap();
    /// let e = Element::parse(&s, "cfb:story=0:eta=0.6:freq_hz=0.25").unwrap();
    /// assert!(matches!(e.kind, ElementKind::Cfb { loss_factor, .. } if loss_factor == 0.6));
    /// assert!(Element::parse(&s, "rild:story=9:eta=0.6").is_err());
    /// ```
    pub fn parse(structure: &Structure, spec: &str) -> Result<Self, AnalysisError> {
        let bad = |msg: String| AnalysisError::Unsupported(format!("device spec `{spec}`: {msg}"));
        let mut parts = spec.split(':');
        let kind = parts.next().unwrap_or_default();
        let mut fields: Vec<(&str, &str)> = Vec::new();
        for p in parts {
            let (key, value) = p.split_once('=').ok_or_else(|| bad(format!("`{p}` is not KEY=VALUE")))?;
            fields.push((key, value));
        }
        let expected: &[&str] = match kind {
            "viscous" => &["story", "c"],
            "rild" => &["story", "eta"],
            "cfb" => &["story", "eta", "freq_hz"],
            "biot" | "makris" => &["story", "eta", "eps"],
            other => {
                return Err(bad(format!(
                    "unknown device `{other}`; expected viscous, rild, cfb, biot or makris"
                )));
            }
        };
        for (i, (key, _)) in fields.iter().enumerate() {
            if !expected.contains(key) {
                return Err(bad(format!("unexpected field `{key}`; `{kind}` takes {}", expected.join(", "))));
            }
            // A second value would be silently ignored.
            if fields[..i].iter().any(|(k, _)| k == key) {
                return Err(bad(format!("field `{key}` is given twice")));
            }
        }
        let get =
            |key: &str| {
                fields.iter().find(|(k, _)| *k == key).map(|(_, v)| *v).ok_or_else(|| {
                    bad(format!("missing field `{key}`; `{kind}` takes {}", expected.join(", ")))
                })
            };
        let num = |key: &str| -> Result<f64, AnalysisError> {
            let text = get(key)?;
            text.parse::<f64>().map_err(|_| bad(format!("`{key}={text}` is not a number")))
        };
        let story = get("story")?;
        let kind = match kind {
            "viscous" => ElementKind::Viscous { damping_n_s_per_m: num("c")? },
            "rild" => ElementKind::Rild { loss_factor: num("eta")? },
            "cfb" => ElementKind::Cfb {
                loss_factor: num("eta")?,
                filter_frequency_rad_s: 2.0 * PI * num("freq_hz")?,
            },
            "biot" => ElementKind::Biot { loss_factor: num("eta")?, epsilon_rad_s: num("eps")? },
            _ => ElementKind::Makris { loss_factor: num("eta")?, epsilon_rad_s: num("eps")? },
        };
        Self::new(structure, story, kind)
    }
}

/// The `ε` of "Biot 1" (docs/theory.md §5): the one for which `|K_B(ω_n) − k| = ηk`. It does not
/// depend on `η`: with `r = ω_n/ε` the condition is `ln²(1 + r²) + 4 atan²(r) = π²`, solved
/// by bisection (monotone in `r`) to machine precision.
///
/// ```
/// let eps = rild_structures::biot1_epsilon_rad_s(1.5708);
/// assert!(eps > 0.0 && eps < 1.5708);
/// ```
pub fn biot1_epsilon_rad_s(natural_frequency_rad_s: f64) -> f64 {
    let f = |r: f64| {
        let l = (1.0 + r * r).ln();
        let a = 2.0 * r.atan();
        l.hypot(a) - PI
    };
    let (mut lo, mut hi) = (0.0_f64, 1e3_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    natural_frequency_rad_s / (0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_absurd_loss_factor_is_refused_naming_eta_not_a_frequency() {
        let s = crate::Structure::load("base-isolated-5story").unwrap();
        for spec in
            ["rild:story=0:eta=1e300", "cfb:story=0:eta=101:freq_hz=0.25", "biot:story=0:eta=1e9:eps=1"]
        {
            let e = Element::parse(&s, spec).unwrap_err().to_string();
            assert!(e.contains("loss_factor") && e.contains("at most 100"), "{spec}: {e}");
        }
        assert!(Element::parse(&s, "rild:story=0:eta=100").is_ok());
    }

    #[test]
    fn biot1_identity_holds() {
        // |K_B(ω_n) − k| = ηk for any η, to bisection precision (relative 1e-12).
        let wn = 2.0 * PI * 0.25;
        let eps = biot1_epsilon_rad_s(wn);
        for &eta in &[0.2, 0.4, 0.6] {
            let k = 12_337.0;
            let kb = ElementKind::Biot { loss_factor: eta, epsilon_rad_s: eps }.dynamic_stiffness(wn, k);
            assert!((kb.norm() - eta * k).abs() < 1e-12 * eta * k, "{} vs {}", kb.norm(), eta * k);
        }
    }

    #[test]
    fn cfb_storage_and_loss_moduli_are_as_stated() {
        // docs/theory.md §5: storage k[1 + η(ω² − ω_f²)/(ω² + ω_f²)], loss kη 2ω_f ω/(ω² + ω_f²).
        let (k, eta, wf) = (1000.0, 0.6, 2.0);
        let cfb = ElementKind::Cfb { loss_factor: eta, filter_frequency_rad_s: wf };
        for &w in &[0.0, 0.3, 2.0, 7.0] {
            let z = cfb.dynamic_stiffness(w, k);
            let storage = k * eta * (w * w - wf * wf) / (w * w + wf * wf);
            let loss = k * eta * 2.0 * wf * w / (w * w + wf * wf);
            assert!((z.re - storage).abs() < 1e-12 * k && (z.im - loss).abs() < 1e-12 * k);
        }
    }

    #[test]
    fn passive_maxwell_plus_negative_spring_equals_cfb() {
        // docs/theory.md §9: k_N = −ηk, k_M = 2ηk, c_M = 2ηk/ω_f gives exactly ηk H_AP(ω).
        let (k, eta, wf) = (12_300.0, 0.4, 1.57);
        let cfb = ElementKind::Cfb { loss_factor: eta, filter_frequency_rad_s: wf };
        let neg = ElementKind::Spring { stiffness_n_per_m: -eta * k };
        let maxwell =
            ElementKind::Maxwell { stiffness_n_per_m: 2.0 * eta * k, damping_n_s_per_m: 2.0 * eta * k / wf };
        for i in 0..200 {
            let w = 0.05 * f64::from(i);
            let passive = neg.dynamic_stiffness(w, k) + maxwell.dynamic_stiffness(w, k);
            let active = cfb.dynamic_stiffness(w, k);
            // Both are O(ηk); rounding of a few operations: 1e-13 relative.
            assert!((passive - active).norm() < 1e-13 * eta * k, "ω = {w}: {passive} vs {active}");
        }
    }

    #[test]
    fn an_inerter_across_the_ground_link_adds_inertia_but_no_forcing() {
        // m ẍ + b ẍ + k x = −m ẍ_g: H_d(ω) = −m/(k − (m + b)ω²), the frequency-domain solver
        // to 1e-12 relative.
        let s = Structure::load("damping-comparison-sdof").unwrap();
        let (m, k, b) = (s.mass()[(0, 0)], s.stiffness()[(0, 0)], 1234.0);
        let e = Element::new(&s, &s.links()[0].label, ElementKind::Inerter { inertance_kg: b }).unwrap();
        let model = crate::FrequencyDomainModel::new(&s, &[e]).unwrap();
        let omegas = [0.3, 1.0, 2.7];
        let h = model.transfer(crate::Output::Displacement(0), &omegas).unwrap();
        for (w, h) in omegas.iter().zip(h) {
            let exact = -m / (k - (m + b) * w * w);
            assert!(
                (h.re - exact).abs() < 1e-12 * exact.abs() && h.im.abs() < 1e-12 * exact.abs(),
                "{h} vs {exact}"
            );
        }
        assert!(Element::new(&s, &s.links()[0].label, ElementKind::Inerter { inertance_kg: -1.0 }).is_err());
    }

    #[test]
    fn spec_errors_are_clear() {
        let s = Structure::load("base-isolated-5story").unwrap();
        let msg = |spec: &str| Element::parse(&s, spec).unwrap_err().to_string();
        assert!(msg("rild:story=0").contains("missing field `eta`"));
        assert!(msg("rild:story=0:eta=abc").contains("`eta=abc` is not a number"));
        assert!(msg("foo:story=0").contains("unknown device `foo`"));
        assert!(msg("rild:story=0:eta=0.5:c=3").contains("unexpected field `c`"));
        assert!(msg("rild:story=42:eta=0.5").contains("no story `42`"));
        assert!(msg("rild:story=0:eta=-1").contains("loss_factor = -1"));
        let ok = Element::parse(&s, "viscous:story=3:c=1e5").unwrap();
        assert_eq!(ok, Element { link: 3, kind: ElementKind::Viscous { damping_n_s_per_m: 1e5 } });
    }
}
