//! Every configuration in examples/rt parses and passes its checks, so the documented examples
//! cannot rot: `rt-*.toml` as a runtime configuration, `hil-*.toml` as a HIL plant's.

use heavecomp_rt::config::RtConfig;
use heavecomp_rt::hil::HilConfig;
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
            RtConfig::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else if name.starts_with("hil-") {
            let text = std::fs::read_to_string(&path).unwrap();
            toml::from_str::<HilConfig>(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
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
