//! The field solver against steady states known in closed form (issue 20's validation): linear uptake σc in a
//! slab between two reservoirs, c = c∞ cosh(x/ℓ)/cosh(L/ℓ), and in a disk inside a reservoir at radius R,
//! c = c∞ I0(r/ℓ)/I0(R/ℓ), ℓ = √(D/σ); plus the discrete conservation law, the Monod law's linear limit, warm
//! starts and bad input.
use colony_field::{solve, FieldError, Grid, Problem, SolveOptions, Uptake};

const D: f64 = 1.0;
const ELL: f64 = 0.3;

/// I0 by its power series Σ (x/2)^{2k}/(k!)² (converged to rounding for the arguments used here).
fn bessel_i0(x: f64) -> f64 {
    let (mut term, mut sum) = (1.0, 1.0);
    for k in 1..200 {
        term *= (x / 2.0) * (x / 2.0) / (k as f64 * k as f64);
        sum += term;
        if term < 1e-17 * sum {
            break;
        }
    }
    sum
}

/// Largest error of the slab x ∈ [−1, 1] (reservoirs c∞ = 1 at both ends, 3 rows) at spacing h.
fn slab_error(h: f64) -> f64 {
    let nx = (2.0 / h).round() as usize + 1;
    let g = Grid::new(nx, 3, h, [-1.0, 0.0]).unwrap();
    let fixed: Vec<Option<f64>> = (0..g.len()).map(|k| (k % nx == 0 || k % nx == nx - 1).then_some(1.0)).collect();
    let cap = vec![D / (ELL * ELL); g.len()];
    let p = Problem { grid: &g, diffusion: D, fixed: &fixed, capacity: &cap, uptake: Uptake::Linear };
    let s = solve(&p, None, &SolveOptions { tolerance: 1e-13, ..Default::default() }).unwrap();
    assert!(s.converged);
    (0..g.len())
        .map(|k| {
            let x = g.position(k)[0];
            (s.c[k] - (x / ELL).cosh() / (1.0 / ELL).cosh()).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn slab_of_linear_uptake_matches_the_cosh_profile_to_second_order() {
    let e: Vec<f64> = [0.05, 0.025, 0.0125].iter().map(|&h| slab_error(h)).collect();
    eprintln!("slab errors {e:?}");
    // the profile's minimum is cosh(0)/cosh(1/0.3) ≈ 0.071, so these are small against the field itself
    assert!(e[2] < 1e-4, "{e:?}");
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((order - 2.0).abs() < 0.1, "observed order {order} from errors {e:?}");
    }
}

/// Largest error inside the disk r < R = 1 (reservoir c∞ = 1 on the nodes with r ≥ R) at spacing h, and the
/// solution's uptake and reservoir flux.
fn disk(h: f64) -> (f64, f64, f64) {
    let n = (2.4 / h).round() as usize + 1;
    let g = Grid::new(n, n, h, [-1.2, -1.2]).unwrap();
    let r = |k: usize| {
        let [x, y] = g.position(k);
        (x * x + y * y).sqrt()
    };
    let fixed: Vec<Option<f64>> = (0..g.len()).map(|k| (r(k) >= 1.0).then_some(1.0)).collect();
    let cap = vec![D / (ELL * ELL); g.len()];
    let p = Problem { grid: &g, diffusion: D, fixed: &fixed, capacity: &cap, uptake: Uptake::Linear };
    let s = solve(&p, None, &SolveOptions { tolerance: 1e-12, ..Default::default() }).unwrap();
    assert!(s.converged);
    let i0_r = bessel_i0(1.0 / ELL);
    let err =
        (0..g.len()).filter(|&k| r(k) < 1.0).map(|k| (s.c[k] - bessel_i0(r(k) / ELL) / i0_r).abs()).fold(0.0, f64::max);
    (err, s.total_uptake(&p), s.reservoir_flux(&p))
}

#[test]
fn disk_of_linear_uptake_matches_the_bessel_profile_to_first_order() {
    // The reservoir is the staircase of nodes with r ≥ R, so the boundary sits up to h off the circle: first order.
    let e: Vec<f64> = [0.04, 0.02, 0.01].iter().map(|&h| disk(h).0).collect();
    eprintln!("disk errors {e:?}");
    assert!(e[2] < 0.02, "{e:?}");
    let order = (e[0] / e[2]).log2() / 2.0;
    assert!(order > 0.8, "observed order {order} from errors {e:?}");
    // The total uptake converges to the exact 2π R ℓ σ c∞ I1(R/ℓ)/I0(R/ℓ) · (D/σℓ²) = 2π R D c∞ I1/I0 / ℓ
    // (the flux through the circle); I1 = I0' by differentiating the series numerically.
    let x = 1.0 / ELL;
    let i1 = (bessel_i0(x + 1e-5) - bessel_i0(x - 1e-5)) / 2e-5;
    let exact = 2.0 * std::f64::consts::PI * D * i1 / bessel_i0(x) / ELL;
    let (_, uptake, _) = disk(0.01);
    eprintln!("disk uptake {uptake} exact {exact}");
    assert!((uptake / exact - 1.0).abs() < 0.05, "uptake {uptake} against {exact}");
}

#[test]
fn uptake_equals_the_flux_out_of_the_reservoir() {
    // Monod uptake, a patchy capacity: nothing of the balance depends on the law
    let g = Grid::new(41, 31, 0.05, [0.0, 0.0]).unwrap();
    let fixed: Vec<Option<f64>> = (0..g.len()).map(|k| (k % 41 == 0).then_some(2.0)).collect();
    let cap: Vec<f64> = (0..g.len()).map(|k| if (k / 41 + k % 41) % 3 == 0 { 30.0 } else { 5.0 }).collect();
    let p = Problem {
        grid: &g,
        diffusion: 0.7,
        fixed: &fixed,
        capacity: &cap,
        uptake: Uptake::Monod { half_saturation: 0.5 },
    };
    let s = solve(&p, None, &SolveOptions { tolerance: 1e-12, ..Default::default() }).unwrap();
    assert!(s.converged && s.newton_iterations > 1);
    let (u, f) = (s.total_uptake(&p), s.reservoir_flux(&p));
    eprintln!("uptake {u} flux {f} newton {} cg {}", s.newton_iterations, s.cg_iterations);
    assert!(u > 0.0 && (u - f).abs() < 1e-9 * u, "uptake {u}, flux {f}");
    assert!(s.c.iter().all(|&c| (0.0..=2.0).contains(&c)), "maximum principle");
}

#[test]
fn monod_far_from_saturation_is_linear_uptake() {
    let g = Grid::new(30, 20, 0.05, [0.0, 0.0]).unwrap();
    let fixed: Vec<Option<f64>> = (0..g.len()).map(|k| (k < 30).then_some(1.0)).collect();
    let k_half = 1e6;
    let lin = vec![8.0; g.len()];
    let monod: Vec<f64> = lin.iter().map(|q| q * k_half).collect();
    let opts = SolveOptions { tolerance: 1e-12, ..Default::default() };
    let a = solve(
        &Problem { grid: &g, diffusion: 1.0, fixed: &fixed, capacity: &lin, uptake: Uptake::Linear },
        None,
        &opts,
    )
    .unwrap();
    let b = solve(
        &Problem {
            grid: &g,
            diffusion: 1.0,
            fixed: &fixed,
            capacity: &monod,
            uptake: Uptake::Monod { half_saturation: k_half },
        },
        None,
        &opts,
    )
    .unwrap();
    let diff = a.c.iter().zip(&b.c).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    // relative deviation of c/(K+c) from c/K is c/K ≤ 10⁻⁶
    assert!(diff < 1e-5, "{diff}");
}

#[test]
fn a_warm_start_from_the_solution_needs_no_work() {
    let g = Grid::new(25, 25, 0.1, [0.0, 0.0]).unwrap();
    let fixed: Vec<Option<f64>> = (0..g.len()).map(|k| (k % 25 == 24).then_some(1.0)).collect();
    let cap = vec![3.0; g.len()];
    let p = Problem {
        grid: &g,
        diffusion: 1.0,
        fixed: &fixed,
        capacity: &cap,
        uptake: Uptake::Monod { half_saturation: 0.2 },
    };
    let opts = SolveOptions::default();
    let cold = solve(&p, None, &opts).unwrap();
    let warm = solve(&p, Some(&cold.c), &opts).unwrap();
    assert!(
        cold.newton_iterations > 0 && warm.newton_iterations == 0,
        "{} {}",
        cold.newton_iterations,
        warm.newton_iterations
    );
}

#[test]
fn no_uptake_leaves_the_reservoir_value_everywhere() {
    let g = Grid::new(10, 7, 0.1, [0.0, 0.0]).unwrap();
    let fixed: Vec<Option<f64>> = (0..g.len()).map(|k| (k == 0).then_some(0.8)).collect();
    let cap = vec![0.0; g.len()];
    let p = Problem { grid: &g, diffusion: 2.0, fixed: &fixed, capacity: &cap, uptake: Uptake::Linear };
    let s = solve(&p, Some(&vec![0.0; g.len()]), &SolveOptions { tolerance: 1e-12, ..Default::default() }).unwrap();
    assert!(s.c.iter().all(|c| (c - 0.8).abs() < 1e-10), "{:?}", &s.c[..5]);
}

#[test]
fn bad_input_names_the_field() {
    assert!(matches!(Grid::new(1, 5, 0.1, [0.0, 0.0]), Err(FieldError::Invalid { field: "nx", .. })));
    assert!(matches!(Grid::new(5, 5, -0.1, [0.0, 0.0]), Err(FieldError::Invalid { field: "h", .. })));
    let g = Grid::new(4, 4, 0.1, [0.0, 0.0]).unwrap();
    let free = vec![None; 16];
    let mut fixed = free.clone();
    fixed[0] = Some(1.0);
    let cap = vec![1.0; 16];
    let opts = SolveOptions::default();
    let p = |d: f64, fixed: &[Option<f64>], cap: &[f64], u: Uptake| {
        solve(&Problem { grid: &g, diffusion: d, fixed, capacity: cap, uptake: u }, None, &opts).map(|_| ())
    };
    assert!(matches!(p(0.0, &fixed, &cap, Uptake::Linear), Err(FieldError::Invalid { field: "diffusion", .. })));
    assert_eq!(p(1.0, &free, &cap, Uptake::Linear), Err(FieldError::NoReservoir));
    assert!(matches!(p(1.0, &fixed, &cap[..3], Uptake::Linear), Err(FieldError::Length { field: "capacity", .. })));
    let neg: Vec<f64> = (0..16).map(|k| if k == 5 { -1.0 } else { 1.0 }).collect();
    assert!(matches!(p(1.0, &fixed, &neg, Uptake::Linear), Err(FieldError::Invalid { field: "capacity", .. })));
    let monod = Uptake::Monod { half_saturation: f64::NAN };
    assert!(matches!(p(1.0, &fixed, &cap, monod), Err(FieldError::Invalid { field: "half_saturation", .. })));
    let msg = p(0.0, &fixed, &cap, Uptake::Linear).unwrap_err().to_string();
    assert!(msg.contains("diffusion") && msg.contains("positive"), "{msg}");
}

/// The multigrid preconditioner changes the work, not the answer: on grids of 2^k + 1 nodes it gives Jacobi-CG's
/// field to the solver tolerance, and its CG iterations stay flat as the grid is refined (Jacobi's double).
#[test]
fn multigrid_gives_the_same_field_with_iterations_that_do_not_grow() {
    let run = |n: usize, multigrid: bool| {
        let h = 2.4 / (n - 1) as f64;
        let g = Grid::new(n, n, h, [-1.2, -1.2]).unwrap();
        let r = |k: usize| {
            let [x, y] = g.position(k);
            (x * x + y * y).sqrt()
        };
        let fixed: Vec<Option<f64>> = (0..g.len()).map(|k| (r(k) >= 1.0).then_some(1.0)).collect();
        let cap: Vec<f64> = (0..g.len()).map(|k| if r(k) < 0.8 { 50.0 } else { 0.0 }).collect();
        let p = Problem {
            grid: &g,
            diffusion: 1.0,
            fixed: &fixed,
            capacity: &cap,
            uptake: Uptake::Monod { half_saturation: 0.2 },
        };
        let s = solve(&p, None, &SolveOptions { tolerance: 1e-12, multigrid, ..Default::default() }).unwrap();
        assert!(s.converged);
        s
    };
    let (mg, jacobi) = (run(65, true), run(65, false));
    let diff = mg.c.iter().zip(&jacobi.c).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(diff < 1e-9, "multigrid and Jacobi differ by {diff}");
    let fine = run(257, true);
    eprintln!(
        "CG iterations: multigrid {} (65²), {} (257²); Jacobi {} (65²)",
        mg.cg_iterations, fine.cg_iterations, jacobi.cg_iterations
    );
    assert!(mg.cg_iterations * 4 < jacobi.cg_iterations, "{} against {}", mg.cg_iterations, jacobi.cg_iterations);
    assert!(
        (fine.cg_iterations as f64) < 1.5 * mg.cg_iterations as f64,
        "{} at 257² against {} at 65²",
        fine.cg_iterations,
        mg.cg_iterations
    );
}
