//! # heavecomp-core
//!
//! The deployable part of heavecomp: the controllers of Woodacre (2015), "Model-predictive control of a
//! hydraulic active heave compensation system with heave prediction" (Dalhousie MASc thesis), and the
//! pieces they share. The same objects run in simulation (`heavecomp-sim`), in hardware-in-the-loop and
//! on the machine: only timing and I/O differ (thesis §5.4 and future-work item 4 ask for exactly this).
//!
//! * [`mpc`] — the thesis MPC (eq. 4.1) with set-point previewing on the model of eq. 4.14;
//! * [`qp`] — an exact dense QP solver (Goldfarb–Idnani dual active set) for the MPC's condensed QP;
//! * [`pid`] — the thesis PID (eq. 4.15, LabVIEW form);
//! * [`valve`] — the §4.3.1 valve corrections (non-linear gain, deadband, dither, signal clamp);
//! * [`best`] — the project's recommended controller, a recipe on the thesis MPC;
//! * [`preview`] — the set-point preview the controller sees (exact, held, or predicted);
//! * [`pipeline`] — [`pipeline::ControlLoop`]: measurement → controller → valve command, per sample;
//! * [`operator`] — the operator's pay-out command superposed on the compensation, previewed held.
//! * [`drum`] — a layered winch drum: the revolutions that pay out a length of line.
//! * [`modes`] — manual, AHC and constant tension, and the bumpless transfer between them.
//! * [`safety`] — the line guard: overload rendering, slack-wire detection, the drum's end limits.
//!
//! Rules: SI units inside (the thesis's motor revolutions and volts are kept where the thesis's
//! models are written in them, and every such field says so in its name); configuration is validated
//! once, at construction, with a [`ConfigError`] naming the field and its bound; `step` never
//! allocates, never panics and never returns an error — a bad outcome is a safe command plus a
//! [`signals::StepStatus`].
//!
//! The crate is `no_std` (with `alloc`) when built without the default `std` feature: all maths goes
//! through `libm`, which also makes results bit-identical across platforms.
#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

pub mod best;
pub mod drum;
pub mod error;
pub mod model;
pub mod modes;
pub mod mpc;
pub mod mru;
pub mod operator;
pub mod pid;
pub mod pipeline;
pub mod predict;
pub mod preview;
pub mod qp;
pub mod safety;
pub mod signals;
pub mod units;
pub mod valve;

pub use error::ConfigError;
