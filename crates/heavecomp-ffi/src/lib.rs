//! C interface to the heavecomp control loop — the same `ControlLoop` the simulator runs — so the
//! controller can be called from C, LabVIEW (Call Library Function node) or a PLC runtime.
//!
//! ```c
//! char err[256];
//! HcLoop *lp = hc_loop_new("{\"controller\": {\"kind\": \"mpc\"}}", err, sizeof err);
//! HcOutput out;
//! int status = hc_loop_step(lp, position_rev, preview_rev, n_preview, &out);  // every 50 ms
//! double v = hc_loop_valve_output(lp, out.valve_v, t_s);                       // every valve update
//! hc_loop_free(lp);
//! ```
//!
//! Configuration is the JSON of `heavecomp_core::pipeline::LoopConfig` (every field has a default);
//! errors name the field. No function panics across the boundary: a null pointer or a non-finite
//! input gives a safe result (valve neutral, 6 V) and a status saying why.
#![allow(unsafe_code)] // this crate is the FFI boundary

use heavecomp_core::pipeline::{ControlLoop, LoopConfig};
use heavecomp_core::signals::Observation;
use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A control loop (opaque).
pub struct HcLoop {
    inner: ControlLoop,
}

/// What one step produced.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct HcOutput {
    /// Controller output [model V].
    pub model_v: f64,
    /// Valve signal at the controller rate, before dither [V], within 3–9 V.
    pub valve_v: f64,
    /// Status code (also the return value of `hc_loop_step`): 0 ok, 1 constrained, 2 invalid
    /// measurement, 3 invalid reference, 4 solver fallback, −1 null pointer.
    pub status: c_int,
}

/// Returned by `hc_loop_step` for a null loop or output pointer.
pub const HC_STATUS_NULL: c_int = -1;

fn write_err(err: *mut c_char, len: usize, msg: &str) {
    if err.is_null() || len == 0 {
        return;
    }
    let bytes = msg.as_bytes();
    let n = bytes.len().min(len - 1);
    // SAFETY: the caller gives a buffer of `len` bytes; we write n < len bytes and a terminator.
    unsafe {
        std::ptr::copy_nonoverlapping(bytes.as_ptr(), err as *mut u8, n);
        *err.add(n) = 0;
    }
}

/// Creates a control loop from a JSON configuration (NUL-terminated; NULL or "" for the defaults:
/// the thesis MPC). Returns NULL on error and writes the reason (naming the field) into `err`
/// (`err_len` bytes, may be NULL).
///
/// # Safety
/// `config_json` must be NULL or a valid NUL-terminated string; `err` must be NULL or point to
/// `err_len` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn hc_loop_new(
    config_json: *const c_char,
    err: *mut c_char,
    err_len: usize,
) -> *mut HcLoop {
    let result = catch_unwind(|| {
        let text = if config_json.is_null() {
            ""
        } else {
            // SAFETY: the caller guarantees a NUL-terminated string
            match unsafe { CStr::from_ptr(config_json) }.to_str() {
                Ok(s) => s,
                Err(_) => return Err("configuration is not UTF-8".to_string()),
            }
        };
        let cfg: LoopConfig = if text.trim().is_empty() {
            LoopConfig::default()
        } else {
            serde_json::from_str(text).map_err(|e| {
                let msg = heavecomp_core::error::with_suggestion(&e.to_string());
                format!("configuration: {msg}")
            })?
        };
        ControlLoop::new(&cfg).map_err(|e| e.to_string())
    });
    match result {
        Ok(Ok(inner)) => Box::into_raw(Box::new(HcLoop { inner })),
        Ok(Err(msg)) => {
            write_err(err, err_len, &msg);
            std::ptr::null_mut()
        }
        Err(_) => {
            write_err(err, err_len, "internal error while creating the loop");
            std::ptr::null_mut()
        }
    }
}

/// One controller sample: the measured position [rev] and the set-point preview
/// `preview_rev[0] = r(k)`, … (`n_preview` values; shorter than the controller's horizon is
/// extended by holding the last value). Writes `out` and returns its status.
///
/// # Safety
/// `lp` must come from `hc_loop_new` (or be NULL); `preview_rev` must point to `n_preview` doubles
/// (or be NULL with `n_preview == 0`); `out` must be a valid pointer (or NULL).
#[no_mangle]
pub unsafe extern "C" fn hc_loop_step(
    lp: *mut HcLoop,
    position_rev: f64,
    preview_rev: *const f64,
    n_preview: usize,
    out: *mut HcOutput,
) -> c_int {
    if lp.is_null() || out.is_null() {
        return HC_STATUS_NULL;
    }
    // SAFETY: pointers checked non-null; validity is the caller's contract
    let (lp, out) = unsafe { (&mut *lp, &mut *out) };
    let preview: &[f64] = if preview_rev.is_null() || n_preview == 0 {
        &[]
    } else {
        unsafe { std::slice::from_raw_parts(preview_rev, n_preview) }
    };
    let r = catch_unwind(AssertUnwindSafe(|| {
        lp.inner.step(&Observation {
            position_rev,
            reference_rev: preview,
        })
    }));
    *out = match r {
        Ok(o) => HcOutput {
            model_v: o.model_v,
            valve_v: o.valve_v,
            status: o.status.code() as c_int,
        },
        Err(_) => HcOutput {
            model_v: 0.0,
            valve_v: heavecomp_core::units::VALVE_NEUTRAL_V,
            status: 4,
        },
    };
    out.status
}

/// The valve signal at time `t_s` [s] for a controller-rate signal `valve_v`: adds the dither and
/// clamps to 3–9 V. NULL loop: 6 V (neutral).
///
/// # Safety
/// `lp` must come from `hc_loop_new` or be NULL.
#[no_mangle]
pub unsafe extern "C" fn hc_loop_valve_output(lp: *const HcLoop, valve_v: f64, t_s: f64) -> f64 {
    if lp.is_null() || !valve_v.is_finite() || !t_s.is_finite() {
        return heavecomp_core::units::VALVE_NEUTRAL_V;
    }
    // SAFETY: non-null; validity is the caller's contract
    unsafe { &*lp }.inner.valve_output(valve_v, t_s)
}

/// Forgets the controller's state (integrals, estimates, previous inputs).
///
/// # Safety
/// `lp` must come from `hc_loop_new` or be NULL.
#[no_mangle]
pub unsafe extern "C" fn hc_loop_reset(lp: *mut HcLoop) {
    if !lp.is_null() {
        // SAFETY: non-null; validity is the caller's contract
        unsafe { &mut *lp }.inner.reset();
    }
}

/// How many preview values the controller reads (r(k) … r(k + n − 1)); 0 for a NULL loop.
///
/// # Safety
/// `lp` must come from `hc_loop_new` or be NULL.
#[no_mangle]
pub unsafe extern "C" fn hc_loop_preview_len(lp: *const HcLoop) -> usize {
    use heavecomp_core::pipeline::Controller;
    if lp.is_null() {
        return 0;
    }
    // SAFETY: non-null; validity is the caller's contract
    unsafe { &*lp }.inner.controller().preview_len()
}

/// Destroys a loop made by `hc_loop_new` (NULL is ignored).
///
/// # Safety
/// `lp` must come from `hc_loop_new`, or be NULL, and not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn hc_loop_free(lp: *mut HcLoop) {
    if !lp.is_null() {
        // SAFETY: made by Box::into_raw in hc_loop_new
        drop(unsafe { Box::from_raw(lp) });
    }
}
