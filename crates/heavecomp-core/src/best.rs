//! The project's recommended controller, `best`: a recipe on top of the thesis MPC (eq. 4.1), defined
//! once here so that the simulator, the Python API, the real-time runtime and the C library expand it
//! the same way.
//!
//! ```text
//! best = thesis MPC (eq. 4.1, Q = 10)
//!      + the parallel integral term the thesis proposes (§5.5.1), gain Kᵢ
//!      + a steady-state Kalman velocity estimate (σ_u = 0.3 V, σ_θ = 1/(N √12) for an N-count encoder)
//!      + the winch's own identified model (thesis ch. 3): deadband edges and a gain lookup table per
//!        valve side (§4.3.1, Fig. 4.5) for the valve corrections, and the step fit's gain K and
//!        corner a (eq. 3.3) for the MPC's model (eq. 4.14), scaled: K' = K·gain_scale, a' = a·corner_scale
//!      + R, Np, Nc, Kᵢ, the scales and (on an elastic cable) the payload damping ratio ζ_a from a
//!        tuning profile that `heavecomp tune` recorded, each overridable.
//! ```
//!
//! The recorded profiles and the recorded models of the two simulated plants ship inside the crate
//! (`recorded/*.toml`) and are read with the `std` feature; without it every value must be given.

use crate::error::{check_range, ConfigError};
use crate::model::PositionModel;
use crate::mpc::{MpcConfig, ParallelIntegral, VelocityEstimate};
use crate::pipeline::PayloadCompensation;
use crate::valve::{DeadbandCorrection, ValveCorrectionConfig};
use alloc::string::String;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// σ_u of best's Kalman velocity estimate [model V] (**assumed**: the error std on Test Cases A–C
/// moves by < 1 % over 0.1–1 V on the hydraulic plant).
pub const INPUT_NOISE_V: f64 = 0.3;

/// The payload bounce frequency [Hz] above which the `auto` profile on an elastic cable is
/// `short-cable` (**assumed**: between the 1.36 Hz of a 100 m cable, which the long-cable profile
/// handles, and the 2.5 Hz of a 30 m one).
pub const SHORT_CABLE_BOUNCE_HZ: f64 = 2.0;

/// A recorded tuning profile, each tuned by `heavecomp tune --profile NAME` on its own ensemble.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", try_from = "String")]
pub enum Profile {
    /// `default` without a payload on a cable, else `cable` or `short-cable` by the payload's bounce
    /// frequency ([`SHORT_CABLE_BOUNCE_HZ`]).
    #[default]
    Auto,
    /// Clean motion-sensor data, rigid load.
    Default,
    /// The thesis's noisy test cases (a sensor with ±0.05 m noise).
    NoisySensor,
    /// Elastic cables of 100–1000 m, scored by the payload's motion.
    Cable,
    /// Elastic cables of 10–30 m.
    ShortCable,
}

impl Profile {
    /// Every concrete profile, in the order `heavecomp tune` starts from them.
    pub const RECORDED: [Profile; 4] = [
        Profile::Default,
        Profile::NoisySensor,
        Profile::Cable,
        Profile::ShortCable,
    ];

    /// The profile's name as written in a scenario.
    pub fn name(self) -> &'static str {
        match self {
            Profile::Auto => "auto",
            Profile::Default => "default",
            Profile::NoisySensor => "noisy-sensor",
            Profile::Cable => "cable",
            Profile::ShortCable => "short-cable",
        }
    }

    /// `Auto` made concrete for a loop with (or without) payload damping.
    pub fn concrete(self, payload: Option<&PayloadCompensation>) -> Profile {
        match (self, payload) {
            (Profile::Auto, None) => Profile::Default,
            (Profile::Auto, Some(p)) if p.bounce_hz() > SHORT_CABLE_BOUNCE_HZ => {
                Profile::ShortCable
            }
            (Profile::Auto, Some(_)) => Profile::Cable,
            (p, _) => p,
        }
    }
}

impl TryFrom<String> for Profile {
    type Error = String;

