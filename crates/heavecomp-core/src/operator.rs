//! The operator's command superposed on the heave compensation: the line the operator has paid
//! out, and its preview, held. The same code runs in the simulator (a scenario's `operator`) and is
//! what a runtime adds to the heave's set-point.
//!
//! ```text
//! ℓ(k+1) = ℓ(k) + v(k)·ts                      the commanded line [rev of drum], v the joystick's speed
//! window'(i) = window(i) + ℓ(k) + i·v(k)·ts      i = 0…len−1: the heave's preview plus the command
//!                                                as it is known (held), never the joystick's future
//! ```

/// The commanded line and its held preview.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CommandedLine {
    line_rev: f64,
    speed_rps: f64,
}

impl CommandedLine {
    /// The line paid out so far [rev of drum] (+ pays out).
    pub fn line_rev(&self) -> f64 {
        self.line_rev
    }

    /// Takes the joystick's speed now [rev of drum per s]: the line then grows at it until the
    /// next sample ([`Self::advance`]). A speed that is not finite is taken as 0 (stop).
    pub fn command(&mut self, speed_rps: f64) {
        self.speed_rps = if speed_rps.is_finite() {
            speed_rps
        } else {
            0.0
        };
    }

    /// One sample of `ts_s` at the commanded speed.
    pub fn advance(&mut self, ts_s: f64) {
        self.line_rev += self.speed_rps * ts_s;
    }

    /// `out[i] = window[i] + ℓ + i·v·ts` (the shorter of the two lengths).
    pub fn add_to(&self, window: &[f64], ts_s: f64, out: &mut [f64]) {
        for (i, (o, w)) in out.iter_mut().zip(window).enumerate() {
            *o = w + self.line_rev + i as f64 * self.speed_rps * ts_s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_integrates_the_command_and_the_preview_holds_it() {
        let mut c = CommandedLine::default();
        c.command(2.0);
        c.advance(0.5);
        assert_eq!(c.line_rev(), 1.0);
        let mut out = [0.0; 3];
        c.add_to(&[10.0, 10.0, 10.0], 0.5, &mut out);
        assert_eq!(out, [11.0, 12.0, 13.0]);
        c.command(f64::NAN); // a bad input stops the line, it does not poison it
        c.advance(0.5);
        assert_eq!(c.line_rev(), 1.0);
    }
}
