//! Replays a heave record or a motion-sensor log as TSS1 or `$PSXN,23` datagrams at real time
//! (or `speed` × real time), as an MRU would send them.
//!
//! Inputs: a CSV with `time_s, heave_m` (heave positive up; optional `roll_deg`, `pitch_deg`;
//! rows with a non-finite heave, the −999.99 sentinel or `flag_primary = 9` are skipped), or a log
//! of `ISO-timestamp sentence` lines (`.nmea`, `.nmea.gz`, like the Seapath log in shared/data) whose
//! `$PSXN,23` sentences are decoded by the core's parser. With `rate_hz` the record is resampled
//! by linear interpolation between neighbouring samples (never across a gap longer than three
//! median intervals: a gap stays a gap, the runtime must see it).

use crate::config::{address, MotionFormat};
use crate::runtime::{sender, RtError};
use heavecomp_core::mru::{nmea, tss1};
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// One motion sample of a record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time [s] from the record's start.
    pub t_s: f64,
    /// Heave [m], positive up.
    pub heave_m: f64,
    /// Roll [deg].
    pub roll_deg: f64,
    /// Pitch [deg].
    pub pitch_deg: f64,
}

/// What to replay, where.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayConfig {
    /// The record.
    pub input: PathBuf,
    /// Datagram format.
    pub format: MotionFormat,
    /// Destination.
    pub to: String,
    /// Resample to this rate [Hz] (default: the record's own instants).
    pub rate_hz: Option<f64>,
    /// Replay speed (1 = real time).
    pub speed: f64,
    /// Start this far into the record [s].
    pub start_s: f64,
    /// Replay this long [s] (default: to the end).
    pub duration_s: Option<f64>,
}

fn data_err(path: &Path, msg: String) -> RtError {
    RtError::Io {
        what: path.display().to_string(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, msg),
    }
}

/// Reads a record (module docs give the formats).
pub fn read_record(path: &Path) -> Result<Vec<Sample>, RtError> {
    let file = std::fs::File::open(path).map_err(|source| RtError::Io {
        what: path.display().to_string(),
        source,
    })?;
    let name = path.to_string_lossy().to_lowercase();
    let reader: Box<dyn Read> = if name.ends_with(".gz") {
        Box::new(flate2::read::GzDecoder::new(file))
    } else {
        Box::new(file)
    };
    let lines = BufReader::new(reader).lines();
    let samples = if name.ends_with(".nmea") || name.ends_with(".nmea.gz") {
        read_log(path, lines)?
    } else {
        read_csv(path, lines)?
    };
    if samples.len() < 2 {
        return Err(data_err(path, "fewer than 2 usable samples".into()));
    }
    if let Some(w) = samples.windows(2).find(|w| w[1].t_s <= w[0].t_s) {
        return Err(data_err(
            path,
            format!("time does not increase at t = {} s", w[1].t_s),
        ));
    }
    Ok(samples)
}

fn read_csv(
    path: &Path,
    mut lines: impl Iterator<Item = std::io::Result<String>>,
) -> Result<Vec<Sample>, RtError> {
    let io = |source| RtError::Io {
        what: path.display().to_string(),
        source,
    };
    let header = lines
        .next()
        .ok_or_else(|| data_err(path, "empty file".into()))?
        .map_err(io)?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |n: &str| cols.iter().position(|c| *c == n);
    let (Some(it), Some(ih)) = (col("time_s"), col("heave_m")) else {
        return Err(data_err(path, "needs columns time_s and heave_m".into()));
    };
    let (ir, ip, iflag) = (col("roll_deg"), col("pitch_deg"), col("flag_primary"));
    let mut out = Vec::new();
    for (n, line) in lines.enumerate() {
        let line = line.map_err(io)?;
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: Option<usize>| {
            i.and_then(|i| f.get(i))
                .and_then(|v| v.trim().parse::<f64>().ok())
        };
        let (Some(t), Some(h)) = (num(Some(it)), num(Some(ih))) else {
            return Err(data_err(
                path,
                format!("line {}: time_s or heave_m is not a number", n + 2),
            ));
        };
        if !h.is_finite() || h <= -999.0 || num(iflag) == Some(9.0) {
            continue;
        }
        out.push(Sample {
            t_s: t,
            heave_m: h,
            roll_deg: num(ir).unwrap_or(0.0),
            pitch_deg: num(ip).unwrap_or(0.0),
        });
    }
    Ok(out)
}

