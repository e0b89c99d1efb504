//! `roughgas.sweep(...)`: the columns of `roughgas sweep` as numpy arrays, computed in
//! parallel straight into the arrays (no text in between), from the same rows as the CSV
//! ([`crate::cli::sweep::Plan`]).

use crate::cli::sweep::{
    columns, invalid_cells, prepare, varied_column, Cell, Mode, Plan, SweepArgs,
};
use crate::python::conversions::{argv, parse};
use crate::python::errors::to_py;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// Keyword -> flag renames of sweep (`from` is a Python keyword).
pub const RENAMES: &[(&str, &str)] = &[("start", "from"), ("stop", "to")];

/// Rows of a tracer sweep between two checks for Ctrl-C (0.02-0.1 s of rows on 2 threads):
/// 128 of the continuation's blocks, so the chunks' tails (one block a thread waiting for the
/// last) are a quarter of those of the CLI's 32768 (impurity-hcs.md eq. 8.13).
pub const TRACER_CHUNK: u64 = 1 << 17;

/// Ask the kernel for transparent huge pages (2 MiB) behind the whole 2 MiB-aligned part of
/// `v`'s buffer before its pages are first touched (Linux `madvise(MADV_HUGEPAGE)`, a hint:
/// nothing changes where it is refused). A 10^6-row sweep's columns are ~80 MB of fresh
/// pages; with 4 KiB pages their ~20,000 first-touch faults were ~9 % of the filling threads'
/// time (impurity-hcs.md §8.23).
fn huge_pages<T>(v: &mut Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let start = v.as_mut_ptr() as usize;
        let end = start + v.capacity() * std::mem::size_of::<T>();
        let (lo, hi) = (start.next_multiple_of(HUGE), end / HUGE * HUGE);
        if hi > lo {
            // SAFETY: [lo, hi) lies inside the live allocation of `v`; MADV_HUGEPAGE only
            // changes how its not yet present pages are backed, never their contents
            unsafe { libc::madvise(lo as *mut libc::c_void, hi - lo, libc::MADV_HUGEPAGE) };
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}

/// A column of `n` copies of `x` written in parallel, its buffer on huge pages where the
/// kernel allows.
fn column<T: Clone + Send + Sync>(n: usize, x: T) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    huge_pages(&mut v);
    v.par_extend(rayon::iter::repeat_n(x, n));
    v
}

/// A zeroed column of `n` (`vec!`'s zeroed allocation: fresh pages are not touched here but
/// by the parallel fill), on huge pages where the kernel allows.
fn zeroed<T: Clone + Default>(n: usize) -> Vec<T> {
    let mut v = vec![T::default(); n];
    huge_pages(&mut v);
    v
}

/// The columns being filled: numbers (the varied value first) and words.
struct Columns {
    nums: Vec<Vec<f64>>,
    words: Vec<Vec<&'static str>>,
}

/// One parallel task's rows: a slice of each number column and of each word column.
type Block<'a> = (Vec<&'a mut [f64]>, Vec<&'a mut [&'static str]>);

