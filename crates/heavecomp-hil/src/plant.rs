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
use heavecomp_core::operator::CommandedLine;
use heavecomp_core::units::M_PER_REV;
use heavecomp_core::units::VALVE_NEUTRAL_V;
use heavecomp_core::valve::{ValveCorrection, ValveCorrectionConfig};
use heavecomp_rt::auth::{self, Key, FEEDBACK_V4_LEN};
use heavecomp_rt::config::address;
use heavecomp_rt::protocol::{Command, Feedback, FEEDBACK_LEN};
use heavecomp_rt::runtime::{sender, RtError};
use heavecomp_sim::plant::hydraulic::HydraulicPlant;
use heavecomp_sim::plant::identified::IdentifiedPlant;
use heavecomp_sim::plant::{AnyPlant, Plant, PlantConfig};
use heavecomp_sim::seabed::PayloadState;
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
    /// Press the emergency stop over [from, to] s: the feedback says so (authenticated protocol)
    /// and the valve driver holds neutral itself, as a PLC's e-stop does.
    pub emergency_stop_s: Option<[f64; 2]>,
    /// The first feedback sequence number (to test the 32-bit wrap: `4294967295 - 2500` wraps
    /// 2.5 s in). Default 0.
    pub first_seq: u32,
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
    /// The pre-shared key file of the authenticated plant protocol (the runtime's
    /// `plant.key_file`): feedback version 3, and only authenticated commands of the current
    /// epoch are taken. A relative path is taken from the configuration file's directory.
    /// Required, unless `insecure_v1`.
    pub key_file: Option<std::path::PathBuf>,
    /// Speak the unauthenticated, CRC-checked versions instead (the runtime's
    /// `plant.insecure_v1`). Default false.
    pub insecure_v1: bool,
    /// The plant's first epoch (raised by one at each restart), the authenticated protocol's; a
    /// real plant takes its boot count or start time. Default 1.
    pub epoch: u32,
    /// The operator's joystick, relayed in every feedback (version 4: the authenticated protocol
    /// only): a scenario's `operator` ([`heavecomp_sim::operator::OperatorCommand`]). The ship's
    /// scores are then about the commanded line. Default none.
    pub operator: Option<heavecomp_sim::operator::OperatorCommand>,
    /// The operator's mode selector, relayed in every feedback (authenticated protocol): from each
    /// `[time_s, mode]` on the plant asks for that mode (a scenario's `mode_requests`). Default
    /// none.
    pub mode_requests: Vec<(f64, heavecomp_core::modes::Mode)>,
    /// The seabed under the payload on a cable (a scenario's `seabed`): the plant reports the
    /// payload's touchdown and the seabed holds it from then on. Default none.
    pub seabed: Option<heavecomp_sim::seabed::Seabed>,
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
            key_file: None,
            insecure_v1: false,
            epoch: 1,
            operator: None,
            mode_requests: Vec::new(),
            seabed: None,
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
    /// Commands that asked for the brake (the runtime holding for an emergency stop).
    pub brake_commands: u64,
    /// Steps that woke more than 1 ms late.
    pub late_steps: u64,
    /// Final position [rev].
    pub position_rev: f64,
    /// With a `[heave]`: the datagrams sent and the runtime's scores against the true heave.
    pub heave: Option<HeaveSummary>,
    /// With a `seabed`: the payload's first contact with it.
    pub touchdown: Option<heavecomp_sim::seabed::Touchdown>,
}

/// Runs the HIL plant at real time (1 ms steps on the wall clock) on its sockets until
/// `duration_s` or `stop`.
pub fn run(cfg: &HilConfig, stop: &AtomicBool) -> Result<HilSummary, RtError> {
    let mut world = AnyWorld::new(cfg)?;
    let cfg = world.config().clone();
    let io = |what: String| move |source| RtError::Io { what, source };
    let sock =
        UdpSocket::bind(address("bind", &cfg.bind)?).map_err(io(format!("bind {}", cfg.bind)))?;
    sock.set_nonblocking(true).map_err(io("bind".into()))?;
    let feedback_to = address("feedback_to", &cfg.feedback_to)?;
    let mru = match &cfg.heave {
        Some(h) => {
            let to = address("heave.send_to", &h.send_to)?;
            Some((sender(to, "heave socket")?, to))
        }
        None => None,
    };
    let t0 = Instant::now();
    while !stop.load(Ordering::Relaxed) && !world.finished() {
        let deadline = t0 + Duration::from_secs_f64(world.time_s());
        let now = Instant::now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        } else if now - deadline > Duration::from_millis(1) {
            world.count_late();
        }
        world.step(&mut |buf| sock.recv(buf).ok(), &mut |wire, dg| match wire {
            Wire::Feedback => drop(sock.send_to(dg, feedback_to)),
            Wire::Motion => {
                if let Some((s, to)) = &mru {
                    drop(s.send_to(dg, to));
                }
            }
        });
    }
    Ok(world.summary())
}

