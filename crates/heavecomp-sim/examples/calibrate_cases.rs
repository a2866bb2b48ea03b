//! Calibrates the free amplitudes of the reconstructed thesis cases ([`CaseParams`]) so that the
//! thesis PID on the reproduction's testbed (the identified plant with its loop latency,
//! [`TESTBED_LATENCY_S`]) gives the testbed PID's tracking error (§4.4.2): Benchmark 0.01911, A
//! 0.01704, B 0.07235, C 0.1528 rev. A first (B and C contain it), then the others; each amplitude by
//! bisection (the error grows monotonically with it). It also prints what Table 3.1's full scale
//! (2.5 m peak) would give. An optional argument is another loop latency [s] to calibrate with (0:
//! none, as the constants were before the latency was identified).
//! `cargo run --release -p heavecomp-sim --example calibrate_cases [-- LATENCY_S]`
use heavecomp_core::pid::PidConfig;
use heavecomp_core::pipeline::ControllerConfig;
use heavecomp_sim::cases::{CaseParams, ThesisCase};
use heavecomp_sim::plant::identified::TESTBED_LATENCY_S;
use heavecomp_sim::reference::ReferenceConfig;
use heavecomp_sim::{run, Scenario};

fn pid_error(case: ThesisCase, p: &CaseParams, latency_s: f64) -> f64 {
    let n = (case.duration_s() / 0.05) as usize + 1;
    let h = case.heave_m_with(p, false, 0.05, n).unwrap();
    let (from, to) = case.score_window_s();
    let s = Scenario {
        controller: ControllerConfig::Pid(PidConfig::default()),
        reference: ReferenceConfig::Heave {
            t_s: (0..n).map(|k| k as f64 * 0.05).collect(),
            heave_m: h,
        },
        score_from_s: Some(from),
        score_to_s: Some(to),
        command_delay_s: latency_s,
        ..Default::default()
    };
    run(&s).unwrap().metrics.error_std_rev
}

fn bisect(
    base: CaseParams,
    error: impl Fn(&CaseParams) -> f64,
    target: f64,
    set: impl Fn(&mut CaseParams, f64),
    lo: f64,
    hi: f64,
) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        let mut p = base;
        set(&mut p, mid);
        if error(&p) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn main() {
    let latency_s = match std::env::args().nth(1) {
        None => TESTBED_LATENCY_S,
        Some(a) => a
            .parse::<f64>()
            .ok()
            .filter(|v| (0.0..0.05).contains(v))
            .unwrap_or_else(|| {
                eprintln!("calibrate_cases: the latency {a:?} must be seconds in [0, 0.05)");
                std::process::exit(2)
            }),
    };
    let full = CaseParams {
        a_peak_m: heavecomp_sim::cases::TABLE_3_1_PEAK_M,
        ..CaseParams::CALIBRATED
    };
    println!(
        "A at Table 3.1 scale (2.5 m peak): PID {:.5} rev (testbed 0.01704)",
        pid_error(ThesisCase::A, &full, latency_s)
    );
    // (case, the testbed PID's error [rev], the amplitude it fixes, bisection bracket)
    type Amplitude = fn(&mut CaseParams) -> &mut f64;
    let steps: [(ThesisCase, f64, Amplitude, f64, f64); 4] = [
        (ThesisCase::A, 0.01704, |p| &mut p.a_peak_m, 0.1, 6.0),
        (
            ThesisCase::Benchmark,
            0.01911,
            |p| &mut p.benchmark_peak_m,
            0.1,
            6.0,
        ),
        (ThesisCase::B, 0.07235, |p| &mut p.b_amplitude_m, 0.0, 2.0),
        (ThesisCase::C, 0.1528, |p| &mut p.c_amplitude_m, 0.0, 2.0),
    ];
    let mut p = CaseParams::CALIBRATED;
    for (case, target, amplitude, lo, hi) in steps {
        let error = |q: &CaseParams| pid_error(case, q, latency_s);
        *amplitude(&mut p) = bisect(p, error, target, |q, v| *amplitude(q) = v, lo, hi);
    }
    println!(
        "CaseParams {{ a_peak_m: {:.3}, benchmark_peak_m: {:.3}, b_amplitude_m: {:.3}, c_amplitude_m: {:.3} }}",
        p.a_peak_m, p.benchmark_peak_m, p.b_amplitude_m, p.c_amplitude_m
    );
}
