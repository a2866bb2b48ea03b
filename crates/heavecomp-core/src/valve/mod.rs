//! The valve-signal corrections of thesis §4.3.1 (Fig. 4.4), shared by every controller:
//!
//! ```text
//! controller output u [model V] → non-linear gain correction → deadband correction → clamp → valve [V]
//!                                                    (+ dither at the valve signal rate, then clamp)
//! ```
//!
//! * [`table`] — monotone piecewise-linear tables (the 1-D lookups);
//! * [`curve`] — the testbed's identified static velocity curve (Figs. 3.13 and 4.5);
//! * [`correction`] — gain and deadband correction and the 3–9 V clamp;
//! * [`dither`] — the 50 Hz, 0.3 V peak dither of §3.4.

pub mod correction;
pub mod curve;
pub mod dither;
pub mod table;

pub use correction::{DeadbandCorrection, ValveCorrection, ValveCorrectionConfig};
pub use dither::Dither;
pub use table::Table;
