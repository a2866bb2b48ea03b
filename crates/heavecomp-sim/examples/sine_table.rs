//! Prints the Table 4.4 comparison (sine tracking, 2 rev, 20 s scored from 2 s) on the identified
//! plant: `cargo run --release -p heavecomp-sim --example sine_table`.
use heavecomp_core::pid::PidConfig;
use heavecomp_core::pipeline::ControllerConfig;
use heavecomp_sim::reference::ReferenceConfig;
use heavecomp_sim::{run, Scenario};

fn main() {
    let thesis = [
        (0.1, 0.0279, 0.0298),
        (0.125, 0.0242, 0.0457),
        (0.15, 0.0270, 0.0651),
        (0.2, 0.0360, 0.1076),
    ];
    println!("freq_hz  mpc_rev (thesis)   pid_rev (thesis)   pid/mpc");
    for (f, mpc_t, pid_t) in thesis {
        let sc = |controller| Scenario {
            controller,
            reference: ReferenceConfig::Sine {
                freq_hz: f,
                amplitude_rev: 2.0,
                offset_rev: 0.0,
            },
            duration_s: Some(20.0),
            score_from_s: Some(2.0),
            ..Default::default()
        };
        let m = run(&sc(ControllerConfig::default()))
            .unwrap()
            .metrics
            .error_std_rev;
        let p = run(&sc(ControllerConfig::Pid(PidConfig::default())))
            .unwrap()
            .metrics
            .error_std_rev;
        println!(
            "{f:<8} {m:.4} ({mpc_t:.4})    {p:.4} ({pid_t:.4})    {:.2}",
            p / m
        );
    }
}
