//! Sea states and vessel motion: wave spectra ([`spectrum`]), the vessel's response ([`rao`]) and
//! seeded random-phase synthesis of the winch's vertical motion ([`synth`]).

pub mod rao;
pub mod spectrum;
pub mod synth;

pub use rao::RaoConfig;
pub use spectrum::{Gamma, Spectrum};
pub use synth::SeaState;

/// Standard gravity [m/s²].
pub const G: f64 = 9.80665;
