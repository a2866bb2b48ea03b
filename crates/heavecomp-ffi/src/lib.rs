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
//! Configuration is the JSON of `heavecomp_core::pipeline::LoopConfig` (every field has a default,
//! `{"controller": {"kind": "best", "model": ...}}` included); errors name the field.
//!
//! Contracts:
//! * **ABI**: `hc_abi_version()` is [`HC_ABI_VERSION`], raised on any change of a signature or of
//!   `HcOutput`; `hc_output_size()` is `sizeof(HcOutput)` as this library was built. A caller
//!   compares both with its header's before the first call (`HC_ABI_VERSION`, `sizeof(HcOutput)`).
//! * **No unwinding across the boundary**: every function catches panics. A panic inside a step
//!   poisons its loop: that step and every later one return [`HC_STATUS_PANIC`] with the valve
//!   neutral (6 V) until the loop is freed and made again.
//! * **Inputs are checked before they move the valve**: a position or preview value that is not
//!   finite or beyond ±[`HC_MAX_REV`] gives [`HC_STATUS_INVALID_INPUT`], 6 V, and leaves the
//!   controller's state as it was.
//! * **Threads**: a loop is used by one thread at a time (calls on one handle are not
//!   synchronised); different loops are independent and may run on different threads.
#![allow(unsafe_code)] // this crate is the FFI boundary

use heavecomp_core::pipeline::{ControlLoop, LoopConfig};
use heavecomp_core::signals::Observation;
use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A control loop (opaque).
pub struct HcLoop {
    inner: ControlLoop,
    /// A panic was caught inside a call on this loop: its state cannot be trusted.
    poisoned: bool,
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
    /// measurement, 3 invalid reference, 4 solver fallback, 5 invalid input
    /// ([`HC_STATUS_INVALID_INPUT`]), 6 panic ([`HC_STATUS_PANIC`]), −1 null pointer.
    pub status: c_int,
}

/// This library's ABI version (`hc_abi_version()`); compare with the header's.
pub const HC_ABI_VERSION: u32 = 2;

/// Returned by `hc_loop_step` for a null loop or output pointer.
pub const HC_STATUS_NULL: c_int = -1;

/// A position or preview value not finite or beyond ±`HC_MAX_REV`: valve neutral, state unchanged.
pub const HC_STATUS_INVALID_INPUT: c_int = 5;

/// A panic was caught in this loop (now or in an earlier call): valve neutral until it is freed.
pub const HC_STATUS_PANIC: c_int = 6;

/// The largest |position| or |set-point| a step accepts [motor rev]: 10⁵ rev is 128 km of line on
/// the testbed's drum, beyond any winch.
pub const HC_MAX_REV: f64 = 1e5;

/// The ABI version this library was built with ([`HC_ABI_VERSION`]).
#[no_mangle]
pub extern "C" fn hc_abi_version() -> u32 {
    HC_ABI_VERSION
}

/// `sizeof(HcOutput)` as this library was built (a caller compiled against another header sees a
/// different size).
#[no_mangle]
pub extern "C" fn hc_output_size() -> usize {
    std::mem::size_of::<HcOutput>()
}

fn neutral(status: c_int) -> HcOutput {
    HcOutput {
        model_v: 0.0,
        valve_v: heavecomp_core::units::VALVE_NEUTRAL_V,
        status,
    }
}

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
        Ok(Ok(inner)) => Box::into_raw(Box::new(HcLoop {
            inner,
            poisoned: false,
        })),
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
    let plausible = |x: f64| x.is_finite() && x.abs() <= HC_MAX_REV;
    *out = if lp.poisoned {
        neutral(HC_STATUS_PANIC)
    } else if !plausible(position_rev) && position_rev.is_finite()
        || preview.iter().any(|&r| r.is_finite() && !plausible(r))
    {
        // (NaN stays the controller's own "invalid measurement/reference" status, 2 or 3)
        neutral(HC_STATUS_INVALID_INPUT)
    } else {
        let r = catch_unwind(AssertUnwindSafe(|| {
            lp.inner.step(&Observation {
                position_rev,
                reference_rev: preview,
            })
        }));
        match r {
            Ok(o) => HcOutput {
                model_v: o.model_v,
                valve_v: o.valve_v,
                status: o.status.code() as c_int,
            },
            Err(_) => {
                lp.poisoned = true;
                neutral(HC_STATUS_PANIC)
            }
        }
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
    let lp = unsafe { &*lp };
    if lp.poisoned {
        return heavecomp_core::units::VALVE_NEUTRAL_V;
    }
    catch_unwind(AssertUnwindSafe(|| lp.inner.valve_output(valve_v, t_s)))
        .unwrap_or(heavecomp_core::units::VALVE_NEUTRAL_V)
}

