//! Offline signal analysis (feature `std`): these allocate and run on whole records.
//!
//! All work in `f64`. Where a caller may run the same analysis in a loop, a plan type
//! (`HilbertPlan`, `Convolver`, `MorletCwt`) allocates once and its `*_into` methods reuse it.

pub mod convolve;
pub mod cwt;
pub mod delay;
pub mod fft;
pub mod filtfilt;
pub mod hilbert;
pub mod mean_period;
pub mod pool;
pub mod spectrum;
pub mod welch;

pub use convolve::{Convolver, fft_convolve};
pub use cwt::{MorletCwt, Scalogram};
pub use delay::{
    DelayEstimate, FrequencyEvaluation, cross_correlation_delay, cross_correlation_delay_between,
    frequency_evaluation_index,
};
pub use fft::{ComplexToReal, Fft, FftPlans, RealFftPlans, RealToComplex};
pub use filtfilt::{filter_sections, filtfilt, filtfilt_with_padding};
pub use hilbert::{HilbertPlan, analytic_signal, hilbert, preceded_displacement};
pub use mean_period::mean_period_s;
pub use spectrum::{
    ResponseSpectrum, SdofResponse, SpectrumAccumulator, log_periods, response_spectrum, sdof_response,
};
pub use welch::{Psd, TransferEstimate, welch_h1, welch_psd};

use rustfft::num_complex::Complex;

/// `n` complex zeros.
fn zeros(n: usize) -> Vec<Complex<f64>> {
    vec![Complex::new(0.0, 0.0); n]
}