    /// A profile by name; the error names the field, the names and the nearest one (a message
    /// that reads the same inside a tagged `controller` table, where serde loses the path).
    fn try_from(name: String) -> Result<Self, String> {
        let all = [
            Profile::Auto,
            Profile::Default,
            Profile::NoisySensor,
            Profile::Cable,
            Profile::ShortCable,
        ];
        all.into_iter().find(|p| p.name() == name).ok_or_else(|| {
            let names: Vec<String> = all
                .iter()
                .map(|p| alloc::format!("`{}`", p.name()))
                .collect();
            crate::error::with_suggestion(&alloc::format!(
                "profile: unknown variant `{name}`, expected one of {}",
                names.join(", ")
            ))
        })
    }
}

/// How a tuned value is searched (`heavecomp tune`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Continuous, log-uniform.
    Log,
    /// Continuous, uniform.
    Linear,
    /// Integer.
    Int,
}

/// One tuned quantity: its name, range [low, high] and search scale.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Dimension {
    /// Field name in [`TunedValues`] and in [`BestConfig`].
    pub name: &'static str,
    /// Lowest value.
    pub low: f64,
    /// Highest value.
    pub high: f64,
    /// Search scale.
    pub scale: Scale,
}

const fn dim(name: &'static str, low: f64, high: f64, scale: Scale) -> Dimension {
    Dimension {
        name,
        low,
        high,
        scale,
    }
}

/// The tuned quantities and their ranges: what `heavecomp tune` searches and what any tuned value
/// must lie in.
pub const SPACE: [Dimension; 7] = [
    dim("corner_scale", 0.5, 8.0, Scale::Log),
    dim("gain_scale", 0.7, 1.4, Scale::Linear),
    dim("r", 0.05, 50.0, Scale::Log),
    dim("np", 3.0, 12.0, Scale::Int),
    dim("nc", 1.0, 3.0, Scale::Int),
    dim("ki_v_per_rev_s", 1.0, 50.0, Scale::Log),
    dim("payload_damping_ratio", 0.05, 1.0, Scale::Log),
];

/// A complete set of tuned values (a profile's `[tuned]` table, missing entries untuned).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TunedValues {
    /// Factor on the identified corner a (eq. 3.3). Untuned 1.
    pub corner_scale: f64,
    /// Factor on the identified gain K. Untuned 1.
    pub gain_scale: f64,
    /// The MPC's input-rate weight R [1/V²] (eq. 4.1). Untuned 0.5 (the thesis's).
    pub r: f64,
    /// Prediction horizon Np [samples]. Untuned 5 (the thesis's).
    pub np: usize,
    /// Control horizon Nc [samples]. Untuned 1 (the thesis's).
    pub nc: usize,
    /// Parallel integral gain Kᵢ [V/(rev·s)] (§5.5.1). Untuned 10.
    pub ki_v_per_rev_s: f64,
    /// The payload damping's ζ_a (on an elastic cable only). Untuned 0.2.
    pub payload_damping_ratio: f64,
}

impl Default for TunedValues {
    /// The untuned controller: the thesis MPC's weights and horizons, the identified model as it
    /// is, Kᵢ = 10, ζ_a = 0.2 — the first point of every search.
    fn default() -> Self {
        Self {
            corner_scale: 1.0,
            gain_scale: 1.0,
            r: 0.5,
            np: 5,
            nc: 1,
            ki_v_per_rev_s: 10.0,
            payload_damping_ratio: 0.2,
        }
    }
}

impl TunedValues {
    /// Checks every value against [`SPACE`] (field paths `prefix` + name) and Nc ≤ Np.
    pub fn validate(&self, prefix: Prefix) -> Result<(), ConfigError> {
        let values = [
            self.corner_scale,
            self.gain_scale,
            self.r,
            self.np as f64,
            self.nc as f64,
            self.ki_v_per_rev_s,
            self.payload_damping_ratio,
        ];
        for (d, v) in SPACE.iter().zip(values) {
            check_range(
                prefix.path(d.name),
                v,
                (d.low..=d.high).contains(&v),
                prefix.bound(d.name),
            )?;
        }
        if self.nc > self.np {
            return Err(ConfigError::OutOfRange {
                field: prefix.path("nc"),
                value: self.nc as f64,
                bound: "<= np",
            });
        }
        Ok(())
    }