/// Forgets the controller's state (integrals, estimates, previous inputs).
///
/// # Safety
/// `lp` must come from `hc_loop_new` or be NULL.
#[no_mangle]
pub unsafe extern "C" fn hc_loop_reset(lp: *mut HcLoop) {
    if !lp.is_null() {
        // SAFETY: non-null; validity is the caller's contract
        let lp = unsafe { &mut *lp };
        if catch_unwind(AssertUnwindSafe(|| lp.inner.reset())).is_err() {
            lp.poisoned = true;
        }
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
    let lp = unsafe { &*lp };
    catch_unwind(AssertUnwindSafe(|| lp.inner.controller().preview_len())).unwrap_or(0)
}

/// Destroys a loop made by `hc_loop_new` (NULL is ignored).
///
/// # Safety
/// `lp` must come from `hc_loop_new`, or be NULL, and not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn hc_loop_free(lp: *mut HcLoop) {
    if !lp.is_null() {
        // SAFETY: made by Box::into_raw in hc_loop_new
        let owned = unsafe { Box::from_raw(lp) };
        // a panic in a drop must not cross the boundary; the memory is lost then, not corrupted
        let _ = catch_unwind(AssertUnwindSafe(move || drop(owned)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn new_loop() -> *mut HcLoop {
        // SAFETY: NULL configuration and error buffer are allowed
        let lp = unsafe { hc_loop_new(std::ptr::null(), std::ptr::null_mut(), 0) };
        assert!(!lp.is_null());
        lp
    }

    fn step(lp: *mut HcLoop, position: f64, preview: &[f64]) -> HcOutput {
        let mut out = HcOutput::default();
        // SAFETY: a live loop, a slice and an output
        unsafe { hc_loop_step(lp, position, preview.as_ptr(), preview.len(), &mut out) };
        out
    }

    #[test]
    fn abi_is_versioned_and_sized() {
        assert_eq!(hc_abi_version(), HC_ABI_VERSION);
        assert_eq!(hc_output_size(), 24);
    }

    #[test]
    fn an_implausible_input_is_neutral_and_leaves_the_state() {
        let lp = new_loop();
        let fresh = new_loop();
        for bad in [(1e300, 0.0), (0.0, 1e300), (-2e5, 0.0)] {
            let out = step(lp, bad.0, &[bad.1; 6]);
            assert_eq!(
                (out.status, out.valve_v),
                (HC_STATUS_INVALID_INPUT, 6.0),
                "{bad:?}"
            );
        }
        // the refused steps did not move the controller: the next step equals a fresh loop's
        let a = step(lp, 0.1, &[0.3; 6]);
        let b = step(fresh, 0.1, &[0.3; 6]);
        assert_eq!(
            (a.model_v, a.valve_v, a.status),
            (b.model_v, b.valve_v, b.status)
        );
        // NaN stays the controller's own status
        assert_eq!(step(lp, f64::NAN, &[0.0; 6]).status, 2);
        // SAFETY: made by hc_loop_new
        unsafe {
            hc_loop_free(lp);
            hc_loop_free(fresh);
        }
    }

    #[test]
    fn a_poisoned_loop_stays_neutral() {
        let lp = new_loop();
        // SAFETY: a live loop
        unsafe { (*lp).poisoned = true };
        let out = step(lp, 0.0, &[0.5; 6]);
        assert_eq!((out.status, out.valve_v), (HC_STATUS_PANIC, 6.0));
        // SAFETY: a live loop, then freed
        unsafe {
            assert_eq!(hc_loop_valve_output(lp, 8.0, 0.0), 6.0);
            hc_loop_free(lp);
        }
    }
}