/// Seconds since midnight of an ISO `YYYY-MM-DDTHH:MM:SS.ffffffZ` timestamp (records are shorter
/// than a day; a wrap past midnight is carried by the caller).
fn iso_seconds(ts: &str) -> Option<f64> {
    let time = ts.split('T').nth(1)?.trim_end_matches('Z');
    let mut p = time.split(':');
    let h: f64 = p.next()?.parse().ok()?;
    let m: f64 = p.next()?.parse().ok()?;
    let s: f64 = p.next()?.parse().ok()?;
    Some(h * 3600.0 + m * 60.0 + s)
}

fn read_log(
    path: &Path,
    lines: impl Iterator<Item = std::io::Result<String>>,
) -> Result<Vec<Sample>, RtError> {
    let cfg = nmea::Psxn23Config::default();
    let (mut out, mut t_first, mut day) = (Vec::new(), None, 0.0);
    let mut last = f64::NEG_INFINITY;
    for line in lines {
        let line = line.map_err(|source| RtError::Io {
            what: path.display().to_string(),
            source,
        })?;
        let Some((ts, sentence)) = line.split_once(' ') else {
            continue;
        };
        let Ok(s) = nmea::parse_psxn23(sentence.trim().as_bytes(), &cfg) else {
            continue;
        };
        let Some(mut t) = iso_seconds(ts) else {
            continue;
        };
        t += day;
        if t < last - 43_200.0 {
            day += 86_400.0;
            t += 86_400.0;
        }
        last = t;
        let t0 = *t_first.get_or_insert(t);
        out.push(Sample {
            t_s: t - t0,
            heave_m: s.heave_m,
            roll_deg: s.roll_deg,
            pitch_deg: s.pitch_deg,
        });
    }
    Ok(out)
}

/// The samples at `rate_hz`, interpolated between neighbours closer than three median intervals.
pub fn resample(s: &[Sample], rate_hz: f64) -> Vec<Sample> {
    let mut dts: Vec<f64> = s.windows(2).map(|w| w[1].t_s - w[0].t_s).collect();
    dts.sort_by(|a, b| a.total_cmp(b));
    let gap = 3.0 * dts[dts.len() / 2];
    let (t_end, dt) = (s[s.len() - 1].t_s, 1.0 / rate_hz);
    let mut out = Vec::with_capacity((t_end * rate_hz) as usize + 1);
    let mut j = 0;
    let mut k = 0u64;
    loop {
        let t = s[0].t_s + k as f64 * dt;
        if t > t_end {
            break;
        }
        while j + 2 < s.len() && s[j + 1].t_s < t {
            j += 1;
        }
        let (a, b) = (s[j], s[j + 1]);
        if b.t_s - a.t_s <= gap && t >= a.t_s && t <= b.t_s {
            let w = (t - a.t_s) / (b.t_s - a.t_s);
            let lerp = |x: f64, y: f64| x + w * (y - x);
            out.push(Sample {
                t_s: t,
                heave_m: lerp(a.heave_m, b.heave_m),
                roll_deg: lerp(a.roll_deg, b.roll_deg),
                pitch_deg: lerp(a.pitch_deg, b.pitch_deg),
            });
        }
        k += 1;
    }
    out
}