    /// The recorded values of a concrete profile (`Auto` is an error: make it concrete first).
    #[cfg(feature = "std")]
    pub fn recorded(profile: Profile) -> Result<TunedValues, ConfigError> {
        recorded::profile(profile)
    }
}

/// Where tuned values sit, for error messages: `controller.*` in a scenario, `tuned.*` in a
/// tuning file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prefix {
    /// `controller.<name>` (a `best` controller's field).
    Controller,
    /// `tuned.<name>` (a profile file's `[tuned]` table).
    Tuned,
}

macro_rules! space_strings {
    ($($name:literal => $bound:literal),* $(,)?) => {
        impl Prefix {
            fn path(self, name: &str) -> &'static str {
                match (self, name) {
                    $((Prefix::Controller, $name) => concat!("controller.", $name),
                      (Prefix::Tuned, $name) => concat!("tuned.", $name),)*
                    _ => "controller",
                }
            }
            fn bound(self, name: &str) -> &'static str {
                match name {
                    $($name => $bound,)*
                    _ => "a tuned value",
                }
            }
        }
    };
}

space_strings! {
    "corner_scale" => "in [0.5, 8]",
    "gain_scale" => "in [0.7, 1.4]",
    "r" => "in [0.05, 50]",
    "np" => "in [3, 12]",
    "nc" => "in [1, 3]",
    "ki_v_per_rev_s" => "in [1, 50]",
    "payload_damping_ratio" => "in [0.05, 1]",
}

/// The valve part of an identified model (`heavecomp identify --model-out`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelValve {
    /// The identified deadband edges (thesis §3.4), used by the deadband correction.
    pub deadband: DeadbandCorrection,
    /// The gain lookup table `[model V, V past the edge]` (§4.3.1, Fig. 4.5).
    pub gain_table: Vec<[f64; 2]>,
}

/// The MPC part of an identified model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelController {
    /// The first-order step fit (eq. 3.3) as the MPC's model (eq. 4.14).
    pub model: PositionModel,
}

/// A winch's identified model: the file `heavecomp identify --model-out` writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentifiedModel {
    /// Where it was identified (a record file, or `plant:hydraulic` for a simulated plant).
    #[serde(default)]
    pub source: String,
    /// Deadband and gain table.
    pub valve: ModelValve,
    /// The MPC's model.
    pub controller: ModelController,
}

impl IdentifiedModel {
    /// The recorded model of a simulated plant (`"identified"` or `"hydraulic"`, default
    /// parameters, unloaded, no counter-balance valve).
    #[cfg(feature = "std")]
    pub fn recorded(plant: &str) -> Option<IdentifiedModel> {
        recorded::model(plant)
    }
}

/// `best` as a scenario or runtime configuration gives it (`{"kind": "best", ...}`). Every value
/// left out comes from the profile; `model` from the simulated plant's recorded model (a real
/// winch's must be given: `heavecomp identify --model-out`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BestConfig {
    /// The tuning profile. Default `auto`.
    pub profile: Profile,
    /// The winch's identified model. Default: the recorded model of the simulated plant.
    pub model: Option<IdentifiedModel>,
    /// Factor on the model's corner ([`TunedValues::corner_scale`]). Default: the profile's.
    pub corner_scale: Option<f64>,
    /// Factor on the model's gain. Default: the profile's.
    pub gain_scale: Option<f64>,
    /// Input-rate weight R [1/V²]. Default: the profile's.
    pub r: Option<f64>,
    /// Prediction horizon Np. Default: the profile's.
    pub np: Option<usize>,
    /// Control horizon Nc. Default: the profile's.
    pub nc: Option<usize>,
    /// Parallel integral gain Kᵢ [V/(rev·s)]. Default: the profile's.
    pub ki_v_per_rev_s: Option<f64>,
    /// ζ_a of the payload damping on an elastic cable. Default: the profile's.
    pub payload_damping_ratio: Option<f64>,
    /// Tracking weight Q [1/rev²] (eq. 4.1), > 0. Default 10 (the thesis's; only R/Q matters).
    pub q: f64,
    /// Sample time [s], > 0. Default 0.05 (§4.3).
    pub ts_s: f64,
    /// Clamp on the integral term [V], > 0. Default 1.
    pub integral_limit_v: f64,
    /// Encoder counts per revolution, ≥ 0 (0: not quantised), for the Kalman filter's position
    /// noise 1/(N √12). Default 57 600 (the testbed's, §3.3); the simulator takes its plant's.
    pub encoder_counts_per_rev: f64,
    /// On an elastic cable, damp the payload's bounce from the cable tension (the simulator adds
    /// the loop's payload compensation with ζ_a = `payload_damping_ratio`). Default true.
    pub damp_payload: bool,
    /// Decay τ [s] of the tracking weight along the preview ([`MpcConfig::preview_decay_s`],
    /// beyond the thesis), > 0. Default none: no recorded profile was tuned with it
    /// (docs/tuning.md, "Longer horizons").
    pub preview_decay_s: Option<f64>,
}

