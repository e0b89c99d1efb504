//! Where a figure's time went (issue 22 item 5): wall seconds and the CPU seconds of the
//! whole process over the figure (every thread of the rayon pool), so a figure whose points
//! run side by side shows CPU > wall. `figure all` writes them to `OUT/data/timings.csv`.

use super::plan::FigureName;
use super::table::{num, opt, Csv};
use std::time::Instant;

/// CPU seconds used by this process so far (all threads); None where not measurable.
pub fn process_cpu_seconds() -> Option<f64> {
    #[cfg(target_os = "linux")]
    {
        let mut t = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: clock_gettime writes one timespec into the valid `t`.
        let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
        (rc == 0).then_some(t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64)
    }
    #[cfg(not(target_os = "linux"))]
    {
        None
    }
}

/// A started clock: wall and process CPU time.
pub struct Clock {
    wall: Instant,
    cpu: Option<f64>,
}

impl Clock {
    /// Start now.
    pub fn start() -> Self {
        Clock {
            wall: Instant::now(),
            cpu: process_cpu_seconds(),
        }
    }
    /// Wall and CPU seconds since the start (CPU None where not measurable).
    pub fn elapsed(&self) -> (f64, Option<f64>) {
        let cpu = self.cpu.zip(process_cpu_seconds()).map(|(a, b)| b - a);
        (self.wall.elapsed().as_secs_f64(), cpu)
    }
}

/// The timings table of a `figure all` run: one row per figure, then the total.
pub fn timings_csv(rows: &[(FigureName, f64, Option<f64>)], provenance: serde_json::Value) -> Csv {
    let mut c = Csv::new(provenance, &["figure", "wall_seconds", "cpu_seconds"]);
    for (name, wall, cpu) in rows {
        c.push(vec![name.stem().into(), num(*wall), opt(*cpu)]);
    }
    let wall: f64 = rows.iter().map(|r| r.1).sum();
    let cpu: Option<f64> = rows.iter().map(|r| r.2).sum();
    c.push(vec!["total".into(), num(wall), opt(cpu)]);
    c
}