impl HilConfig {
    /// Reads a TOML file; a relative `key_file` is taken from the file's directory.
    pub fn load(path: &std::path::Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut cfg = toml::from_str::<HilConfig>(&text).map_err(|e| {
            let msg = heavecomp_core::error::with_suggestion(&e.to_string());
            format!("{}: {msg}", path.display())
        })?;
        cfg.key_file = cfg.key_file.map(|k| heavecomp_rt::config::beside(path, k));
        Ok(cfg)
    }
}

/// Checks a configuration as [`run`] does at start-up, without binding its command socket.
pub fn check(cfg: &HilConfig) -> Result<(), RtError> {
    prepare(cfg).map(|_| ())
}

/// The plant, the valve driver, the configuration with the heave's duration filled in, and the
/// ship; or what is wrong with the configuration.
#[allow(clippy::type_complexity)]
fn prepare(
    cfg: &HilConfig,
) -> Result<
    (
        AnyPlant,
        ValveCorrection,
        HilConfig,
        Option<ShipMotion>,
        Option<Key>,
    ),
    RtError,
> {
    heavecomp_rt::config::check_link(
        "hil",
        cfg.key_file.as_deref(),
        cfg.insecure_v1,
        "heavecomp-rt keygen --out plant.key",
    )
    .map_err(|e| RtError::Control(e.to_string()))?;
    if let Some(o) = &cfg.operator {
        o.validate().map_err(|e| RtError::Control(e.to_string()))?;
        if cfg.key_file.is_none() {
            return Err(RtError::Control(
                "operator: the operator's command travels in the authenticated feedback (version \
                 4): give key_file"
                    .into(),
            ));
        }
    }
    if let Some(bed) = &cfg.seabed {
        bed.validate()
            .map_err(|e| RtError::Control(e.to_string()))?;
        if !cfg.plant.has_payload() {
            return Err(RtError::Control(
                "seabed: a seabed needs a payload on an elastic cable (the hydraulic plant with \
                 load.kind = cable)"
                    .into(),
            ));
        }
    }
    if !cfg.mode_requests.is_empty() && cfg.key_file.is_none() {
        return Err(RtError::Control(
            "mode_requests: a mode request travels in the authenticated feedback: give key_file"
                .into(),
        ));
    }
    let key = cfg
        .key_file
        .as_deref()
        .map(|p| Key::load(p).map_err(|e| RtError::Control(format!("key_file: {e}"))))
        .transpose()?;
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
    Ok((plant, valve, cfg, ship, key))
}

/// Which way a datagram the HIL plant makes goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wire {
    /// Plant feedback, to the runtime's `plant.bind`.
    Feedback,
    /// An MRU datagram of the ship, to the runtime's `motion.bind`.
    Motion,
}

fn within(window: Option<[f64; 2]>, t: f64) -> bool {
    window.is_some_and(|[a, b]| t >= a && t <= b)
}

/// The HIL plant between its 1 ms steps — plant state, valve driver, faults, ship — whatever
/// carries its datagrams: sockets at real time ([`run`]) or a simulated world in lockstep with
/// the runtime ([`crate::sim::SimRig`]).
pub struct HilWorld<P: Plant> {
    plant: P,
    x: P::State,
    valve: ValveCorrection,
    cfg: HilConfig,
    ship: Option<ShipMotion>,
    summary: HilSummary,
    cmd_v: f64,
    cmd_at: f64,
    last_seq: Option<u32>,
    seq: u32,
    started_at: f64,
    restarted: bool,
    frozen: Option<f64>,
    i: u64,
    n_max: Option<u64>,
    feedback: [u8; FEEDBACK_V4_LEN],
    key: Option<Key>,
    epoch: u32,
    /// The line the operator has commanded so far, within its limits ([`HilConfig::operator`]):
    /// what the ship scores the drum about.
    line: CommandedLine,
    /// The payload in the earth's frame at the last step (with a seabed, until it touches down).
    payload_before: Option<PayloadState>,
}

impl<P: Plant> HilWorld<P> {
    /// The plant step [s].
    pub const DT_S: f64 = 1e-3;

