use std::f64::consts::PI;

use super::*;
use crate::{FrequencyDomainModel, Output, Padding};

const SCHEMES: [Scheme; 4] = [Scheme::Zoh, Scheme::Cr, Scheme::Rk4, Scheme::Newmark];

fn sdof(m: f64, w: f64, zeta: f64) -> Structure {
    Structure::sdof(m, w, zeta).unwrap()
}

fn run(s: &Structure, scheme: Scheme, dt: f64, ag: &[f64]) -> Vec<f64> {
    let cfg = IntegratorConfig { scheme, dt_s: dt, forces: vec![], elements: vec![] };
    let mut integ = cfg.build(s).unwrap();
    let mut out = Vec::with_capacity(ag.len());
    for &a in ag {
        integ.process(StepInput { ground_acceleration_m_per_s2: a, forces_n: &[] });
        out.push(integ.displacement_m()[0]);
    }
    out
}

fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let peak = b.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
    a.iter().zip(b).fold(0.0_f64, |s, (x, y)| s.max((x - y).abs())) / peak
}

fn nrmse(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

/// Tolerances per scheme for `ωΔt = 2π·1 Hz·1 ms` over 5 cycles. ZOH is exact for held input
/// (rounding only). RK4's global error is O((ωΔt)⁴) ≈ 2e-9 per radian, times ωt ≈ 31. CR and
/// Newmark are second order with period elongation (ωΔt)²/12 per radian: phase error
/// ωt·(ωΔt)²/12 ≈ 1e-4, so 5e-4 of the peak.
fn tolerance(scheme: Scheme) -> f64 {
    match scheme {
        Scheme::Zoh => 1e-10,
        Scheme::Rk4 => 1e-7,
        Scheme::Cr | Scheme::Newmark => 5e-4,
    }
}

#[test]
fn pulse_response_matches_closed_form() {
    // One step of ground acceleration A (a rectangular pulse of width Δt, what a held input
    // is); exact response x(t) = A[s(t) − s(t − Δt)] with the step response s.
    let (w, zeta, dt, amp) = (2.0 * PI, 0.05_f64, 1e-3, 3.0);
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let step = |t: f64| {
        if t <= 0.0 {
            0.0
        } else {
            -(1.0 - (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin())) / (w * w)
        }
    };
    let steps = 5000;
    let mut ag = vec![0.0; steps];
    ag[0] = amp;
    let exact: Vec<f64> =
        (1..=steps).map(|k| amp * (step(k as f64 * dt) - step((k - 1) as f64 * dt))).collect();
    // CR applies the input at t_k as a kick (x_{k+1} = x_k + Δt v_{k+1}), not as a hold: its
    // reference is the Dirac impulse of the same area at t = 0, −AΔt e^{−ζωt} sin(ω_d t)/ω_d.
    let impulse: Vec<f64> = (1..=steps)
        .map(|k| {
            let t = k as f64 * dt;
            -amp * dt * (-zeta * w * t).exp() * (wd * t).sin() / wd
        })
        .collect();
    let s = sdof(1000.0, w, zeta);
    for scheme in SCHEMES {
        let reference = if scheme == Scheme::Cr { &impulse } else { &exact };
        let err = rel_err(&run(&s, scheme, dt, &ag), reference);
        assert!(err < tolerance(scheme), "{scheme:?}: {err}");
    }
}

#[test]
fn harmonic_response_from_rest_matches_closed_form() {
    // a_g = A sin Ωt held per step: the staircase is the continuous input delayed by Δt/2 to
    // O(Δt²), so compare with the closed form at t − Δt/2.
    let (w, zeta, big_w, amp, dt) = (2.0 * PI, 0.05_f64, 2.0 * PI * 0.7, 2.0, 1e-3);
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let xc = -amp / num_complex::Complex::new(w * w - big_w * big_w, 2.0 * zeta * w * big_w);
    let xp = |t: f64| (xc * num_complex::Complex::from_polar(1.0, big_w * t)).im;
    let vp = |t: f64| {
        (xc * num_complex::Complex::new(0.0, big_w) * num_complex::Complex::from_polar(1.0, big_w * t)).im
    };
    let c1 = -xp(0.0);
    let c2 = (zeta * w * c1 - vp(0.0)) / wd;
    let x = |t: f64| xp(t) + (-zeta * w * t).exp() * (c1 * (wd * t).cos() + c2 * (wd * t).sin());
    let steps = 5000;
    let ag: Vec<f64> = (0..steps).map(|k| amp * (big_w * f64::from(k) * dt).sin()).collect();
    let exact: Vec<f64> = (1..=steps).map(|k| x((f64::from(k) - 0.5) * dt)).collect();
    // CR kicks rather than holds (see the pulse test): no half-step delay.
    let exact_cr: Vec<f64> = (1..=steps).map(|k| x(f64::from(k) * dt)).collect();
    let s = sdof(500.0, w, zeta);
    for scheme in SCHEMES {
        let reference = if scheme == Scheme::Cr { &exact_cr } else { &exact };
        let err = rel_err(&run(&s, scheme, dt, &ag), reference);
        // The hold adds an O((ΩΔt)²) ≈ 2e-5 error on top of each scheme's own.
        assert!(err < tolerance(scheme) + 5e-5, "{scheme:?}: {err}");
    }
}

fn signal(t: f64) -> f64 {
    (-(t - 2.0).powi(2) / 0.5).exp() * ((7.0 * t).sin() + 0.5 * (2.0 * t).cos())
}

fn record(len: usize, dt: f64) -> Vec<f64> {
    (0..len).map(|i| signal(i as f64 * dt)).collect()
}

#[test]
fn cr_and_zoh_agree_on_the_15_dof_building() {
    // Both approximate the response to the continuous signal: CR fed a(t_k) (it kicks), ZOH
    // fed a(t_k + Δt/2) (its staircase then matches a(t) to O(Δt²)).
    let s = Structure::load("inter-story-isolated-14story").unwrap();
    let dt = 1e-3;
    let len = 8000;
    let roof = s.dof_count() - 1;
    let mut outs: Vec<Vec<f64>> = Vec::new();
    for (scheme, offset) in [(Scheme::Zoh, 0.5), (Scheme::Cr, 0.0)] {
        let cfg = IntegratorConfig { scheme, dt_s: dt, forces: vec![], elements: vec![] };
        let mut integ = cfg.build(&s).unwrap();
        let mut y = Vec::new();
        for i in 0..len {
            let a = signal((f64::from(i) + offset) * dt);
            integ.process(StepInput { ground_acceleration_m_per_s2: a, forces_n: &[] });
            y.push(integ.displacement_m()[roof] - integ.displacement_m()[8]);
        }
        outs.push(y);
    }
    // CR is second order: the dominant modes (0.3 and 1 Hz) have ωΔt ≤ 0.007, phase error
    // ~(ωΔt)²/12 per radian over ~50 rad: 3e-6; 1e-4 leaves room for the stiff upper modes.
    let e = nrmse(&outs[1], &outs[0]);
    assert!(e < 1e-4, "CR vs ZOH NRMSE {e}");
}

#[test]
fn viscous_sdof_in_time_and_frequency_agree() {
    let (m, w, zeta, dt) = (5000.0, 2.0 * PI * 0.8, 0.0, 2e-3);
    let s = sdof(m, w, zeta);
    let c = 2.0 * 0.1 * m * w;
    let visc = Element { link: 0, kind: ElementKind::Viscous { damping_n_s_per_m: c } };
    let ag = record(3000, dt);
    let model = FrequencyDomainModel::new(&s, &[visc]).unwrap();
    let freq = model.response(&ag, dt, &[Output::Displacement(0)], &Padding::default()).unwrap().remove(0);
    // The integrator holds each input over a step; feeding it the input at mid-step makes the
    // staircase match the band-limited signal to O((ωΔt)²).
    let mid: Vec<f64> = (0..ag.len()).map(|i| signal((i as f64 + 0.5) * dt)).collect();
    let cfg = IntegratorConfig { scheme: Scheme::Zoh, dt_s: dt, forces: vec![], elements: vec![visc] };
    let mut integ = cfg.build(&s).unwrap();
    // Frequency output at t_i is the state at t_i; integrator output after step i is at t_{i+1}.
    let mut time = vec![0.0];
    for &a in &mid[..mid.len() - 1] {
        integ.process(StepInput { ground_acceleration_m_per_s2: a, forces_n: &[] });
        time.push(integ.displacement_m()[0]);
    }
    let e = nrmse(&time, &freq);
    // (7 rad/s · 2 ms)²/24 ≈ 1e-5 from the hold; 1e-4 bound.
    assert!(e < 1e-4, "NRMSE {e}");
}

#[test]
fn cfb_in_time_with_the_allpass_tracks_cfb_in_frequency() {
    // CFB across the SDOF: frequency solver with K_CFB(ω) versus the rild-dsp all-pass on the
    // drift inside the ZOH integrator at 2 kHz. Not exact because (1) the digital all-pass is
    // the bilinear map of H_AP, exact in phase only at ω_f (warping ~(ωΔt)²/12 elsewhere),
    // and (2) the force computed from x_k is held over [t_k, t_{k+1}): a Δt/2 lag, phase
    // error ωΔt/2 ≈ 4e-4 rad at 0.25 Hz.
    let (m, w, eta, dt) = (5000.0, 2.0 * PI * 0.25, 0.4, 5e-4);
    let s = sdof(m, w, 0.0);
    let k = m * w * w;
    let len = 40_000;
    let ag = record(len, dt);
    let cfb = Element { link: 0, kind: ElementKind::Cfb { loss_factor: eta, filter_frequency_rad_s: w } };
    let model = FrequencyDomainModel::new(&s, &[cfb]).unwrap();
    let padding = Padding { factor: 2.0, decay_time_s: Some(60.0) };
    let freq = model.response(&ag, dt, &[Output::Displacement(0)], &padding).unwrap().remove(0);
    let cfg = IntegratorConfig {
        scheme: Scheme::Zoh,
        dt_s: dt,
        forces: vec![ForceInput::Link(0)],
        elements: vec![],
    };
    let mut integ = cfg.build(&s).unwrap();
    let mut ap = rild_dsp::AllPass::new(w, dt).unwrap();
    let mut time = vec![0.0];
    for &a in &ag[..len - 1] {
        let f = eta * k * ap.process(integ.displacement_m()[0]);
        integ.process(StepInput { ground_acceleration_m_per_s2: a, forces_n: &[f] });
        time.push(integ.displacement_m()[0]);
    }
    let e = nrmse(&time, &freq);
    assert!(e < 5e-3, "CFB time vs frequency NRMSE {e}");
}

#[test]
fn frequency_only_elements_are_refused_in_time() {
    let s = sdof(1.0, 1.0, 0.1);
    for kind in [
        ElementKind::Rild { loss_factor: 0.5 },
        ElementKind::Biot { loss_factor: 0.5, epsilon_rad_s: 1.0 },
        ElementKind::Makris { loss_factor: 0.5, epsilon_rad_s: 1.0 },
    ] {
        let cfg = IntegratorConfig {
            scheme: Scheme::Zoh,
            dt_s: 0.01,
            forces: vec![],
            elements: vec![Element { link: 0, kind }],
        };
        let e = cfg.build(&s).err().expect("must be refused").to_string();
        assert!(e.contains("frequency-domain"), "{e}");
    }
    let cfg = IntegratorConfig { scheme: Scheme::Zoh, dt_s: -1.0, forces: vec![], elements: vec![] };
    assert!(matches!(cfg.build(&s), Err(AnalysisError::Parameter { parameter: "dt_s", .. })));
    let cfg = IntegratorConfig {
        scheme: Scheme::Cr,
        dt_s: 0.01,
        forces: vec![ForceInput::Dof(4)],
        elements: vec![],
    };
    assert!(cfg.build(&s).is_err());
}

#[test]
fn stepped_accelerations_match_the_equation_of_motion() {
    // ZOH's one-pass step maps the previous state and the held input to the accelerations
    // (through Φ and Γ); the other schemes use the equation of motion. Either way they must
    // equal the equation of motion at the new state with the held input, to rounding: 1e-10
    // of the peak acceleration.
    let s = Structure::load("base-isolated-5story").unwrap();
    for scheme in SCHEMES {
        let cfg =
            IntegratorConfig { scheme, dt_s: 5e-4, forces: vec![ForceInput::Link(0)], elements: vec![] };
        let mut integ = cfg.build(&s).unwrap();
        let mut from_eom = vec![0.0; s.dof_count()];
        let mut stepped = vec![f64::NAN; s.dof_count()];
        let mut worst = 0.0_f64;
        let mut peak = 0.0_f64;
        for k in 0..4000 {
            let t = f64::from(k) * 5e-4;
            let ag = signal(t);
            let input = StepInput { ground_acceleration_m_per_s2: ag, forces_n: &[2e4 * (7.0 * t).sin()] };
            // Alternate plain and one-pass steps, so both must carry the same state forward.
            if k % 2 == 0 {
                integ.process(input);
                continue;
            }
            integ.process_with_acceleration(input, &mut stepped);
            integ.relative_acceleration_into(&mut from_eom);
            for (a, b) in stepped.iter().zip(&from_eom) {
                worst = worst.max((a - b).abs());
                peak = peak.max(b.abs());
            }
        }
        assert!(peak > 0.1, "{scheme:?}: the test must excite the structure (peak {peak})");
        assert!(worst <= 1e-10 * peak, "{scheme:?}: |Δa| {worst} vs peak {peak}");
        integ.reset();
        integ.relative_acceleration_into(&mut stepped);
        assert!(stepped.iter().all(|a| *a == 0.0), "{scheme:?} after reset: {stepped:?}");
    }
}
