//! A landing on the HIL rig in simulated time (`examples/scenarios/landing.toml`): the runtime runs
//! best from the scenario against the HIL plant, which relays the operator's joystick and mode
//! selector and has the seabed; writes the runtime's telemetry to the given file and prints the
//! plant's touchdown and the offline run's as JSON.
//!
//! ```text
//! cargo run --release -p heavecomp-hil --example landing -- OUT.jsonl
//! ```

use heavecomp_hil::from_scenario::{hil_config, rt_config, Sensor};
use heavecomp_hil::sim;
use heavecomp_rt::auth::Key;
use heavecomp_rt::config::MotionFormat;
use heavecomp_sim::Scenario;

fn main() {
    let out = std::env::args().nth(1).expect("usage: landing OUT.jsonl");
    let scenario: Scenario =
        toml::from_str(include_str!("../../../examples/scenarios/landing.toml"))
            .expect("the landing scenario");
    let dir = std::env::temp_dir().join(format!("heavecomp-landing-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let key = dir.join("plant.key");
    Key::generate()
        .and_then(|k| k.write_new(&key))
        .expect("a key file");
    let sensor = Sensor {
        format: MotionFormat::Tss1,
        rate_hz: 20.0,
        smoothing_samples: None,
    };
    let mut rt = rt_config(&scenario, sensor, &key).expect("the runtime's configuration");
    let hil = hil_config(&scenario, sensor, &key).expect("the plant's configuration");
    rt.telemetry.path = Some(out.into());
    let (summary, plant) = sim::run(&rt, &hil).expect("the simulated run");
    let offline = heavecomp_sim::run(&scenario).expect("the offline run");
    println!(
        "{}",
        serde_json::json!({
            "touchdown": plant.touchdown,
            "offline_touchdown": offline.touchdown,
            "rejected": summary.rejected,
            "hold_periods": summary.hold_periods,
        })
    );
    std::fs::remove_dir_all(&dir).ok();
}
