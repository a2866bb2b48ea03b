//! What the rig tests share: a key file for the authenticated plant protocol, and the ship.

use heavecomp_hil::ship::HeaveConfig;
use heavecomp_rt::config::MotionFormat;
use heavecomp_sim::reference::ReferenceConfig;
use std::path::PathBuf;

/// The ship of the fault and telemetry tests: a 0.6 m heave at 0.1 Hz, TSS1 at 20 Hz to the
/// runtime's default motion port.
#[allow(dead_code)] // (not every test binary uses it)
pub fn sine_ship() -> HeaveConfig {
    HeaveConfig {
        reference: ReferenceConfig::Sine {
            freq_hz: 0.1,
            amplitude_rev: 0.6 / heavecomp_core::units::M_PER_REV,
            offset_rev: 0.0,
        },
        send_to: "127.0.0.1:5600".into(),
        format: MotionFormat::Tss1,
        rate_hz: 20.0,
        score_from_s: None,
        score_to_s: None,
    }
}

/// A key file holding `hex`, readable by its owner only, in a directory of this test process.
pub fn key_file(name: &str, hex: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("heavecomp-rig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // written aside and renamed, so a test reading it while another writes sees a whole key
    let tmp = dir.join(format!("{name}.{:?}", std::thread::current().id()));
    std::fs::write(&tmp, hex).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&tmp, std::fs::Permissions::from_mode(0o600)).unwrap();
    }
    let f = dir.join(name);
    std::fs::rename(&tmp, &f).unwrap();
    f
}

/// The rigs' key: 0f 0f … 0f.
#[allow(dead_code)] // (not every test binary uses it)
pub fn rig_key() -> PathBuf {
    key_file("rig.key", &"0f".repeat(32))
}
