//! The runtime and the HIL plant in one process, in simulated time: [`SimRig`] is the runtime's
//! [`Io`], and the plant steps (1 ms) between the runtime's periods in lockstep with it. A run is
//! a pure function of the two configurations — bit-for-bit repeatable, however loaded the machine
//! — and runs as fast as the machine can.
//!
//! Timing follows the real rig at its best: at period k (t_k) the runtime reads every datagram the
//! plant sent during the steps before t_k and the ship's MRU datagram due at t_k, and its command
//! reaches the valve at the step that starts at t_k (no I/O latency, the offline runner's
//! `command_delay_s = 0`). Datagrams arrive from the addresses the runtime is pinned to.

use crate::plant::{AnyWorld, HilConfig, HilSummary, Wire};
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::io::Io;
use heavecomp_rt::runtime::{self, RtError, Summary};
use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::atomic::AtomicBool;

/// The simulated world of a runtime and its HIL plant.
pub struct SimRig {
    world: AnyWorld,
    now_s: f64,
    motion: VecDeque<(SocketAddr, Vec<u8>)>,
    feedback: VecDeque<(SocketAddr, Vec<u8>)>,
    commands: VecDeque<Vec<u8>>,
    /// Where the MRU datagrams come from (an ephemeral port of the runtime's pinned sensor IP).
    motion_from: SocketAddr,
    /// Where the feedback comes from (the plant's command address).
    feedback_from: SocketAddr,
    /// Called once when the simulated time reaches the instant ([`SimRig::at`]).
    hooks: Vec<(f64, Box<dyn FnMut()>)>,
    /// Datagrams from elsewhere, delivered at the first period at or after their time
    /// ([`SimRig::inject`]).
    injected: Vec<Injected>,
    /// Every command the runtime sent: (time [s], valve signal [V], hold), unless not kept.
    sent: Vec<(f64, f64, bool)>,
    keep_sent: bool,
    /// The ship's datagrams in these windows [s] are lost ([`SimRig::lose_motion`]).
    lost_motion: Vec<[f64; 2]>,
}

/// Which of the runtime's sockets an injected datagram reaches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Port {
    /// `motion.bind`.
    Motion,
    /// `plant.bind`.
    Feedback,
}

struct Injected {
    t_s: f64,
    port: Port,
    from: SocketAddr,
    datagram: Vec<u8>,
}

impl SimRig {
    /// A rig for the runtime configured by `rt` and the plant by `hil` (no sockets are opened).
    pub fn new(rt: &RtConfig, hil: &HilConfig) -> Result<Self, RtError> {
        let command_to = heavecomp_rt::config::address("plant.command_to", &rt.plant.command_to)?;
        let sensor = heavecomp_rt::config::address("motion.bind", &rt.motion.bind)?;
        Ok(Self {
            world: AnyWorld::new(hil)?,
            now_s: 0.0,
            motion: VecDeque::new(),
            feedback: VecDeque::new(),
            commands: VecDeque::new(),
            motion_from: SocketAddr::new(sensor.ip(), 40_000),
            feedback_from: command_to,
            hooks: Vec::new(),
            injected: Vec::new(),
            sent: Vec::new(),
            keep_sent: true,
            lost_motion: Vec::new(),
        })
    }

    /// Keeps no log of the commands (a long run whose memory is measured).
    pub fn without_command_log(mut self) -> Self {
        self.keep_sent = false;
        self
    }

    /// Loses the ship's MRU datagrams sent within [from, to] s (a sensor dropout).
    pub fn lose_motion(&mut self, window: [f64; 2]) {
        self.lost_motion.push(window);
    }

    /// Delivers `datagram` to `port` as if sent by `from`, at the first period at or after `t_s`,
    /// ahead of the world's own datagrams of that period (an attacker or a faulty network).
    pub fn inject(&mut self, t_s: f64, port: Port, from: SocketAddr, datagram: &[u8]) {
        self.injected.push(Injected {
            t_s,
            port,
            from,
            datagram: datagram.to_vec(),
        });
    }

    /// Every command the runtime sent: (time [s], valve signal [V], hold flag) (none
    /// [`SimRig::without_command_log`]).
    pub fn commands(&self) -> &[(f64, f64, bool)] {
        &self.sent
    }

    /// Calls `f` once, at the first period at or after `t_s` (a measurement, or a fault to
    /// inject through shared state).
    pub fn at(&mut self, t_s: f64, f: impl FnMut() + 'static) {
        self.hooks.push((t_s, Box::new(f)));
    }

    /// The HIL plant's summary (with a ship: the runtime's scores against the true heave).
    pub fn plant_summary(&self) -> HilSummary {
        self.world.summary()
    }