impl Default for BestConfig {
    fn default() -> Self {
        let mpc = MpcConfig::default();
        Self {
            profile: Profile::Auto,
            model: None,
            corner_scale: None,
            gain_scale: None,
            r: None,
            np: None,
            nc: None,
            ki_v_per_rev_s: None,
            payload_damping_ratio: None,
            q: mpc.q,
            ts_s: mpc.ts_s,
            integral_limit_v: ParallelIntegral::default().limit_v,
            encoder_counts_per_rev: 57_600.0,
            damp_payload: true,
            preview_decay_s: None,
        }
    }
}

impl BestConfig {
    /// Every value filled in: `profile` made concrete for the loop's payload damping, the values
    /// left out taken from it (the recorded profiles need the `std` feature), and `model` from
    /// `fallback_model` if not given. The result resolves to itself.
    pub fn resolved(
        &self,
        payload: Option<&PayloadCompensation>,
        fallback_model: Option<IdentifiedModel>,
    ) -> Result<BestConfig, ConfigError> {
        let profile = self.profile.concrete(payload);
        let mut out = self.clone();
        out.profile = profile;
        if out.model.is_none() {
            out.model = fallback_model;
        }
        if self.values().is_err() {
            let p = profile_values(profile)?;
            out.corner_scale.get_or_insert(p.corner_scale);
            out.gain_scale.get_or_insert(p.gain_scale);
            out.r.get_or_insert(p.r);
            out.np.get_or_insert(p.np);
            out.nc.get_or_insert(p.nc);
            out.ki_v_per_rev_s.get_or_insert(p.ki_v_per_rev_s);
            out.payload_damping_ratio
                .get_or_insert(p.payload_damping_ratio);
        }
        out.values()?.validate(Prefix::Controller)?;
        Ok(out)
    }

    /// The tuned values, if every one is given.
    pub fn values(&self) -> Result<TunedValues, ConfigError> {
        let missing = |field| ConfigError::Inconsistent {
            field,
            reason: String::from(
                "not given, and the recorded tuning profiles need heavecomp-core's std feature",
            ),
        };
        Ok(TunedValues {
            corner_scale: self
                .corner_scale
                .ok_or(missing("controller.corner_scale"))?,
            gain_scale: self.gain_scale.ok_or(missing("controller.gain_scale"))?,
            r: self.r.ok_or(missing("controller.r"))?,
            np: self.np.ok_or(missing("controller.np"))?,
            nc: self.nc.ok_or(missing("controller.nc"))?,
            ki_v_per_rev_s: self
                .ki_v_per_rev_s
                .ok_or(missing("controller.ki_v_per_rev_s"))?,
            payload_damping_ratio: self
                .payload_damping_ratio
                .ok_or(missing("controller.payload_damping_ratio"))?,
        })
    }