    fn new(
        plant: P,
        valve: ValveCorrection,
        cfg: HilConfig,
        ship: Option<ShipMotion>,
        key: Option<Key>,
    ) -> Self {
        let x = plant.initial_state();
        let n_max = cfg.duration_s.map(|d| (d / Self::DT_S).round() as u64);
        let first_seq = cfg.faults.first_seq;
        let first_epoch = cfg.epoch;
        let cfg_line = cfg
            .operator
            .as_ref()
            .map_or_else(CommandedLine::default, |o| o.line());
        Self {
            plant,
            x,
            valve,
            cfg,
            ship,
            summary: HilSummary::default(),
            cmd_v: VALVE_NEUTRAL_V,
            cmd_at: f64::NEG_INFINITY,
            last_seq: None,
            seq: first_seq,
            started_at: 0.0,
            restarted: false,
            frozen: None,
            i: 0,
            n_max,
            feedback: [0u8; FEEDBACK_V4_LEN],
            key,
            epoch: first_epoch,
            line: cfg_line,
            payload_before: None,
        }
    }

    /// The start of the next step [s].
    pub fn time_s(&self) -> f64 {
        self.i as f64 * Self::DT_S
    }

    /// Sends the ship's MRU datagram due at the next step's start, if any, now (the simulated
    /// world does so before the runtime reads at that instant, as a sensor's message is there
    /// when the controller samples).
    pub fn emit_motion(&mut self, send: &mut dyn FnMut(Wire, &[u8])) {
        let t = self.time_s();
        if let Some(ship) = self.ship.as_mut() {
            if let Some(j) = ship.due(t, Self::DT_S) {
                send(Wire::Motion, ship.datagram(j));
                // scored about the operator's commanded line, as offline
                let line_rev = self.line.line_rev();
                let p = self.plant.measured_position_rev(&self.x) - line_rev;
                ship.score(
                    j,
                    p,
                    self.plant.payload_m(&self.x) + line_rev * M_PER_REV,
                    self.plant.tension_n(&self.x),
                );
            }
        }
    }

    /// One 1 ms step: the newest valid command (`recv` gives the waiting ones), the ship's
    /// datagram, the plant, and every `feedback_every_ms` a feedback datagram (`send`).
    pub fn step(
        &mut self,
        recv: &mut dyn FnMut(&mut [u8]) -> Option<usize>,
        send: &mut dyn FnMut(Wire, &[u8]),
    ) {
        let t = self.time_s();
        let faults = self.cfg.faults.clone();
        if faults
            .restart_at_s
            .is_some_and(|r| !self.restarted && t >= r)
        {
            self.restarted = true;
            self.x = self.plant.initial_state();
            self.seq = 0;
            self.epoch = self.epoch.wrapping_add(1);
            self.started_at = t;
            self.last_seq = None;
        }
        let mut buf = [0u8; 256];
        while let Some(n) = recv(&mut buf) {
            let decoded = match &self.key {
                // an authenticated command counts only for this epoch of the plant
                Some(k) => auth::decode_command(&buf[..n.min(buf.len())], k)
                    .ok()
                    .filter(|&(_, e)| e == self.epoch)
                    .map(|(c, _)| c)
                    .ok_or(()),
                None => Command::decode(&buf[..n.min(buf.len())]).map_err(|_| ()),
            };
            match decoded {
                Ok(c)
                    if self
                        .last_seq
                        .is_none_or(|l| c.seq > l || c.seq < l.saturating_sub(1000)) =>
                {
                    self.cmd_v = c.valve_v;
                    self.cmd_at = t;
                    self.last_seq = Some(c.seq);
                    self.summary.commands += 1;
                    self.summary.brake_commands += u64::from(c.brake);
                }
                _ => self.summary.rejected += 1,
            }
        }
        let v = if within(faults.emergency_stop_s, t) {
            VALVE_NEUTRAL_V
        } else if t - self.cmd_at > self.cfg.command_timeout_s {
            self.summary.timed_out_steps += 1;
            VALVE_NEUTRAL_V
        } else {
            self.cmd_v
        };
        self.emit_motion(send);
        if let Some(ship) = self.ship.as_ref() {
            let support = ship.support(t);
            self.plant.set_support(&mut self.x, support);
            if let (Some(bed), None) = (&self.cfg.seabed, self.summary.touchdown) {
                let now = PayloadState {
                    time_s: t,
                    height_m: support.height_m + self.plant.payload_m(&self.x),
                    velocity_mps: support.velocity_mps + self.plant.payload_velocity_mps(&self.x),
                };
                self.summary.touchdown = self.payload_before.and_then(|b| bed.touchdown(&b, &now));
                self.payload_before = Some(now);
            }
        }
        self.plant
            .step(&mut self.x, self.valve.with_dither(v, t), Self::DT_S);
        if let Some(o) = &self.cfg.operator {
            self.line.command(o.speed_mps(t) / M_PER_REV);
            self.line.advance(Self::DT_S);
        }
        if self.i.is_multiple_of(self.cfg.feedback_every_ms as u64) {
            let measured = self.plant.measured_position_rev(&self.x);
            let tension = self.plant.tension_n(&self.x);
            let pos = match (within(faults.freeze_encoder_s, t), self.frozen) {
                (true, Some(p)) => p,
                (true, None) => *self.frozen.insert(measured),
                (false, _) => {
                    self.frozen = None;
                    measured
                }
            };
            let fb = Feedback {
                restarted: t - self.started_at < 0.5,
                seq: self.seq,
                time_s: t,
                position_rev: pos,
                tension_n: (tension.is_finite() && !within(faults.tension_lost_s, t))
                    .then_some(tension),
                operator_mps: self.cfg.operator.as_ref().map(|o| o.speed_mps(t)),
                emergency_stop: within(faults.emergency_stop_s, t),
                mode_request: self
                    .cfg
                    .mode_requests
                    .iter()
                    .take_while(|(at, _)| *at <= t)
                    .last()
                    .map(|&(_, m)| m),
            };
            match &self.key {
                Some(k) => {
                    let n = auth::encode_feedback(&fb, self.epoch, k, &mut self.feedback);
                    send(Wire::Feedback, &self.feedback[..n]);
                }
                None => {
                    let v2: &mut [u8; FEEDBACK_LEN] = (&mut self.feedback[..FEEDBACK_LEN])
                        .try_into()
                        .unwrap_or_else(|_| unreachable!("the buffer holds a version 2 datagram"));
                    fb.encode(v2);
                    send(Wire::Feedback, &self.feedback[..FEEDBACK_LEN]);
                }
            }
            self.seq = self.seq.wrapping_add(1);
        }
        self.i += 1;
    }