/// One datagram for a sample.
pub fn encode(s: &Sample, format: MotionFormat, out: &mut Vec<u8>) {
    out.clear();
    match format {
        MotionFormat::Tss1 => {
            let mut m = [0u8; 27];
            tss1::format(s.heave_m, s.roll_deg, s.pitch_deg, true, &mut m);
            out.extend_from_slice(&m);
        }
        MotionFormat::Psxn23 => {
            // the Seapath convention: heave positive down
            let body = format!(
                "PSXN,23,{:.2},{:.2},0.00,{:.2}",
                s.roll_deg, s.pitch_deg, -s.heave_m
            );
            let cs = body.bytes().fold(0u8, |a, b| a ^ b);
            out.extend_from_slice(format!("${body}*{cs:02X}\r\n").as_bytes());
        }
    }
}

/// Replays at real time; returns the number of datagrams sent.
pub fn run(cfg: &ReplayConfig, stop: &AtomicBool) -> Result<u64, RtError> {
    if !(cfg.speed > 0.0 && cfg.speed.is_finite()) {
        return Err(RtError::Control(format!(
            "speed = {} must be > 0",
            cfg.speed
        )));
    }
    if let Some(r) = cfg.rate_hz {
        if !(r > 0.0 && r <= 1000.0) {
            return Err(RtError::Control(format!(
                "rate_hz = {r} must be in (0, 1000]"
            )));
        }
    }
    let mut s = read_record(&cfg.input)?;
    if let Some(r) = cfg.rate_hz {
        s = resample(&s, r);
    }
    let end = cfg.duration_s.map_or(f64::INFINITY, |d| cfg.start_s + d);
    s.retain(|x| x.t_s >= cfg.start_s && x.t_s <= end);
    let to = address("to", &cfg.to)?;
    let sock = sender(to, "replay socket")?;
    let t0 = Instant::now();
    let mut buf = Vec::with_capacity(64);
    let mut sent = 0;
    for x in &s {
        if stop.load(Ordering::Relaxed) {
            break;
        }
        let at = t0 + Duration::from_secs_f64((x.t_s - cfg.start_s) / cfg.speed);
        let now = Instant::now();
        if at > now {
            std::thread::sleep(at - now);
        }
        encode(x, cfg.format, &mut buf);
        if sock.send_to(&buf, to).is_ok() {
            sent += 1;
        }
    }
    Ok(sent)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::MotionConfig;
    use crate::motion::{Motion, MotionInput};

    #[test]
    fn encoded_datagrams_decode_to_the_same_heave() {
        let s = Sample {
            t_s: 0.0,
            heave_m: 1.23,
            roll_deg: 2.0,
            pitch_deg: -1.0,
        };
        let mut buf = Vec::new();
        for format in [MotionFormat::Tss1, MotionFormat::Psxn23] {
            encode(&s, format, &mut buf);
            let input = MotionInput::new(&MotionConfig::of_format(format));
            assert_eq!(input.decode(&buf), Motion::Heave(1.23), "{format:?}");
        }
    }

    #[test]
    fn resampling_interpolates_but_keeps_gaps() {
        let mk = |t: f64| Sample {
            t_s: t,
            heave_m: t,
            roll_deg: 0.0,
            pitch_deg: 0.0,
        };
        let s: Vec<Sample> = [0.0, 1.0, 2.0, 3.0, 10.0, 11.0].map(mk).to_vec();
        let r = resample(&s, 4.0);
        assert!(r.iter().all(|x| (x.heave_m - x.t_s).abs() < 1e-12));
        assert!(
            !r.iter().any(|x| x.t_s > 3.0 && x.t_s < 10.0),
            "no samples in the gap"
        );
        assert!(r.iter().any(|x| (x.t_s - 10.5).abs() < 1e-9));
    }

    #[test]
    fn iso_timestamps() {
        assert_eq!(iso_seconds("2014-08-01T00:10:24.525000Z"), Some(624.525));
        assert_eq!(iso_seconds("garbage"), None);
    }
}
