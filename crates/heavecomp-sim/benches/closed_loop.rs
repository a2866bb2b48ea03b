//! Whole closed-loop runs: 450 s (the length of the thesis's test cases) of the thesis MPC and PID
//! with a 1 ms plant step, heave-like two-tone reference: on the identified plant, and the MPC on
//! the hydraulic plant unloaded and with 1800 N·m through the counter-balance valve.
//! Run: `cargo bench -p heavecomp-sim --bench closed_loop`.
use criterion::{criterion_group, criterion_main, Criterion};
use heavecomp_core::pid::PidConfig;
use heavecomp_core::pipeline::ControllerConfig;
use heavecomp_sim::plant::hydraulic::HydraulicParams;
use heavecomp_sim::plant::PlantConfig;
use heavecomp_sim::reference::ReferenceConfig;
use heavecomp_sim::{run, Scenario};
use std::hint::black_box;

fn heave_like() -> ReferenceConfig {
    // 7.5 s and 4.3 s swells (thesis Table 3.1 period), 20 Hz samples for 450 s
    let t: Vec<f64> = (0..=9000).map(|k| k as f64 * 0.05).collect();
    let h = t
        .iter()
        .map(|t| {
            1.2 * (std::f64::consts::TAU * t / 7.5).sin()
                + 0.4 * (std::f64::consts::TAU * t / 4.3 + 1.0).sin()
        })
        .collect();
    ReferenceConfig::Heave { t_s: t, heave_m: h }
}

fn bench_runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("closed_loop_450s");
    g.sample_size(20);
    let loaded = HydraulicParams::loaded(1800.0, true);
    let hydraulic = |p: HydraulicParams| PlantConfig::Hydraulic(Box::new(p));
    for (name, controller, plant) in [
        ("mpc", ControllerConfig::default(), PlantConfig::default()),
        (
            "pid",
            ControllerConfig::Pid(PidConfig::default()),
            PlantConfig::default(),
        ),
        (
            "mpc_hydraulic",
            ControllerConfig::default(),
            hydraulic(HydraulicParams::default()),
        ),
        (
            "mpc_hydraulic_1800nm_cbv",
            ControllerConfig::default(),
            hydraulic(loaded.clone()),
        ),
    ] {
        let s = Scenario {
            controller,
            plant,
            reference: heave_like(),
            duration_s: Some(450.0),
            ..Default::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| black_box(run(black_box(&s)).unwrap().metrics))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_runs);
criterion_main!(benches);
