//! The QP solver against hand-solved problems, the KKT conditions (property tests) and an
//! independent interior-point solver (Clarabel).
use super::*;
use proptest::prelude::*;

/// Solves with one-sided rows cᵢᵀx ≥ bᵢ.
fn solve(
    n: usize,
    h: &[f64],
    m: usize,
    c: &[f64],
    f: &[f64],
    b: &[f64],
) -> (QpStatus, Vec<f64>, Vec<f64>) {
    let mut qp = DenseQp::new(n, h, m, c).unwrap();
    let mut x = vec![0.0; n];
    let st = qp.solve(f, b, &vec![f64::INFINITY; m], &mut x);
    let mut lam = vec![0.0; m];
    qp.multipliers(&mut lam);
    (st, x, lam)
}

#[test]
fn box_constrained_2d_by_hand() {
    // min (x-2)² + (y+3)²  s.t.  0 ≤ x ≤ 1, -1 ≤ y ≤ 1   → (1, -1)
    let h = [2.0, 0.0, 0.0, 2.0];
    let f = [-4.0, 6.0];
    let c = [1.0, 0.0, -1.0, 0.0, 0.0, 1.0, 0.0, -1.0];
    let b = [0.0, -1.0, -1.0, -1.0];
    let (st, x, lam) = solve(2, &h, 4, &c, &f, &b);
    assert!(matches!(st, QpStatus::Optimal { active: 2, .. }), "{st:?}");
    assert!(
        (x[0] - 1.0).abs() < 1e-12 && (x[1] + 1.0).abs() < 1e-12,
        "{x:?}"
    );
    // multipliers: ∇ = (2·1−4, 2·(−1)+6) = (−2, 4) = λ₁(−1,0) + λ₂(0,1)
    assert!(
        (lam[1] - 2.0).abs() < 1e-12 && (lam[2] - 4.0).abs() < 1e-12,
        "{lam:?}"
    );
}

#[test]
fn general_constraint_by_hand() {
    // min x² + y²  s.t.  x + y ≥ 2  → (1, 1), λ = 2
    let (st, x, lam) = solve(
        2,
        &[2.0, 0.0, 0.0, 2.0],
        1,
        &[1.0, 1.0],
        &[0.0, 0.0],
        &[2.0],
    );
    assert!(matches!(st, QpStatus::Optimal { active: 1, .. }));
    assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12);
    assert!((lam[0] - 2.0).abs() < 1e-12);
}

#[test]
fn open_rows_are_ignored() {
    let (st, x, _) = solve(
        1,
        &[1.0],
        2,
        &[1.0, -1.0],
        &[-5.0],
        &[f64::NEG_INFINITY, -3.0],
    );
    assert!(matches!(st, QpStatus::Optimal { active: 1, .. }));
    assert!((x[0] - 3.0).abs() < 1e-12);
}

#[test]
fn infeasible_is_reported() {
    // x ≥ 1 and x ≤ 0
    let (st, _, _) = solve(1, &[1.0], 2, &[1.0, -1.0], &[0.0], &[1.0, 0.0]);
    assert_eq!(st, QpStatus::Infeasible);
}

#[test]
fn parallel_and_duplicate_constraints() {
    // x ≥ 1 twice and 2x ≥ 1.5 → x = 1
    let (st, x, _) = solve(1, &[1.0], 3, &[1.0, 1.0, 2.0], &[0.0], &[1.0, 1.0, 1.5]);
    assert!(matches!(st, QpStatus::Optimal { .. }), "{st:?}");
    assert!((x[0] - 1.0).abs() < 1e-12);
}