    /// The MPC and valve corrections this recipe stands for, on top of `valve` (whose gain
    /// correction switch and dither stay; deadband and gain table become the model's). Needs a
    /// resolved configuration ([`BestConfig::resolved`]).
    pub fn expand(
        &self,
        valve: &ValveCorrectionConfig,
    ) -> Result<(MpcConfig, ValveCorrectionConfig), ConfigError> {
        let v = self.values()?;
        v.validate(Prefix::Controller)?;
        let model = self
            .model
            .as_ref()
            .ok_or_else(|| ConfigError::Inconsistent {
                field: "controller.model",
                reason: String::from(
                    "best needs the winch's identified model (heavecomp identify --model-out); \
                 recorded ones exist for the simulated plants only",
                ),
            })?;
        check_range(
            "controller.encoder_counts_per_rev",
            self.encoder_counts_per_rev,
            self.encoder_counts_per_rev >= 0.0,
            ">= 0",
        )?;
        if let Some(tau) = self.preview_decay_s {
            check_range("controller.preview_decay_s", tau, tau > 0.0, "> 0")?;
        }
        let counts = if self.encoder_counts_per_rev > 0.0 {
            self.encoder_counts_per_rev
        } else {
            1e9 // not quantised: a negligible position noise
        };
        let identified = model.controller.model;
        let mpc = MpcConfig {
            np: v.np,
            nc: v.nc,
            q: self.q,
            r: v.r,
            ts_s: self.ts_s,
            model: PositionModel {
                gain_rps_per_v: identified.gain_rps_per_v * v.gain_scale,
                corner_rad_s: identified.corner_rad_s * v.corner_scale,
            },
            velocity_estimate: VelocityEstimate::Kalman {
                input_noise_v: INPUT_NOISE_V,
                position_noise_rev: 1.0 / (counts * libm::sqrt(12.0)),
            },
            integral: Some(ParallelIntegral {
                ki_v_per_rev_s: v.ki_v_per_rev_s,
                limit_v: self.integral_limit_v,
            }),
            preview_decay_s: self.preview_decay_s,
            ..MpcConfig::default()
        };
        let valve = ValveCorrectionConfig {
            deadband: Some(model.valve.deadband),
            gain_table: model.valve.gain_table.clone(),
            ..valve.clone()
        };
        Ok((mpc, valve))
    }
}

#[cfg(feature = "std")]
fn profile_values(profile: Profile) -> Result<TunedValues, ConfigError> {
    recorded::profile(profile)
}

#[cfg(not(feature = "std"))]
fn profile_values(_profile: Profile) -> Result<TunedValues, ConfigError> {
    Err(ConfigError::Inconsistent {
        field: "controller.profile",
        reason: String::from("the recorded tuning profiles need heavecomp-core's std feature"),
    })
}

/// The recorded profiles and models, embedded at build time.
#[cfg(feature = "std")]
mod recorded {
    use super::{IdentifiedModel, Prefix, Profile, TunedValues};
    use crate::error::ConfigError;
    use alloc::string::ToString;
    use serde::Deserialize;

    /// The text of a recorded profile file.
    pub(super) fn profile_text(profile: Profile) -> Option<&'static str> {
        Some(match profile {
            Profile::Auto => return None,
            Profile::Default => include_str!("../recorded/tuned_default.toml"),
            Profile::NoisySensor => include_str!("../recorded/tuned_noisy_sensor.toml"),
            Profile::Cable => include_str!("../recorded/tuned_cable.toml"),
            Profile::ShortCable => include_str!("../recorded/tuned_short_cable.toml"),
        })
    }

    #[derive(Deserialize)]
    struct TunedFile {
        tuned: TunedValues,
    }

    pub(super) fn profile(profile: Profile) -> Result<TunedValues, ConfigError> {
        let text = profile_text(profile).ok_or(ConfigError::Inconsistent {
            field: "controller.profile",
            reason: "auto has no recorded values of its own".to_string(),
        })?;
        let file: TunedFile = toml::from_str(text).map_err(|e| ConfigError::Inconsistent {
            field: "controller.profile",
            reason: alloc::format!("the recorded profile {} is unreadable: {e}", profile.name()),
        })?;
        file.tuned.validate(Prefix::Tuned)?;
        Ok(file.tuned)
    }

    pub(super) fn model(plant: &str) -> Option<IdentifiedModel> {
        let text = match plant {
            "identified" => include_str!("../recorded/model_identified.toml"),
            "hydraulic" => include_str!("../recorded/model_hydraulic.toml"),
            _ => return None,
        };
        // the files ship with the crate and are parsed by its tests
        toml::from_str(text).ok()
    }
}

