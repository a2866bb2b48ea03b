//! heavecomp-rt: the real-time controller runtime (docs/runtime.md). It links heavecomp-core only;
//! the hardware-in-the-loop plant, which needs the simulator, is heavecomp-hil.
//!
//! * [`runtime`] — the fixed-rate loop: motion datagrams in, `ControlLoop`, valve command out;
//! * [`failsafe`] — the hold/resume state machine;
//! * [`io`] — the clock and the datagram streams: sockets, or a simulated world;
//! * [`auth`] — the authenticated plant protocol (HMAC-SHA256, plant epochs);
//! * [`protocol`] — the plant I/O datagrams a user bridges to their DAQ or PLC;
//! * [`motion`] — motion datagrams through the core's MRU parsers;
//! * [`replay`] — a heave record or a motion log sent as MRU datagrams at real time;
//! * [`config`] — the TOML configuration, checked at start-up;
//! * [`stats`] — running statistics for the summaries.

pub mod auth;
pub mod config;
pub mod failsafe;
pub mod io;
pub mod motion;
pub mod protocol;
pub mod replay;
pub mod runtime;
pub mod stats;
