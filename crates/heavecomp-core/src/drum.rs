//! A winch drum the wire winds onto in layers: how many drum revolutions pay out a length of line,
//! as the radius grows layer by layer. The thesis's testbed drum is a single 16 in (0.4064 m)
//! layer (§3.2), one revolution paying out π · 0.4064 m; an offshore winch holds hundreds of metres
//! in several layers, and the metres per revolution then change as the line pays out.
//!
//! ```text
//! rᵢ = D₁/2 + i · ρ · d             the pitch radius of layer i = 0 … L−1 (D₁: the first layer's pitch
//!                                    diameter, the barrel plus one wire; d: the wire; ρ: the layer rise)
//! n  = ⌊W / d⌋                       wraps per layer (W: the width between the flanges)
//! C  = Σᵢ n · 2π rᵢ                  the drum's capacity [m]
//! Ψ(S) = Σ_{i<j} n + (S − Sⱼ) / (2π rⱼ)   revolutions that wind S metres onto the empty drum, Sⱼ the
//!                                    length below layer j (the outermost layer carries the wire)
//! θ(ℓ) = Ψ(S₀) − Ψ(S₀ − ℓ)          drum revolutions that pay out ℓ metres from the start, S₀ = C − ℓ₀
//! ```
//!
//! Ψ is piecewise linear and increasing, so θ(ℓ) and its inverse ℓ(θ) are exact (no iteration).
//! Past either end (the drum empty, or wound over its capacity) the innermost or outermost radius is
//! extended: the drum's end limits are the winch's, not this map's. A layer's change-over (the
//! wire climbing to the next layer at a flange) is taken as instantaneous **[A]**.

use crate::error::{check_range, ConfigError};
use core::f64::consts::TAU;
use serde::{Deserialize, Serialize};

/// Most layers a drum may have.
pub const MAX_LAYERS: usize = 30;

/// The layer rise ρ, per wire diameter: each layer sits in the grooves of the one below, its centre
/// √3/2 · d above (a grooved, e.g. Lebus, drum's close-packed wraps) **[A]**: a plainly stacked
/// layer would rise by d.
pub const LAYER_RISE: f64 = 0.866_025_403_784_438_6;

/// A drum's geometry and the line on it at the start (a scenario's `drum`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DrumConfig {
    /// Pitch diameter of the first layer D₁ [m] (the barrel plus one wire), in (0, 10]. Default
    /// 0.4064, the testbed's 16 in drum (thesis §3.2): one layer of it is the thesis's drum.
    pub first_layer_diameter_m: f64,
    /// Wire diameter d [mm], in (0, 200]. Default 12 **[A]** (the cable's default).
    pub wire_diameter_mm: f64,
    /// Width between the flanges W [m], at least one wire. Default 1.0 **[A]**.
    pub width_m: f64,
    /// Layers the drum holds, in [1, 30]. Default 5 **[A]**.
    pub layers: usize,
    /// Line paid out at the start ℓ₀ [m], in [0, capacity]. Default 0 (a full drum).
    pub paid_out_m: f64,
    /// Whether the controller converts its set-point with the start's radius for the whole run
    /// (what a controller that ignores the layers does; to compare). Default false: with the
    /// radius of the layer the wire is on.
    pub fixed_radius: bool,
}

impl Default for DrumConfig {
    fn default() -> Self {
        Self {
            first_layer_diameter_m: crate::units::DRUM_DIAMETER_M,
            wire_diameter_mm: 12.0,
            width_m: 1.0,
            layers: 5,
            paid_out_m: 0.0,
            fixed_radius: false,
        }
    }
}

/// A validated drum ([`DrumConfig`]) with its map between line and revolutions (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drum {
    /// Circumference of each layer's pitch circle [m], `layers` of them.
    circumference_m: [f64; MAX_LAYERS],
    layers: usize,
    wraps: f64,
    capacity_m: f64,
    /// Line on the drum at the start, S₀ [m], and Ψ(S₀).
    spooled0_m: f64,
    wound0_rev: f64,
    fixed_radius: bool,
}

