//! Runs scenarios with `heavecomp_sim::run` alone — no Python — and writes their traces and metrics
//! as JSON: the Rust side of the cross-language test (`tests/test_one_answer.py`), which demands
//! the same traces, bit for bit, from the Python API and the CLI.
//!
//! ```text
//! cargo run -p heavecomp-sim --example run_scenarios -- scenarios.json results.json
//! ```
//!
//! `scenarios.json` holds a list of scenarios as written (unresolved: `run` resolves them); each
//! result is `{"trace": {...}, "metrics": {...}}` or `{"error": "..."}`. Non-finite numbers are
//! written as JSON null.

use heavecomp_sim::{run, Scenario};
use serde_json::{json, Value};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, output] = args.as_slice() else {
        eprintln!("usage: run_scenarios SCENARIOS.json RESULTS.json");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(input).unwrap_or_else(|e| fail(&format!("{input}: {e}")));
    let scenarios: Vec<Scenario> =
        serde_json::from_str(&text).unwrap_or_else(|e| fail(&format!("{input}: {e}")));
    let results: Vec<Value> = scenarios
        .iter()
        .map(|s| match run(s) {
            Ok(r) => json!({"trace": r.trace, "metrics": r.metrics, "controller": r.controller}),
            Err(e) => json!({"error": e.to_string()}),
        })
        .collect();
    let out = serde_json::to_string(&results).unwrap_or_else(|e| fail(&e.to_string()));
    std::fs::write(output, out).unwrap_or_else(|e| fail(&format!("{output}: {e}")));
}

fn fail(msg: &str) -> ! {
    eprintln!("run_scenarios: {msg}");
    std::process::exit(1)
}
