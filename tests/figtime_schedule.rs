//! The longest-first pool of the figures (issue 22 item 5) returns exactly the numbers of the
//! runs made one after the other: same seed, same numbers, whatever the order the costs impose
//! and whatever the number of threads (DSMC points whose replicas run on the same pool, and
//! tracer MD points whose two packings run side by side).

use roughgas::figures::runners::{DsmcRunner, MdRunner};
use roughgas::figures::sim::{hcs_start, longest_first, RunSize, SimPoint, SimRequest, Simulator};
use roughgas::model::ImpurityProblem;

fn scene(size_ratio: f64) -> ImpurityProblem {
    roughgas::figures::fig2::scene(0.9, size_ratio).unwrap()
}

/// The numbers of a point (CPU seconds excluded: they are measured).
fn numbers(p: &SimPoint) -> Vec<f64> {
    vec![
        p.tau_tr.mean,
        p.tau_tr.stderr,
        p.tau_rot.mean,
        p.tau_rot.stderr,
        p.theta.mean,
        p.theta.stderr,
        p.collisions_per_particle,
        p.relaxation_time,
    ]
}

fn in_pool<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

fn run_all(
    sim: &dyn Simulator,
    req: &SimRequest,
    sizes: &[f64],
    cost: impl Fn(&f64) -> f64 + Send,
    threads: usize,
) -> Vec<Vec<f64>> {
    in_pool(threads, || {
        longest_first(sizes, cost, |&s| sim.run(&scene(s), req))
            .unwrap()
            .iter()
            .map(numbers)
            .collect()
    })
}

#[test]
fn dsmc_points_are_the_same_in_any_order_and_thread_count() {
    let runner = DsmcRunner::default();
    let sizes = [0.5, 1.25, 1.5, 2.0];
    let req = |s: f64| SimRequest {
        size: RunSize {
            hosts: 300,
            impurities: 200,
            collisions_per_particle: 60.0,
            replicas: 3,
            seed: 11,
        },
        keep_series: false,
        initial: Some(hcs_start(&scene(s))),
        until_stationary: None,
        md_packings: None,
    };
    let r = req(1.0);
    // one after the other, in item order, on one thread
    let sequential: Vec<Vec<f64>> = in_pool(1, || {
        sizes
            .iter()
            .map(|&s| numbers(&runner.run(&scene(s), &r).unwrap()))
            .collect()
    });
    for threads in [1, 2, 3] {
        let costs: [fn(&f64) -> f64; 2] = [|s| *s, |s| -*s];
        for cost in costs {
            assert_eq!(run_all(&runner, &r, &sizes, cost, threads), sequential);
        }
    }
}

#[test]
fn md_zero_density_points_are_the_same_in_any_order_and_thread_count() {
    let runner = MdRunner::default();
    let sizes = [0.7, 1.25];
    let r = SimRequest {
        size: RunSize {
            hosts: 200,
            impurities: 50,
            collisions_per_particle: 15.0,
            replicas: 1,
            seed: 5,
        },
        keep_series: false,
        initial: None,
        until_stationary: None,
        md_packings: Some((0.02, 0.005)),
    };
    let sequential: Vec<Vec<f64>> = in_pool(1, || {
        sizes
            .iter()
            .map(|&s| numbers(&runner.run(&scene(s), &r).unwrap()))
            .collect()
    });
    for threads in [1, 2] {
        assert_eq!(run_all(&runner, &r, &sizes, |s| *s, threads), sequential);
    }
}

#[test]
fn longest_first_keeps_the_item_order_and_reports_the_first_error() {
    let items: Vec<u32> = (0..9).collect();
    let r = in_pool(2, || {
        longest_first(&items, |&k| (k % 4) as f64, |&k| Ok(k * k))
    })
    .unwrap();
    assert_eq!(r, items.iter().map(|k| k * k).collect::<Vec<_>>());
    let e = in_pool(2, || {
        longest_first(
            &items,
            |&k| k as f64,
            |&k| {
                if k == 3 || k == 6 {
                    Err(roughgas::Error::Simulation(format!("item {k}")))
                } else {
                    Ok(k)
                }
            },
        )
    })
    .unwrap_err();
    assert!(e.to_string().contains("item 3"), "{e}");
}
