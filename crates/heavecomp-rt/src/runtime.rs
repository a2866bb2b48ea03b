//! The real-time loop: the offline simulator's `ControlLoop` and `Previewer`, unchanged, at a fixed
//! rate against a motion sensor and a plant over UDP, behind the fail-safe state machine.
//!
//! Each period k (deadline t₀ + k·T, drift-free: a late period does not shift the next):
//!
//! ```text
//! wake ≥ deadline_k ─ drain motion datagrams ─ drain plant feedback ─ fail-safe update
//!   Run:  r(k) = heave / (π·0.4064 m) ─ preview ─ ControlLoop::step_with_tension ─ valve signal
//!   Hold: neutral (or ramp)                                           ─ send command ─ telemetry line
//! ```
//!
//! A predicted preview is shifted ahead by `motion.latency_s`, a fraction of a period included
//! ([`Previewer::window_ahead`] interpolates between the predicted samples). With
//! `motion.smoothing_samples` > 1 each sample's heave is the least-squares line through the
//! sensor's last samples, at the newest ([`LineFit`]), restarted after a break in the stream.
//!
//! The heave predictor is fed every period the motion stream is intact, in Hold as in Run, and is
//! reset on resuming only if the stream broke (silent or flagged) meanwhile: a hold for a plant
//! fault or an overrun does not cost the predictor its warm-up (120 s for `ar-adaptive`).
//!
//! With `control.payload` (a payload on an elastic cable) the loop damps the payload's bounce from
//! the tension in the plant's feedback. Without a valid tension (a version-1 plant, a failed load
//! cell) it tracks the drum's set-point undamped, as the thesis's controller does; each switch is a
//! `damping` telemetry line with its reason, and the periods without are counted.
//!
//! Sockets are non-blocking and bound only to the configured addresses, and each reads only its
//! pinned sender (`motion.peer`, `plant.peer`): any other datagram is counted as `foreign` and
//! never touches state. Every datagram is read into a fixed buffer (no allocation driven by input
//! size) and validated — a heave also against physics ([`Plausibility`]), a feedback's sequence by
//! serial-number arithmetic ([`Sequence`]: the 32-bit wrap is an ordinary step, a replay or a
//! far-ahead forgery is refused without locking the real plant out). Of the valid motion
//! datagrams at most `max_rate_hz / rate_hz + 1` count per period, the rest are dropped and
//! counted. Jitter and work times go into fixed-size histograms, so memory does not grow with
//! the run. Nothing here panics on input: a bad datagram is a counted rejection, a bad state is a
//! hold.

use crate::auth;
use crate::config::{address, RtConfig, RtConfigError};
use crate::failsafe::{Failsafe, Mode, Observed, Reason, Transition};
use crate::io::{Io, Sockets};
use crate::motion::{Motion, MotionInput, Plausibility};
use crate::protocol::{Command, Feedback, Order, Sequence, COMMAND_LEN};
use crate::stats::{Counts, Percentiles, RunningStd};
use heavecomp_core::drum::Drum;
use heavecomp_core::modes::{Line, Mode as OperatingMode, ModeSwitch, Transfer};
use heavecomp_core::mru::smoothing::LineFit;
use heavecomp_core::operator::CommandedLine;
use heavecomp_core::pipeline::ControlLoop;
use heavecomp_core::preview::Previewer;
use heavecomp_core::safety::{GuardState, LineGuard};
use heavecomp_core::signals::Observation;
use heavecomp_core::units::{M_PER_REV, VALVE_NEUTRAL_V};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::{BufWriter, Write};
use std::net::UdpSocket;
use std::sync::atomic::{AtomicBool, Ordering};

