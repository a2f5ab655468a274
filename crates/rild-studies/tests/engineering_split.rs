//! The floor spectra fed apart from the rest of the engineering outputs (an actuator run feeds
//! them on a second thread, in blocks of their own) give the same outputs, bit for bit, as one
//! accumulator fed the whole histories at once.

use rild_structures::{Structure, WorkRule};
use rild_studies::engineering::{Accumulator, Block};

/// Each series' samples `r`.
fn slices(y: &[Vec<f64>], r: std::ops::Range<usize>) -> Vec<&[f64]> {
    y.iter().map(|c| &c[r.clone()]).collect()
}

#[test]
fn spectra_fed_apart_in_other_blocks_give_the_same_outputs() {
    let s = Structure::load("base-isolated-5story").unwrap();
    let n = s.dof_count();
    let (dt, len, every) = (0.0005, 20_011, 10);
    // Smooth, distinct histories per DOF (m, m/s, m/s²) and a force on link 0 (N).
    let wave = |i: usize, k: usize, w: f64| ((k as f64) * dt * w * (1.0 + 0.3 * i as f64)).sin() * 1e-2;
    let series =
        |w: f64| -> Vec<Vec<f64>> { (0..n).map(|i| (0..len).map(|k| wave(i, k, w)).collect()).collect() };
    let (x, v, a) = (series(2.0), series(3.0), series(40.0));
    let ground: Vec<f64> = (0..len).map(|k| wave(0, k, 7.0) * 100.0).collect();
    let force: Vec<f64> = (0..len).map(|k| wave(1, k, 5.0) * 1e5).collect();
    let block = |r: std::ops::Range<usize>, f: &mut dyn FnMut(&Block<'_>)| {
        let (dx, dv, da) = (slices(&x, r.clone()), slices(&v, r.clone()), slices(&a, r.clone()));
        f(&Block {
            ground: &ground[r.clone()],
            displacement: &dx,
            velocity: &dv,
            acceleration: &da,
            forces: &[&force[r]],
            coupling: &[],
        });
    };
    let new = || Accumulator::new(&s, &[0], WorkRule::Held, dt, 0.05, every).unwrap();

    let mut whole = new();
    block(0..len, &mut |b| whole.push(b));

    let mut split = new();
    let mut spectra = split.split_spectra();
    // The rest in blocks of 777 samples, the spectra in blocks of 1,024: neither a multiple of
    // the decimation.
    for start in (0..len).step_by(777) {
        block(start..(start + 777).min(len), &mut |b| split.push_without_spectra(b));
    }
    for start in (0..len).step_by(1024) {
        let end = (start + 1024).min(len);
        spectra.push(&slices(&a, start..end), end - start);
    }
    split.rejoin_spectra(spectra);

    let (whole, split) = (whole.finish(None), split.finish(None));
    assert!(whole.floor_spectra.psa_m_per_s2.iter().flatten().all(|p| *p > 0.0));
    assert_eq!(whole, split);
}
