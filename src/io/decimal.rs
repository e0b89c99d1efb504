//! Grid values as the decimals people type: the points of a linear sweep and the equal-density
//! mass law `m1/m2 = (sigma1/sigma2)^d` computed on the shortest decimal of a number, exactly,
//! then rounded once to the nearest float (`0.5375^3` is `0.155287109375`, not
//! `0.15528710937499998`; `-1 + 0.92 k/...` gives `-0.08`, not `-0.08000000000000007`).
//!
//! On the per-point path of a sweep (10^6 points and more) this allocates nothing: the shortest
//! decimal is ryu's where it is unique (up to 15 digits), else the formatter's `{x:e}` written
//! on the stack; the decimal of a grid's ends is derived once ([`LinearGrid`]); a decimal
//! `M 10^E` becomes a float by one
//! correctly rounded multiplication or division when `M` and `10^|E|` are exact in double
//! precision (Clinger's fast path), else by the standard library's correctly rounded parser.

use std::fmt::Write as _;

/// The shortest decimal of `x` as an exact integer mantissa and power of ten (`0.5375` ->
/// `(5375, -4)`, `0` -> `(0, 0)`), if `x` is finite: the digits of `format!("{x:e}")`.
pub fn decimal_parts(x: f64) -> Option<(i128, i32)> {
    let (m, e, digits) = shortest_parts(x)?;
    if digits <= UNIQUE_DIGITS {
        Some((m, e))
    } else {
        formatter_parts(x)
    }
}

/// Up to this many significant digits the shortest decimal of a float is unique: two distinct
/// decimals of at most 15 digits differ by more than 1e-15 of their size, the floats that
/// round to one double by at most 2^-52 (2.2e-16) of it; so ryu's digits are the formatter's.
/// From 16 digits on two shortest candidates can tie, and ryu and the formatter break ties
/// differently (1658206780088562.25: `...62` and `...63`).
const UNIQUE_DIGITS: u32 = 15;

/// ryu's shortest decimal of `x` as `(mantissa, power of ten, significant digits)`, the
/// mantissa without trailing zeros (`0`: `(0, 0, 0)`).
fn shortest_parts(x: f64) -> Option<(i128, i32, u32)> {
    if !x.is_finite() {
        return None;
    }
    let mut buf = ryu::Buffer::new();
    let (m, e) = read_decimal(buf.format_finite(x).as_bytes())?;
    if m == 0 {
        return Some((0, 0, 0));
    }
    let (mut m, mut e) = (m, e);
    while m % 10 == 0 {
        m /= 10;
        e += 1;
    }
    Some((m, e, m.unsigned_abs().ilog10() + 1))
}

/// The formatter's shortest scientific notation (`5.375e-1`), written on the stack.
fn formatter_parts(x: f64) -> Option<(i128, i32)> {
    let mut buf = arrayvec::ArrayString::<32>::new();
    write!(buf, "{x:e}").ok()?;
    read_decimal(buf.as_bytes())
}

/// A decimal as printed (`-0.5375`, `1.5e-7`, `123.0`) as mantissa and power of ten.
fn read_decimal(s: &[u8]) -> Option<(i128, i32)> {
    let (neg, s) = match s.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, s),
    };
    let (mut m, mut frac, mut after_point, mut exp) = (0i128, 0i32, false, 0i32);
    for (i, &c) in s.iter().enumerate() {
        match c {
            b'0'..=b'9' => {
                m = m.checked_mul(10)?.checked_add(i128::from(c - b'0'))?;
                frac += i32::from(after_point);
            }
            b'.' => after_point = true,
            b'e' => {
                exp = std::str::from_utf8(&s[i + 1..]).ok()?.parse().ok()?;
                break;
            }
            _ => return None,
        }
    }
    Some((if neg { -m } else { m }, exp - frac))
}

