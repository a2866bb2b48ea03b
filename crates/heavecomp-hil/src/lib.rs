//! heavecomp-hil: the hardware-in-the-loop plant for the real-time runtime (docs/runtime.md).
//! It links the simulator, so the runtime (heavecomp-rt, core only) does not.
//!
//! * [`plant`] — the simulator's plant at real time behind the runtime's plant I/O protocol;
//! * [`ship`] — the ship's heave for the HIL plant: MRU datagrams, the winch's motion, the scores.

pub mod plant;
pub mod ship;
