//! Finds the first seed whose Test Case A record meets Table 3.1 (peak heave 2.5 m by scaling,
//! dominant period 7.5 s, peak velocity 2.1 m/s, each within 10 %).
//! `cargo run --release -p heavecomp-sim --example case_search`
use heavecomp_sim::sea::{spectrum::Gamma, RaoConfig, SeaState, Spectrum};

fn dominant_period_s(h: &[f64], ts: f64) -> f64 {
    // periodogram peak over 0.04–0.5 Hz in 0.0005 Hz steps
    let (mut best, mut fbest) = (0.0, 0.0);
    for i in 80..=1000 {
        let f = i as f64 * 0.0005;
        let (mut re, mut im) = (0.0, 0.0);
        for (k, v) in h.iter().enumerate() {
            let a = std::f64::consts::TAU * f * k as f64 * ts;
            re += v * a.cos();
            im += v * a.sin();
        }
        let p = re * re + im * im;
        if p > best {
            best = p;
            fbest = f;
        }
    }
    1.0 / fbest
}

fn main() {
    for seed in 1u64..400 {
        let s = SeaState {
            spectrum: Spectrum::Jonswap {
                hs_m: 1.0,
                tp_s: 7.5,
                gamma: Gamma::Value(3.3),
            },
            seed,
            rao: RaoConfig::default(),
            ..Default::default()
        };
        let h = s.winch_motion_m(0.05, 9000).unwrap();
        let peak = h.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let vmax = h
            .windows(2)
            .map(|w| ((w[1] - w[0]) / 0.05).abs())
            .fold(0.0, f64::max)
            / peak
            * 2.5;
        if (vmax / 2.1 - 1.0).abs() < 0.08 {
            let tdom = dominant_period_s(&h, 0.05);
            println!("seed {seed}: peak velocity {vmax:.3} m/s, dominant period {tdom:.2} s");
            if (tdom / 7.5 - 1.0).abs() < 0.08 {
                break;
            }
        }
    }
}
