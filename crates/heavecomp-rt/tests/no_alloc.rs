//! The runtime's control period allocates nothing (DESIGN.md: allocate before the loop, never in
//! it), whatever arrives: a counting global allocator, armed from the moment the loop wakes for a
//! period until it next waits, over 3000 periods of the thesis MPC with a predicted preview and
//! the payload damping, on the authenticated plant protocol, with telemetry to a file, while the
//! world sends every kind of bad datagram — junk, oversize, foreign senders, NaN, the sensor's
//! invalid flag, an implausible heave, a flood over the rate limit, forged and replayed feedback, a
//! dropout, a plant restart — so every rejection reason and every hold is first seen inside an
//! armed period. (The telemetry's writer thread serialises on its own thread, which is not
//! counted; the summary after the last period allocates, by design, so that period is not
//! measured.)
#![allow(unsafe_code)] // the counting allocator only
use heavecomp_core::modes::Mode;
use heavecomp_core::mru::tss1;
use heavecomp_core::pipeline::PayloadCompensation;
use heavecomp_rt::auth::{self, Key, FEEDBACK_V3_LEN, FEEDBACK_V4_LEN};
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::io::Io;
use heavecomp_rt::protocol::Feedback;
use heavecomp_rt::runtime;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::atomic::AtomicBool;