/// The float nearest to `m 10^e` (`m 10^e` must be representable after rounding: the
/// callers' decimals are grid values and their powers).
pub fn decimal_to_f64(m: i128, e: i32) -> Option<f64> {
    /// Powers of ten exact in double precision (5^22 < 2^53, so up to 10^22).
    const EXACT: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
        1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
    ];
    const MAX_EXACT_INT: i128 = 1 << 53;
    if m.abs() <= MAX_EXACT_INT && e.unsigned_abs() < EXACT.len() as u32 {
        // both operands exact: one correctly rounded operation, the float the parser gives
        let (mf, p) = (m as f64, EXACT[e.unsigned_abs() as usize]);
        return Some(if e >= 0 { mf * p } else { mf / p });
    }
    if let Some(y) = divided_exactly(m, e) {
        return Some(y);
    }
    let mut s = arrayvec::ArrayString::<64>::new();
    write!(s, "{m}e{e}").ok()?;
    s.parse().ok()
}

/// The float nearest to `m 10^e` for `2^53 < |m| < 2^106` and `-22 <= e < 0` (a cube of a
/// grid value's decimal, e.g. `0.5000035^3`), without text: `m = m_h + m_l` exactly (two
/// floats), the quotient `y0 = m_h / 10^-e`, its exact remainder `m - y0 10^-e` from an
/// error-free product (fma), and the correction in units of `y0`'s ulp, `f`; the nearest float
/// is `y0 + round(f) ulp`. `f` is known to about 1e-15 (three roundings of a remainder of an
/// ulp or so), so the rounding is decided unless `f` lies within 1e-3 of a midpoint (or `y0`
/// is a power of two, where the ulp changes): then `None` and the parser decides. Tested
/// against the parser on random decimals.
fn divided_exactly(m: i128, e: i32) -> Option<f64> {
    const POW10_EXACT: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
        1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
    ];
    let a = m.unsigned_abs();
    if !(a < 1u128 << 106 && (-22..0).contains(&e)) {
        return None;
    }
    let p = POW10_EXACT[e.unsigned_abs() as usize];
    let mh = a as f64; // nearest float; |a - mh| <= 2^52, exact as a float
    let ml = (a as i128 - mh as i128) as f64;
    let y0 = mh / p;
    if !y0.is_normal() || y0.to_bits() & ((1u64 << 52) - 1) == 0 {
        return None;
    }
    let prod = y0 * p;
    let perr = y0.mul_add(p, -prod); // y0 p = prod + perr exactly
    let rem = ((mh - prod) - perr) + ml; // mh - prod exact (Sterbenz)
    let ulp = f64::from_bits(y0.to_bits() + 1) - y0;
    let f = rem / p / ulp;
    let j = f.round();
    if !(j.abs() <= 1.0 && ((f - j).abs() - 0.5).abs() > 1e-3) {
        return None;
    }
    let y = f64::from_bits((y0.to_bits() as i64 + j as i64) as u64);
    Some(if m < 0 { -y } else { y })
}

/// `x^3` as the float nearest to the exact cube of `x`'s shortest decimal: `0.5375^3` is
/// `0.155287109375`, not the `0.15528710937499998` of `x * x * x` (the equal-density mass law,
/// `m1/m2 = (sigma1/sigma2)^3`, of sweeps, batches and figures). Falls back to `x.powi(3)` for
/// decimals too long to cube in 128 bits.
pub fn exact_cube(x: f64) -> f64 {
    exact_power(x, 3)
}

/// `x^k` (k = 2 or 3: the equal-density mass law m1/m2 = (sigma1/sigma2)^d_t) as the float
/// nearest to the exact decimal power of the decimal `x` prints as, like [`exact_cube`]
/// (falls back to `x * x`, `x.powi(3)` for decimals too long to raise in 128 bits).
#[inline(always)]
pub fn exact_power(x: f64, k: i32) -> f64 {
    let fallback = if k == 2 { x * x } else { x.powi(3) };
    // the per-point path: decided without ryu when x is a plain positive number (the same
    // answer, tested against the route below)
    if k == 3 {
        match short_decimal(x) {
            Some(None) => return fallback,
            Some(Some((m, e))) => {
                return m
                    .checked_mul(m)
                    .and_then(|mm| mm.checked_mul(m))
                    .and_then(|c| decimal_to_f64(c, 3 * e))
                    .unwrap_or(fallback)
            }
            None => {}
        }
    }
    power_of_digits(x, k)
}

