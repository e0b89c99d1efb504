//! fig2's MD runs fewer tracers where they are light (figures::plan::fig2_md_point_size,
//! md.md §9.9). The premise: tracers never act back, so the host of a seed is the same
//! trajectory with any number of them — theta, which sets the run's length at the light sizes,
//! is bit-identical — and only the tracers' own statistics change.

use roughgas::figures::plan::{fig2_md_point_size, FIG2_MD_LIGHT_TRACERS_PER_HOST};
use roughgas::figures::runners::MdRunner;
use roughgas::figures::sim::{RunSize, SimRequest, Simulator};

fn size(impurities: usize) -> RunSize {
    RunSize {
        hosts: 400,
        impurities,
        collisions_per_particle: 20.0,
        replicas: 1,
        seed: 9,
    }
}

#[test]
fn the_host_does_not_see_how_many_tracers_it_carries() {
    let p = roughgas::figures::fig2::scene(0.9, 0.5).unwrap();
    let run = |n: usize| {
        MdRunner::default()
            .run(
                &p,
                &SimRequest {
                    size: size(n),
                    keep_series: false,
                    initial: None,
                    until_stationary: None,
                    md_packings: None,
                },
            )
            .unwrap()
    };
    let (few, many) = (run(100), run(400));
    assert_eq!(few.theta, many.theta);
    // the tracers are measured: the light impurity is colder than the host
    for r in [&few, &many] {
        assert!(r.tau_tr.mean < 0.9 && r.tau_tr.mean > 0.4, "{:?}", r.tau_tr);
    }
}

#[test]
fn light_tracers_are_a_quarter_of_the_hosts_and_heavy_ones_keep_the_run_size() {
    let s = size(400);
    let at =
        |sigma: f64| fig2_md_point_size(s, &roughgas::figures::fig2::scene(0.9, sigma).unwrap());
    assert_eq!(FIG2_MD_LIGHT_TRACERS_PER_HOST, 0.25);
    assert_eq!(at(0.3).impurities, 100);
    assert_eq!(at(0.7).impurities, 100);
    assert_eq!(at(1.0), s);
    assert_eq!(at(1.25), s);
    // disks keep the run size's tracers (fig2b-2d at 0.7 lost its stationarity at N2/4)
    let disk = |sigma: f64| {
        let p = roughgas::figures::stability_map::scene_in(
            roughgas::model::Dimension::Two,
            0.7,
            -0.5,
            sigma,
        )
        .unwrap();
        fig2_md_point_size(s, &p)
    };
    assert_eq!(disk(0.7), s);
    assert_eq!(disk(0.3), s);
    // never more tracers than the run size has
    let small = RunSize {
        impurities: 20,
        ..s
    };
    assert_eq!(
        fig2_md_point_size(small, &roughgas::figures::fig2::scene(0.9, 0.3).unwrap()).impurities,
        20
    );
}
