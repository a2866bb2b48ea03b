//! The runtime's configuration, from a TOML file. Every value is checked at start-up and a bad one
//! is reported with its field (`motion.bind: ...`, `rate_hz = 2000 is out of range ...`).

use crate::failsafe::FailsafeConfig;
use heavecomp_core::error::check_range as range;
use heavecomp_core::pipeline::LoopConfig;
use heavecomp_core::preview::PreviewMode;
use heavecomp_core::ConfigError;
use serde::{Deserialize, Serialize};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};

/// Motion-sensor message format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionFormat {
    /// TSS1 (27 bytes, heave in cm, positive up).
    Tss1,
    /// Kongsberg Seatex `$PSXN,23` (heave positive down).
    Psxn23,
}

/// The motion-sensor input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionConfig {
    /// Address to bind (only this address: default loopback). Default 127.0.0.1:5600.
    #[serde(default = "default_motion_bind")]
    pub bind: String,
    /// Message format.
    pub format: MotionFormat,
    /// Sign that makes the sensor's heave positive up. Default: the format's (TSS1 +1, PSXN −1).
    pub heave_sign: Option<f64>,
    /// Lever arm from the sensor to the winch's sheave, x forward, y to port [m]: z = ζ + x θ + y φ
    /// with pitch θ and roll φ in radians (small angles, as the simulator's sea states). Default 0.
    #[serde(default)]
    pub lever_arm_m: [f64; 2],
    /// Sensor-to-valve latency to compensate [s], ≥ 0: the controller's set-point is the heave
    /// predicted this far ahead, interpolated within a period (needs a predicted preview).
    /// Default 0.
    #[serde(default)]
    pub latency_s: f64,
    /// Highest accepted message rate [Hz]; faster datagrams are dropped and counted. Default 200.
    #[serde(default = "default_max_rate")]
    pub max_rate_hz: f64,
    /// Smooth the heave over the sensor's last this many samples, in [1, 64]: the least-squares
    /// line's value at the newest (`heavecomp_core::mru::smoothing`), which averages the messages'
    /// rounding without delay. For a sensor several times faster than the loop, e.g. 20 at
    /// 200 Hz (95 ms). Default 1: each sample as it is.
    #[serde(default = "default_smoothing")]
    pub smoothing_samples: usize,
    /// The only sender accepted: `IP` (any source port, as most sensors send from one that
    /// varies) or `IP:port`. Datagrams from anywhere else are counted as `motion.foreign` and
    /// never read. Default: the bound address's own IP when it is a loopback one; binding any other
    /// address needs a peer.
    #[serde(default)]
    pub peer: Option<String>,
    /// What a heave may be before it moves the valve.
    #[serde(default)]
    pub limits: MotionLimits,
}

impl MotionConfig {
    /// A sensor of `format` with every other field at its default.
    pub fn of_format(format: MotionFormat) -> Self {
        Self {
            bind: default_motion_bind(),
            format,
            heave_sign: None,
            lever_arm_m: [0.0; 2],
            latency_s: 0.0,
            max_rate_hz: default_max_rate(),
            smoothing_samples: default_smoothing(),
            peer: None,
            limits: MotionLimits::default(),
        }
    }
}

/// Physical bounds on the sensor's heave at the winch: a sample outside them is rejected and
/// counted (`motion.implausible_heave`, `motion.implausible_speed`), and if no plausible sample
/// comes for `failsafe.motion_timeout_s` the runtime holds. A vessel's heave acceleration is not
/// bounded per sample: a 1 cm sensor at 200 Hz already differentiates to 400 m/s² of rounding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotionLimits {
    /// Largest |heave| [m], > 0. Default 15 (**assumed**: a ship's heave stays within half of the
    /// largest significant wave heights met in operation, Hs ≈ 15 m).
    pub max_heave_m: f64,
    /// Largest vertical speed between two samples [m/s], > 0, judged by the runtime's own clock
    /// (never less than the sensor's fastest period, 1 / `max_rate_hz`). Default 6 (**assumed**:
    /// 2π × 7.5 m amplitude / 8 s period).
    pub max_speed_mps: f64,
}

impl Default for MotionLimits {
    fn default() -> Self {
        Self {
            max_heave_m: 15.0,
            max_speed_mps: 6.0,
        }
    }
}

