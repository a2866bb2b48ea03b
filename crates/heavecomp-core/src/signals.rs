//! What flows through a control step: the observation in, the command and a status out.

/// One controller sample's input.
///
/// `reference_rev` is the set-point now and over the preview horizon (thesis §4.1, "set-point
/// previewing"): `reference_rev[0]` = r(k), `reference_rev[i]` = r(k + i) for the controller sample
/// time. A slice shorter than a controller needs is extended by holding its last value, so a
/// controller without preview can be given just `[r(k)]`.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// Measured motor position [rev] (the encoder, thesis §3.3).
    pub position_rev: f64,
    /// Set-point now and over the preview horizon [rev]; at least one value.
    pub reference_rev: &'a [f64],
}

impl Observation<'_> {
    /// r(k + i), holding the last available value beyond the end of the preview.
    /// Returns NaN for an empty slice (which a controller reports as an invalid reference).
    #[inline]
    pub fn reference_at(&self, i: usize) -> f64 {
        match self.reference_rev.len() {
            0 => f64::NAN,
            n => self.reference_rev[i.min(n - 1)],
        }
    }
}

/// The outcome of one control step. The command that comes with it is always safe to apply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[repr(u8)]
pub enum StepStatus {
    /// Nominal: the optimum (MPC) or the control law (PID) was applied, no limit active.
    #[default]
    Ok = 0,
    /// Nominal, with at least one input, rate or output constraint (or the PID integral clamp) active.
    Constrained = 1,
    /// The position measurement was NaN or infinite: neutral command (0 model volts), state kept.
    InvalidMeasurement = 2,
    /// The reference preview was empty, NaN or infinite: neutral command, state kept.
    InvalidReference = 3,
    /// The QP was infeasible (contradictory position bounds) or hit its iteration limit; the
    /// command is the input-bound-only solution instead.
    SolverFallback = 4,
    /// The loop did not run: the winch was held (an emergency stop), the valve neutral.
    Held = 5,
}

impl StepStatus {
    /// Every status, by code.
    pub const ALL: [StepStatus; 6] = [
        StepStatus::Ok,
        StepStatus::Constrained,
        StepStatus::InvalidMeasurement,
        StepStatus::InvalidReference,
        StepStatus::SolverFallback,
        StepStatus::Held,
    ];

    /// A stable name (`ok`, `constrained`, `invalid_measurement`, ...).
    pub fn name(self) -> &'static str {
        match self {
            StepStatus::Ok => "ok",
            StepStatus::Constrained => "constrained",
            StepStatus::InvalidMeasurement => "invalid_measurement",
            StepStatus::InvalidReference => "invalid_reference",
            StepStatus::SolverFallback => "solver_fallback",
            StepStatus::Held => "held",
        }
    }

    /// Stable integer code, for traces and telemetry.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// Whether the step ran nominally (possibly with active constraints).
    pub fn is_nominal(self) -> bool {
        matches!(self, StepStatus::Ok | StepStatus::Constrained)
    }
}
