//! Software prefetch of one cache line (derivations/md.md eq. 4.4, dsmc.md §2.5): a leaf
//! shared by the MD engine and calendar and the paired DSMC scan. A hint only: it changes no
//! result, only when the memory arrives.

/// Hint the CPU to fetch the cache line of `x` into L1 (no-op off x86-64).
#[inline(always)]
pub(crate) fn prefetch<T>(x: &T) {
    prefetch_ptr(x as *const T);
}

/// Hint the CPU to fetch the cache line of `v[k]` into L1, without a bounds check: the
/// address is computed with wrapping arithmetic and never dereferenced, and a prefetch of any
/// address (even an unmapped one) has no architectural effect, so any `k` is sound; an
/// out-of-range `k` merely wastes the hint.
#[inline(always)]
pub(crate) fn prefetch_index<T>(v: &[T], k: usize) {
    prefetch_ptr(v.as_ptr().wrapping_add(k));
}

#[inline(always)]
fn prefetch_ptr<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: `_mm_prefetch` only hints the cache; it never faults, reads no data into the
    // program and needs no valid pointer (SSE, part of the x86-64 baseline)
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(p as *const i8);
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}