struct Counting;
thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ARMED.with(Cell::get) {
            ALLOCS.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const PERIOD: f64 = 0.05;
const PERIODS: u64 = 3000;

fn at(ip: [u8; 4], port: u16) -> SocketAddr {
    SocketAddr::new(IpAddr::V4(Ipv4Addr::from(ip)), port)
}

/// A world in fixed memory: each period it offers a scripted list of motion and feedback
/// datagrams, written into the runtime's buffer on demand; a winch that turns with the valve.
struct World {
    key: Key,
    forged: Key,
    k: u64,
    now_s: f64,
    motion_i: usize,
    feedback_i: usize,
    position_rev: f64,
    valve_v: f64,
    seq: u32,
    epoch: u32,
    restarted_at: Option<u64>,
    /// Allocations in the armed periods, and the periods measured.
    allocations: u64,
    measured: u64,
}

const SENSOR: ([u8; 4], u16) = ([127, 0, 0, 1], 40_000);
const PLANT: ([u8; 4], u16) = ([127, 0, 0, 1], 5602);
const STRANGER: ([u8; 4], u16) = ([127, 0, 0, 2], 40_000);

impl World {
    fn heave(&self) -> f64 {
        0.6 * (std::f64::consts::TAU * 0.1 * self.now_s).sin()
    }

    fn dropout(&self) -> bool {
        (1200..1230).contains(&self.k)
    }

    /// The `i`-th motion datagram of this period into `buf`: its length and sender.
    fn motion(&self, i: usize, buf: &mut [u8]) -> Option<(usize, SocketAddr)> {
        let mut m = [0u8; 27];
        let phase = self.k % 50;
        let (h, valid, from) = match (i, phase) {
            (0, _) if self.dropout() => return None,
            (0, _) => (self.heave(), true, SENSOR),
            (1, 7) => {
                buf[..10].copy_from_slice(b"\xff junk \x00\x01\x02");
                return Some((10, at(SENSOR.0, SENSOR.1)));
            }
            (1, 8) => {
                buf.fill(b'X'); // oversize: the socket truncates it to the buffer
                return Some((buf.len(), at(SENSOR.0, SENSOR.1)));
            }
            (1, 9) => (2.0, true, STRANGER),
            (1, 11) => (self.heave(), false, SENSOR),
            (1, 13) => (99.0, true, SENSOR),
            (1, 15) => {
                tss1::format(self.heave(), 0.0, 0.0, true, &mut m);
                m[9..12].copy_from_slice(b"nan");
                buf[..27].copy_from_slice(&m);
                return Some((27, at(SENSOR.0, SENSOR.1)));
            }
            // a flood: many more valid samples than the rate limit lets through
            (1..=40, 17) => (self.heave(), true, SENSOR),
            _ => return None,
        };
        tss1::format(h, 0.0, 0.0, valid, &mut m);
        buf[..27].copy_from_slice(&m);
        Some((27, at(from.0, from.1)))
    }

    /// The `i`-th feedback datagram of this period into `buf`.
    fn feedback(&mut self, i: usize, buf: &mut [u8]) -> Option<(usize, SocketAddr)> {
        let phase = self.k % 50;
        let mut out = [0u8; FEEDBACK_V4_LEN];
        let fb = |seq, restarted| Feedback {
            restarted,
            seq,
            time_s: self.now_s,
            position_rev: self.position_rev,
            tension_n: Some(8856.0 + 300.0 * (self.now_s * 4.0).sin()),
            operator_mps: None,
            emergency_stop: false,
            // the mode selector: none, then manual, constant tension and AHC in turn
            mode_request: [
                None,
                Some(Mode::Manual),
                Some(Mode::ConstantTension),
                Some(Mode::Ahc),
            ][(self.k / 700 % 4) as usize],
        };
        let from = match (i, phase) {
            (0, _) => {
                let restarted = self.restarted_at.is_some_and(|r| self.k < r + 10);
                auth::encode_feedback(&fb(self.seq, restarted), self.epoch, &self.key, &mut out);
                self.seq = self.seq.wrapping_add(1);
                PLANT
            }
            (1, 21) => {
                auth::encode_feedback(&fb(self.seq, false), self.epoch, &self.key, &mut out);
                out[30] ^= 0x08; // a flipped bit
                PLANT
            }
            (1, 23) => {
                auth::encode_feedback(&fb(self.seq, false), self.epoch, &self.key, &mut out);
                STRANGER
            }
            (1, 25) => {
                let old = self.seq.wrapping_sub(40); // a replay
                auth::encode_feedback(&fb(old, false), self.epoch, &self.key, &mut out);
                PLANT
            }
            (1, 27) => {
                auth::encode_feedback(&fb(self.seq, false), self.epoch, &self.forged, &mut out);
                PLANT
            }
            _ => return None,
        };
        buf[..FEEDBACK_V3_LEN].copy_from_slice(&out[..FEEDBACK_V3_LEN]);
        Some((FEEDBACK_V3_LEN, at(from.0, from.1)))
    }
}

impl Io for World {
    fn wait_until(&mut self, deadline_s: f64) -> f64 {
        if ARMED.with(Cell::get) {
            self.measured += 1;
        }
        ARMED.with(|a| a.set(false));
        // the winch turns with the valve (outside the deadband)
        let v = self.valve_v - 6.0;
        self.position_rev += PERIOD * 0.3 * v.signum() * (v.abs() - 0.9).max(0.0);
        self.now_s = deadline_s;
        self.k = (deadline_s / PERIOD).round() as u64;
        if self.k == 2000 {
            // the plant restarts: a new epoch, its sequence from 0
            self.epoch += 1;
            self.seq = 0;
            self.restarted_at = Some(self.k);
        }
        (self.motion_i, self.feedback_i) = (0, 0);
        self.allocations = ALLOCS.with(Cell::get);
        ARMED.with(|a| a.set(true));
        deadline_s
    }
    fn now(&self) -> f64 {
        self.now_s
    }
    fn recv_motion(&mut self, buf: &mut [u8]) -> Option<(usize, SocketAddr)> {
        let got = self.motion(self.motion_i, buf);
        self.motion_i += 1;
        got
    }
    fn recv_feedback(&mut self, buf: &mut [u8]) -> Option<(usize, SocketAddr)> {
        let got = self.feedback(self.feedback_i, buf);
        self.feedback_i += 1;
        got
    }
    fn send_command(&mut self, datagram: &[u8]) {
        if let Ok((c, _)) = auth::decode_command(datagram, &self.key) {
            self.valve_v = c.valve_v;
        }
    }
}

#[test]
fn the_runtime_period_does_not_allocate() {
    let dir = std::env::temp_dir().join(format!("heavecomp-noalloc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let key_path = dir.join("plant.key");
    let key = Key::generate().unwrap();
    key.write_new(&key_path).unwrap();
    let mut cfg = RtConfig::from_toml(&format!(
        "rate_hz = 20.0\nduration_s = {}\npreview = {{predicted = \"ar\"}}\n\
         [motion]\nformat = \"tss1\"\n[plant]\nkey_file = {key_path:?}\n\
         [telemetry]\npath = {:?}\n[modes]\n[safety]\noverload_n = 9000.0\nslack_n = 100.0\nmax_line_m = 50.0\n",
        PERIODS as f64 * PERIOD,
        dir.join("telemetry.jsonl")
    ))
    .unwrap();
    cfg.control.payload = Some(PayloadCompensation::new(6_560.0, 8_856.0));
    let mut world = World {
        key,
        forged: Key::from_hex(&"ab".repeat(32)).unwrap(),
        k: 0,
        now_s: 0.0,
        motion_i: 0,
        feedback_i: 0,
        position_rev: 0.0,
        valve_v: 6.0,
        seq: 0,
        epoch: 1,
        restarted_at: None,
        allocations: 0,
        measured: 0,
    };
    let summary = runtime::run_with(&cfg, &mut world, &AtomicBool::new(false)).unwrap();
    ARMED.with(|a| a.set(false));
    // every period but the last, which the summary follows in the same armed span
    let allocated = world.allocations;
    // the script reached every reason and hold it was written for
    for reason in [
        "motion.foreign",
        "motion.flagged_invalid",
        "motion.implausible_heave",
        "motion.field",
        "motion.over_rate",
        "motion.too_long",
        "feedback.foreign",
        "feedback.auth",
        "feedback.out_of_order",
    ] {
        assert!(
            summary.rejected.get(reason).copied().unwrap_or(0) > 0,
            "{reason}: {:?}",
            summary.rejected
        );
    }
    for hold in [
        "run",
        "hold.motion_silent",
        "hold.motion_invalid",
        "hold.plant_restart",
    ] {
        assert!(
            summary.transitions.contains_key(hold),
            "{hold}: {:?}",
            summary.transitions
        );
    }
    assert_eq!(summary.periods, PERIODS);
    assert_eq!(world.measured, PERIODS - 1);
    assert_eq!(
        allocated, 0,
        "{allocated} allocations in {PERIODS} periods; {summary:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
