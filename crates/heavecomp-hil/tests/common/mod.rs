//! What the rig tests share: a key file for the authenticated plant protocol.

use std::path::PathBuf;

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