/// Why the runtime cannot start (configuration or sockets); once running it never fails.
#[derive(Debug, thiserror::Error)]
pub enum RtError {
    /// Bad configuration (names the field).
    #[error(transparent)]
    Config(#[from] RtConfigError),
    /// The controller or preview rejects its configuration.
    #[error("{0}")]
    Control(String),
    /// A socket or the telemetry file cannot be opened.
    #[error("{what}: {source}")]
    Io {
        /// Which (`motion.bind 127.0.0.1:5600`, ...).
        what: String,
        /// Why.
        source: std::io::Error,
    },
}

/// One period of telemetry.
#[derive(Debug, Clone, Copy, Serialize)]
struct Tick {
    k: u64,
    t_s: f64,
    late_us: f64,
    work_us: f64,
    #[serde(flatten)]
    mode: Mode,
    heave_m: Option<f64>,
    setpoint_rev: Option<f64>,
    position_rev: Option<f64>,
    error_rev: Option<f64>,
    tension_n: Option<f64>,
    /// The operator's pay-out command the plant relayed [m/s], and the line commanded so far [rev].
    operator_mps: Option<f64>,
    line_rev: f64,
    /// The operating mode (`ahc` without `[modes]`).
    operating: &'static str,
    /// The heave predictor's state (`warming_up`, `ready`, ...), with a predicted preview.
    preview: Option<&'static str>,
    model_v: Option<f64>,
    valve_v: f64,
    status: Option<u8>,
}

/// What a run did, written as the telemetry's last line.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    /// Periods run.
    pub periods: u64,
    /// Periods whose work ended after the next deadline.
    pub missed_deadlines: u64,
    /// Wake-up lateness against the deadline [µs]: p50, p99, max.
    pub jitter_us: [f64; 3],
    /// Work per period [µs]: p50, p99, max.
    pub work_us: [f64; 3],
    /// Telemetry records dropped because the writer fell behind.
    pub telemetry_dropped: u64,
    /// Rejected datagrams by reason (`motion.checksum`, `feedback.crc`, `feedback.out_of_order`, ...).
    pub rejected: BTreeMap<String, u64>,
    /// Transitions by target (`hold.motion_silent`, `run`, ...).
    pub transitions: BTreeMap<String, u64>,
    /// Periods spent holding.
    pub hold_periods: u64,
    /// Tracking error std over the periods in `Run` [rev].
    pub error_std_rev: f64,
    /// With `control.payload`: periods in `Run` without a valid tension, so undamped.
    pub undamped_periods: u64,
}

/// A socket that sends to `to` from an ephemeral loopback port of its address family (`what`
/// names it in an error).
pub fn sender(to: std::net::SocketAddr, what: &str) -> Result<UdpSocket, RtError> {
    let local = if to.is_ipv4() {
        "127.0.0.1:0"
    } else {
        "[::1]:0"
    };
    UdpSocket::bind(local).map_err(|source| RtError::Io {
        what: what.into(),
        source,
    })
}

/// Sends a command: authenticated for the plant's `epoch` with a key, else the CRC-checked
/// version 1.
fn send(io: &mut impl Io, c: &Command, epoch: u32, key: Option<&auth::Key>) {
    match key {
        Some(k) => {
            let mut dg = [0u8; auth::COMMAND_V2_LEN];
            auth::encode_command(c, epoch, k, &mut dg);
            io.send_command(&dg);
        }
        None => {
            let mut dg = [0u8; COMMAND_LEN];
            c.encode(&mut dg);
            io.send_command(&dg);
        }
    }
}

/// One telemetry record.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
enum Record {
    Tick(Tick),
    Transition {
        event: &'static str,
        k: u64,
        t_s: f64,
        from: Mode,
        to: Mode,
    },
    /// A mode request the plant relayed, and what the switch did (`accepted`, `no_tension`,
    /// `unconfigured`).
    ModeRequest {
        event: &'static str,
        k: u64,
        t_s: f64,
        from: &'static str,
        to: &'static str,
        outcome: &'static str,
    },
    /// The line guard's state changed: rendering, the wire slack, the set-point at an end limit.
    Guard {
        event: &'static str,
        k: u64,
        t_s: f64,
        rendering: bool,
        slack: bool,
        at_limit: bool,
        rendered_m: f64,
    },
    /// The payload damping switched on (a valid tension) or off (none: `no_tension`).
    Damping {
        event: &'static str,
        k: u64,
        t_s: f64,
        on: bool,
        reason: &'static str,
    },
    Summary {
        summary: Summary,
    },
}

