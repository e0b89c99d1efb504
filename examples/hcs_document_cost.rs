//! The Rust side of one `roughgas.hcs` call (issue 23): the time to build (and drop) the
//! document of `roughgas hcs --json`, the part a Python call shares with the CLI, so that
//! `benches/python_overhead.py` can report the Python call's overhead as call - document.
//!
//! `cargo run --release --example hcs_document_cost [-- ROUNDS]`: for each case, the best
//! of ROUNDS (default 60) runs of 100 documents, one line `document <case> <microseconds>`;
//! the cases are python_overhead.py's, as flags.

use clap::Parser;
use std::time::Instant;

/// `roughgas hcs`'s arguments as a command of their own.
#[derive(Parser)]
#[command(no_binary_name = true)]
struct Hcs {
    #[command(flatten)]
    args: roughgas::cli::hcs::HcsArgs,
}

/// python_overhead.py's cases: its name, and the flags.
const CASES: &[(&str, &[&str])] = &[
    ("hcs()", &[]),
    (
        "hcs(size_ratio=2.0, mass_ratio=8.0, alpha=0.8)",
        &["--size-ratio", "2", "--mass-ratio", "8", "--alpha", "0.8"],
    ),
];

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(60);
    for (name, flags) in CASES {
        let h = Hcs::try_parse_from(*flags).expect("the cases' flags parse");
        let mut best = f64::INFINITY;
        for _ in 0..rounds {
            let t = Instant::now();
            for _ in 0..100 {
                std::hint::black_box(roughgas::cli::hcs::document(&h.args).expect("a document"));
            }
            best = best.min(t.elapsed().as_secs_f64() / 100.0);
        }
        println!("document {name} {:.2}", best * 1e6);
    }
}
