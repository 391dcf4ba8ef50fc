//! Cost of a field solve against the grid size (docs/BENCHMARKS.md, "Nutrient field"): a disk of Monod uptake
//! inside a reservoir, solved cold, then warm after the capacity grows by 1 % (as between two steps of a colony).
//! Usage: cargo run --release -p colony-field --example field_bench -- [N1,N2,...]   (JACOBI=1: without multigrid)
use colony_field::{solve, Grid, Problem, SolveOptions, Uptake};
use std::time::Instant;

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .nth(1)
        .map(|s| s.split(',').map(|v| v.parse().unwrap()).collect())
        .unwrap_or_else(|| vec![65, 129, 257, 513]);
    println!("nodes | cold: Newton, CG, seconds | warm after +1 % capacity: Newton, CG, seconds");
    for n in sizes {
        let h = 2.4 / (n - 1) as f64;
        let g = Grid::new(n, n, h, [-1.2, -1.2]).unwrap();
        let r = |k: usize| {
            let [x, y] = g.position(k);
            (x * x + y * y).sqrt()
        };
        let fixed: Vec<Option<f64>> = (0..g.len()).map(|k| (r(k) >= 1.0).then_some(1.0)).collect();
        let cap: Vec<f64> = (0..g.len()).map(|k| if r(k) < 0.8 { 50.0 } else { 0.0 }).collect();
        let law = Uptake::Monod { half_saturation: 0.2 };
        let opts = SolveOptions { multigrid: std::env::var_os("JACOBI").is_none(), ..Default::default() };
        let p = Problem { grid: &g, diffusion: 1.0, fixed: &fixed, capacity: &cap, uptake: law };
        let t = Instant::now();
        let cold = solve(&p, None, &opts).unwrap();
        let t_cold = t.elapsed().as_secs_f64();
        let cap2: Vec<f64> = cap.iter().map(|q| q * 1.01).collect();
        let p2 = Problem { capacity: &cap2, ..p };
        let t = Instant::now();
        let warm = solve(&p2, Some(&cold.c), &opts).unwrap();
        let t_warm = t.elapsed().as_secs_f64();
        println!(
            "{n}² = {} | {}, {}, {t_cold:.3} | {}, {}, {t_warm:.3}",
            g.len(),
            cold.newton_iterations,
            cold.cg_iterations,
            warm.newton_iterations,
            warm.cg_iterations
        );
    }
}
