//! The hardware-in-the-loop plant: heavecomp-sim's identified or hydraulic plant run at real time
//! (1 ms steps on the wall clock) behind the plant I/O protocol, so the runtime can be tested as it
//! would run against a DAQ.
//!
//! Each millisecond: the newest valid command is taken (by sequence; a corrupted or stale one is
//! counted and ignored), the valve driver adds the dither as the offline runner does, the plant
//! steps, and every `feedback_every_ms` a feedback datagram goes out. With no valid command for
//! `command_timeout_s` the driver itself puts the valve to neutral (a second line of defence).
//!
//! A plant with a load cell (a payload on an elastic cable) sends its tension in each feedback
//! (protocol version 2). With a `[heave]` table the HIL plant is also the ship: it sends the MRU
//! datagrams, moves the winch with the heave (the payload feels its acceleration) and scores the
//! runtime against the true heave ([`crate::ship`]).
//!
//! Fault injection (for the runtime's tests): freeze the encoder over a window, lose the load
//! cell over a window, or restart the plant (fresh state, sequence from 0, the restart flag set
//! for 0.5 s).

use crate::ship::{HeaveConfig, HeaveSummary, ShipMotion};
use heavecomp_core::units::VALVE_NEUTRAL_V;
use heavecomp_core::valve::{ValveCorrection, ValveCorrectionConfig};
use heavecomp_rt::config::address;
use heavecomp_rt::protocol::{Command, Feedback, FEEDBACK_LEN};
use heavecomp_rt::runtime::RtError;
use heavecomp_sim::plant::{AnyPlant, Plant, PlantConfig};
use serde::{Deserialize, Serialize};
use std::net::UdpSocket;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Faults the HIL plant can inject.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HilFaults {
    /// Freeze the encoder output over [from, to] s.
    pub freeze_encoder_s: Option<[f64; 2]>,
    /// Restart the plant at this time [s].
    pub restart_at_s: Option<f64>,
    /// Send no valid tension over [from, to] s (a failed load cell).
    pub tension_lost_s: Option<[f64; 2]>,
}

/// HIL plant configuration (a TOML file, or the CLI's options).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HilConfig {
    /// The plant, as a scenario's `[plant]` table. Default: identified.
    pub plant: PlantConfig,
    /// The valve corrections whose dither the driver adds (a scenario's `[valve]`).
    pub valve: ValveCorrectionConfig,
    /// Address to bind for commands. Default 127.0.0.1:5602.
    pub bind: String,
    /// Where feedback goes. Default 127.0.0.1:5601.
    pub feedback_to: String,
    /// Feedback every this many milliseconds, ≥ 1. Default 1.
    pub feedback_every_ms: u32,
    /// The valve goes neutral after this long without a valid command [s], > 0. Default 0.2.
    pub command_timeout_s: f64,
    /// Stop after this long [s]. Default: until interrupted.
    pub duration_s: Option<f64>,
    /// Fault injection.
    pub faults: HilFaults,
    /// The ship's heave: MRU datagrams to the runtime and the winch's motion, until `duration_s`,
    /// else the end of the reference's scored span (a thesis case's 240 s) or its own length.
    /// Default none: the winch stands still and the motion comes from elsewhere (`replay`).
    pub heave: Option<HeaveConfig>,
}

impl Default for HilConfig {
    fn default() -> Self {
        Self {
            plant: PlantConfig::default(),
            valve: ValveCorrectionConfig::default(),
            bind: "127.0.0.1:5602".into(),
            feedback_to: "127.0.0.1:5601".into(),
            feedback_every_ms: 1,
            command_timeout_s: 0.2,
            duration_s: None,
            faults: HilFaults::default(),
            heave: None,
        }
    }
}

/// What the HIL plant saw.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct HilSummary {
    /// Plant steps.
    pub steps: u64,
    /// Valid commands taken.
    pub commands: u64,
    /// Commands rejected (bad datagrams) or stale (out of sequence).
    pub rejected: u64,
    /// Steps with the valve forced neutral for lack of commands.
    pub timed_out_steps: u64,
    /// Steps that woke more than 1 ms late.
    pub late_steps: u64,
    /// Final position [rev].
    pub position_rev: f64,
    /// With a `[heave]`: the datagrams sent and the runtime's scores against the true heave.
    pub heave: Option<HeaveSummary>,
}

/// Runs the HIL plant until `duration_s` or `stop`.
pub fn run(cfg: &HilConfig, stop: &AtomicBool) -> Result<HilSummary, RtError> {
    let (plant, valve, cfg, mut ship) = prepare(cfg)?;
    let sock = UdpSocket::bind(address("bind", &cfg.bind)?).map_err(|source| RtError::Io {
        what: format!("bind {}", cfg.bind),
        source,
    })?;
    sock.set_nonblocking(true).map_err(|source| RtError::Io {
        what: "bind".into(),
        source,
    })?;
    let io = Io {
        sock: &sock,
        to: address("feedback_to", &cfg.feedback_to)?,
        ship: ship.as_mut(),
    };
    match plant {
        AnyPlant::Identified(p) => Ok(hil_loop(&p, &valve, &cfg, io, stop)),
        AnyPlant::Hydraulic(p) => Ok(hil_loop(p.as_ref(), &valve, &cfg, io, stop)),
    }
}

/// Checks a configuration as [`run`] does at start-up, without binding its command socket.
pub fn check(cfg: &HilConfig) -> Result<(), RtError> {
    prepare(cfg).map(|_| ())
}

