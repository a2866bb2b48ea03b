//! Landing a payload on the seabed (a scenario's `seabed`): lowered at a steady speed through a
//! sea while the winch compensates, it touches down near that speed, and the seabed then holds it.

use heavecomp_core::pipeline::ControllerConfig;
use heavecomp_sim::operator::OperatorCommand;
use heavecomp_sim::plant::hydraulic::load::CableParams;
use heavecomp_sim::plant::hydraulic::HydraulicParams;
use heavecomp_sim::plant::PlantConfig;
use heavecomp_sim::reference::ReferenceConfig;
use heavecomp_sim::seabed::Seabed;
use heavecomp_sim::{run, RunResult, Scenario};

fn lowering(amplitude_rev: f64, seabed: Option<Seabed>, plant: PlantConfig) -> Scenario {
    Scenario {
        controller: ControllerConfig::default(),
        plant,
        reference: ReferenceConfig::Sine {
            freq_hz: 0.1,
            amplitude_rev,
            offset_rev: 0.0,
        },
        operator: Some(OperatorCommand {
            pay_out_mps: vec![[2.0, 0.2]],
            limits: None,
        }),
        seabed,
        duration_s: Some(30.0),
        ..Default::default()
    }
}

/// The payload's height in the earth's frame from the trace: its motion about the commanded line
/// (`payload_m`) less the line.
fn earth_height_m(r: &RunResult, k: usize, line_mps: f64, from_s: f64) -> f64 {
    r.trace.payload_m[k] - line_mps * (r.trace.time_s[k] - from_s).max(0.0)
}

#[test]
fn a_still_ship_lands_the_payload_near_the_lowering_speed() {
    let r = run(&lowering(
        0.0,
        Some(Seabed::at(3.0)),
        PlantConfig::cable(300.0),
    ))
    .unwrap();
    let t = r.touchdown.expect("it reaches the seabed");
    // 3 m at 0.2 m/s from 2 s, the winch's lag behind the command, the payload's bounce on 300 m
    assert!((16.0..18.0).contains(&t.time_s), "{t:?}");
    assert!((0.1..0.35).contains(&t.speed_mps), "{t:?}");
    // the seabed holds it (pressed in by its weight over k_s) and the line paid out on slackens
    let end = r.trace.len() - 1;
    let rest = -3.0 - 903.0 * heavecomp_core::units::G / 1e6;
    assert!(
        (earth_height_m(&r, end, 0.2, 2.0) - rest).abs() < 0.01,
        "{}",
        earth_height_m(&r, end, 0.2, 2.0)
    );
    assert!(r.trace.tension_n[end] < 100.0, "{}", r.trace.tension_n[end]);
}

#[test]
fn the_touchdown_speed_is_the_payloads_own_in_the_earths_frame() {
    // a heaving ship: the payload's earth-frame speed over the sample in which it reaches the
    // seabed's depth, in the same run without a seabed there (its motion up to the contact is the
    // same; the seabed stops it within the sample)
    for amplitude in [0.5, 1.0] {
        let t = run(&lowering(
            amplitude,
            Some(Seabed::at(3.0)),
            PlantConfig::cable(300.0),
        ))
        .unwrap()
        .touchdown
        .unwrap();
        let free = run(&lowering(amplitude, None, PlantConfig::cable(300.0))).unwrap();
        let k = free
            .trace
            .time_s
            .iter()
            .position(|&s| s >= t.time_s)
            .unwrap();
        let (before, after) = (
            earth_height_m(&free, k - 1, 0.2, 2.0),
            earth_height_m(&free, k, 0.2, 2.0),
        );
        assert!(before > -3.0 && after <= -3.0, "{before} {after}");
        let fall = (before - after) / 0.05;
        assert!((t.speed_mps - fall).abs() < 0.05, "{t:?} {fall}");
    }
}

#[test]
fn no_touchdown_above_the_seabed_and_a_seabed_needs_a_payload() {
    let r = run(&lowering(
        0.0,
        Some(Seabed::at(100.0)),
        PlantConfig::cable(300.0),
    ))
    .unwrap();
    assert_eq!(r.touchdown, None);
    assert_eq!(r.trace.len(), 601);
    let e = run(&lowering(
        0.0,
        Some(Seabed::at(3.0)),
        PlantConfig::default(),
    ))
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("seabed"), "{e}");
}

/// Hauling the payload up through the splash zone (from 4 m deep at 0.5 m/s, a still ship): deep
/// down the cable carries its weight less its buoyancy (m g − ρ g V), out of the water all of it,
/// and the change happens as the payload crosses the surface.
#[test]
fn lifting_through_the_splash_zone_takes_the_buoyancy_away() {
    use heavecomp_sim::plant::hydraulic::payload::WaterParams;
    let water = WaterParams {
        start_depth_m: 4.0,
        ..Default::default()
    };
    let plant = PlantConfig::Hydraulic(Box::new(HydraulicParams::on_cable(
        CableParams {
            length_m: 50.0,
            damping_ratio: 0.2,
            water: Some(water),
            ..Default::default()
        },
        true,
    )));
    let r = run(&Scenario {
        plant,
        reference: ReferenceConfig::Sine {
            freq_hz: 0.1,
            amplitude_rev: 0.0,
            offset_rev: 0.0,
        },
        operator: Some(OperatorCommand {
            pay_out_mps: vec![[2.0, -0.5]],
            limits: None,
        }),
        duration_s: Some(20.0),
        ..Default::default()
    })
    .unwrap();
    let at = |t: f64| r.trace.tension_n[(t / 0.05) as usize];
    let g = heavecomp_core::units::G;
    let (wet, dry) = (903.0 * g - 1025.0 * g * 0.5, 903.0 * g);
    assert!((at(1.5) - wet).abs() < 0.03 * wet, "{} vs {wet}", at(1.5));
    assert!((at(19.0) - dry).abs() < 0.03 * dry, "{} vs {dry}", at(19.0));
    // the payload reaches the surface (its top at 3.5 m) at about 9 s and is out by about 11 s
    assert!(at(8.0) < wet + 0.2 * (dry - wet) && at(12.5) > dry - 0.2 * (dry - wet));
}