/// A pinned sender: an address, with or without its port.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Peer {
    /// Any port of this address.
    Ip(std::net::IpAddr),
    /// This address and port only.
    Socket(SocketAddr),
}

impl Peer {
    /// Parses `IP` or `IP:port` (field `field` in an error).
    pub fn parse(field: &'static str, value: &str) -> Result<Self, RtConfigError> {
        if let Ok(a) = value.parse::<SocketAddr>() {
            return Ok(Peer::Socket(a));
        }
        value
            .parse()
            .map(Peer::Ip)
            .map_err(|_| RtConfigError::Address {
                field,
                value: value.into(),
            })
    }

    /// Whether a datagram from `from` is this peer's.
    pub fn accepts(&self, from: SocketAddr) -> bool {
        match self {
            Peer::Ip(ip) => from.ip() == *ip,
            Peer::Socket(a) => from == *a,
        }
    }
}

/// The peer of a socket bound at `bind` (`peer` given, or the bound loopback IP).
fn peer_of(
    field: &'static str,
    peer: Option<&str>,
    bind: SocketAddr,
    default: impl FnOnce() -> Option<Peer>,
) -> Result<Peer, RtConfigError> {
    match peer {
        Some(p) => Peer::parse(field, p),
        None => default().ok_or(RtConfigError::Value(ConfigError::Inconsistent {
            field,
            reason: format!(
                "binding {bind}, which is not a loopback address, needs the sender's address: \
                 give {field} = \"IP\" or \"IP:port\""
            ),
        })),
    }
}

/// The plant I/O (see [`crate::protocol`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantIoConfig {
    /// Address to bind for feedback. Default 127.0.0.1:5601.
    #[serde(default = "default_feedback_bind")]
    pub bind: String,
    /// Where commands go. Default 127.0.0.1:5602.
    #[serde(default = "default_command_to")]
    pub command_to: String,
    /// The only sender whose feedback is read (`IP` or `IP:port`); any other is counted as
    /// `feedback.foreign`. Default `command_to`: the plant answers from where it takes commands.
    #[serde(default)]
    pub peer: Option<String>,
    /// The file with the pre-shared key of the authenticated plant protocol ([`crate::auth`]:
    /// feedback version 3, command version 2; 64 hexadecimal digits, readable by its owner only,
    /// made by `heavecomp-rt keygen`). A relative path is taken from the configuration file's
    /// directory. Required, unless `insecure_v1`.
    #[serde(default)]
    pub key_file: Option<PathBuf>,
    /// Speak the unauthenticated, CRC-checked versions (feedback 1–2, command 1) instead: only for
    /// a plant on a trusted, private link that cannot sign. Default false.
    #[serde(default)]
    pub insecure_v1: bool,
}

impl Default for PlantIoConfig {
    fn default() -> Self {
        Self {
            bind: default_feedback_bind(),
            command_to: default_command_to(),
            peer: None,
            key_file: None,
            insecure_v1: false,
        }
    }
}

/// Where the JSON-lines telemetry goes.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TelemetryConfig {
    /// A file (one JSON object per period, then a summary line).
    pub path: Option<PathBuf>,
    /// Or a UDP address (one datagram per period).
    pub udp: Option<String>,
}

/// The whole runtime configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RtConfig {
    /// Control rate [Hz], in [1, 1000]. Default 20 (thesis: 50 ms).
    #[serde(default = "default_rate")]
    pub rate_hz: f64,
    /// Stop after this long [s] (default: run until interrupted).
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Motion sensor.
    pub motion: MotionConfig,
    /// Plant I/O.
    #[serde(default)]
    pub plant: PlantIoConfig,
    /// The control loop: the same `controller` and `valve` tables as a scenario's. The
    /// controller's `ts_s` must be 1/rate_hz.
    #[serde(default)]
    pub control: LoopConfig,
    /// Set-point preview: "hold" or {predicted = "ar"} (the runtime cannot see the future).
    /// Default hold.
    #[serde(default = "default_preview")]
    pub preview: PreviewMode,
    /// Fail-safe thresholds.
    #[serde(default)]
    pub failsafe: FailsafeConfig,
    /// Telemetry.
    #[serde(default)]
    pub telemetry: TelemetryConfig,
    /// The operator's command the plant relays (feedback version 4).
    #[serde(default)]
    pub operator: OperatorConfig,
    /// The operating modes the plant's mode requests switch between, and their transfer
    /// ([`heavecomp_core::modes`]). Default none: AHC throughout, a request refused (counted as
    /// `mode.unconfigured`).
    #[serde(default)]
    pub modes: Option<heavecomp_core::modes::ModeConfig>,
    /// The line guard: overload rendering, slack-wire detection, the drum's end limits on the
    /// whole set-point ([`heavecomp_core::safety`], a scenario's `safety`). Default none.
    #[serde(default)]
    pub safety: Option<heavecomp_core::safety::SafetyConfig>,
    /// The winch drum, if its line winds on in layers ([`heavecomp_core::drum`], a scenario's
    /// `drum`): the set-point in revolutions follows the radius of the layer the wire is on.
    /// Default none: the testbed's single 0.4064 m layer.
    #[serde(default)]
    pub drum: Option<heavecomp_core::drum::DrumConfig>,
}

