//! Classical fourth-order Runge–Kutta on `ż = Az + Bw` with `w` held over the step.

use super::accel;

/// The four stage derivatives and the stage state.
pub(super) struct Rk4 {
    k: [Vec<f64>; 4],
    tmp: Vec<f64>,
}

impl Rk4 {
    /// Scratch for `n` degrees of freedom (state length `2n`).
    pub(super) fn new(n: usize) -> Self {
        Self { k: std::array::from_fn(|_| vec![0.0; 2 * n]), tmp: vec![0.0; 2 * n] }
    }

    /// Advances the state `z` over one step of `h`, the equation of motion given by `mk`,
    /// `mc` and the held-input term `c`.
    pub(super) fn step(&mut self, mk: &[f64], mc: &[f64], c: &[f64], z: &mut [f64], h: f64) {
        let Self { k, tmp } = self;
        let n = c.len();
        let ns = 2 * n;
        let stages = [0.0, 0.5 * h, 0.5 * h, h];
        for s in 0..4 {
            if s == 0 {
                tmp.copy_from_slice(z);
            } else {
                for i in 0..ns {
                    tmp[i] = z[i] + stages[s] * k[s - 1][i];
                }
            }
            let (dx, dv) = k[s].split_at_mut(n);
            dx.copy_from_slice(&tmp[n..]);
            accel(mk, mc, c, tmp, dv);
        }
        for (i, zi) in z.iter_mut().enumerate() {
            *zi += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        }
    }
}
