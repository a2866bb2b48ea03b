//! Every configuration in examples/rt passes the start-up checks (`heavecomp-rt check`,
//! `heavecomp-hil check`), so the
//! documented examples cannot rot: `rt-*.toml` as a runtime configuration, `hil-*.toml` as a HIL
//! plant's.

use heavecomp_hil::plant::{self as hil, HilConfig};
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::runtime;
use std::path::Path;

#[test]
fn every_example_configuration_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/rt");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.ends_with(".toml") {
            continue;
        }
        if name.starts_with("rt-") {
            let cfg = RtConfig::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
            runtime::check(&cfg).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else if name.starts_with("hil-") {
            let text = std::fs::read_to_string(&path).unwrap();
            let cfg = toml::from_str::<HilConfig>(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
            hil::check(&cfg).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else {
            panic!("{name}: neither rt-*.toml nor hil-*.toml");
        }
        seen += 1;
    }
    assert!(
        seen >= 5,
        "{seen} example configurations in {}",
        dir.display()
    );
}

#[test]
fn a_heave_without_a_length_of_its_own_needs_a_duration() {
    let text = "[heave]\nreference = {kind = \"sine\", freq_hz = 0.1, amplitude_rev = 1.0}\n";
    let mut cfg = toml::from_str::<HilConfig>(text).unwrap();
    let e = hil::check(&cfg).unwrap_err().to_string();
    assert!(e.contains("duration_s"), "{e}");
    cfg.duration_s = Some(10.0);
    hil::check(&cfg).unwrap();
    // a thesis case has its own (240 s)
    let case = "[heave]\nreference = {kind = \"case\", case = \"a\"}\n";
    hil::check(&toml::from_str::<HilConfig>(case).unwrap()).unwrap();
}