/// The operator's command (a joystick the plant relays in its feedback, version 4).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OperatorConfig {
    /// Where the operator's line must stay [m from where it was at start], slowing before each
    /// end ([`heavecomp_core::operator::LineLimits`]). Default none.
    pub limits: Option<heavecomp_core::operator::LineLimits>,
}

fn default_motion_bind() -> String {
    "127.0.0.1:5600".into()
}
fn default_feedback_bind() -> String {
    "127.0.0.1:5601".into()
}
fn default_command_to() -> String {
    "127.0.0.1:5602".into()
}
fn default_rate() -> f64 {
    20.0
}
fn default_max_rate() -> f64 {
    200.0
}
fn default_smoothing() -> usize {
    1
}
fn default_preview() -> PreviewMode {
    PreviewMode::Hold
}

/// A configuration error, with the field it concerns.
#[derive(Debug, thiserror::Error)]
pub enum RtConfigError {
    /// The file cannot be read.
    #[error("{path}: {source}")]
    Read {
        /// File.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not valid TOML, or a field of the wrong type or unknown (toml names it).
    #[error("{path}: {message}")]
    Parse {
        /// File.
        path: PathBuf,
        /// toml's message (with line and field).
        message: String,
    },
    /// A value out of range or inconsistent.
    #[error(transparent)]
    Value(#[from] ConfigError),
    /// An address that does not parse.
    #[error("{field} = {value:?}: not an IP:port address")]
    Address {
        /// Field.
        field: &'static str,
        /// Value.
        value: String,
    },
}

/// Parses `field`'s socket address.
pub fn address(field: &'static str, value: &str) -> Result<SocketAddr, RtConfigError> {
    value.parse().map_err(|_| RtConfigError::Address {
        field,
        value: value.into(),
    })
}

/// `file` as named in the configuration file `config`: a relative path from its directory.
pub fn beside(config: &Path, file: PathBuf) -> PathBuf {
    match config.parent() {
        Some(dir) if file.is_relative() => dir.join(file),
        _ => file,
    }
}

/// The plant link's rule, the runtime's and the HIL plant's: authenticated with a key file, or
/// unauthenticated only when said outright (`{side}.insecure_v1 = true`), never both.
pub fn check_link(
    side: &'static str,
    key_file: Option<&Path>,
    insecure_v1: bool,
    make_one: &str,
) -> Result<(), ConfigError> {
    let (key_field, insecure_field) = match side {
        "plant" => ("plant.key_file", "plant.insecure_v1"),
        _ => ("key_file", "insecure_v1"),
    };
    match (key_file, insecure_v1) {
        (Some(_), true) => Err(ConfigError::Inconsistent {
            field: insecure_field,
            reason: format!("give {key_field} or {insecure_field} = true, not both"),
        }),
        (None, false) => Err(ConfigError::Inconsistent {
            field: key_field,
            reason: format!(
                "the plant protocol is authenticated: give {key_field} = \"plant.key\" (make one \
                 with `{make_one}` and give the plant the same key), or {insecure_field} = true \
                 for a plant on a trusted link that cannot sign"
            ),
        }),
        _ => Ok(()),
    }
}

/// The fastest motion sensor the runtime reads [Hz] (a limit the per-period count can honour).
pub const MAX_MOTION_RATE_HZ: f64 = 10_000.0;

impl RtConfig {
    /// The motion sensor's pinned sender ([`MotionConfig::peer`]).
    pub fn motion_peer(&self) -> Result<Peer, RtConfigError> {
        let bind = address("motion.bind", &self.motion.bind)?;
        peer_of("motion.peer", self.motion.peer.as_deref(), bind, || {
            bind.ip().is_loopback().then_some(Peer::Ip(bind.ip()))
        })
    }

    /// The plant protocol's key ([`PlantIoConfig::key_file`]), read and checked; `None` only with
    /// `insecure_v1`.
    pub fn plant_key(&self) -> Result<Option<crate::auth::Key>, RtConfigError> {
        self.check_plant_link()?;
        self.plant
            .key_file
            .as_deref()
            .map(|p| {
                crate::auth::Key::load(p).map_err(|reason| {
                    RtConfigError::Value(ConfigError::Inconsistent {
                        field: "plant.key_file",
                        reason,
                    })
                })
            })
            .transpose()
    }

    /// Either a key or, said outright, the unauthenticated protocol ([`PlantIoConfig::insecure_v1`]).
    fn check_plant_link(&self) -> Result<(), RtConfigError> {
        check_link(
            "plant",
            self.plant.key_file.as_deref(),
            self.plant.insecure_v1,
            "heavecomp-rt keygen --out plant.key",
        )
        .map_err(Into::into)
    }

    /// The plant's pinned sender ([`PlantIoConfig::peer`]).
    pub fn plant_peer(&self) -> Result<Peer, RtConfigError> {
        let bind = address("plant.bind", &self.plant.bind)?;
        let to = address("plant.command_to", &self.plant.command_to)?;
        peer_of("plant.peer", self.plant.peer.as_deref(), bind, || {
            Some(Peer::Socket(to))
        })
    }

    /// Reads and checks a TOML file.
    pub fn load(path: &Path) -> Result<Self, RtConfigError> {
        let text = std::fs::read_to_string(path).map_err(|source| RtConfigError::Read {
            path: path.into(),
            source,
        })?;
        let mut cfg = Self::from_toml(&text).map_err(|e| match e {
            RtConfigError::Parse { message, .. } => RtConfigError::Parse {
                path: path.into(),
                message,
            },
            other => other,
        })?;
        cfg.plant.key_file = cfg.plant.key_file.map(|k| beside(path, k));
        Ok(cfg)
    }

    /// Parses and checks TOML text.
    pub fn from_toml(text: &str) -> Result<Self, RtConfigError> {
        let cfg: RtConfig = toml::from_str(text).map_err(|e| RtConfigError::Parse {
            path: PathBuf::new(),
            message: heavecomp_core::error::with_suggestion(&e.to_string()),
        })?;
        cfg.check()?;
        Ok(cfg)
    }

    /// Every range and consistency check; the controller and predictor check their own fields.
    pub fn check(&self) -> Result<(), RtConfigError> {
        range(
            "rate_hz",
            self.rate_hz,
            (1.0..=1000.0).contains(&self.rate_hz),
            "in [1, 1000] Hz",
        )?;
        if let Some(d) = self.duration_s {
            range("duration_s", d, d > 0.0, "> 0 s")?;
        }
        let m = &self.motion;
        if let Some(s) = m.heave_sign {
            range("motion.heave_sign", s, s == 1.0 || s == -1.0, "+1 or -1")?;
        }
        for v in m.lever_arm_m {
            range(
                "motion.lever_arm_m",
                v,
                v.abs() <= 500.0,
                "|x|, |y| <= 500 m",
            )?;
        }
        range(
            "motion.latency_s",
            m.latency_s,
            (0.0..=5.0).contains(&m.latency_s),
            "in [0, 5] s",
        )?;
        let n = m.smoothing_samples;
        range(
            "motion.smoothing_samples",
            n as f64,
            (1..=heavecomp_core::mru::smoothing::MAX_SAMPLES).contains(&n),
            "in [1, 64]",
        )?;
        range(
            "motion.max_rate_hz",
            m.max_rate_hz,
            m.max_rate_hz >= self.rate_hz && m.max_rate_hz <= MAX_MOTION_RATE_HZ,
            ">= rate_hz and <= 10000 Hz",
        )?;
        range(
            "motion.limits.max_heave_m",
            m.limits.max_heave_m,
            m.limits.max_heave_m > 0.0 && m.limits.max_heave_m <= 100.0,
            "in (0, 100] m",
        )?;
        range(
            "motion.limits.max_speed_mps",
            m.limits.max_speed_mps,
            m.limits.max_speed_mps > 0.0 && m.limits.max_speed_mps <= 50.0,
            "in (0, 50] m/s",
        )?;
        let f = &self.failsafe;
        range(
            "failsafe.motion_timeout_s",
            f.motion_timeout_s,
            f.motion_timeout_s > 0.0,
            "> 0 s",
        )?;
        range(
            "failsafe.feedback_timeout_s",
            f.feedback_timeout_s,
            f.feedback_timeout_s > 0.0,
            "> 0 s",
        )?;
        range(
            "failsafe.max_speed_rps",
            f.max_speed_rps,
            f.max_speed_rps > 0.0,
            "> 0",
        )?;
        range(
            "failsafe.frozen_after_s",
            f.frozen_after_s,
            f.frozen_after_s > 0.0,
            "> 0 s",
        )?;
        range(
            "failsafe.resume_after_s",
            f.resume_after_s,
            f.resume_after_s >= 0.0,
            ">= 0 s",
        )?;
        range(
            "failsafe.overrun_resume_s",
            f.overrun_resume_s,
            f.overrun_resume_s >= 0.0,
            ">= 0 s",
        )?;
        if let crate::failsafe::HoldMode::Ramp { rate_v_per_s } = f.hold {
            range(
                "failsafe.hold.rate_v_per_s",
                rate_v_per_s,
                rate_v_per_s > 0.0,
                "> 0 V/s",
            )?;
        }
        self.motion_peer()?;
        self.plant_peer()?;
        self.check_plant_link()?;
        if let Some(u) = &self.telemetry.udp {
            address("telemetry.udp", u)?;
        }
        if let Some(l) = &self.operator.limits {
            l.validate()?;
        }
        if let Some(m) = &self.modes {
            m.validate()?;
        }
        if let Some(g) = &self.safety {
            g.validate()?;
        }
        if let Some(d) = &self.drum {
            heavecomp_core::drum::Drum::new(d)?;
        }
        let ts = self.control.controller.ts_s();
        if (ts * self.rate_hz - 1.0).abs() > 1e-9 {
            return Err(ConfigError::Inconsistent {
                field: "control.controller.ts_s",
                reason: format!("{ts} s must be 1/rate_hz = {} s", 1.0 / self.rate_hz),
            }
            .into());
        }
        match &self.preview {
            PreviewMode::Exact => {
                return Err(ConfigError::Inconsistent {
                    field: "preview",
                    reason: "\"exact\" needs the future; use \"hold\" or {predicted = \"ar\"}"
                        .into(),
                }
                .into())
            }
            PreviewMode::Hold if m.latency_s > 0.0 => {
                return Err(ConfigError::Inconsistent {
                    field: "motion.latency_s",
                    reason: "latency compensation needs a predicted preview".into(),
                }
                .into())
            }
            _ => {}
        }
        Ok(())
    }

    /// The control period [s].
    pub fn period_s(&self) -> f64 {
        1.0 / self.rate_hz
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(motion: &str) -> Result<RtConfig, RtConfigError> {
        RtConfig::from_toml(&format!(
            "[plant]\ninsecure_v1 = true\n[motion]\nformat = \"tss1\"\n{motion}\n"
        ))
    }

    #[test]
    fn the_plant_link_is_authenticated_unless_said_outright() {
        let motion = "[motion]\nformat = \"tss1\"\n";
        let e = RtConfig::from_toml(motion).unwrap_err().to_string();
        assert!(
            e.starts_with("plant.key_file: the plant protocol is authenticated"),
            "{e}"
        );
        assert!(
            e.contains("heavecomp-rt keygen") && e.contains("plant.insecure_v1 = true"),
            "{e}"
        );
        let both = format!("{motion}[plant]\nkey_file = \"k\"\ninsecure_v1 = true\n");
        let e = RtConfig::from_toml(&both).unwrap_err().to_string();
        assert!(
            e.starts_with("plant.insecure_v1: give plant.key_file"),
            "{e}"
        );
        // a key file is checked when the runtime starts (or `check`s), not when parsed
        let keyed = RtConfig::from_toml(&format!("{motion}[plant]\nkey_file = \"no.key\"\n"));
        let e = keyed.unwrap().plant_key().unwrap_err().to_string();
        assert!(e.starts_with("plant.key_file: no.key"), "{e}");
        // and a relative one is the configuration file's neighbour
        let dir = std::env::temp_dir().join(format!("heavecomp-cfg-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("rt.toml");
        std::fs::write(
            &path,
            format!("{motion}[plant]\nkey_file = \"plant.key\"\n"),
        )
        .unwrap();
        let cfg = RtConfig::load(&path).unwrap();
        assert_eq!(cfg.plant.key_file, Some(dir.join("plant.key")));
        crate::auth::Key::generate()
            .unwrap()
            .write_new(&dir.join("plant.key"))
            .unwrap();
        assert!(cfg.plant_key().unwrap().is_some());
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn each_socket_is_pinned_to_its_sender() {
        let cfg = with("").unwrap();
        let local = |a: &str| a.parse::<SocketAddr>().unwrap();
        // the sensor: the bound loopback address, any port; another loopback address: no
        let m = cfg.motion_peer().unwrap();
        assert!(m.accepts(local("127.0.0.1:40000")) && !m.accepts(local("127.0.0.2:40000")));
        // the plant: where the commands go, that port only
        let p = cfg.plant_peer().unwrap();
        assert!(p.accepts(local("127.0.0.1:5602")) && !p.accepts(local("127.0.0.1:5603")));
        let pinned = with("peer = \"10.0.0.7:9000\"")
            .unwrap()
            .motion_peer()
            .unwrap();
        assert_eq!(pinned, Peer::Socket(local("10.0.0.7:9000")));
    }

    #[test]
    fn a_public_bind_needs_a_peer_and_rates_are_bounded() {
        let e = with("bind = \"0.0.0.0:5600\"").unwrap_err().to_string();
        assert!(e.starts_with("motion.peer: binding 0.0.0.0:5600"), "{e}");
        assert!(with("bind = \"0.0.0.0:5600\"\npeer = \"192.0.2.1\"").is_ok());
        let e = with("peer = \"sensor\"").unwrap_err().to_string();
        assert!(e.starts_with("motion.peer"), "{e}");
        let e = with("max_rate_hz = 1e300").unwrap_err().to_string();
        assert!(e.starts_with("motion.max_rate_hz = 1e300"), "{e}");
        let e = with("limits = { max_heave_m = -1.0 }")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("motion.limits.max_heave_m"), "{e}");
    }

    #[test]
    fn bad_configuration_names_the_field() {
        let base = "[plant]\ninsecure_v1 = true\n[motion]\nformat = \"tss1\"\n";
        assert!(RtConfig::from_toml(base).is_ok());
        for (extra, field) in [
            ("rate_hz = 5000.0\n", "rate_hz"),
            (
                "[failsafe]\nmotion_timeout_s = -1.0\n",
                "failsafe.motion_timeout_s",
            ),
            ("preview = \"exact\"\n", "preview"),
            ("[telemetry]\nudp = \"not an address\"\n", "telemetry.udp"),
            (
                "[control.controller]\nkind = \"mpc\"\nts_s = 0.01\n",
                "control.controller.ts_s",
            ),
        ] {
            let text = if extra.starts_with('[') {
                format!("{base}{extra}")
            } else {
                format!("{extra}{base}")
            };
            let e = RtConfig::from_toml(&text).unwrap_err().to_string();
            assert!(e.contains(field), "{extra:?}: {e}");
        }
        let e = RtConfig::from_toml(
            "[plant]\nbind = \"not an address\"\ninsecure_v1 = true\n[motion]\nformat = \"tss1\"\n",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("plant.bind"), "{e}");
        for n in [0, 65] {
            let e = RtConfig::from_toml(&format!("{base}smoothing_samples = {n}\n"))
                .unwrap_err()
                .to_string();
            assert!(e.contains("motion.smoothing_samples"), "{n}: {e}");
        }
        assert!(RtConfig::from_toml(&format!("{base}smoothing_samples = 64\n")).is_ok());
        let e = RtConfig::from_toml("[motion]\nformat = \"tss2\"\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("format"), "{e}");
    }
}
