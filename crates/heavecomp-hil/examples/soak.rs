//! Memory soak: the runtime at 1 kHz against the HIL plant (identified plant, a 0.1 Hz heave from
//! the ship at 1 kHz) in simulated time, for an hour by default; prints the runtime's resident
//! memory after a minute and at the end, and the growth between (target: at most 64 kB), on the
//! authenticated plant protocol.
//!
//! ```text
//! cargo run --release -p heavecomp-hil --example soak -- [simulated seconds, default 3600]
//! ```

use heavecomp_hil::plant::HilConfig;
use heavecomp_hil::ship::HeaveConfig;
use heavecomp_hil::sim::SimRig;
use heavecomp_rt::config::{MotionFormat, RtConfig};
use heavecomp_rt::runtime;
use heavecomp_sim::reference::ReferenceConfig;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

/// Resident memory [bytes] (Linux: /proc/self/statm's second field, in pages of 4 KiB).
fn rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<u64>().ok())
        .map_or(0, |pages| pages * 4096)
}

fn rig_configs(duration_s: f64, key: &std::path::Path) -> (RtConfig, HilConfig) {
    let rt = RtConfig::from_toml(&format!(
        "rate_hz = 1000.0\nduration_s = {duration_s}\n[motion]\nformat = \"tss1\"\nmax_rate_hz = 1000.0\n\
         [plant]\nkey_file = {key:?}\n[control.controller]\nkind = \"pid\"\nts_s = 0.001\n"
    ))
    .expect("the soak's runtime configuration");
    let hil = HilConfig {
        duration_s: Some(duration_s),
        key_file: Some(key.into()),
        heave: Some(HeaveConfig {
            reference: ReferenceConfig::Sine {
                freq_hz: 0.1,
                amplitude_rev: 0.5,
                offset_rev: 0.0,
            },
            send_to: "127.0.0.1:5600".into(),
            format: MotionFormat::Tss1,
            rate_hz: 1000.0,
            score_from_s: None,
            score_to_s: None,
        }),
        ..Default::default()
    };
    (rt, hil)
}

fn main() {
    let total: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(3600.0);
    let warm = 60.0f64.min(total / 2.0);
    let t0 = Instant::now();
    let dir = std::env::temp_dir().join(format!("heavecomp-soak-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let key = dir.join("plant.key");
    heavecomp_rt::auth::Key::generate()
        .and_then(|k| k.write_new(&key))
        .expect("a key");
    let (rt, hil) = rig_configs(total, &key);
    // the ship's heave is sampled for the whole run up front; the runtime's memory is what grows
    let mut rig = SimRig::new(&rt, &hil).expect("rig").without_command_log();
    let marks = std::rc::Rc::new(std::cell::Cell::new(0u64));
    let m = marks.clone();
    rig.at(warm, move || m.set(rss_bytes()));
    let s = runtime::run_with(&rt, &mut rig, &AtomicBool::new(false)).expect("soak run");
    let at_end = rss_bytes();
    let after_warmup = marks.get();
    println!(
        "{} periods at 1 kHz ({total} s simulated) in {:.0} s: resident {} kB after {warm} s, {} kB \
         after {total} s: growth {} kB; hold periods {}, missed deadlines {}",
        s.periods,
        t0.elapsed().as_secs_f64(),
        after_warmup / 1024,
        at_end / 1024,
        (at_end as i64 - after_warmup as i64) / 1024,
        s.hold_periods,
        s.missed_deadlines,
    );
    std::fs::remove_dir_all(&dir).ok();
}