    /// Whether `duration_s` is over.
    pub fn finished(&self) -> bool {
        self.n_max.is_some_and(|n| self.i >= n)
    }

    /// What the plant saw so far.
    pub fn summary(&self) -> HilSummary {
        HilSummary {
            steps: self.i,
            position_rev: self.plant.position_rev(&self.x),
            heave: self.ship.as_ref().map(|sh| sh.summary()),
            ..self.summary.clone()
        }
    }
}

/// A [`HilWorld`] of either plant.
#[allow(clippy::large_enum_variant)] // one per rig
pub enum AnyWorld {
    /// The identified plant (thesis ch. 3).
    Identified(HilWorld<IdentifiedPlant>),
    /// The hydraulic plant (thesis ch. 5).
    Hydraulic(HilWorld<HydraulicPlant>),
}

macro_rules! each {
    ($self:ident, $w:ident => $e:expr) => {
        match $self {
            AnyWorld::Identified($w) => $e,
            AnyWorld::Hydraulic($w) => $e,
        }
    };
}

impl AnyWorld {
    /// The world of a checked configuration (the heave's duration filled in).
    pub fn new(cfg: &HilConfig) -> Result<Self, RtError> {
        let (plant, valve, cfg, ship, key) = prepare(cfg)?;
        Ok(match plant {
            AnyPlant::Identified(p) => {
                AnyWorld::Identified(HilWorld::new(p, valve, cfg, ship, key))
            }
            AnyPlant::Hydraulic(p) => {
                let p = p.on_seabed(cfg.seabed);
                AnyWorld::Hydraulic(HilWorld::new(p, valve, cfg, ship, key))
            }
        })
    }

    /// The configuration, its heave's duration filled in.
    pub fn config(&self) -> &HilConfig {
        each!(self, w => &w.cfg)
    }

    /// [`HilWorld::time_s`].
    pub fn time_s(&self) -> f64 {
        each!(self, w => w.time_s())
    }

    /// [`HilWorld::step`].
    pub fn step(
        &mut self,
        recv: &mut dyn FnMut(&mut [u8]) -> Option<usize>,
        send: &mut dyn FnMut(Wire, &[u8]),
    ) {
        each!(self, w => w.step(recv, send))
    }

    /// [`HilWorld::emit_motion`].
    pub fn emit_motion(&mut self, send: &mut dyn FnMut(Wire, &[u8])) {
        each!(self, w => w.emit_motion(send))
    }

    /// [`HilWorld::finished`].
    pub fn finished(&self) -> bool {
        each!(self, w => w.finished())
    }

    /// [`HilWorld::summary`].
    pub fn summary(&self) -> HilSummary {
        each!(self, w => w.summary())
    }

    /// Counts a step that woke more than 1 ms late (real time only).
    pub fn count_late(&mut self) {
        each!(self, w => w.summary.late_steps += 1)
    }
}