/// [`exact_power`] from the digits ryu (or the formatter) prints.
fn power_of_digits(x: f64, k: i32) -> f64 {
    let fallback = if k == 2 { x * x } else { x.powi(3) };
    // a decimal of 14 digits or more (m >= 1e13) has a cube above i128::MAX (1.7e38): the
    // fallback, known from ryu's digit count alone (the formatter's has the same length)
    if k != 2 && shortest_parts(x).is_some_and(|(_, _, digits)| digits >= 14) {
        return fallback;
    }
    let Some((m, e)) = decimal_parts(x) else {
        return fallback;
    };
    let power = if k == 2 {
        m.checked_mul(m)
    } else {
        m.checked_mul(m).and_then(|mm| mm.checked_mul(m))
    };
    match power {
        Some(c) => decimal_to_f64(c, if k == 2 { 2 * e } else { 3 * e }).unwrap_or(fallback),
        None => fallback,
    }
}

/// Significant digits of [`short_decimal`]'s decimals (as [`exact_power`]'s cube limit).
const SHORT_DIGITS: i32 = 13;

/// Whether the shortest decimal of `x` has at most 13 significant digits, decided with a few
/// float operations instead of ryu: `Some(Some((m, e)))`, that decimal `m 10^e` (no trailing
/// zeros: the parts [`decimal_parts`] gives), `Some(None)`: 14 digits or more; `None`: not
/// decided here (x not a positive normal number, or outside about 1e-10 .. 1e34).
///
/// Why it is exact: with `s = 12 - floor(log10 x)` (found from the binary exponent), a 13-digit decimal `S 10^-s` that rounds
/// to `x` lies within half an ulp of `x` (2^-53 of it), so `x 10^s`, and its float (one more
/// rounding, at most 2^-9 absolute below 1e13), are within 0.003 of the integer `S`:
/// `round(x 10^s)` is `S`. Two 13-digit decimals differ by more than an ulp, so at most one
/// rounds to `x`, and it is the shortest (with its zeros stripped). Whether `D 10^-s` rounds
/// to `x` is one correctly rounded operation ([`decimal_to_f64`]: D < 2^53, |s| <= 22).
#[inline(always)]
fn short_decimal(x: f64) -> Option<Option<(i128, i32)>> {
    if !(x.is_normal() && x > 0.0) {
        return None;
    }
    // floor(log10 x) is k0 = floor(e2 log10 2) or k0 + 1 (x in [2^e2, 2^(e2+1)), log10 2 < 1):
    // try s for k0, and for k0 + 1 if that gives 14 digits (no log10 call on the sweep's path)
    let e2 = ((x.to_bits() >> 52) as i32) - 1023;
    let k0 = (e2 * 78913) >> 18; // floor(e2 log10 2) (78913 / 2^18 = 0.30102997)
    let scaled = |s: i32| {
        (0..=22).contains(&s.abs()).then(|| {
            let p = POW10[s.unsigned_abs() as usize];
            if s >= 0 { x * p } else { x / p }.round()
        })
    };
    let mut s = SHORT_DIGITS - 1 - k0;
    let mut d = scaled(s)?;
    if d >= 1e13 {
        s -= 1;
        d = scaled(s)?;
    }
    // an estimate off near a power of ten: a 12- or 14-digit candidate, not decided here
    if !(1e12..1e13).contains(&d) {
        return None;
    }
    // `decimal_to_f64(d, -s)` without its i128 conversions (impurity-hcs.md eq. 8.14): `d` is
    // an integer below 1e13 < 2^53 and |s| <= 22, so that function's exact-operands branch,
    // `d * 10^-s` or `d / 10^s`, the same correctly rounded operation
    let p = POW10[s.unsigned_abs() as usize];
    if (if s <= 0 { d * p } else { d / p }) != x {
        return Some(None);
    }
    let (mut m, mut e) = (d as i64, -s);
    while m % 10 == 0 {
        m /= 10;
        e += 1;
    }
    Some(Some((i128::from(m), e)))
}

/// Powers of ten exact in double precision (5^22 < 2^53, so up to 10^22).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Point `k` of `n1 + 1` evenly spaced points from `from` to `to` (both ends exact), as the
/// float nearest to the exact decimal `(from (n1 - k) + to k) / n1` when that decimal is finite
/// (`-1 + 0.92 k/... ` gives `-0.08`, not `-0.08000000000000007`), else the float formula.
pub fn linear_point(from: f64, to: f64, n1: u64, k: u64) -> f64 {
    LinearGrid::new(from, to, n1).point(k)
}

