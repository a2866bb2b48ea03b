//! The winch's line guard: overload protection (rendering), slack-wire detection and the drum's
//! end limits, applied to the set-point the controller tracks, with everything it adds included
//! (the heave's compensation, the operator's line, the rendered line). The same code runs in the
//! simulator (a scenario's `safety`) and the runtime (`[safety]`).
//!
//! ```text
//! overload:  T > T_max                → render: the set-point pays out at v_r until T < 0.9 T_max
//! ρ(k+1) = ρ(k) + v_r ts / M  while rendering        the rendered line [rev of drum], kept
//! slack:     T < T_slack              → reported (a slack wire can snap when it takes up again)
//! w(i) = window(i) + ρ(k) + i·v_r·ts/M [rendering]
//! window'(i) = soft(w(i))                            the end limits bound the line itself:
//! soft(w) = L − s e^{−(w − (L − s))/s}   for w > L − s (L = ℓ_max/M, s the slow-down), w below
//!                                        (and mirrored at ℓ_min): the set-point slows as it nears
//!                                        the end and never reaches it; s = 0 clamps hard
//! ```
//!
//! (M = π · 0.4064 m; the limits are metres of line from where it was at the start.) DNV-ST-0378
//! asks a heave-compensated lifting appliance for overload protection and end limits; rendering is
//! how AHC winches protect the wire against a snagged load or a snap load. Without a tension
//! reading the overload and slack checks are off (their state is kept) and the limits still hold.

use crate::error::{check_range, ConfigError};
use crate::units::M_PER_REV;
use alloc::format;
use serde::{Deserialize, Serialize};

/// The line guard's settings (a scenario's `safety`, the runtime's `[safety]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SafetyConfig {
    /// Tension above which the winch renders [N], > 0. Default none (no overload protection).
    pub overload_n: Option<f64>,
    /// The rendering speed [m/s of line paid out], in (0, 5]. Default 0.5 **[A]**.
    pub render_mps: f64,
    /// Tension below which the wire counts as slack [N], ≥ 0. Default none.
    pub slack_n: Option<f64>,
    /// The least line the drum may hold out [m from the start, ≤ 0]. Default none.
    pub min_line_m: Option<f64>,
    /// The most line the drum may pay out [m from the start, ≥ 0]. Default none.
    pub max_line_m: Option<f64>,
    /// The slow-down before either end limit [m], ≥ 0: within it the set-point eases towards
    /// the end (module docs). Default 0.5 **[A]**; 0 stops it hard at the end.
    pub slow_down_m: f64,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        Self {
            overload_n: None,
            render_mps: 0.5,
            slack_n: None,
            min_line_m: None,
            max_line_m: None,
            slow_down_m: 0.5,
        }
    }
}

impl SafetyConfig {
    /// Checks the fields (paths `safety.*`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        if let Some(t) = self.overload_n {
            check_range("safety.overload_n", t, t > 0.0, "> 0 N")?;
        }
        check_range(
            "safety.render_mps",
            self.render_mps,
            self.render_mps > 0.0 && self.render_mps <= 5.0,
            "in (0, 5] m/s",
        )?;
        if let Some(t) = self.slack_n {
            check_range("safety.slack_n", t, t >= 0.0, ">= 0 N")?;
        }
        if let (Some(slack), Some(over)) = (self.slack_n, self.overload_n) {
            if slack >= over {
                return Err(ConfigError::Inconsistent {
                    field: "safety.slack_n",
                    reason: format!("{slack} N must be below safety.overload_n = {over} N"),
                });
            }
        }
        if let Some(m) = self.min_line_m {
            check_range("safety.min_line_m", m, m <= 0.0, "<= 0 m")?;
        }
        if let Some(m) = self.max_line_m {
            check_range("safety.max_line_m", m, m >= 0.0, ">= 0 m")?;
        }
        check_range(
            "safety.slow_down_m",
            self.slow_down_m,
            self.slow_down_m >= 0.0,
            ">= 0 m",
        )
    }
}

