//! The control-loop step allocates nothing (DESIGN.md: allocate in `new`, never in `step`): a
//! counting global allocator around thousands of steps of every controller configuration.
#![allow(unsafe_code)] // the counting allocator only
use heavecomp_core::mpc::MpcConfig;
use heavecomp_core::pid::PidConfig;
use heavecomp_core::pipeline::{ControlLoop, ControllerConfig, LoopConfig};
use heavecomp_core::signals::Observation;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The counter is global: tests that count run one at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

#[test]
fn control_loop_step_does_not_allocate() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let configs = [
        ControllerConfig::Mpc(MpcConfig::default()),
        ControllerConfig::Mpc(MpcConfig {
            np: 20,
            nc: 5,
            du_max_v: Some(0.5),
            ..Default::default()
        }),
        ControllerConfig::Mpc(MpcConfig {
            np: 50,
            nc: 10,
            du_max_v: Some(0.5),
            position_min_rev: Some(-2.5),
            position_max_rev: Some(2.5),
            ..Default::default()
        }),
        ControllerConfig::Pid(PidConfig::default()),
    ];
    for controller in configs {
        let mut lp = ControlLoop::new(&LoopConfig {
            controller,
            ..Default::default()
        })
        .unwrap();
        let preview = vec![0.0; 64];
        let mut preview = preview;
        let mut theta = 0.0;
        let before = ALLOCS.load(Ordering::SeqCst);
        for k in 0..5000 {
            for (i, r) in preview.iter_mut().enumerate() {
                *r = 3.0 * ((k + i) as f64 * 0.05 * 0.25 * std::f64::consts::TAU).sin();
            }
            let out = lp.step(&Observation {
                position_rev: theta,
                reference_rev: &preview,
            });
            theta += 0.05 * 1.12 * out.model_v;
            std::hint::black_box(lp.valve_output(out.valve_v, k as f64 * 0.05));
        }
        let after = ALLOCS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "{:?} allocated", lp.controller());
    }
}

#[test]
fn predictor_update_and_predict_do_not_allocate() {
    let _guard = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    use heavecomp_core::predict::{AnyPredictor, Predictor, PredictorConfig};
    for name in ["thesis", "kalman", "ar"] {
        let mut p = AnyPredictor::new(&PredictorConfig::named(name).unwrap()).unwrap();
        let mut out = vec![0.0; 100];
        // warm up past identification and the first fits (these reuse buffers too)
        let f = |k: usize| (k as f64 * 0.05 * 0.6).sin() + 0.3 * (k as f64 * 0.05 * 1.1).sin();
        let before = ALLOCS.load(Ordering::SeqCst);
        for k in 0..8000 {
            let h = if k % 1500 == 700 { f64::NAN } else { f(k) };
            p.update(h);
            std::hint::black_box(p.predict(&mut out));
        }
        let after = ALLOCS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "{name} allocated");
    }
}
