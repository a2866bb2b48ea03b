//! # heavecomp-sim
//!
//! The simulator side of heavecomp: plants of the thesis testbed, references, the fixed-step
//! closed-loop runner, traces and metrics. A run is a pure function of its [`Scenario`]: parameters
//! are immutable, plant state is explicit, nothing depends on the wall clock except the measured
//! solve times.
//!
//! * [`plant`] — the identified plant of thesis ch. 3 ([`plant::identified`]);
//! * [`reference`] — sine, step, heave records (through the drum), open-loop voltage ramps;
//! * [`scenario`] — the serde description of one run;
//! * [`runner`] — fixed-step plant integration with the controller at its sample time (ZOH);
//! * [`sensor`] — the motion sensor the controller reads: resolution, rate, smoothing;
//! * [`winch`] — the heaving winch's acceleration, as a payload on the cable feels it;
//! * [`trace`], [`metrics`] — columnar output and the thesis's error statistics.

pub mod cases;
pub mod error;
pub mod estop;
pub mod metrics;
pub mod operator;
pub mod plant;
pub mod prediction;
pub mod reference;
pub mod runner;
pub mod scenario;
pub mod sea;
pub mod seabed;
pub mod sensor;
pub mod trace;
pub mod winch;

pub use error::SimError;
pub use runner::{run, RunResult};
pub use scenario::Scenario;
