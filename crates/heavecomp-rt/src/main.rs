//! `heavecomp-rt run | check | keygen | replay` (docs/runtime.md). The HIL plant is `heavecomp-hil`.

use clap::{Parser, Subcommand, ValueEnum};
use heavecomp_rt::config::{MotionFormat, RtConfig};
use heavecomp_rt::replay::{self, ReplayConfig};
use heavecomp_rt::runtime;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "heavecomp-rt",
    version,
    about = "heavecomp's real-time AHC controller runtime"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Clone, Copy, ValueEnum)]
enum Format {
    Tss1,
    Psxn23,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run the controller against a motion sensor and a plant (a TOML configuration).
    Run {
        /// The configuration file.
        #[arg(long)]
        config: PathBuf,
        /// Stop after this long [s] (overrides the file's duration_s).
        #[arg(long)]
        duration_s: Option<f64>,
    },
    /// Check a configuration as `run` would at start-up, without opening sockets.
    Check {
        /// A runtime configuration (`run --config`).
        #[arg(long)]
        config: PathBuf,
    },
    /// Write a new pre-shared key for the authenticated plant protocol (64 hexadecimal digits,
    /// readable by its owner only): the runtime's `plant.key_file`, and the plant's.
    Keygen {
        /// The key file to create (never overwritten).
        #[arg(long)]
        out: PathBuf,
    },
    /// Send a heave record (CSV) or a motion log (.nmea, .nmea.gz) as MRU datagrams at real time.
    Replay {
        /// The record.
        #[arg(long)]
        input: PathBuf,
        /// Datagram format.
        #[arg(long, value_enum, default_value = "tss1")]
        format: Format,
        /// Destination address.
        #[arg(long, default_value = "127.0.0.1:5600")]
        to: String,
        /// Resample to this rate [Hz].
        #[arg(long)]
        rate_hz: Option<f64>,
        /// Replay speed (1 = real time).
        #[arg(long, default_value_t = 1.0)]
        speed: f64,
        /// Start this far into the record [s].
        #[arg(long, default_value_t = 0.0)]
        start_s: f64,
        /// Replay this long [s].
        #[arg(long)]
        duration_s: Option<f64>,
    },
}

fn fail(e: impl std::fmt::Display) -> ! {
    eprintln!("heavecomp-rt: error: {e}");
    std::process::exit(1);
}

fn main() {
    let cli = Cli::parse();
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        if let Err(e) = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed)) {
            fail(format!("cannot install the Ctrl-C handler: {e}"));
        }
    }
    match cli.cmd {
        Cmd::Run { config, duration_s } => {
            let mut cfg = RtConfig::load(&config).unwrap_or_else(|e| fail(e));
            if duration_s.is_some() {
                cfg.duration_s = duration_s;
            }
            let s = runtime::run(&cfg, &stop).unwrap_or_else(|e| fail(e));
            println!("{}", serde_json::to_string(&s).unwrap_or_default());
        }
        Cmd::Check { config } => {
            let cfg = RtConfig::load(&config).unwrap_or_else(|e| fail(e));
            runtime::check(&cfg).unwrap_or_else(|e| fail(format!("{}: {e}", config.display())));
            println!("{}: ok", config.display());
        }
        Cmd::Keygen { out } => {
            heavecomp_rt::auth::Key::generate()
                .and_then(|k| k.write_new(&out))
                .unwrap_or_else(|e| fail(e));
            eprintln!(
                "wrote {} (mode 600): give the plant the same key",
                out.display()
            );
        }
        Cmd::Replay {
            input,
            format,
            to,
            rate_hz,
            speed,
            start_s,
            duration_s,
        } => {
            let cfg = ReplayConfig {
                input,
                format: match format {
                    Format::Tss1 => MotionFormat::Tss1,
                    Format::Psxn23 => MotionFormat::Psxn23,
                },
                to,
                rate_hz,
                speed,
                start_s,
                duration_s,
            };
            let n = replay::run(&cfg, &stop).unwrap_or_else(|e| fail(e));
            eprintln!("sent {n} datagrams");
        }
    }
}
