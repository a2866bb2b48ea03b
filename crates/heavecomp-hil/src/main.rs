//! `heavecomp-hil plant | check` (docs/runtime.md): the simulator's winch at real time, for testing
//! `heavecomp-rt run` without hardware.

use clap::{Parser, Subcommand, ValueEnum};
use heavecomp_hil::plant::{self, HilConfig};
use heavecomp_sim::plant::PlantConfig;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Parser)]
#[command(
    name = "heavecomp-hil",
    version,
    about = "heavecomp's hardware-in-the-loop plant for the real-time runtime"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Clone, Copy, ValueEnum)]
enum PlantKind {
    Identified,
    Hydraulic,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run the simulator's plant at real time behind the plant I/O protocol.
    Plant {
        /// A TOML file with a HilConfig (plant, valve, addresses, faults, ship).
        #[arg(long)]
        config: Option<PathBuf>,
        /// The plant (overrides the file's).
        #[arg(long, value_enum)]
        plant: Option<PlantKind>,
        /// Stop after this long [s].
        #[arg(long)]
        duration_s: Option<f64>,
        /// The plant protocol's pre-shared key file (overrides the file's; `heavecomp-rt keygen`).
        #[arg(long)]
        key_file: Option<PathBuf>,
    },
    /// Check a HIL plant configuration as `plant` would at start-up, without opening sockets.
    Check {
        /// The configuration file.
        #[arg(long)]
        config: PathBuf,
    },
}

fn fail(e: impl std::fmt::Display) -> ! {
    eprintln!("heavecomp-hil: error: {e}");
    std::process::exit(1);
}

/// Reads a HIL plant configuration, or exits naming the file and the problem.
fn hil_config(p: &std::path::Path) -> HilConfig {
    HilConfig::load(p).unwrap_or_else(|e| fail(e))
}

fn main() {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Check { config } => {
            plant::check(&hil_config(&config))
                .unwrap_or_else(|e| fail(format!("{}: {e}", config.display())));
            println!("{}: ok", config.display());
        }
        Cmd::Plant {
            config,
            plant: kind,
            duration_s,
            key_file,
        } => {
            let stop = Arc::new(AtomicBool::new(false));
            {
                let stop = stop.clone();
                if let Err(e) = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed)) {
                    fail(format!("cannot install the Ctrl-C handler: {e}"));
                }
            }
            let mut cfg = config
                .as_deref()
                .map_or_else(HilConfig::default, hil_config);
            if let Some(k) = kind {
                cfg.plant = match k {
                    PlantKind::Identified => PlantConfig::default(),
                    PlantKind::Hydraulic => PlantConfig::Hydraulic(Box::default()),
                };
            }
            if duration_s.is_some() {
                cfg.duration_s = duration_s;
            }
            if key_file.is_some() {
                cfg.key_file = key_file;
                cfg.insecure_v1 = false;
            }
            let s = plant::run(&cfg, &stop).unwrap_or_else(|e| fail(e));
            println!("{}", serde_json::to_string(&s).unwrap_or_default());
        }
    }
}