    #[allow(clippy::type_complexity)]
    fn post(
        motion: &mut VecDeque<(SocketAddr, Vec<u8>)>,
        feedback: &mut VecDeque<(SocketAddr, Vec<u8>)>,
        (motion_from, feedback_from): (SocketAddr, SocketAddr),
        wire: Wire,
        dg: &[u8],
    ) {
        match wire {
            Wire::Motion => motion.push_back((motion_from, dg.to_vec())),
            Wire::Feedback => feedback.push_back((feedback_from, dg.to_vec())),
        }
    }
}

fn pop(q: &mut VecDeque<Vec<u8>>, buf: &mut [u8]) -> Option<usize> {
    let dg = q.pop_front()?;
    let n = dg.len().min(buf.len());
    buf[..n].copy_from_slice(&dg[..n]);
    Some(n)
}

/// A datagram from a queue into `buf`, truncated to it as a socket would.
fn pop_from(
    q: &mut VecDeque<(SocketAddr, Vec<u8>)>,
    buf: &mut [u8],
) -> Option<(usize, SocketAddr)> {
    let (from, dg) = q.pop_front()?;
    let n = dg.len().min(buf.len());
    buf[..n].copy_from_slice(&dg[..n]);
    Some((n, from))
}

impl Io for SimRig {
    fn wait_until(&mut self, deadline_s: f64) -> f64 {
        let Self {
            world,
            motion,
            feedback,
            commands,
            motion_from,
            feedback_from,
            injected,
            lost_motion,
            ..
        } = self;
        let lost = lost_motion
            .iter()
            .any(|[a, b]| (*a..=*b).contains(&deadline_s));
        let from = (*motion_from, *feedback_from);
        // the injected datagrams due now go first: an attacker is not polite
        for d in injected.iter().filter(|d| d.t_s <= deadline_s) {
            let q = match d.port {
                Port::Motion => &mut *motion,
                Port::Feedback => &mut *feedback,
            };
            q.push_back((d.from, d.datagram.clone()));
        }
        injected.retain(|d| d.t_s > deadline_s);
        while world.time_s() < deadline_s - 1e-9 && !world.finished() {
            world.step(&mut |buf| pop(commands, buf), &mut |w, dg| {
                Self::post(motion, feedback, from, w, dg)
            });
        }
        world.emit_motion(&mut |w, dg| Self::post(motion, feedback, from, w, dg));
        if lost {
            motion.retain(|(f, _)| *f != from.0);
        }
        self.now_s = deadline_s;
        for (_, f) in self.hooks.iter_mut().filter(|(t, _)| *t <= deadline_s) {
            f();
        }
        self.hooks.retain(|(t, _)| *t > deadline_s);
        deadline_s
    }
    fn now(&self) -> f64 {
        self.now_s
    }
    fn recv_motion(&mut self, buf: &mut [u8]) -> Option<(usize, SocketAddr)> {
        pop_from(&mut self.motion, buf)
    }
    fn recv_feedback(&mut self, buf: &mut [u8]) -> Option<(usize, SocketAddr)> {
        pop_from(&mut self.feedback, buf)
    }
    fn send_command(&mut self, datagram: &[u8]) {
        // what the runtime sent, in either protocol (the authenticated one's fields read, not
        // verified: the plant verifies)
        let sent = match datagram.len() {
            heavecomp_rt::protocol::COMMAND_LEN => {
                heavecomp_rt::protocol::Command::decode(datagram)
                    .ok()
                    .map(|c| (c.valve_v, c.hold))
            }
            heavecomp_rt::auth::COMMAND_V2_LEN => {
                let v = f64::from_le_bytes(datagram[16..24].try_into().unwrap_or_default());
                // (mode 1 hold, 2 hold and brake)
                Some((v, datagram[5] >= 1))
            }
            _ => None,
        };
        if let (Some((v, hold)), true) = (sent, self.keep_sent) {
            self.sent.push((self.now_s, v, hold));
        }
        self.commands.push_back(datagram.to_vec());
    }
    fn real_time(&self) -> bool {
        false
    }
}

/// Runs the runtime against the HIL plant in simulated time until the runtime's `duration_s`:
/// the runtime's summary and the plant's.
pub fn run(rt: &RtConfig, hil: &HilConfig) -> Result<(Summary, HilSummary), RtError> {
    let mut rig = SimRig::new(rt, hil)?;
    let summary = runtime::run_with(rt, &mut rig, &AtomicBool::new(false))?;
    Ok((summary, rig.plant_summary()))
}