impl Drum {
    /// Validates the geometry (paths `drum.*`).
    pub fn new(c: &DrumConfig) -> Result<Self, ConfigError> {
        let d1 = c.first_layer_diameter_m;
        check_range(
            "drum.first_layer_diameter_m",
            d1,
            d1 > 0.0 && d1 <= 10.0,
            "in (0, 10] m",
        )?;
        let d = c.wire_diameter_mm;
        check_range(
            "drum.wire_diameter_mm",
            d,
            d > 0.0 && d <= 200.0,
            "in (0, 200] mm",
        )?;
        let d = d * 1e-3;
        check_range(
            "drum.width_m",
            c.width_m,
            c.width_m >= d && c.width_m <= 100.0,
            "at least one wire diameter and at most 100 m",
        )?;
        check_range(
            "drum.layers",
            c.layers as f64,
            (1..=MAX_LAYERS).contains(&c.layers),
            "in [1, 30]",
        )?;
        let wraps = libm::floor(c.width_m / d);
        let mut circumference_m = [0.0; MAX_LAYERS];
        for (i, ci) in circumference_m.iter_mut().take(c.layers).enumerate() {
            *ci = TAU * (d1 / 2.0 + i as f64 * LAYER_RISE * d);
        }
        let capacity_m = wraps * circumference_m[..c.layers].iter().sum::<f64>();
        check_range(
            "drum.paid_out_m",
            c.paid_out_m,
            (0.0..=capacity_m).contains(&c.paid_out_m),
            "in [0, the drum's capacity] m",
        )?;
        let mut drum = Self {
            circumference_m,
            layers: c.layers,
            wraps,
            capacity_m,
            spooled0_m: capacity_m - c.paid_out_m,
            wound0_rev: 0.0,
            fixed_radius: c.fixed_radius,
        };
        drum.wound0_rev = drum.wound_rev(drum.spooled0_m);
        Ok(drum)
    }

    /// The line the full drum holds, C [m].
    pub fn capacity_m(&self) -> f64 {
        self.capacity_m
    }

    /// Ψ(S): revolutions that wind `spooled_m` onto the empty drum (module docs).
    fn wound_rev(&self, spooled_m: f64) -> f64 {
        let mut left = spooled_m;
        let mut rev = 0.0;
        for (i, &c) in self.circumference_m[..self.layers].iter().enumerate() {
            let layer = self.wraps * c;
            if left <= layer || i + 1 == self.layers {
                return rev + left / c;
            }
            left -= layer;
            rev += self.wraps;
        }
        unreachable!("a drum has at least one layer")
    }

    /// Ψ⁻¹(ψ): the line on the drum after `wound_rev` revolutions from empty [m].
    fn spooled_m(&self, wound_rev: f64) -> f64 {
        let mut left = wound_rev;
        let mut spooled = 0.0;
        for (i, &c) in self.circumference_m[..self.layers].iter().enumerate() {
            if left <= self.wraps || i + 1 == self.layers {
                return spooled + left * c;
            }
            left -= self.wraps;
            spooled += self.wraps * c;
        }
        unreachable!("a drum has at least one layer")
    }

    /// θ(ℓ): drum revolutions that pay out `line_m` from the start (negative hauls in).
    pub fn rev_for_line(&self, line_m: f64) -> f64 {
        self.wound0_rev - self.wound_rev(self.spooled0_m - line_m)
    }

    /// ℓ(θ): the line paid out from the start after `rev` drum revolutions.
    pub fn line_for_rev(&self, rev: f64) -> f64 {
        self.spooled0_m - self.spooled_m(self.wound0_rev - rev)
    }

    /// The layer the wire leaves from with `line_m` paid out from the start (0 = innermost).
    pub fn layer_at_line(&self, line_m: f64) -> usize {
        let wound = self.wound_rev(self.spooled0_m - line_m);
        // a layer's last wrap belongs to it (Ψ's convention)
        let layer = libm::ceil(wound / self.wraps) - 1.0;
        layer.clamp(0.0, (self.layers - 1) as f64) as usize
    }

    /// Pitch radius of the layer the wire leaves from with `line_m` paid out from the start [m].
    pub fn radius_at_line_m(&self, line_m: f64) -> f64 {
        self.circumference_m[self.layer_at_line(line_m)] / TAU
    }

