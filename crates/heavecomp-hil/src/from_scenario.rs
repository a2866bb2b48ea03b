//! The runtime's and the HIL plant's configurations from a scenario: the controller a simulation
//! runs — `best` with its model and tuned values, its valve corrections, its payload damping — on
//! the machine, and the plant and heave it ran on behind the plant protocol. The scenario is
//! resolved first ([`Scenario::resolve`]), so both run the values the simulation ran.

use crate::plant::HilConfig;
use crate::ship::HeaveConfig;
use heavecomp_core::pipeline::LoopConfig;
use heavecomp_core::preview::PreviewMode;
use heavecomp_rt::config::{MotionConfig, MotionFormat, RtConfig};
use heavecomp_rt::runtime::RtError;
use heavecomp_sim::Scenario;

/// The motion sensor a scenario's runtime reads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sensor {
    /// Message format.
    pub format: MotionFormat,
    /// Message rate [Hz] (the HIL ship sends at it).
    pub rate_hz: f64,
}

/// The runtime configuration that runs `scenario`'s controller (default addresses and
/// fail-safe; no telemetry). The preview must be one a runtime can have (`hold` or a predictor).
pub fn rt_config(scenario: &Scenario, sensor: Sensor) -> Result<RtConfig, RtError> {
    let s = scenario
        .resolve()
        .map_err(|e| RtError::Control(e.to_string()))?;
    if s.preview == PreviewMode::Exact {
        return Err(RtError::Control(
            "preview: exact needs the future, which a runtime does not have: use hold or a predictor".into(),
        ));
    }
    let ts = s.controller.ts_s();
    let mut motion = MotionConfig::of_format(sensor.format);
    motion.max_rate_hz = sensor.rate_hz.max(1.0 / ts);
    motion.smoothing_samples = s.motion.smoothing_samples;
    motion.latency_s = s.motion.latency_s;
    let cfg = RtConfig {
        rate_hz: 1.0 / ts,
        duration_s: s.duration_s,
        motion,
        plant: Default::default(),
        control: LoopConfig {
            controller: s.controller.clone(),
            valve: s.valve.clone(),
            payload: s.payload,
        },
        preview: s.preview.clone(),
        failsafe: Default::default(),
        telemetry: Default::default(),
    };
    cfg.check()?;
    Ok(cfg)
}

/// The HIL plant configuration for `scenario`: its plant, the valve whose dither the driver adds,
/// and the ship sending its reference as `sensor` datagrams over its duration and scoring window.
pub fn hil_config(scenario: &Scenario, sensor: Sensor) -> Result<HilConfig, RtError> {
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
        ..Default::default()
    })
}
