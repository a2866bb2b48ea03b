//! The runtime's and the HIL plant's configurations from a scenario: the controller a simulation
//! runs — `best` with its model and tuned values, its valve corrections, its payload damping — on
//! the machine, and the plant and heave it ran on behind the plant protocol. The scenario is
//! resolved first ([`Scenario::resolve`]), so both run the values the simulation ran. Both speak
//! the authenticated plant protocol with the key in `key_file` (`heavecomp-rt keygen` makes one).

use crate::plant::HilConfig;
use crate::ship::HeaveConfig;
use heavecomp_core::pipeline::LoopConfig;
use heavecomp_core::preview::PreviewMode;
use heavecomp_rt::config::{MotionConfig, MotionFormat, PlantIoConfig, RtConfig};
use heavecomp_rt::runtime::RtError;
use heavecomp_sim::Scenario;
use std::path::Path;

/// The motion sensor a scenario's runtime reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensor {
    /// Message format.
    pub format: MotionFormat,
    /// Message rate [Hz], in [1, 1000] (the HIL ship sends at it).
    pub rate_hz: f64,
    /// Smooth the heave over this many samples; `None`: [`SMOOTHING_S`] of them.
    pub smoothing_samples: Option<usize>,
}

/// How long a fast sensor's heave is smoothed over when not said [s]: on the HIL rig 20 samples
/// of a 200 Hz TSS1 sensor did better than none or 40 (docs/runtime.md); at 20 Hz this is 2, i.e.
/// none to speak of.
pub const SMOOTHING_S: f64 = 0.1;

/// The samples of a sensor at `rate_hz` in [`SMOOTHING_S`], within the runtime's [1, 64].
pub fn smoothing_samples(rate_hz: f64) -> usize {
    ((SMOOTHING_S * rate_hz).round() as usize).clamp(1, heavecomp_core::mru::smoothing::MAX_SAMPLES)
}

fn check_rate(sensor: &Sensor) -> Result<(), RtError> {
    heavecomp_core::error::check_range(
        "mru_rate_hz",
        sensor.rate_hz,
        (1.0..=1000.0).contains(&sensor.rate_hz),
        "in [1, 1000] Hz",
    )
    .map_err(|e| RtError::Control(e.to_string()))
}

/// The runtime configuration that runs `scenario`'s controller (default addresses and
/// fail-safe; no telemetry; the plant protocol authenticated with `key_file`), for the scenario's
/// `duration_s` if it sets one (else until stopped). The preview must be one a runtime can have
/// (`hold` or a predictor).
pub fn rt_config(
    scenario: &Scenario,
    sensor: Sensor,
    key_file: &Path,
) -> Result<RtConfig, RtError> {
    let s = scenario
        .resolve()
        .map_err(|e| RtError::Control(e.to_string()))?;
    if s.preview == PreviewMode::Exact {
        return Err(RtError::Control(
            "preview: exact needs the future, which a runtime does not have: use hold or a predictor \
             (ar-adaptive is the project's best)"
                .into(),
        ));
    }
    check_rate(&sensor)?;
    let ts = s.controller.ts_s();
    let mut motion = MotionConfig::of_format(sensor.format);
    motion.max_rate_hz = sensor.rate_hz.max(motion.max_rate_hz);
    motion.smoothing_samples = sensor
        .smoothing_samples
        .unwrap_or_else(|| smoothing_samples(sensor.rate_hz));
    motion.latency_s = s.motion.latency_s;
    let cfg = RtConfig {
        rate_hz: 1.0 / ts,
        duration_s: scenario.duration_s,
        motion,
        plant: PlantIoConfig {
            key_file: Some(key_file.into()),
            ..Default::default()
        },
        control: LoopConfig {
            controller: s.controller.clone(),
            valve: s.valve.clone(),
            payload: s.payload,
        },
        preview: s.preview.clone(),
        failsafe: Default::default(),
        telemetry: Default::default(),
        operator: heavecomp_rt::config::OperatorConfig {
            limits: s.operator.as_ref().and_then(|o| o.limits),
        },
        modes: s.modes,
        safety: s.safety,
        drum: s.drum,
    };
    cfg.check()?;
    Ok(cfg)
}

/// The HIL plant configuration for `scenario`: its plant, the valve whose dither the driver adds,
/// and the ship sending its reference as `sensor` datagrams over its duration and scoring window,
/// the plant protocol authenticated with `key_file`, and the scenario's operator's command and mode
/// requests relayed in its feedback (the runtime takes them from there; its `[modes]` say how).
pub fn hil_config(
    scenario: &Scenario,
    sensor: Sensor,
    key_file: &Path,
) -> Result<HilConfig, RtError> {
    let s = scenario
        .resolve()
        .map_err(|e| RtError::Control(e.to_string()))?;
    Ok(HilConfig {
        plant: s.plant.clone(),
        valve: s.valve.clone(),
        duration_s: s.duration_s,
        heave: Some(HeaveConfig {
            reference: s.reference.clone(),
            send_to: MotionConfig::of_format(sensor.format).bind,
            format: sensor.format,
            rate_hz: sensor.rate_hz,
            score_from_s: s.score_from_s,
            score_to_s: s.score_to_s,
        }),
        key_file: Some(key_file.into()),
        operator: s.operator.clone(),
        mode_requests: s.mode_requests.clone(),
        seabed: s.seabed,
        ..Default::default()
    })
}