#[test]
fn two_sided_rows_by_hand() {
    // min (x-2)² + (y+3)²  s.t.  0 ≤ x ≤ 1, -1 ≤ y ≤ 1 as two two-sided rows → (1, -1)
    let mut qp = DenseQp::new(2, &[2.0, 0.0, 0.0, 2.0], 2, &[1.0, 0.0, 0.0, 1.0]).unwrap();
    let mut x = [0.0; 2];
    let st = qp.solve(&[-4.0, 6.0], &[0.0, -1.0], &[1.0, 1.0], &mut x);
    assert!(matches!(st, QpStatus::Optimal { active: 2, .. }), "{st:?}");
    assert!(
        (x[0] - 1.0).abs() < 1e-12 && (x[1] + 1.0).abs() < 1e-12,
        "{x:?}"
    );
    let mut lam = [0.0; 2];
    qp.multipliers(&mut lam);
    // upper side of row 0 active (λ < 0), lower side of row 1 active (λ > 0): ∇ = (−2, 4) = Σ λᵢ aᵢ
    assert!(
        (lam[0] + 2.0).abs() < 1e-12 && (lam[1] - 4.0).abs() < 1e-12,
        "{lam:?}"
    );
}

#[test]
fn indefinite_hessian_is_rejected() {
    let e = DenseQp::new(2, &[1.0, 2.0, 2.0, 1.0], 0, &[]).unwrap_err();
    assert_eq!(e, QpSetupError::NotPositiveDefinite { pivot: 1 });
}

