//! heavecomp-rt: the real-time controller runtime (docs/runtime.md).
//!
//! * [`runtime`] — the fixed-rate loop: motion datagrams in, `ControlLoop`, valve command out;
//! * [`failsafe`] — the hold/resume state machine;
//! * [`protocol`] — the plant I/O datagrams a user bridges to their DAQ or PLC;
//! * [`motion`] — motion datagrams through the core's MRU parsers;
//! * [`hil`] — the simulator's plant at real time behind the protocol;
//! * [`ship`] — the ship's heave for the HIL plant: MRU datagrams, the winch's motion, the scores;
//! * [`replay`] — a heave record or a motion log sent as MRU datagrams at real time;
//! * [`config`] — the TOML configuration, checked at start-up;
//! * [`stats`] — running statistics for the summaries.

pub mod config;
pub mod failsafe;
pub mod hil;
pub mod motion;
pub mod protocol;
pub mod replay;
pub mod runtime;
pub mod ship;
pub mod stats;