/// The grid of [`linear_point`] with its ends' decimals derived once (a sweep's per-point path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearGrid {
    from: f64,
    to: f64,
    n1: u64,
    /// The ends as integers `a`, `b` over a common power of ten `exp`, if they fit.
    exact: Option<(i128, i128, i32)>,
    /// `n1` without its factors 2 and 5: `num / n1` is a finite decimal iff it divides `num`.
    coprime: i128,
    /// The ends' integers in 64 bits with `coprime`'s inverse modulo 2^64, when every `num` of
    /// the grid fits (impurity-hcs.md eq. 8.14): the divisibility test without i128 division.
    narrow: Option<Narrow>,
}

/// [`LinearGrid`]'s divisibility test in 64-bit words (impurity-hcs.md eq. 8.14): for odd `c`,
/// `n` (0 <= n < 2^64) is a multiple of `c` iff `n c^-1 mod 2^64 <= (2^64 - 1)/c`
/// (multiplication by `c^-1` maps the multiples `0, c, .., floor((2^64-1)/c) c` onto
/// `0..=floor((2^64-1)/c)`, a bijection of Z/2^64, so nothing else lands there).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Narrow {
    a: i64,
    b: i64,
    inverse: u64,
    limit: u64,
}

impl Narrow {
    /// The 64-bit form of a grid's ends `a`, `b` over `n1` steps with odd `coprime`, if
    /// `|a| n1 + |b| n1 < 2^62` (then `a (n1 - k) + b k` cannot overflow).
    fn new(a: i128, b: i128, n1: u64, coprime: i128) -> Option<Narrow> {
        let bound = (a.unsigned_abs() + b.unsigned_abs()).checked_mul(u128::from(n1))?;
        if bound >= 1 << 62 || coprime % 2 == 0 || coprime <= 0 {
            return None;
        }
        let c = u64::try_from(coprime).ok()?;
        // Newton's iteration for the inverse modulo 2^64: each step doubles the correct bits
        // (c c = 1 mod 8 for odd c: 3 bits to start)
        let mut inverse = c;
        for _ in 0..5 {
            inverse = inverse.wrapping_mul(2u64.wrapping_sub(c.wrapping_mul(inverse)));
        }
        debug_assert_eq!(c.wrapping_mul(inverse), 1);
        Some(Narrow {
            a: i64::try_from(a).ok()?,
            b: i64::try_from(b).ok()?,
            inverse,
            limit: u64::MAX / c,
        })
    }

    /// Whether `a (n1 - k) + b k` is a multiple of the grid's `coprime`.
    #[inline]
    fn divisible(&self, n1: u64, k: u64) -> bool {
        if k > n1 {
            return true; // not a grid point: the general route decides
        }
        let num = self.a * (n1 - k) as i64 + self.b * k as i64;
        num.unsigned_abs().wrapping_mul(self.inverse) <= self.limit
    }
}

impl LinearGrid {
    /// The grid from `from` to `to` in `n1` steps.
    pub fn new(from: f64, to: f64, n1: u64) -> LinearGrid {
        let exact = (|| {
            let (ma, ea) = decimal_parts(from)?;
            let (mb, eb) = decimal_parts(to)?;
            let exp = ea.min(eb);
            // mantissas have at most 17 digits; keep A n1 within i128 (about 1.7e38)
            let scale = |m: i128, e: i32| -> Option<i128> {
                let shift = u32::try_from(e - exp).ok().filter(|&s| s <= 18)?;
                m.checked_mul(10i128.checked_pow(shift)?)
            };
            Some((scale(ma, ea)?, scale(mb, eb)?, exp))
        })();
        let mut coprime = i128::from(n1.max(1));
        for f in [2, 5] {
            while coprime % f == 0 {
                coprime /= f;
            }
        }
        let narrow = exact.and_then(|(a, b, _)| Narrow::new(a, b, n1, coprime));
        LinearGrid {
            from,
            to,
            n1,
            exact,
            coprime,
            narrow,
        }
    }