/// Telemetry: records go through a bounded channel to a writer thread, so a slow disk or network
/// never stalls the control period (a full channel drops the record and counts it).
struct Telemetry {
    tx: Option<std::sync::mpsc::SyncSender<Record>>,
    writer: Option<std::thread::JoinHandle<()>>,
    dropped: u64,
    /// Wait for room rather than drop (simulated time: nothing is lost, runs repeat).
    blocking: bool,
}

/// Where the writer thread puts the records.
enum Sink {
    File(BufWriter<std::fs::File>),
    Udp(UdpSocket),
}

impl Telemetry {
    fn open(cfg: &RtConfig, blocking: bool) -> Result<Self, RtError> {
        let sink = if let Some(p) = &cfg.telemetry.path {
            let f = std::fs::File::create(p).map_err(|source| RtError::Io {
                what: format!("telemetry.path {}", p.display()),
                source,
            })?;
            Some(Sink::File(BufWriter::new(f)))
        } else if let Some(u) = &cfg.telemetry.udp {
            let to = address("telemetry.udp", u)?;
            let s = sender(to, "telemetry socket")?;
            s.connect(to).map_err(|source| RtError::Io {
                what: format!("telemetry.udp {u}"),
                source,
            })?;
            Some(Sink::Udp(s))
        } else {
            None
        };
        let Some(mut sink) = sink else {
            return Ok(Self {
                tx: None,
                writer: None,
                dropped: 0,
                blocking,
            });
        };
        // two seconds of periods at 1 kHz
        let (tx, rx) = std::sync::mpsc::sync_channel::<Record>(2048);
        let writer = std::thread::spawn(move || {
            let mut buf = Vec::with_capacity(512);
            for rec in rx {
                buf.clear();
                if serde_json::to_writer(&mut buf, &rec).is_err() {
                    continue;
                }
                match &mut sink {
                    Sink::File(w) => {
                        buf.push(b'\n');
                        if w.write_all(&buf).is_err() {
                            return;
                        }
                    }
                    Sink::Udp(s) => {
                        let _ = s.send(&buf);
                    }
                }
            }
            if let Sink::File(w) = &mut sink {
                let _ = w.flush();
            }
        });
        Ok(Self {
            tx: Some(tx),
            writer: Some(writer),
            dropped: 0,
            blocking,
        })
    }

    /// Queues a record, without waiting in real time.
    fn write(&mut self, rec: Record) {
        if let Some(tx) = &self.tx {
            let sent = if self.blocking {
                tx.send(rec).is_ok()
            } else {
                tx.try_send(rec).is_ok()
            };
            self.dropped += u64::from(!sent);
        }
    }

    /// Sends the last record, waiting for room, and waits for the writer to finish.
    fn finish(mut self, rec: Record) {
        if let Some(tx) = self.tx.take() {
            let _ = tx.send(rec);
        }
        if let Some(w) = self.writer.take() {
            let _ = w.join();
        }
    }
}

/// Checks a configuration as [`run`] does at start-up, without opening sockets: every field, the
/// controller and the preview.
pub fn check(cfg: &RtConfig) -> Result<(), RtError> {
    prepare(cfg).map(|_| ())
}