/// A random strictly convex QP that is feasible by construction: b = C x₀ − slack, slack ≥ 0 with
/// about a third of the slacks zero (so that many constraints are active or degenerate).
fn random_qp() -> impl Strategy<Value = (usize, Vec<f64>, usize, Vec<f64>, Vec<f64>, Vec<f64>)> {
    (1usize..8, 0usize..14).prop_flat_map(|(n, m)| {
        (
            Just(n),
            Just(m),
            proptest::collection::vec(-1.0f64..1.0, n * n),
            proptest::collection::vec(-1.0f64..1.0, m * n),
            proptest::collection::vec(-3.0f64..3.0, n),
            proptest::collection::vec(-1.0f64..1.0, n),
            proptest::collection::vec(-0.5f64..1.0, m),
        )
            .prop_map(|(n, m, a, c, f, x0, sl)| {
                let mut h = vec![0.0; n * n];
                for i in 0..n {
                    for j in 0..n {
                        h[i * n + j] = (0..n).map(|k| a[k * n + i] * a[k * n + j]).sum::<f64>();
                    }
                    h[i * n + i] += 0.1;
                }
                let b = (0..m)
                    .map(|i| (0..n).map(|j| c[i * n + j] * x0[j]).sum::<f64>() - sl[i].max(0.0))
                    .collect();
                (n, h, m, c, f, b)
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// KKT conditions: primal feasibility, dual feasibility, complementarity, stationarity.
    #[test]
    fn kkt_conditions_hold((n, h, m, c, f, b) in random_qp()) {
        let (st, x, lam) = solve(n, &h, m, &c, &f, &b);
        prop_assert!(matches!(st, QpStatus::Optimal { .. }), "{:?}", st);
        for i in 0..m {
            let s: f64 = (0..n).map(|j| c[i * n + j] * x[j]).sum::<f64>() - b[i];
            prop_assert!(s > -1e-9, "row {} violated by {}", i, s);
            prop_assert!(lam[i] >= -1e-12, "negative multiplier {}", lam[i]);
            prop_assert!((lam[i] * s).abs() < 1e-8, "complementarity {} * {}", lam[i], s);
        }
        for j in 0..n {
            let g: f64 = (0..n).map(|k| h[j * n + k] * x[k]).sum::<f64>() + f[j];
            let cl: f64 = (0..m).map(|i| c[i * n + j] * lam[i]).sum();
            prop_assert!((g - cl).abs() < 1e-8 * (1.0 + g.abs()), "stationarity {} vs {}", g, cl);
        }
    }
}

/// The same problems through Clarabel (interior point, an independent method and code base).
#[test]
fn agrees_with_clarabel_on_random_problems() {
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{
        DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    };
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;

    let mut runner = TestRunner::deterministic();
    let strategy = random_qp();
    for _ in 0..300 {
        let (n, h, m, c, f, b) = strategy.new_tree(&mut runner).unwrap().current();
        let (st, x, _) = solve(n, &h, m, &c, &f, &b);
        assert!(matches!(st, QpStatus::Optimal { .. }));
        // Clarabel: min ½xᵀPx + qᵀx, Ax + s = b_c, s ≥ 0  with A = −C, b_c = −b
        let upper: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if j >= i { h[i * n + j] } else { 0.0 })
                    .collect()
            })
            .collect();
        let p = CscMatrix::from(&upper);
        let a_rows: Vec<Vec<f64>> = (0..m)
            .map(|i| (0..n).map(|j| -c[i * n + j]).collect())
            .collect();
        let a = if m > 0 {
            CscMatrix::from(&a_rows)
        } else {
            CscMatrix::zeros((0, n))
        };
        let bc: Vec<f64> = b.iter().map(|v| -v).collect();
        let cones = if m > 0 {
            vec![NonnegativeConeT(m)]
        } else {
            vec![]
        };
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(1e-11)
            .tol_gap_rel(1e-11)
            .tol_feas(1e-11)
            .build()
            .unwrap();
        let mut cl = DefaultSolver::new(&p, &f, &a, &bc, &cones, settings).unwrap();
        cl.solve();
        assert!(matches!(
            cl.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ));
        for j in 0..n {
            assert!(
                (x[j] - cl.solution.x[j]).abs() < 1e-5 * (1.0 + x[j].abs()),
                "x[{j}] {} vs {}",
                x[j],
                cl.solution.x[j]
            );
        }
    }
}

/// One solver instance reused over a sequence of problems (warm starts from the previous active
/// set) gives the same minimisers as a fresh instance per problem (cold start).
#[test]
fn warm_starts_equal_cold_starts() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let strategy = random_qp();
    for _ in 0..100 {
        let (n, h, m, c, _, _) = strategy.new_tree(&mut runner).unwrap().current();
        let mut warm = DenseQp::new(n, &h, m, &c).unwrap();
        let seq = proptest::collection::vec(
            (
                proptest::collection::vec(-3.0f64..3.0, n),
                proptest::collection::vec(-1.0f64..1.0, n),
            ),
            40,
        );
        for (k, (f, x0)) in seq
            .new_tree(&mut runner)
            .unwrap()
            .current()
            .into_iter()
            .enumerate()
        {
            // bounds around a random feasible point, two-sided, some rows open on one side
            let ax: Vec<f64> = (0..m)
                .map(|i| (0..n).map(|j| c[i * n + j] * x0[j]).sum())
                .collect();
            let lo: Vec<f64> = ax
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    if (i + k) % 5 == 0 {
                        f64::NEG_INFINITY
                    } else {
                        a - 0.05 * (i % 3) as f64
                    }
                })
                .collect();
            let hi: Vec<f64> = ax
                .iter()
                .enumerate()
                .map(|(i, a)| {
                    if (i + k) % 4 == 0 {
                        f64::INFINITY
                    } else {
                        a + 0.1
                    }
                })
                .collect();
            let mut xw = vec![0.0; n];
            let sw = warm.solve(&f, &lo, &hi, &mut xw);
            let mut cold = DenseQp::new(n, &h, m, &c).unwrap();
            let mut xc = vec![0.0; n];
            let sc = cold.solve(&f, &lo, &hi, &mut xc);
            assert!(
                matches!(sw, QpStatus::Optimal { .. }) && matches!(sc, QpStatus::Optimal { .. }),
                "{sw:?} {sc:?}"
            );
            for j in 0..n {
                assert!(
                    (xw[j] - xc[j]).abs() < 1e-7 * (1.0 + xc[j].abs()),
                    "problem {k}: {xw:?} vs {xc:?}"
                );
            }
        }
    }
}