/// The soft end limit (module docs): `w` eased towards `limit` within `slow` of it, from the side
/// `up` says (true: an upper limit).
fn soft_limit(w: f64, limit: f64, slow: f64, up: bool) -> f64 {
    let (beyond, sign) = if up {
        (w - (limit - slow), 1.0)
    } else {
        ((limit + slow) - w, -1.0)
    };
    if beyond <= 0.0 {
        w
    } else if slow == 0.0 {
        limit
    } else {
        limit - sign * slow * libm::exp(-beyond / slow)
    }
}

/// What the guard is doing at one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GuardState {
    /// Rendering: the tension went over the limit and has not come back under 90 % of it.
    pub rendering: bool,
    /// The wire is slack.
    pub slack: bool,
    /// The set-point's window was clamped at an end limit.
    pub at_limit: bool,
}

/// The line guard (module docs). `apply` never allocates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineGuard {
    cfg: SafetyConfig,
    rendered_rev: f64,
    state: GuardState,
}

impl LineGuard {
    /// A guard with validated settings.
    pub fn new(cfg: &SafetyConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        Ok(Self {
            cfg: *cfg,
            rendered_rev: 0.0,
            state: GuardState::default(),
        })
    }

    /// The line rendered so far [m].
    pub fn rendered_m(&self) -> f64 {
        self.rendered_rev * M_PER_REV
    }