/// Fill rows `lo..hi` of `cols` from `plan`, in parallel tasks of `sub` rows.
fn fill(plan: &Plan, cols: &mut Columns, lo: usize, hi: usize, sub: usize) {
    let nblocks = (hi - lo).div_ceil(sub);
    let mut blocks: Vec<Block> = (0..nblocks).map(|_| (Vec::new(), Vec::new())).collect();
    for col in cols.nums.iter_mut() {
        for (b, ch) in col[lo..hi].chunks_mut(sub).enumerate() {
            blocks[b].0.push(ch);
        }
    }
    for col in cols.words.iter_mut() {
        for (b, ch) in col[lo..hi].chunks_mut(sub).enumerate() {
            blocks[b].1.push(ch);
        }
    }
    let invalid = invalid_cells(plan.mode);
    blocks
        .into_par_iter()
        .enumerate()
        .for_each(|(b, (mut nums, mut words))| {
            let len = nums[0].len();
            if plan.mode == Mode::Tracer {
                // the block's rows continued along it (derivations/impurity-hcs.md §8), as the CSV
                let first = (lo + b * sub) as u64;
                // (the lanes' blocks interleaved: each row written at its index, eq. 8.27)
                plan.tracer_rows_lanes(first, first + len as u64, |k, row| {
                    let i = (k - first) as usize;
                    nums[0][i] = row.value;
                    for (col, x) in nums[1..].iter_mut().zip(row.nums()) {
                        col[i] = x;
                    }
                    words[0][i] = row.status;
                });
                return;
            }
            let first = (lo + b * sub) as u64;
            for (i, (v, cells)) in plan
                .points(first, first + len as u64)
                .into_iter()
                .enumerate()
            {
                nums[0][i] = v;
                let cells = cells.as_ref().unwrap_or(&invalid);
                let (mut n, mut w) = (1, 0);
                for c in cells.iter() {
                    match *c {
                        Cell::Num(x) => {
                            nums[n][i] = x.unwrap_or(f64::NAN);
                            n += 1;
                        }
                        Cell::Text(t) => {
                            words[w][i] = t;
                            w += 1;
                        }
                    }
                }
            }
        });
}

/// A column of words as a numpy array of str, dtype `U{longest word}` (what
/// `numpy.asarray(words)` gives), its code points written in parallel straight into the
/// array's buffer (a `uint32` array viewed as str: numpy's str is UCS-4).
fn word_array<'py>(py: Python<'py>, col: &[&'static str]) -> PyResult<Bound<'py, PyAny>> {
    // the longest word found in parallel (a serial pass over 10^6 rows is ~1 % of the wall
    // time of a tracer sweep on 2 threads, impurity-hcs.md eq. 8.17)
    let width = py
        .detach(|| {
            col.par_iter()
                .with_min_len(1 << 14)
                .map(|w| w.chars().count())
                .max()
        })
        .unwrap_or(0)
        .max(1);
    let mut ucs4 = zeroed::<u32>(col.len() * width);
    py.detach(|| {
        ucs4.par_chunks_mut(width)
            .zip(col.par_iter())
            .for_each(|(cells, w)| {
                for (cell, ch) in cells.iter_mut().zip(w.chars()) {
                    *cell = u32::from(ch);
                }
            })
    });
    PyArray1::from_vec(py, ucs4).call_method1("view", (format!("U{width}"),))
}

/// The dict of arrays of rows `0..n`.
fn to_dict<'py>(
    py: Python<'py>,
    names: &[String],
    text: &[bool],
    cols: Columns,
    n: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let mut nums = cols.nums.into_iter();
    let mut words = cols.words.into_iter();
    for (name, &is_text) in names.iter().zip(text) {
        if is_text {
            let w = words.next().unwrap_or_default();
            out.set_item(name, word_array(py, &w[..n.min(w.len())])?)?;
        } else {
            let mut v = nums.next().unwrap_or_default();
            v.truncate(n);
            out.set_item(name, PyArray1::from_vec(py, v))?;
        }
    }
    Ok(out)
}

/// Whether `points` exceed the CLI's size limit without `force`
/// ([`crate::cli::sweep::check_output_size`]: 1 GB of CSV), to be said of what Python makes:
/// arrays, not a file (the CLI's text, "this sweep would write about 160 GB of CSV", was
/// untrue here). A point's arrays hold 60-300 B (7-15 float64 columns, 1-3 str columns of
/// 3-18 UCS-4 characters).
fn too_large(points: u64, force: bool) -> bool {
    use crate::cli::sweep::{MAX_BYTES_WITHOUT_FORCE, ROW_BYTES_ESTIMATE};
    !force && points > MAX_BYTES_WITHOUT_FORCE / ROW_BYTES_ESTIMATE
}