/// The text of a recorded profile file (its provenance included), for `heavecomp tune` to show.
#[cfg(feature = "std")]
pub fn recorded_profile_text(profile: Profile) -> Option<&'static str> {
    recorded::profile_text(profile)
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    #[test]
    fn every_recorded_profile_and_model_parses_and_is_in_range() {
        for p in Profile::RECORDED {
            let v = TunedValues::recorded(p).unwrap();
            v.validate(Prefix::Tuned).unwrap();
        }
        for plant in ["identified", "hydraulic"] {
            let m = IdentifiedModel::recorded(plant).unwrap();
            assert!(m.controller.model.validate().is_ok());
            assert!(m.valve.deadband.validate().is_ok());
            assert_eq!(m.source, alloc::format!("plant:{plant}"));
        }
        assert!(IdentifiedModel::recorded("other").is_none());
    }

    #[test]
    fn auto_profile_follows_the_payload_bounce() {
        assert_eq!(Profile::Auto.concrete(None), Profile::Default);
        // 1 t on a 10 m and a 1000 m steel cable of 12 mm (E A ≈ 1.1e7 N): 5.3 Hz and 0.53 Hz
        let short = PayloadCompensation::new(1.1e6, 9_806.65);
        let long = PayloadCompensation::new(1.1e4, 9_806.65);
        assert_eq!(Profile::Auto.concrete(Some(&short)), Profile::ShortCable);
        assert_eq!(Profile::Auto.concrete(Some(&long)), Profile::Cable);
        assert_eq!(
            Profile::NoisySensor.concrete(Some(&short)),
            Profile::NoisySensor
        );
    }

    #[test]
    fn resolved_fills_from_the_profile_keeps_overrides_and_is_idempotent() {
        let cfg = BestConfig {
            np: Some(9),
            ..BestConfig::default()
        };
        let r = cfg
            .resolved(None, IdentifiedModel::recorded("identified"))
            .unwrap();
        let p = TunedValues::recorded(Profile::Default).unwrap();
        assert_eq!(r.profile, Profile::Default);
        assert_eq!(r.np, Some(9));
        assert_eq!(r.r, Some(p.r));
        assert_eq!(r.resolved(None, None).unwrap(), r);
    }

    #[test]
    fn expand_applies_the_model_and_the_scales() {
        let model = IdentifiedModel::recorded("hydraulic").unwrap();
        let r = BestConfig::default()
            .resolved(None, Some(model.clone()))
            .unwrap();
        let v = r.values().unwrap();
        let (mpc, valve) = r.expand(&ValveCorrectionConfig::default()).unwrap();
        let k = model.controller.model;
        assert_eq!(mpc.model.corner_rad_s, k.corner_rad_s * v.corner_scale);
        assert_eq!(mpc.model.gain_rps_per_v, k.gain_rps_per_v * v.gain_scale);
        assert_eq!(mpc.integral.unwrap().ki_v_per_rev_s, v.ki_v_per_rev_s);
        assert_eq!(valve.deadband, Some(model.valve.deadband));
        assert_eq!(valve.gain_table, model.valve.gain_table);
        assert_eq!(mpc.preview_decay_s, None);
        assert!(mpc.validate().is_ok());
    }

    #[test]
    fn preview_decay_passes_to_the_mpc_and_is_checked() {
        let model = IdentifiedModel::recorded("hydraulic");
        let with = |tau| {
            BestConfig {
                preview_decay_s: Some(tau),
                ..BestConfig::default()
            }
            .resolved(None, model.clone())
            .unwrap()
            .expand(&ValveCorrectionConfig::default())
        };
        let (mpc, _) = with(0.2).unwrap();
        assert_eq!(mpc.preview_decay_s, Some(0.2));
        assert!(mpc.q_at(2) < mpc.q_at(1));
        for bad in [0.0, -0.1, f64::NAN] {
            let e = with(bad).unwrap_err();
            assert!(
                e.to_string().starts_with("controller.preview_decay_s"),
                "{e}"
            );
        }
    }

    #[test]
    fn out_of_range_and_missing_model_name_the_field() {
        let e = BestConfig {
            r: Some(1e3),
            ..BestConfig::default()
        }
        .resolved(None, None)
        .unwrap_err();
        assert!(e.to_string().starts_with("controller.r = 1000"), "{e}");
        let r = BestConfig::default().resolved(None, None).unwrap();
        let e = r.expand(&ValveCorrectionConfig::default()).unwrap_err();
        assert!(e.to_string().starts_with("controller.model"), "{e}");
    }
}