    /// Point `k` (0 ..= n1).
    pub fn point(&self, k: u64) -> f64 {
        let (from, to, n1) = (self.from, self.to, self.n1);
        if k == 0 || n1 == 0 {
            return from;
        }
        if k == n1 {
            return to;
        }
        self.exact_point(k)
            .unwrap_or_else(|| (from * (n1 - k) as f64 + to * k as f64) / n1 as f64)
    }

    fn exact_point(&self, k: u64) -> Option<f64> {
        // the common answer (not a finite decimal) decided in 64 bits, eq. 8.14
        if let Some(w) = &self.narrow {
            if !w.divisible(self.n1, k) {
                return None;
            }
        }
        let (a, b, exp) = self.exact?;
        let (n1, k) = (i128::from(self.n1), i128::from(k));
        let num = a.checked_mul(n1 - k)?.checked_add(b.checked_mul(k)?)?;
        // 10^j is coprime to `coprime`: no j makes num 10^j divisible by n1 unless it divides num
        if num % self.coprime != 0 {
            return None;
        }
        // num / n1 is a finite decimal iff some num 10^j is divisible by n1
        let mut scaled = num;
        for j in 0..=24 {
            if scaled % n1 == 0 {
                return decimal_to_f64(scaled / n1, exp - j);
            }
            scaled = scaled.checked_mul(10)?;
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cube decided by [`short_decimal`] is the one from ryu's digits, bit for bit: on
    /// grid values of every decade (short decimals and 16-17 digit ones), decimals of 12-15
    /// digits, floats next to them, and 2e5 random positive floats of every exponent.
    #[test]
    fn fast_cube_equals_the_cube_of_the_printed_digits() {
        let mut xs = vec![
            1e-10,
            9.999999999999e-11,
            1e12,
            1e13,
            9999999999999.0,
            0.5,
            4.0,
        ];
        let mut state = 0x9e3779b97f4a7c15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for decade in -12..36 {
            let g = LinearGrid::new(0.5 * 10f64.powi(decade), 4.0 * 10f64.powi(decade), 999);
            xs.extend((0..1000).map(|k| g.point(k)));
        }
        for digits in 11..16u32 {
            for _ in 0..2000 {
                let m = (next() % 10u64.pow(digits)) as i128;
                let e = (next() % 40) as i32 - 25;
                if let Some(x) = decimal_to_f64(m, e) {
                    xs.extend([
                        x,
                        f64::from_bits(x.to_bits() + 1),
                        f64::from_bits(x.to_bits() - 1),
                    ]);
                }
            }
        }
        xs.extend((0..200_000).map(|_| f64::from_bits(next() >> 1)));
        let mut decided = 0;
        for x in xs.into_iter().filter(|x| x.is_finite()) {
            decided += usize::from(short_decimal(x).is_some());
            assert_eq!(
                exact_power(x, 3).to_bits(),
                power_of_digits(x, 3).to_bits(),
                "{x:e}"
            );
        }
        assert!(decided > 60_000, "{decided}");
    }

    /// The decimal parts as the formatter's shortest scientific notation gives them (the
    /// definition the fast parts must reproduce).
    fn parts_by_formatting(x: f64) -> Option<(i128, i32)> {
        if !x.is_finite() {
            return None;
        }
        let sci = format!("{x:e}");
        let (mant, exp) = sci.split_once('e')?;
        let exp: i32 = exp.parse().ok()?;
        let frac_digits = mant.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
        let m: i128 = mant.replace('.', "").parse().ok()?;
        Some((m, exp - frac_digits))
    }

    /// The digits read off the stack are the formatter's: on every decade's edge cases, a tie
    /// (where ryu's digits differ), grid values, and 2e5 floats of random bit patterns (every
    /// exponent, subnormals included).
    #[test]
    fn decimal_parts_equal_the_formatters_shortest_digits() {
        let mut xs = vec![
            0.0,
            -0.0,
            1.0,
            -2.0,
            0.5375,
            100.0,
            1e16,
            1e22,
            1e23,
            5e-324,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            0.1,
            0.3,
            1.0 / 3.0,
            123456.0,
            1.5e-7,
            9007199254740993.0,
            // a tie: exactly halfway between the 17-digit ...562.2 and ...562.3
            1658206780088562.0 + 0.25,
            1e23,
            f64::from_bits(1e23f64.to_bits() + 1),
            f64::from_bits(1e23f64.to_bits() - 1),
            5.5e12,
            5541191377756.0,
            1.25e13,
        ];
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            xs.push(f64::from_bits(s));
        }
        for k in 0..=1000u64 {
            xs.push(-1.0 + 0.002 * k as f64);
            xs.push(k as f64 * 0.01);
        }
        for x in xs {
            assert_eq!(decimal_parts(x), parts_by_formatting(x), "{x:e}");
        }
        assert_eq!(decimal_parts(f64::NAN), None);
    }

    /// The squares and cubes are those of the old definition (the formatter's digits raised in
    /// i128, the text of the power parsed), bit for bit: grid values, decimals of 12-15 digits
    /// around the cube's overflow (m = 5.5e12), and random floats.
    #[test]
    fn powers_equal_the_formatting_definition() {
        fn by_definition(x: f64, k: i32) -> f64 {
            let fallback = if k == 2 { x * x } else { x.powi(3) };
            let Some((m, e)) = parts_by_formatting(x) else {
                return fallback;
            };
            let p = if k == 2 {
                m.checked_mul(m)
            } else {
                m.checked_mul(m).and_then(|mm| mm.checked_mul(m))
            };
            match p {
                Some(c) => format!("{c}e{}", k * e).parse().unwrap_or(fallback),
                None => fallback,
            }
        }
        let mut xs: Vec<f64> = (0..=20_000)
            .map(|k| linear_point(0.5, 4.0, 20_000, k))
            .collect();
        xs.extend((0..=3000).map(|k| linear_point(0.5, 4.0, 2999, k)));
        for d in 10..=16 {
            for j in 0..200 {
                xs.push((5.4e12 + 1.7e9 * j as f64 + 123.0) / 10f64.powi(d - 3));
                xs.push((5.4e13 + 1.7e10 * j as f64 + 1234.0) / 10f64.powi(d - 3));
            }
        }
        let mut s = 0x1234_5678_9abc_def1u64;
        for _ in 0..50_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            xs.push(f64::from_bits(s));
            xs.push((s % 100_000) as f64 / 1e3);
        }
        for x in xs {
            for k in [2, 3] {
                let (got, want) = (exact_power(x, k), by_definition(x, k));
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "{x:e}^{k}"
                );
            }
        }
    }

    /// The 64-bit divisibility test (eq. 8.14) is `num % coprime == 0` in i128, on grids of
    /// every odd part (n1 = 999999, 3^k, 7 11 13, 2^k 5^j: coprime 1) and random k; a test
    /// off by one (`<` for `<=`) fails on the multiples `num = limit c`.
    #[test]
    fn narrow_divisibility_is_the_i128_remainder() {
        let mut state = 0x5DEE_CE66_D1CE_4E5Bu64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let (mut multiples, mut checked) = (0, 0);
        for n1 in [
            999_999u64,
            3,
            27,
            1001,
            1024,
            1000,
            7 * 11 * 13 * 37,
            123_456_789,
        ] {
            for (a, b) in [(5i128, 40i128), (-1, 84), (0, 1), (-99, 99), (3, 7_000_000)] {
                let mut coprime = i128::from(n1);
                for f in [2, 5] {
                    while coprime % f == 0 {
                        coprime /= f;
                    }
                }
                let w = Narrow::new(a, b, n1, coprime).expect("fits");
                for i in 0..20_000u64 {
                    let k = if i < 2000 {
                        i.min(n1)
                    } else {
                        next() % (n1 + 1)
                    };
                    let num = a * i128::from(n1 - k) + b * i128::from(k);
                    let want = num % coprime == 0;
                    assert_eq!(w.divisible(n1, k), want, "{a} {b} {n1} {k}");
                    multiples += usize::from(want);
                    checked += 1;
                }
            }
        }
        assert!(
            multiples > 1000 && multiples < checked,
            "{multiples} of {checked}"
        );
        // the largest multiple of c below 2^64 maps to the limit exactly
        let w = Narrow::new(1, 0, 1, 999_999).expect("fits");
        let top = (u64::MAX / 999_999) * 999_999;
        assert!(top.wrapping_mul(w.inverse) <= w.limit);
        assert!((top - 1).wrapping_mul(w.inverse) > w.limit);
    }

    /// The fast conversion of `m 10^e` is the parser's correctly rounded float.
    #[test]
    fn decimal_to_f64_is_the_parsers_float() {
        let mut s = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..100_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let m = (s >> 8) as i128 * if s & 1 == 0 { 1 } else { -1 };
            let m = m >> (s % 40);
            let e = (s % 61) as i32 - 30;
            let want: f64 = format!("{m}e{e}").parse().unwrap();
            assert_eq!(decimal_to_f64(m, e), Some(want), "{m}e{e}");
        }
    }

    /// The grid gives the old per-point definition's floats (ends re-derived at every point),
    /// on grids with finite-decimal points, with none, and with ends too long to scale.
    #[test]
    fn grid_points_equal_the_per_point_definition() {
        fn by_definition(from: f64, to: f64, n1: u64, k: u64) -> f64 {
            let exact = (|| {
                let (ma, ea) = parts_by_formatting(from)?;
                let (mb, eb) = parts_by_formatting(to)?;
                let exp = ea.min(eb);
                let scale = |m: i128, e: i32| -> Option<i128> {
                    let shift = u32::try_from(e - exp).ok().filter(|&s| s <= 18)?;
                    m.checked_mul(10i128.checked_pow(shift)?)
                };
                let (a, b, n1, k) = (
                    scale(ma, ea)?,
                    scale(mb, eb)?,
                    i128::from(n1),
                    i128::from(k),
                );
                let num = a.checked_mul(n1 - k)?.checked_add(b.checked_mul(k)?)?;
                let mut scaled = num;
                for j in 0..=24 {
                    if scaled % n1 == 0 {
                        return format!("{}e{}", scaled / n1, exp - j).parse().ok();
                    }
                    scaled = scaled.checked_mul(10)?;
                }
                None
            })();
            if k == 0 || n1 == 0 {
                from
            } else if k == n1 {
                to
            } else {
                exact.unwrap_or_else(|| (from * (n1 - k) as f64 + to * k as f64) / n1 as f64)
            }
        }
        for (from, to, n1) in [
            (0.5, 4.0, 999_999),
            (0.5, 4.0, 1000),
            (-1.0, 0.84, 23),
            (0.6, 1.0, 10),
            (0.0, 1.0, 3),
            (1e-300, 1e300, 640),
            (0.1, 0.7000000000000001, 96),
            (-0.99, 0.99, 3_000_000),
        ] {
            let grid = LinearGrid::new(from, to, n1);
            let step = (n1 / 5000).max(1);
            for k in (0..=n1).step_by(step as usize).chain([1, n1 - 1, n1 / 2]) {
                let (got, want) = (grid.point(k), by_definition(from, to, n1, k));
                assert_eq!(got.to_bits(), want.to_bits(), "{from} {to} {n1} {k}");
            }
        }
    }

    /// The text-free division of [`divided_exactly`] gives the parser's float (or declines) on
    /// random mantissas of 54-106 bits and every exponent -22..-1, and on cubes of 7-digit
    /// grid decimals (the equal-density sweep's case); a wrong rounding of one ulp fails.
    #[test]
    fn division_without_text_is_the_parsers_float() {
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let (mut decided, mut total) = (0, 0);
        for i in 0..200_000u64 {
            let bits = 54 + (next() % 52) as u32;
            let m = if i % 2 == 0 {
                let raw = (u128::from(next()) << 64 | u128::from(next())) >> (128 - bits);
                (raw | 1u128 << (bits - 1)) as i128
            } else {
                // a 7-digit decimal cubed
                let d = 1_000_000 + (next() % 9_000_000) as i128;
                d * d * d
            };
            let m = if i % 3 == 0 { -m } else { m };
            let e = -1 - (next() % 22) as i32;
            let want: f64 = format!("{m}e{e}").parse().unwrap();
            total += 1;
            if let Some(y) = divided_exactly(m, e) {
                decided += 1;
                assert_eq!(y.to_bits(), want.to_bits(), "{m}e{e}");
            }
        }
        // the parser is needed only near a midpoint or at a power of two (~0.2 %)
        assert!(decided * 100 > total * 99, "{decided} of {total}");
    }
}