/// The refusal of [`too_large`] `points`.
fn array_size_error(points: u64) -> PyErr {
    use crate::cli::sweep::{MAX_BYTES_WITHOUT_FORCE, ROW_BYTES_ESTIMATE};
    let bytes = |b: u64| crate::io::format::bytes(points.saturating_mul(b));
    pyo3::exceptions::PyValueError::new_err(format!(
        "invalid value {points} for `points`: allowed at most {} without force=True (the CLI's 1 GB of CSV; this sweep's arrays would take about {} to {} of memory)",
        MAX_BYTES_WITHOUT_FORCE / ROW_BYTES_ESTIMATE,
        bytes(60),
        bytes(300)
    ))
}

/// The theory along one parameter: `roughgas sweep` as numpy arrays, one per CSV column,
/// in the CSV's order, equal to the CSV's numbers bit for bit. Maxwellian rows continue
/// their neighbour's branch, certified (derivations/impurity-hcs.md §8): tau_tr, tau_rot
/// within a few ulp of hcs() (eq. 8.8), the same status.
///
///   vary      the parameter varied: "alpha", "beta", "kappa" (both pairs / species),
///             "alpha22", "beta22", "alpha12", "beta12", "kappa1", "kappa2",
///             "mass_ratio", "size_ratio", or "concentration" (the binary mixture)
///   start, stop, points   first and last value, number of points (>= 1; >= 2 unless
///             start == stop); the CLI's --from, --to, --points
///   log       space the points logarithmically (start, stop > 0)
///   mass_law  "equal_density": m1/m2 = (sigma1/sigma2)^3 (not with mass_ratio)
///   theory    "maxwellian" (default), "sonine" (extra cumulant columns) or "galerkin"
///             (derivations/galerkin.md: galerkin_spin_nodes K in [6, 64], default 20 (12
///             at E = 0); galerkin_laguerre P in [2, 6], default 5 (3 at E = 0);
///             galerkin_decades in [1, 8], default 3; galerkin_orientation E 1 (default,
///             §17, 20-40 ms a point) or 0 (~10 ms, 3-21 % high next to the runaway,
///             not_converged there))
///   force     allow more than 6250000 points (the CLI's 1 GB of CSV; the arrays take
///             60-300 B a point)
///   physics   the fixed parameters, as in hcs(): alpha22=..., size_ratio=..., ...
///
/// Columns: the varied value (named as the CLI's first column, e.g. "alpha" or
/// "varied_size_ratio"), then mass_ratio, size_ratio, theta, zeta, tau_tr, tau_rot: float64
/// arrays, NaN where the CSV field is empty (no such value at that point); status: an array
/// of str (dtype '<U..'): "hcs", "no_hcs", "rotation_decoupled" (beta12 = -1: tau_tr given,
/// tau_rot NaN) or "invalid" (a point outside the parameters' ranges), for the mixture
/// "hcs"/"no_hcs". With concentration: theta1, concentration; with theory="sonine":
/// host_a20 ... b (float64), host_status, trust (str), and status the Sonine impurity's:
/// "hcs", "no_maxwellian_hcs", "no_host_hcs", "no_convergence" (or "invalid"), host_status
/// "hcs", "rotation_decoupled", "no_convergence", trust "good", "marginal", "poor" ("" where
/// there is no state); with theory="galerkin" (values at the
/// finest rung, status "hcs" or "no_hcs"): galerkin_status (str: "converged",
/// "not_converged", "failed", the certificate of eq. 6.1, as the CLI prints it),
/// galerkin_change (float64: the largest relative change from the coarser rung, NaN where
/// it could not be formed) and galerkin_change_in (str: the quantity that change is of,
/// "theta", "zeta", "tau_tr" or "tau_rot", as hcs()'s certificate's "largest_change_in"; ""
/// where none). Only a "converged" row is a prediction.
///
/// Runs on rayon's threads (RAYON_NUM_THREADS, as the CLI). Ctrl-C stops between chunks of
/// 131072 points (mixtures: 32768; theory="sonine": 16 points a thread, 0.1-0.5 s;
/// Galerkin: a line block of 8 points a thread): KeyboardInterrupt is raised with `.partial`,
/// the dict of the points done (as the CLI's CSV keeps the rows written). Raises ValueError naming the keyword and its
/// range, as the CLI does.
#[pyfunction]
#[pyo3(signature = (**kwargs), text_signature = "(*, vary, start, stop, points=101, log=False, mass_law=None, theory=None, sonine_level=None, galerkin_spin_nodes=None, galerkin_laguerre=None, galerkin_decades=None, galerkin_orientation=None, concentration=None, alpha11=None, beta11=None, force=False, scene=None, dimension=None, **physics)")]
pub fn sweep(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Py<PyDict>> {
    let scene_arg = crate::python::scene::SceneArg::take(kwargs)?;
    let args: SweepArgs = parse(
        "sweep",
        argv::<SweepArgs>("sweep", kwargs, RENAMES, &["out"], &scene_arg.flags())?,
        RENAMES,
    )?;
    let err = |e| to_py(e, RENAMES);
    let (eff, scene) = match prepare(&args) {
        // past the size limit: the other checks first, in the CLI's order, then the limit
        // said of arrays
        Err(_) if too_large(args.points, args.force) => {
            let forced = SweepArgs {
                force: true,
                ..args.clone()
            };
            prepare(&forced).map_err(err)?;
            return Err(array_size_error(args.points));
        }
        r => r.map_err(err)?,
    };
    let plan = Plan::new(&eff, &scene.problem).map_err(err)?;
    let n = usize::try_from(plan.points)
        .map_err(|_| pyo3::exceptions::PyValueError::new_err("points: too many"))?;
    let cols_of_mode = columns(plan.mode);
    let mut names = vec![varied_column(eff.vary)];
    names.extend(cols_of_mode.iter().map(|(c, _)| c.to_string()));
    let mut text = vec![false];
    text.extend(cols_of_mode.iter().map(|&(_, t)| t));
    let nnum = text.iter().filter(|t| !**t).count();
    // a tracer row writes every number column (`TracerRow::nums`), so those start zeroed
    // (fresh pages from the allocator, first touched by the parallel fill: no serial pass
    // over them, impurity-hcs.md eq. 8.13); the other modes' start as NaN
    let tracer = plan.mode == Mode::Tracer;
    // the word columns (not zero bits: an empty &str) written in parallel, eq. 8.17
    let mut cols = py.detach(|| Columns {
        nums: (0..nnum)
            .map(|_| {
                if tracer {
                    zeroed(n)
                } else {
                    column(n, f64::NAN)
                }
            })
            .collect(),
        words: (0..text.len() - nnum).map(|_| column(n, "")).collect(),
    });
    // the CLI's tasks (a Galerkin point costs milliseconds: one line block a task); a tracer
    // sweep's chunks TRACER_CHUNK rows (fewer waits for a chunk's last task, eq. 8.13)
    let (chunk, sub) = crate::cli::sweep::chunking(plan.mode, rayon::current_num_threads());
    let (chunk, sub) = match plan.mode {
        Mode::Tracer => (TRACER_CHUNK, sub),
        _ => (chunk, sub),
    };
    let (chunk, sub) = (chunk as usize, sub as usize);
    let mut done = 0;
    while done < n {
        if let Err(e) = py.check_signals() {
            let partial = to_dict(py, &names, &text, cols, done)?;
            return Err(crate::python::interrupt::with_partial(
                py,
                e,
                partial.into_any(),
            ));
        }
        let hi = (done + chunk).min(n);
        py.detach(|| fill(&plan, &mut cols, done, hi, sub));
        done = hi;
    }
    Ok(to_dict(py, &names, &text, cols, n)?.unbind())
}
