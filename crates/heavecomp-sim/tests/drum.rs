//! A layered drum (a scenario's `drum`, `heavecomp_core::drum`): paying out through four layer
//! changes while compensating, the error in metres of line stays what it is on a single-layer drum
//! when the set-point follows the layers, and grows with the radius when it does not.

use heavecomp_core::drum::{Drum, DrumConfig};
use heavecomp_sim::operator::OperatorCommand;
use heavecomp_sim::reference::ReferenceConfig;
use heavecomp_sim::{run, RunResult, Scenario};

/// A 0.1 Hz, 1.5 rev heave while the operator pays out 2 m/s from 5 s to 95 s: 180 m, from the
/// outer layer of a full 5-layer drum (124 m) into the next.
fn paying_out(drum: Option<DrumConfig>) -> RunResult {
    let r = run(&Scenario {
        reference: ReferenceConfig::Sine {
            freq_hz: 0.1,
            amplitude_rev: 1.5,
            offset_rev: 0.0,
        },
        operator: Some(OperatorCommand {
            pay_out_mps: vec![[5.0, 2.0], [95.0, 0.0]],
            limits: None,
        }),
        drum,
        duration_s: Some(100.0),
        score_from_s: Some(10.0),
        ..Default::default()
    })
    .unwrap();
    assert!(r.fault.is_none());
    r
}

#[test]
fn the_set_point_follows_the_layers() {
    let layered_drum = DrumConfig::default();
    // a single layer of the layered drum's mean radius over the 180 m: the same metres per
    // revolution on average (every error in revolutions costs r metres per radian)
    let turns = Drum::new(&layered_drum).unwrap().rev_for_line(180.0);
    let single = paying_out(Some(DrumConfig {
        first_layer_diameter_m: 180.0 / (turns * std::f64::consts::PI),
        layers: 1,
        width_m: 5.0,
        ..Default::default()
    }));
    let layered = paying_out(Some(layered_drum));
    let fixed = paying_out(Some(DrumConfig {
        fixed_radius: true,
        ..Default::default()
    }));
    let [s, l, f] = [&single, &layered, &fixed].map(|r| r.metrics.error_std_m);
    assert!((l / s - 1.0).abs() < 0.1, "single {s} m, layered {l} m");
    // 180 m at the outer layer's radius is 4 % short once the wire is on the inner one
    assert!(f > 5.0 * s, "fixed radius {f} m against {s} m");
    // the metres of a layered drum are its own, not revolutions × π · 0.4064 m
    let nominal = layered.metrics.error_std_rev * heavecomp_core::units::M_PER_REV;
    assert!(
        (layered.metrics.error_std_m / nominal - 1.0).abs() > 0.05,
        "{nominal}"
    );
}

#[test]
fn an_open_loop_run_takes_no_drum() {
    let e = run(&Scenario {
        reference: ReferenceConfig::VoltageSteps {
            levels_v: vec![7.0],
            hold_s: 1.0,
        },
        drum: Some(DrumConfig::default()),
        ..Default::default()
    })
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("drum"), "{e}");
}