    /// Guards the set-point `window` [rev of drum, from the start] in place with the tension now
    /// (NaN: none), then moves one sample of `ts_s` on; returns what it did.
    pub fn apply(&mut self, window: &mut [f64], tension_n: f64, ts_s: f64) -> GuardState {
        if tension_n.is_finite() {
            if let Some(limit) = self.cfg.overload_n {
                self.state.rendering = if self.state.rendering {
                    tension_n >= 0.9 * limit
                } else {
                    tension_n > limit
                };
            }
            self.state.slack = self.cfg.slack_n.is_some_and(|s| tension_n < s);
        }
        let speed = if self.state.rendering {
            self.cfg.render_mps / M_PER_REV
        } else {
            0.0
        };
        let slow = self.cfg.slow_down_m / M_PER_REV;
        let lo = self.cfg.min_line_m.map(|m| m / M_PER_REV);
        let hi = self.cfg.max_line_m.map(|m| m / M_PER_REV);
        let mut at_limit = false;
        for (i, w) in window.iter_mut().enumerate() {
            let guarded = *w + self.rendered_rev + i as f64 * speed * ts_s;
            let mut eased = guarded;
            if let Some(hi) = hi {
                eased = soft_limit(eased, hi, slow, true);
            }
            if let Some(lo) = lo {
                eased = soft_limit(eased, lo, slow, false);
            }
            at_limit |= i == 0 && eased != guarded;
            *w = eased;
        }
        self.state.at_limit = at_limit;
        self.rendered_rev += speed * ts_s;
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TS: f64 = 0.05;

    fn guard(cfg: SafetyConfig) -> LineGuard {
        LineGuard::new(&cfg).unwrap()
    }

    /// Over the limit it renders at v_r, and keeps rendering until the tension is under 90 % of
    /// the limit; the rendered line stays paid out.
    #[test]
    fn an_overload_renders_until_the_tension_is_well_under_the_limit() {
        let mut g = guard(SafetyConfig {
            overload_n: Some(10_000.0),
            render_mps: 0.5,
            ..Default::default()
        });
        let mut w = [1.0; 3];
        assert!(!g.apply(&mut w, 9_999.0, TS).rendering);
        assert_eq!(w, [1.0; 3]);
        let mut w = [1.0; 3];
        assert!(g.apply(&mut w, 10_500.0, TS).rendering);
        let step = 0.5 * TS / M_PER_REV;
        assert!((w[0] - 1.0).abs() < 1e-15 && (w[2] - 1.0 - 2.0 * step).abs() < 1e-12);
        let mut w = [1.0; 3];
        assert!(g.apply(&mut w, 9_500.0, TS).rendering, "still above 90 %");
        let mut w = [1.0; 3];
        assert!(!g.apply(&mut w, 8_900.0, TS).rendering);
        assert!(
            (w[0] - 1.0 - 2.0 * step).abs() < 1e-12,
            "the rendered line stays"
        );
        assert!((g.rendered_m() - 2.0 * 0.5 * TS).abs() < 1e-12);
        // no reading: the state holds
        let mut w = [1.0; 3];
        assert!(!g.apply(&mut w, f64::NAN, TS).rendering);
    }

    #[test]
    fn a_slack_wire_is_reported_and_the_end_limits_bound_the_whole_set_point() {
        let mut g = guard(SafetyConfig {
            slack_n: Some(500.0),
            min_line_m: Some(-1.0),
            max_line_m: Some(2.0),
            slow_down_m: 0.0,
            ..Default::default()
        });
        let (lo, hi) = (-1.0 / M_PER_REV, 2.0 / M_PER_REV);
        let mut w = [hi - 0.1, hi, hi + 0.3];
        let s = g.apply(&mut w, 100.0, TS);
        assert!(s.slack && !s.at_limit);
        assert_eq!(w, [hi - 0.1, hi, hi]);
        let mut w = [lo - 1.0, 0.0];
        assert!(g.apply(&mut w, 9_000.0, TS).at_limit);
        assert_eq!(w, [lo, 0.0]);
    }

    /// Within the slow-down the set-point eases towards the end and never reaches it: continuous
    /// and with its slope at the start of the slow-down, monotone, below the limit.
    #[test]
    fn the_slow_down_eases_the_set_point_towards_the_end() {
        let mut g = guard(SafetyConfig {
            max_line_m: Some(2.0),
            min_line_m: Some(-2.0),
            slow_down_m: 0.5,
            ..Default::default()
        });
        let (hi, s) = (2.0 / M_PER_REV, 0.5 / M_PER_REV);
        let xs: Vec<f64> = (0..400)
            .map(|i| hi - 2.0 * s + i as f64 * 0.01 * s)
            .collect();
        let mut w = xs.clone();
        g.apply(&mut w, f64::NAN, TS);
        let mut last = f64::NEG_INFINITY;
        for (x, y) in xs.iter().zip(&w) {
            assert!(*y <= x.min(hi) + 1e-15 && *y > last && *y < hi);
            last = *y;
        }
        assert_eq!(w[99], xs[99], "untouched before the slow-down");
        assert!(
            ((w[101] - w[100]) / (xs[101] - xs[100]) - 1.0).abs() < 0.02,
            "no kink"
        );
        let mut low = [-hi - 0.3 * s];
        g.apply(&mut low, f64::NAN, TS);
        assert!(low[0] > -hi && low[0] < -hi + s);
    }

    #[test]
    fn bad_settings_name_the_field() {
        for (c, field) in [
            (
                SafetyConfig {
                    overload_n: Some(0.0),
                    ..Default::default()
                },
                "safety.overload_n",
            ),
            (
                SafetyConfig {
                    render_mps: 9.0,
                    ..Default::default()
                },
                "safety.render_mps",
            ),
            (
                SafetyConfig {
                    slack_n: Some(5_000.0),
                    overload_n: Some(4_000.0),
                    ..Default::default()
                },
                "safety.slack_n",
            ),
            (
                SafetyConfig {
                    max_line_m: Some(-1.0),
                    ..Default::default()
                },
                "safety.max_line_m",
            ),
        ] {
            let e = LineGuard::new(&c).unwrap_err().to_string();
            assert!(e.starts_with(field), "{e}");
        }
    }
}