/// The control loop, the preview and the heave smoothing of a checked configuration.
fn prepare(cfg: &RtConfig) -> Result<(ControlLoop, Previewer, LineFit), RtError> {
    cfg.check()?;
    cfg.plant_key()?;
    let period = cfg.period_s();
    let lp = ControlLoop::new(&cfg.control).map_err(|e| RtError::Control(e.to_string()))?;
    let len = heavecomp_core::pipeline::Controller::preview_len(lp.controller());
    let lead = cfg.motion.latency_s / period;
    let preview = Previewer::new(&cfg.preview, period, len, lead)
        .map_err(|e| RtError::Control(e.to_string()))?;
    let smooth = LineFit::new(cfg.motion.smoothing_samples)
        .ok_or_else(|| RtError::Control("motion.smoothing_samples must be in [1, 64]".into()))?;
    Ok((lp, preview, smooth))
}

/// Runs on the configured sockets and the OS clock until `duration_s` or until `stop` is set.
/// Errors only at start-up.
pub fn run(cfg: &RtConfig, stop: &AtomicBool) -> Result<Summary, RtError> {
    let (lp, preview, smooth) = prepare(cfg)?;
    let mut io = Sockets::open(cfg)?;
    run_loop(cfg, &mut io, stop, (lp, preview, smooth))
}

/// Runs against any [`Io`] — the real sockets and clock, or a simulated world in which the loop
/// and the plant step in lockstep — until `duration_s` or until `stop` is set. Errors only at
/// start-up.
pub fn run_with(cfg: &RtConfig, io: &mut impl Io, stop: &AtomicBool) -> Result<Summary, RtError> {
    let parts = prepare(cfg)?;
    run_loop(cfg, io, stop, parts)
}

