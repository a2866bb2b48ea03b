//! Every configuration in examples/rt passes the start-up checks (`heavecomp-rt check`,
//! `heavecomp-hil check`), so the
//! documented examples cannot rot: `rt-*.toml` as a runtime configuration, `hil-*.toml` as a HIL
//! plant's.

use heavecomp_hil::plant::{self as hil, HilConfig};
use heavecomp_rt::auth::Key;
use heavecomp_rt::config::RtConfig;
use heavecomp_rt::runtime;
use std::path::Path;

/// Each example, as a user runs it: copied beside a key made by `heavecomp-rt keygen`'s
/// [`Key::write_new`] (the repository holds no key), loaded as the binaries load it.
#[test]
fn every_example_configuration_loads() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/rt");
    let work = std::env::temp_dir().join(format!("heavecomp-examples-{}", std::process::id()));
    std::fs::create_dir_all(&work).unwrap();
    Key::generate()
        .unwrap()
        .write_new(&work.join("plant.key"))
        .unwrap();
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if !name.ends_with(".toml") {
            continue;
        }
        let copy = work.join(&name);
        std::fs::copy(&path, &copy).unwrap();
        if name.starts_with("rt-") {
            let cfg = RtConfig::load(&copy).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(cfg.plant.key_file.is_some(), "{name}: not authenticated");
            runtime::check(&cfg).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else if name.starts_with("hil-") {
            let cfg = HilConfig::load(&copy).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(cfg.key_file.is_some(), "{name}: not authenticated");
            hil::check(&cfg).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else {
            panic!("{name}: neither rt-*.toml nor hil-*.toml");
        }
        seen += 1;
    }
    // without the key beside them, they say what to do
    let e = runtime::check(&RtConfig::load(&dir.join("rt-20hz.toml")).unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("plant.key_file: ") && e.contains("plant.key"),
        "{e}"
    );
    std::fs::remove_dir_all(&work).ok();
    assert!(
        seen >= 5,
        "{seen} example configurations in {}",
        dir.display()
    );
}

#[test]
fn a_heave_without_a_length_of_its_own_needs_a_duration() {
    let text = "insecure_v1 = true\n[heave]\nreference = {kind = \"sine\", freq_hz = 0.1, amplitude_rev = 1.0}\n";
    let mut cfg = toml::from_str::<HilConfig>(text).unwrap();
    let e = hil::check(&cfg).unwrap_err().to_string();
    assert!(e.contains("duration_s"), "{e}");
    cfg.duration_s = Some(10.0);
    hil::check(&cfg).unwrap();
    // a thesis case has its own (240 s)
    let case = "insecure_v1 = true\n[heave]\nreference = {kind = \"case\", case = \"a\"}\n";
    hil::check(&toml::from_str::<HilConfig>(case).unwrap()).unwrap();
}

#[test]
fn the_hil_plant_needs_a_key_or_insecure_v1() {
    let e = hil::check(&HilConfig::default()).unwrap_err().to_string();
    assert!(
        e.starts_with("key_file: the plant protocol is authenticated"),
        "{e}"
    );
    let both = HilConfig {
        key_file: Some("plant.key".into()),
        insecure_v1: true,
        ..Default::default()
    };
    let e = hil::check(&both).unwrap_err().to_string();
    assert!(e.starts_with("insecure_v1: give key_file"), "{e}");
}
