//! The runtime's clock and datagram streams, behind one trait ([`Io`]): UDP sockets and the OS
//! clock in operation ([`Sockets`]), a simulated world in tests — the HIL plant stepped in lockstep
//! with the loop (heavecomp-hil's `SimRig`), so a run is bit-for-bit repeatable whatever the
//! machine's load.

use crate::config::{address, RtConfig};
use crate::runtime::RtError;
use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

/// What the runtime loop needs from the world.
pub trait Io {
    /// Waits until `deadline_s` [s since the run began] and returns the time then (≥ the
    /// deadline; later if the OS woke the loop late).
    fn wait_until(&mut self, deadline_s: f64) -> f64;
    /// The time now [s since the run began] (the period's work ends then).
    fn now(&self) -> f64;
    /// The next motion datagram waiting, and who sent it; `None` when there is none.
    fn recv_motion(&mut self, buf: &mut [u8]) -> Option<(usize, SocketAddr)>;
    /// The next plant feedback datagram waiting, and who sent it.
    fn recv_feedback(&mut self, buf: &mut [u8]) -> Option<(usize, SocketAddr)>;
    /// Sends a command datagram to the plant (a lost datagram is the plant's watchdog's concern).
    fn send_command(&mut self, datagram: &[u8]);
    /// Whether time passes on its own (true: telemetry that falls behind is dropped, never waited
    /// for). A simulated world waits for everything, so its runs repeat exactly.
    fn real_time(&self) -> bool {
        true
    }
}

/// The real world: non-blocking UDP sockets bound to the configured addresses, and the OS clock.
pub struct Sockets {
    t0: Instant,
    motion: UdpSocket,
    plant: UdpSocket,
    command_to: SocketAddr,
}

impl Sockets {
    /// Binds the motion and feedback sockets; the run's clock starts 10 ms later.
    pub fn open(cfg: &RtConfig) -> Result<Self, RtError> {
        Ok(Self {
            motion: bind("motion.bind", &cfg.motion.bind)?,
            plant: bind("plant.bind", &cfg.plant.bind)?,
            command_to: address("plant.command_to", &cfg.plant.command_to)?,
            t0: Instant::now() + Duration::from_millis(10),
        })
    }
}

impl Io for Sockets {
    fn wait_until(&mut self, deadline_s: f64) -> f64 {
        sleep_until(self.t0 + Duration::from_secs_f64(deadline_s));
        self.now()
    }
    fn now(&self) -> f64 {
        Instant::now()
            .saturating_duration_since(self.t0)
            .as_secs_f64()
    }
    fn recv_motion(&mut self, buf: &mut [u8]) -> Option<(usize, SocketAddr)> {
        self.motion.recv_from(buf).ok()
    }
    fn recv_feedback(&mut self, buf: &mut [u8]) -> Option<(usize, SocketAddr)> {
        self.plant.recv_from(buf).ok()
    }
    fn send_command(&mut self, datagram: &[u8]) {
        let _ = self.plant.send_to(datagram, self.command_to);
    }
}

fn bind(field: &'static str, addr: &str) -> Result<UdpSocket, RtError> {
    let a = address(field, addr)?;
    let io = |source| RtError::Io {
        what: format!("{field} {addr}"),
        source,
    };
    let s = UdpSocket::bind(a).map_err(io)?;
    s.set_nonblocking(true).map_err(io)?;
    Ok(s)
}

/// Sleeps until `deadline`: the OS sleep to within 200 µs, then a short spin.
fn sleep_until(deadline: Instant) {
    let now = Instant::now();
    if deadline > now + Duration::from_micros(200) {
        std::thread::sleep(deadline - now - Duration::from_micros(200));
    }
    while Instant::now() < deadline {
        std::hint::spin_loop();
    }
}