fn run_loop(
    cfg: &RtConfig,
    io: &mut impl Io,
    stop: &AtomicBool,
    (mut lp, mut preview, mut smooth): (ControlLoop, Previewer, LineFit),
) -> Result<Summary, RtError> {
    let period = cfg.period_s();
    let mut telemetry = Telemetry::open(cfg, !io.real_time())?;
    let input = MotionInput::new(&cfg.motion);
    let mut plausible = Plausibility::new(cfg.motion.limits, cfg.motion.max_rate_hz);
    let motion_peer = cfg.motion_peer()?;
    let key = cfg.plant_key()?;
    let plant_peer = cfg.plant_peer()?;
    let mut failsafe = Failsafe::new(&cfg.failsafe);
    let edges = {
        // a best controller's are its model's (LoopConfig::expanded)
        let expanded = cfg
            .control
            .expanded()
            .map_err(|e| RtError::Control(e.to_string()))?;
        let d = expanded.valve.deadband.unwrap_or_default();
        (d.lower_edge_v, d.upper_edge_v)
    };
    let max_motion = (cfg.motion.max_rate_hz / cfg.rate_hz).ceil() as usize + 1;
    let n_max = cfg.duration_s.map(|d| (d / period).round() as u64);

    // static names in fixed memory: counting never allocates
    let (mut rejected, mut transitions) = (Counts::default(), Counts::default());
    let (mut jitter, mut work) = (Percentiles::default(), Percentiles::default());
    let mut buf = [0u8; 512];
    let mut heave: Option<f64> = None;
    let mut motion_at: Option<f64> = None;
    let mut flagged = false;
    let mut feedback_at: Option<f64> = None;
    let mut position: Option<f64> = None;
    let mut tension: Option<f64> = None;
    // the operator's command the plant relays (feedback version 4), superposed on the heave's
    // set-point and previewed held (heavecomp_core::operator)
    let mut operator: Option<f64> = None;
    let mut emergency_stop = false;
    let mut commanded = cfg
        .operator
        .limits
        .as_ref()
        .map_or_else(CommandedLine::default, |l| {
            CommandedLine::limited(l, M_PER_REV)
        });
    let mut with_operator =
        vec![0.0; heavecomp_core::pipeline::Controller::preview_len(lp.controller())];
    // the mode the plant asks for (a level: the operator's selector), and the switch
    // (always there: without [modes] it stays in AHC and refuses requests, and it makes every
    // resume from a hold a transfer from where the winch is)
    let modes_on = cfg.modes.is_some();
    let mut switch = ModeSwitch::new(&cfg.modes.unwrap_or_default())
        .map_err(|e| RtError::Control(e.to_string()))?;
    let mut mode_request: Option<OperatingMode> = None;
    // the line guard, and its state as last told
    let mut guard = cfg
        .safety
        .as_ref()
        .map(LineGuard::new)
        .transpose()
        .map_err(|e| RtError::Control(e.to_string()))?;
    let mut guarded = GuardState::default();
    // the layered drum the set-point is converted through
    let drum = cfg
        .drum
        .as_ref()
        .map(Drum::new)
        .transpose()
        .map_err(|e| RtError::Control(e.to_string()))?;
    // the last request's outcome, so that a refused request held by the plant is told once
    let mut told: Option<(OperatingMode, &'static str)> = None;
    // the motion stream broke since the predictor last ran (it starts with nothing)
    let mut motion_broke = false;
    let damping = cfg.control.payload.is_some();
    let (mut damped, mut undamped) = (None::<bool>, 0u64);
    let mut plant_time = 0.0f64;
    let mut sequence = Sequence::default();
    let mut last_cmd = VALVE_NEUTRAL_V;
    let mut overrun = false;
    let (mut missed, mut holds, mut k) = (0u64, 0u64, 0u64);
    let mut error = RunningStd::default();
    let mut cmd_seq = 0u32;

    while !stop.load(Ordering::Relaxed) && n_max.is_none_or(|n| k < n) {
        let deadline = k as f64 * period;
        let now = io.wait_until(deadline);
        let late_us = (now - deadline).max(0.0) * 1e6;

        // motion: every datagram read; only the pinned sensor's, and of its valid ones at most
        // max_motion a period (a flood of junk cannot starve it)
        let mut used = 0usize;
        while let Some((n, from)) = io.recv_motion(&mut buf) {
            if !motion_peer.accepts(from) {
                rejected.count(("motion", "foreign"));
                continue;
            }
            let decoded = match input.decode(&buf[..n]) {
                Motion::Heave(h) => match plausible.check(h, now) {
                    Ok(h) => Motion::Heave(h),
                    Err(why) => Motion::Rejected(why),
                },
                other => other,
            };
            if matches!(decoded, Motion::Heave(_) | Motion::Flagged) {
                if used >= max_motion {
                    rejected.count(("motion", "over_rate"));
                    continue;
                }
                used += 1;
            }
            match decoded {
                Motion::Heave(h) => {
                    // a break in the stream (silent or flagged) starts the smoothing again
                    if flagged || motion_at.is_none_or(|t| now - t > cfg.failsafe.motion_timeout_s)
                    {
                        smooth.reset();
                    }
                    heave = Some(smooth.push(h));
                    motion_at = Some(now);
                    flagged = false;
                }
                Motion::Flagged => {
                    flagged = true;
                    rejected.count(("motion", "flagged_invalid"));
                }
                Motion::Rejected(r) => rejected.count(("motion", r)),
            }
        }
        // plant feedback: the pinned plant's, the newest in sequence
        let (mut new_feedback, mut restarted) = (false, false);
        while let Some((n, from)) = io.recv_feedback(&mut buf) {
            if !plant_peer.accepts(from) {
                rejected.count(("feedback", "foreign"));
                continue;
            }
            let decoded = match &key {
                Some(k) => auth::decode_feedback(&buf[..n], k),
                None => Feedback::decode(&buf[..n]).map(|f| (f, 0)),
            };
            match decoded {
                Err(b) => rejected.count(("feedback", b.name())),
                Ok((f, epoch)) => {
                    match sequence.judge(&f, epoch, now, cfg.failsafe.feedback_timeout_s) {
                        Order::Old => {
                            rejected.count(("feedback", "out_of_order"));
                            continue;
                        }
                        Order::FarAhead => {
                            rejected.count(("feedback", "far_ahead"));
                            continue;
                        }
                        Order::StaleEpoch => {
                            rejected.count(("feedback", "stale_epoch"));
                            continue;
                        }
                        Order::Restart => restarted = true,
                        Order::Resync => rejected.count(("feedback", "resync")),
                        Order::Next => {}
                    }
                    position = Some(f.position_rev);
                    tension = f.tension_n;
                    operator = f.operator_mps;
                    emergency_stop = f.emergency_stop;
                    mode_request = f.mode_request;
                    plant_time = f.time_s;
                    feedback_at = Some(now);
                    new_feedback = true;
                }
            }
        }
        let driving = last_cmd > edges.1 + 0.3 || last_cmd < edges.0 - 0.3;
        let obs = Observed {
            now_s: now,
            motion_at_s: motion_at,
            motion_flagged: flagged,
            feedback_at_s: feedback_at,
            position_rev: position,
            feedback_time_s: plant_time,
            new_feedback,
            restarted,
            overrun,
            driving,
            emergency_stop,
        };
        if let Some(tr) = failsafe.update(&obs) {
            let Transition { from, to } = tr;
            let key = match to {
                Mode::Run => ("run", ""),
                Mode::Hold(r) => ("hold", r.name()),
            };
            transitions.count(key);
            telemetry.write(Record::Transition {
                event: "transition",
                k,
                t_s: now,
                from,
                to,
            });
            if from != Mode::Run && to == Mode::Run {
                lp.reset();
                // take over from where the held winch is, at rest, not with a lurch to catch up
                // with what the heave did meanwhile (metres of line, as revolutions of the
                // testbed drum)
                if let Some(p) = position {
                    let at = drum.as_ref().map_or(p, |d| d.line_for_rev(p) / M_PER_REV);
                    switch.resume_from(at, 0.0);
                }
                if motion_broke {
                    preview.reset();
                    motion_broke = false;
                }
            }
        }
        let motion_intact =
            !flagged && motion_at.is_some_and(|t| now - t <= cfg.failsafe.motion_timeout_s);
        motion_broke |= !motion_intact;
        let mut tick = Tick {
            k,
            t_s: now,
            late_us,
            work_us: 0.0,
            mode: failsafe.mode(),
            heave_m: heave,
            setpoint_rev: heave.map(|h| h / M_PER_REV + commanded.line_rev()),
            position_rev: position,
            error_rev: None,
            tension_n: tension,
            operator_mps: operator,
            line_rev: commanded.line_rev(),
            operating: switch.mode().name(),
            preview: None,
            model_v: None,
            valve_v: VALVE_NEUTRAL_V,
            status: None,
        };
        let cmd = match (failsafe.mode(), heave, position) {
            (Mode::Run, Some(h), Some(p)) => {
                commanded.command(operator.unwrap_or(0.0) / M_PER_REV);
                let r = [h / M_PER_REV];
                let window = preview.window_ahead(&r, cfg.motion.latency_s / period);
                let len = window.len();
                if let Some(m) = mode_request {
                    let from = switch.mode().name();
                    let outcome = if modes_on {
                        match switch.request(m, tension.unwrap_or(f64::NAN)) {
                            Transfer::Unchanged => None,
                            Transfer::Accepted => Some("accepted"),
                            Transfer::NoTension => Some("no_tension"),
                        }
                    } else {
                        Some("unconfigured")
                    };
                    // (the plant holds its request: each outcome is told once)
                    if let Some(outcome) = outcome.filter(|&o| told != Some((m, o))) {
                        told = Some((m, outcome));
                        if outcome != "accepted" {
                            rejected.count(("mode", outcome));
                        }
                        telemetry.write(Record::ModeRequest {
                            event: "mode_request",
                            k,
                            t_s: now,
                            from,
                            to: m.name(),
                            outcome,
                        });
                    }
                }
                let line = Line {
                    line_rev: commanded.line_rev(),
                    speed_rps: commanded.speed_rps(),
                };
                switch.set_points(
                    window,
                    line,
                    tension.unwrap_or(f64::NAN),
                    period,
                    &mut with_operator,
                );
                if let Some(g) = guard.as_mut() {
                    let state = g.apply(
                        &mut with_operator[..len],
                        tension.unwrap_or(f64::NAN),
                        period,
                    );
                    if state != guarded {
                        guarded = state;
                        telemetry.write(Record::Guard {
                            event: "guard",
                            k,
                            t_s: now,
                            rendering: state.rendering,
                            slack: state.slack,
                            at_limit: state.at_limit,
                            rendered_m: g.rendered_m(),
                        });
                    }
                }
                if let Some(d) = &drum {
                    // metres of line (as revolutions of the testbed drum) → the drum's revolutions
                    for w in &mut with_operator[..len] {
                        *w = d.set_point_rev(*w * M_PER_REV);
                    }
                }
                let r = [with_operator[0]];
                tick.setpoint_rev = Some(r[0]);
                let obs = Observation {
                    position_rev: p,
                    reference_rev: &with_operator[..len],
                };
                // (constant tension holds the payload still at its own tension)
                lp.take_tension_about(switch.held_tension_n());
                let out = lp.step_with_tension(&obs, tension.unwrap_or(f64::NAN));
                if damping {
                    let on = tension.is_some();
                    undamped += u64::from(!on);
                    if damped != Some(on) {
                        damped = Some(on);
                        telemetry.write(Record::Damping {
                            event: "damping",
                            k,
                            t_s: now,
                            on,
                            reason: if on { "tension" } else { "no_tension" },
                        });
                    }
                }
                tick.error_rev = Some(p - r[0]);
                tick.model_v = Some(out.model_v);
                tick.status = Some(out.status.code());
                error.push(p - r[0]);
                // the line grows while the winch is controlled, never while it holds
                commanded.advance(period);
                out.valve_v
            }
            (_, h, _) => {
                if let (true, Some(h)) = (motion_intact, h) {
                    preview.window(&[h / M_PER_REV]);
                }
                holds += 1;
                failsafe.hold_command(last_cmd, period)
            }
        };
        tick.preview = preview.status().map(|s| s.name());
        let command = Command {
            hold: failsafe.mode() != Mode::Run,
            // an emergency stop asks the plant for its brake too
            brake: failsafe.mode() == Mode::Hold(Reason::EmergencyStop),
            seq: cmd_seq,
            valve_v: cmd,
        };
        send(io, &command, sequence.epoch(), key.as_ref());
        cmd_seq = cmd_seq.wrapping_add(1);
        last_cmd = cmd;
        tick.valve_v = cmd;
        let done = io.now();
        tick.work_us = (done - now).max(0.0) * 1e6;
        overrun = done > deadline + period;
        if overrun {
            missed += 1;
        }
        jitter.push(late_us);
        work.push(tick.work_us);
        telemetry.write(Record::Tick(tick));
        k += 1;
    }
    // leave the valve neutral
    let neutral = Command {
        hold: true,
        brake: false,
        seq: cmd_seq,
        valve_v: VALVE_NEUTRAL_V,
    };
    send(io, &neutral, sequence.epoch(), key.as_ref());
    let summary = Summary {
        periods: k,
        missed_deadlines: missed,
        jitter_us: jitter.p50_p99_max(),
        work_us: work.p50_p99_max(),
        telemetry_dropped: telemetry.dropped,
        rejected: rejected.named(),
        transitions: transitions.named(),
        hold_periods: holds,
        error_std_rev: error.std(),
        undamped_periods: undamped,
    };
    telemetry.finish(Record::Summary {
        summary: summary.clone(),
    });
    Ok(summary)
}
