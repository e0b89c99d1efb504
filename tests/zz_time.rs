use roughgas::theory::*;
use roughgas::ImpurityProblem;
#[test]
fn time() {
    let ps: Vec<ImpurityProblem> = (0..100000)
        .map(|k| {
            let s = 0.5 + 2.5 * k as f64 / 1e5;
            ImpurityProblem::new(0.9, -0.5, 0.9, -0.5, 0.4, 0.4, s * s * s, s).unwrap()
        })
        .collect();
    let t = std::time::Instant::now();
    let mut acc = 0.0;
    for p in &ps {
        acc += host_hcs(p).zeta();
    }
    println!("host {:.3} us", t.elapsed().as_secs_f64() * 10.0);
    let t = std::time::Instant::now();
    for p in &ps {
        let h = quartic::ImpurityBalance::derive(p, 0.34, 1.03);
        acc += h.quartic.coeff(0);
    }
    println!("derive {:.3} us", t.elapsed().as_secs_f64() * 10.0);
    let t = std::time::Instant::now();
    for p in &ps {
        let h = quartic::ImpurityBalance::derive(p, 0.34, 1.03);
        acc += polyroots::all_roots(&h.quartic).roots[0].re;
    }
    println!("derive+roots {:.3} us", t.elapsed().as_secs_f64() * 10.0);
    let t = std::time::Instant::now();
    let mut nf = 0;
    for p in &ps {
        let h = impurity_hcs(p);
        acc += h.tau_tr().unwrap_or(0.0);
        if h.method == Some(polyroots::RootMethod::FastQuartic) {
            nf += 1;
        }
    }
    println!("full {:.3} us fast {nf}", t.elapsed().as_secs_f64() * 10.0);
    let t = std::time::Instant::now();
    let args = roughgas::cli::PhysicsArgs::default();
    for k in 0..100000 {
        let p = roughgas::cli::sweep::problem_at(
            &ImpurityProblem::seed_default(),
            &args,
            roughgas::cli::sweep::SweepParam::SizeRatio,
            0.5 + k as f64 * 1e-5,
            Some(roughgas::cli::sweep::MassLaw::EqualDensity),
        )
        .unwrap();
        acc += p.mass_ratio();
    }
    println!("problem_at {:.3} us", t.elapsed().as_secs_f64() * 10.0);
    let t = std::time::Instant::now();
    let mut s = String::new();
    for p in &ps {
        s.clear();
        roughgas::cli::sweep::csv_row(&mut s, 1.0, p);
        acc += s.len() as f64;
    }
    println!("csv_row {:.3} us {acc}", t.elapsed().as_secs_f64() * 10.0);
}
