//! The control-loop step allocates nothing (DESIGN.md: allocate in `new`, never in `step`): a
//! counting global allocator around thousands of steps of every controller configuration.
#![allow(unsafe_code)] // the counting allocator only
use heavecomp_core::mpc::{MpcConfig, ParallelIntegral, VelocityEstimate};
use heavecomp_core::pid::PidConfig;
use heavecomp_core::pipeline::{ControlLoop, ControllerConfig, LoopConfig, PayloadCompensation};
use heavecomp_core::signals::Observation;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;
thread_local! {
    /// Allocations made by this thread (const-initialised: reading it never allocates), so tests
    /// running in parallel — and the test harness — do not disturb each other's counts.
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn control_loop_step_does_not_allocate() {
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
        // `--controller best`'s shape: the tuned horizons (QP path), the Kalman velocity estimate and
        // the parallel integral term
        ControllerConfig::Mpc(MpcConfig {
            np: 3,
            nc: 2,
            r: 0.109,
            velocity_estimate: VelocityEstimate::Kalman {
                input_noise_v: 0.3,
                position_noise_rev: 5.0e-6,
            },
            integral: Some(ParallelIntegral::default()),
            ..Default::default()
        }),
        ControllerConfig::Pid(PidConfig::default()),
    ];
    for controller in configs {
        // every controller with the payload damping on (it is off unless a tension is given)
        let mut lp = ControlLoop::new(&LoopConfig {
            controller,
            payload: Some(PayloadCompensation::new(6_560.0, 8_856.0)),
            ..Default::default()
        })
        .unwrap();
        let preview = vec![0.0; 64];
        let mut preview = preview;
        let mut theta = 0.0;
        let before = allocations();
        for k in 0..5000 {
            for (i, r) in preview.iter_mut().enumerate() {
                *r = 3.0 * ((k + i) as f64 * 0.05 * 0.25 * std::f64::consts::TAU).sin();
            }
            let tension = 8_856.0 + 500.0 * (k as f64 * 0.05 * 4.0).sin();
            let out = lp.step_with_tension(
                &Observation {
                    position_rev: theta,
                    reference_rev: &preview,
                },
                tension,
            );
            theta += 0.05 * 1.12 * out.model_v;
            std::hint::black_box(lp.valve_output(out.valve_v, k as f64 * 0.05));
        }
        let after = allocations();
        assert_eq!(after - before, 0, "{:?} allocated", lp.controller());
    }
}

#[test]
fn predictor_update_and_predict_do_not_allocate() {
    use heavecomp_core::predict::{AnyPredictor, Predictor, PredictorConfig, METHODS};
    for name in METHODS {
        let mut p = AnyPredictor::new(&PredictorConfig::named(name).unwrap()).unwrap();
        let mut out = vec![0.0; 100];
        // warm up past identification and the first fits (these reuse buffers too)
        let f = |k: usize| (k as f64 * 0.05 * 0.6).sin() + 0.3 * (k as f64 * 0.05 * 1.1).sin();
        let before = allocations();
        for k in 0..8000 {
            let h = if k % 1500 == 700 { f64::NAN } else { f(k) };
            p.update(h);
            std::hint::black_box(p.predict(&mut out));
        }
        let after = allocations();
        assert_eq!(after - before, 0, "{name} allocated");
    }
}