    /// The controller's set-point [drum rev] for `line_m` paid out from the start: θ(ℓ), or
    /// ℓ / (2π r(0)) with `fixed_radius`.
    pub fn set_point_rev(&self, line_m: f64) -> f64 {
        if self.fixed_radius {
            line_m / (TAU * self.radius_at_line_m(0.0))
        } else {
            self.rev_for_line(line_m)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::M_PER_REV;

    fn drum(layers: usize, paid_out_m: f64) -> Drum {
        Drum::new(&DrumConfig {
            layers,
            paid_out_m,
            ..Default::default()
        })
        .unwrap()
    }

    /// One layer of the default diameter is the thesis's drum: π · 0.4064 m per revolution.
    #[test]
    fn one_layer_is_the_testbed_drum() {
        let d = drum(1, 20.0);
        for l in [-3.0, 0.0, 0.7, 10.0] {
            assert!((d.rev_for_line(l) - l / M_PER_REV).abs() < 1e-12, "{l}");
        }
        assert_eq!(d.capacity_m(), 83.0 * M_PER_REV);
    }

    /// The capacity is Σ n·2π rᵢ; from a full drum the first wraps pay out at the outer radius and
    /// the last at the inner, and the whole capacity takes n · layers revolutions.
    #[test]
    fn a_full_drum_pays_out_from_the_outer_layer_down() {
        let d = drum(5, 0.0);
        let rise = LAYER_RISE * 0.012;
        let r: Vec<f64> = (0..5).map(|i| 0.2032 + i as f64 * rise).collect();
        let cap: f64 = r.iter().map(|r| 83.0 * TAU * r).sum();
        assert!((d.capacity_m() - cap).abs() < 1e-9);
        assert!((d.radius_at_line_m(0.0) - r[4]).abs() < 1e-12);
        assert!((d.rev_for_line(1.0) - 1.0 / (TAU * r[4])).abs() < 1e-12);
        assert!((d.radius_at_line_m(cap - 1.0) - r[0]).abs() < 1e-12);
        assert!((d.rev_for_line(cap) - 5.0 * 83.0).abs() < 1e-9);
        // the outer layer ends after 83 wraps of the outer circumference
        let outer = 83.0 * TAU * r[4];
        assert_eq!(d.layer_at_line(outer - 1e-6), 4);
        assert_eq!(d.layer_at_line(outer + 1e-6), 3);
    }

    /// ℓ(θ(ℓ)) = ℓ across every layer change, and θ grows faster as the radius shrinks.
    #[test]
    fn the_map_inverts_and_is_monotone() {
        let d = drum(5, 37.0);
        let mut last = f64::NEG_INFINITY;
        for i in -50..=700 {
            let l = i as f64;
            let th = d.rev_for_line(l);
            assert!((d.line_for_rev(th) - l).abs() < 1e-9, "{l}");
            assert!(th > last);
            last = th;
        }
        let per_m_start = d.rev_for_line(1.0) - d.rev_for_line(0.0);
        let per_m_late = d.rev_for_line(501.0) - d.rev_for_line(500.0);
        assert!(
            per_m_late > 1.15 * per_m_start,
            "{per_m_start} {per_m_late}"
        );
    }

    #[test]
    fn a_fixed_radius_set_point_keeps_the_start_radius() {
        let d = Drum::new(&DrumConfig {
            fixed_radius: true,
            ..Default::default()
        })
        .unwrap();
        let r0 = d.radius_at_line_m(0.0);
        assert!((d.set_point_rev(500.0) - 500.0 / (TAU * r0)).abs() < 1e-9);
        assert!(d.set_point_rev(500.0) < d.rev_for_line(500.0));
    }

    #[test]
    fn bad_geometry_names_the_field() {
        let cases: [(DrumConfig, &str); 5] = [
            (
                DrumConfig {
                    layers: 0,
                    ..Default::default()
                },
                "drum.layers",
            ),
            (
                DrumConfig {
                    wire_diameter_mm: f64::NAN,
                    ..Default::default()
                },
                "drum.wire_diameter_mm",
            ),
            (
                DrumConfig {
                    width_m: 0.001,
                    ..Default::default()
                },
                "drum.width_m",
            ),
            (
                DrumConfig {
                    paid_out_m: 1e4,
                    ..Default::default()
                },
                "drum.paid_out_m",
            ),
            (
                DrumConfig {
                    first_layer_diameter_m: -1.0,
                    ..Default::default()
                },
                "drum.first_layer_diameter_m",
            ),
        ];
        for (c, field) in cases {
            let e = Drum::new(&c).unwrap_err().to_string();
            assert!(e.starts_with(field), "{e}");
        }
    }
}
