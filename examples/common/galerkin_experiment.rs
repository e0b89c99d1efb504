//! Shared by the Galerkin experiments' examples (e2ls_convergence, e2ls_identical,
//! e2orth_convergence): their command line, and the DSMC references they print beside the
//! theory. Nothing here enters a theory.
#![allow(dead_code)] // each example uses only some of it

/// `A B RUNG [RUNG ...]`: two numbers and rungs of `parts` comma-separated integers each
/// (`K,P` or `K,P,E`) in the library's ranges (`Resolution::validate_built`: K in [2, 64], P in
/// [1, 6], E in [0, 2]); on anything else the usage on stderr and exit status 2, on `--help`
/// or `-h` the usage on stdout and exit status 0.
pub fn args(usage: &str, parts: usize) -> (f64, f64, Vec<Vec<usize>>) {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("usage: {usage}");
        std::process::exit(0)
    }
    let fail = |why: &str| -> ! { fail(why, usage) };
    let num = |k: usize| -> f64 {
        match args.get(k).map(|a| a.parse::<f64>()) {
            Some(Ok(x)) if x.is_finite() => x,
            _ => fail(&format!("argument {} must be a number", k + 1)),
        }
    };
    let (a, b) = (num(0), num(1));
    if args.len() < 3 {
        fail("at least one rung");
    }
    let rungs = args[2..]
        .iter()
        .map(|spec| {
            let v: Vec<usize> = spec.split(',').filter_map(|x| x.parse().ok()).collect();
            if v.len() != parts || spec.split(',').count() != parts {
                fail(&format!("rung `{spec}`: {parts} comma-separated integers"));
            }
            let rung = roughgas::theory::galerkin::Resolution {
                spin_nodes: v[0],
                laguerre: v[1],
                decades: 3.0,
                orientation: v.get(2).copied().unwrap_or(1),
            };
            if let Err(e) = rung.validate_built() {
                fail(&format!("rung `{spec}`: {e}"));
            }
            v
        })
        .collect();
    (a, b, rungs)
}

/// The usage on stderr after `why`, exit status 2.
pub fn fail(why: &str, usage: &str) -> ! {
    eprintln!("{why}\nusage: {usage}");
    std::process::exit(2)
}

/// The value of `r`, or its error and the usage (exit status 2): the scene of out-of-range
/// arguments (`ALPHA 1.5`, `S -1`) panicked in `unwrap`.
pub fn or_usage<T>(r: roughgas::Result<T>, usage: &str) -> T {
    r.unwrap_or_else(|e| fail(&e.to_string(), usage))
}

/// DSMC references (tau_tr, tau_rot) of the heavy-impurity scenes (galerkin.md eq. 18.8;
/// fig2a's point at S 1.5): beta -0.5, kappa 2/5, m1/m2 = S^3; the reference at (alpha, S), if
/// there is one.
pub fn dsmc(alpha: f64, s: f64) -> Option<(f64, f64)> {
    let at = |a: f64, b: f64| (alpha - a).abs() < 1e-9 && (s - b).abs() < 1e-9;
    if at(0.9, 2.5) {
        Some((59.4378, 183681.0))
    } else if at(0.7, 2.0) {
        Some((30.2552, 3875.0))
    } else if at(0.7, 2.5) {
        Some((119.2485, 29938.0))
    } else if at(0.9, 1.5) {
        Some((1.3716, 182.18))
    } else {
        None
    }
}