/// The plant, the valve driver, the configuration with the heave's duration filled in, and the
/// ship; or what is wrong with the configuration.
fn prepare(
    cfg: &HilConfig,
) -> Result<(AnyPlant, ValveCorrection, HilConfig, Option<ShipMotion>), RtError> {
    let plant = AnyPlant::new(&cfg.plant).map_err(|e| RtError::Control(e.to_string()))?;
    let valve = ValveCorrection::new(&cfg.valve).map_err(|e| RtError::Control(e.to_string()))?;
    let timeout_ok = cfg.command_timeout_s.is_finite() && cfg.command_timeout_s > 0.0;
    if cfg.feedback_every_ms == 0 || !timeout_ok {
        return Err(RtError::Control(
            "feedback_every_ms must be >= 1 and command_timeout_s > 0".into(),
        ));
    }
    address("bind", &cfg.bind)?;
    address("feedback_to", &cfg.feedback_to)?;
    let mut cfg = cfg.clone();
    let ship = match &cfg.heave {
        None => None,
        Some(h) => {
            let d = cfg
                .duration_s
                .or_else(|| h.reference.natural_score_window_s().map(|w| w.1))
                .or_else(|| h.reference.natural_duration_s())
                .ok_or_else(|| {
                    RtError::Control(format!(
                        "heave: a {} reference has no length of its own, so duration_s must be set",
                        h.reference.name()
                    ))
                })?;
            cfg.duration_s = Some(d);
            Some(ShipMotion::new(h, d)?)
        }
    };
    Ok((plant, valve, cfg, ship))
}

/// The HIL plant's sockets, and the ship if it is one.
struct Io<'a> {
    sock: &'a UdpSocket,
    to: std::net::SocketAddr,
    ship: Option<&'a mut ShipMotion>,
}

fn within(window: Option<[f64; 2]>, t: f64) -> bool {
    window.is_some_and(|[a, b]| t >= a && t <= b)
}

fn hil_loop<P: Plant>(
    plant: &P,
    valve: &ValveCorrection,
    cfg: &HilConfig,
    io: Io<'_>,
    stop: &AtomicBool,
) -> HilSummary {
    let Io { sock, to, mut ship } = io;
    let dt = 1e-3;
    let mut x = plant.initial_state();
    let mut s = HilSummary::default();
    let mut buf = [0u8; 256];
    let (mut cmd_v, mut cmd_at, mut last_seq) = (VALVE_NEUTRAL_V, f64::NEG_INFINITY, None::<u32>);
    let (mut seq, mut started_at) = (0u32, 0.0f64);
    let mut restarted = false;
    let mut frozen: Option<f64> = None;
    let n_max = cfg.duration_s.map(|d| (d / dt).round() as u64);
    let t0 = Instant::now();
    let mut i = 0u64;
    while !stop.load(Ordering::Relaxed) && n_max.is_none_or(|n| i < n) {
        let deadline = t0 + Duration::from_secs_f64(i as f64 * dt);
        let now = Instant::now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        } else if now - deadline > Duration::from_millis(1) {
            s.late_steps += 1;
        }
        let t = i as f64 * dt;
        if cfg
            .faults
            .restart_at_s
            .is_some_and(|r| !restarted && t >= r)
        {
            restarted = true;
            x = plant.initial_state();
            seq = 0;
            started_at = t;
            last_seq = None;
        }
        while let Ok(n) = sock.recv(&mut buf) {
            match Command::decode(&buf[..n]) {
                Ok(c) if last_seq.is_none_or(|l| c.seq > l || c.seq < l.saturating_sub(1000)) => {
                    cmd_v = c.valve_v;
                    cmd_at = t;
                    last_seq = Some(c.seq);
                    s.commands += 1;
                }
                _ => s.rejected += 1,
            }
        }
        let v = if t - cmd_at > cfg.command_timeout_s {
            s.timed_out_steps += 1;
            VALVE_NEUTRAL_V
        } else {
            cmd_v
        };
        if let Some(ship) = ship.as_deref_mut() {
            if let Some(j) = ship.due(t, dt) {
                ship.send(j);
                let p = plant.measured_position_rev(&x);
                ship.score(j, p, plant.payload_m(&x), plant.tension_n(&x));
            }
            plant.set_support_acceleration(&mut x, ship.acceleration_mps2(t));
        }
        plant.step(&mut x, valve.with_dither(v, t), dt);
        if i.is_multiple_of(cfg.feedback_every_ms as u64) {
            let measured = plant.measured_position_rev(&x);
            let in_freeze = within(cfg.faults.freeze_encoder_s, t);
            let tension = plant.tension_n(&x);
            let pos = match (in_freeze, frozen) {
                (true, Some(p)) => p,
                (true, None) => *frozen.insert(measured),
                (false, _) => {
                    frozen = None;
                    measured
                }
            };
            let mut dg = [0u8; FEEDBACK_LEN];
            Feedback {
                restarted: t - started_at < 0.5,
                seq,
                time_s: t,
                position_rev: pos,
                tension_n: (tension.is_finite() && !within(cfg.faults.tension_lost_s, t))
                    .then_some(tension),
            }
            .encode(&mut dg);
            let _ = sock.send_to(&dg, to);
            seq = seq.wrapping_add(1);
        }
        i += 1;
    }
    s.steps = i;
    s.position_rev = plant.position_rev(&x);
    s.heave = ship.map(|sh| sh.summary());
    s
}
