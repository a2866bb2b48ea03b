//! heavecomp-hil: the hardware-in-the-loop plant for the real-time runtime (docs/runtime.md).
//! It links the simulator, so the runtime (heavecomp-rt, core only) does not.
//!
//! * [`from_scenario`] — the runtime's and the plant's configurations from a scenario;
//! * [`plant`] — the simulator's plant at real time behind the runtime's plant I/O protocol;
//! * [`ship`] — the ship's heave for the HIL plant: MRU datagrams, the winch's motion, the scores;
//! * [`sim`] — the runtime and the plant in lockstep, in simulated time (repeatable tests).

pub mod from_scenario;
pub mod plant;
pub mod ship;
pub mod sim;
