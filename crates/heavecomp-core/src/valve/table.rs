//! Strictly increasing piecewise-linear 1-D tables (the thesis's "1D lookup table", §4.3.1).

use crate::error::ConfigError;
use alloc::format;
use alloc::vec::Vec;

/// y(x) through points (xᵢ, yᵢ) with strictly increasing x and non-decreasing y; linear between
/// points and linearly extrapolated from the end segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Table {
    /// Builds a table from `[x, y]` points, checking that there are at least two, that x strictly
    /// increases, that y does not decrease and that all are finite. `field` names the configuration
    /// field in errors.
    pub fn new(field: &'static str, points: &[[f64; 2]]) -> Result<Self, ConfigError> {
        if points.len() < 2 {
            return Err(ConfigError::Inconsistent {
                field,
                reason: format!("needs at least 2 points, got {}", points.len()),
            });
        }
        for (i, p) in points.iter().enumerate() {
            if !p[0].is_finite() || !p[1].is_finite() {
                return Err(ConfigError::Inconsistent {
                    field,
                    reason: format!("point {i} = {p:?} is not finite"),
                });
            }
            if i > 0 {
                let q = points[i - 1];
                if p[0] <= q[0] {
                    return Err(ConfigError::Inconsistent {
                        field,
                        reason: format!(
                            "x must strictly increase: point {i} has x = {} after {}",
                            p[0], q[0]
                        ),
                    });
                }
                if p[1] < q[1] {
                    return Err(ConfigError::Inconsistent {
                        field,
                        reason: format!(
                            "y must not decrease: point {i} has y = {} after {}",
                            p[1], q[1]
                        ),
                    });
                }
            }
        }
        Ok(Self {
            x: points.iter().map(|p| p[0]).collect(),
            y: points.iter().map(|p| p[1]).collect(),
        })
    }

    /// The points as `[x, y]` pairs.
    pub fn points(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.x.iter().zip(&self.y).map(|(&x, &y)| [x, y])
    }

    /// Interpolates (extrapolates linearly beyond the ends). NaN in, NaN out.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let n = self.x.len();
        // segment k: [x_k, x_{k+1}]; the first and last segments extend to ±∞
        let mut k = 0;
        while k + 2 < n && x > self.x[k + 1] {
            k += 1;
        }
        let (x0, x1, y0, y1) = (self.x[k], self.x[k + 1], self.y[k], self.y[k + 1]);
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }

    /// The inverse table (x and y swapped); requires y strictly increasing.
    pub fn inverse(&self, field: &'static str) -> Result<Self, ConfigError> {
        let pts: Vec<[f64; 2]> = self.points().map(|[x, y]| [y, x]).collect();
        Self::new(field, &pts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_extrapolates() {
        let t = Table::new("t", &[[0.0, 0.0], [1.0, 2.0], [2.0, 3.0]]).unwrap();
        assert_eq!(t.eval(0.5), 1.0);
        assert_eq!(t.eval(1.5), 2.5);
        assert_eq!(t.eval(3.0), 4.0);
        assert_eq!(t.eval(-1.0), -2.0);
        assert!(t.eval(f64::NAN).is_nan());
        let inv = t.inverse("t").unwrap();
        for x in [-1.0, 0.3, 1.0, 1.7, 2.5] {
            assert!((inv.eval(t.eval(x)) - x).abs() < 1e-12);
        }
    }

    #[test]
    fn rejects_bad_tables_naming_the_field() {
        let e = Table::new("valve.gain_table", &[[0.0, 0.0], [0.0, 1.0]]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("valve.gain_table: x must strictly increase"),
            "{e}"
        );
        assert!(Table::new("t", &[[0.0, 1.0], [1.0, 0.0]]).is_err());
        assert!(Table::new("t", &[[0.0, 1.0]]).is_err());
        assert!(Table::new("t", &[[0.0, f64::NAN], [1.0, 0.0]]).is_err());
    }
}
