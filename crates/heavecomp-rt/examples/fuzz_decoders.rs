//! Fuzzes every decoder a datagram reaches — TSS1, `$PSXN,23`, the plant's feedback and command,
//! plain and authenticated (feedback versions 3 and 4, command version 2, under a fixed key) —
//! with random bytes and with valid messages mutated (bit flips, byte changes, truncation,
//! extension, splices), and the motion path behind them (the plausibility check) with what they
//! decode to. Counts panics (there must be none) and what the decoders made of the inputs.
//!
//! ```text
//! cargo run --release -p heavecomp-rt --example fuzz_decoders -- [N inputs, default 10000000] [seed]
//! ```
//!
//! Deterministic for a seed (a xorshift generator: the point is coverage of byte patterns, not
//! statistical quality).

use heavecomp_core::mru::{nmea, tss1};
use heavecomp_rt::auth::test_vector::{self, key};
use heavecomp_rt::auth::{self, COMMAND_V2_LEN, FEEDBACK_V4_LEN};
use heavecomp_rt::config::{MotionConfig, MotionFormat, MotionLimits};
use heavecomp_rt::motion::{Motion, MotionInput, Plausibility};
use heavecomp_rt::protocol::{Command, Feedback, COMMAND_LEN, FEEDBACK_LEN};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Valid messages of every kind, to mutate.
fn seeds() -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for (h, r, p, ok) in [
        (0.42, 1.0, -2.0, true),
        (-3.1, -10.0, 5.0, false),
        (99.99, 0.0, 0.0, true),
    ] {
        let mut m = [0u8; 27];
        tss1::format(h, r, p, ok, &mut m);
        out.push(m.to_vec());
    }
    out.push(b"$PSXN,23,0.35,-1.74,218.26,0.58*13\r\n".to_vec());
    out.push(b"$PSXN,23,-12.50,4.00,0.00,998.99*00".to_vec());
    let mut fb = [0u8; FEEDBACK_LEN];
    test_vector::FEEDBACK.encode(&mut fb);
    out.push(fb.to_vec());
    // the authenticated versions, valid under the vector's key
    for operator_mps in [None, Some(0.2)] {
        let mut signed = [0u8; FEEDBACK_V4_LEN];
        let feedback = Feedback {
            operator_mps,
            ..test_vector::FEEDBACK
        };
        let n = auth::encode_feedback(&feedback, test_vector::EPOCH, &key(), &mut signed);
        out.push(signed[..n].to_vec());
    }
    let mut signed_cmd = [0u8; COMMAND_V2_LEN];
    auth::encode_command(
        &test_vector::COMMAND,
        test_vector::EPOCH,
        &key(),
        &mut signed_cmd,
    );
    out.push(signed_cmd.to_vec());
    let mut cmd = [0u8; COMMAND_LEN];
    test_vector::COMMAND.encode(&mut cmd);
    out.push(cmd.to_vec());
    out
}

fn mutate(rng: &mut XorShift, seeds: &[Vec<u8>], buf: &mut Vec<u8>) {
    buf.clear();
    if rng.below(4) == 0 {
        let n = rng.below(64);
        buf.extend((0..n).map(|_| rng.next() as u8));
        return;
    }
    buf.extend_from_slice(&seeds[rng.below(seeds.len())]);
    for _ in 0..1 + rng.below(4) {
        match rng.below(5) {
            0 if !buf.is_empty() => {
                let i = rng.below(buf.len());
                buf[i] ^= 1 << rng.below(8);
            }
            1 if !buf.is_empty() => {
                let i = rng.below(buf.len());
                buf[i] = rng.next() as u8;
            }
            2 if !buf.is_empty() => buf.truncate(rng.below(buf.len())),
            3 => buf.extend((0..rng.below(8)).map(|_| rng.next() as u8)),
            _ => {
                let other = &seeds[rng.below(seeds.len())];
                let at = rng.below(other.len());
                buf.extend_from_slice(&other[at..]);
            }
        }
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: u64 = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(10_000_000);
    let seed: u64 = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(0x9E37_79B9_7F4A_7C15);
    let mut rng = XorShift(seed | 1);
    let seeds = seeds();
    let tss1_in = MotionInput::new(&MotionConfig::of_format(MotionFormat::Tss1));
    let psxn_in = MotionInput::new(&MotionConfig::of_format(MotionFormat::Psxn23));
    let mut plausible = Plausibility::new(MotionLimits::default(), 200.0);
    let key = key();
    let mut counts = [0u64; 5]; // panics, heaves, implausible, feedbacks, commands
    let mut buf = Vec::with_capacity(128);
    let t0 = Instant::now();
    for i in 0..n {
        mutate(&mut rng, &seeds, &mut buf);
        let now = i as f64 * 0.005;
        let r = catch_unwind(AssertUnwindSafe(|| {
            let _ = tss1::parse(&buf, &tss1::Tss1Config::default());
            let _ = nmea::parse_psxn23(&buf, &nmea::Psxn23Config::default());
            let mut out = [0u64; 4];
            for input in [&tss1_in, &psxn_in] {
                if let Motion::Heave(h) = input.decode(&buf) {
                    out[0] += 1;
                    out[1] += u64::from(plausible.check(h, now).is_err());
                }
            }
            out[2] += u64::from(Feedback::decode(&buf).is_ok());
            out[2] += u64::from(auth::decode_feedback(&buf, &key).is_ok());
            out[3] += u64::from(Command::decode(&buf).is_ok());
            out[3] += u64::from(auth::decode_command(&buf, &key).is_ok());
            out
        }));
        match r {
            Ok(out) => {
                for (c, o) in counts[1..].iter_mut().zip(out) {
                    *c += o;
                }
            }
            Err(_) => counts[0] += 1,
        }
    }
    let secs = t0.elapsed().as_secs_f64();
    let [panics, heaves, implausible, feedbacks, commands] = counts;
    println!(
        "{n} inputs in {secs:.1} s: {panics} panics; decoded {heaves} heaves ({implausible} \
         implausible), {feedbacks} feedbacks, {commands} commands"
    );
    if panics > 0 {
        std::process::exit(1);
    }
}
