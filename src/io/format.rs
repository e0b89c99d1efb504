//! Numbers for human output (terminal summaries, figure labels): significant digits, never
//! fixed notation that prints `1565426799004999676329984.000000` or `-0.000000`. JSON and CSV
//! keep the shortest round-trip form (ryu); this is only for people.

/// `x` with `digits` significant digits (1..=17): plain notation for 1e-4 <= |x| < 1e6, else
/// scientific (`1.56543e24`, `3.2e-9`); trailing zeros dropped; `-0` and `0` print `0`;
/// NaN and infinities as `NaN`, `inf`, `-inf`.
pub fn sig(x: f64, digits: usize) -> String {
    let digits = digits.clamp(1, 17);
    if x == 0.0 {
        return "0".into();
    }
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    // round to `digits` first: the decade of 999999.7 at 6 digits is that of 1e6
    let sci = format!("{:.*e}", digits - 1, x);
    let (mant, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-4..6).contains(&exp) {
        let decimals = (digits as i32 - 1 - exp).max(0) as usize;
        trim_zeros(&format!("{x:.decimals$}"))
    } else {
        format!("{}e{exp}", trim_zeros(mant))
    }
}

/// [`sig`] with 6 significant digits, the default of human output.
pub fn num(x: f64) -> String {
    sig(x, 6)
}

/// An optional value: [`num`], or `-` when absent.
pub fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".into(), num)
}

/// A mean with its standard error for people: `0.325143 +- 0.00123` (mean to 6 significant
/// digits, error to 3), `n/a` when either is not finite.
pub fn pm(mean: f64, stderr: f64) -> String {
    if !(mean.is_finite() && stderr.is_finite()) {
        return "n/a".into();
    }
    format!("{} +- {}", num(mean), sig(stderr, 3))
}

/// An optional value that may also be non-finite: [`num`], or `n/a`.
pub fn or_na(x: Option<f64>) -> String {
    x.filter(|v| v.is_finite())
        .map_or_else(|| "n/a".into(), num)
}

/// A byte count for messages: `1.6 GB`, `512 kB`, `12 B` (decimal units).
pub fn bytes(n: u64) -> String {
    const UNITS: [&str; 6] = ["B", "kB", "MB", "GB", "TB", "PB"];
    let mut v = n as f64;
    let mut u = 0;
    while v >= 1000.0 && u + 1 < UNITS.len() {
        v /= 1000.0;
        u += 1;
    }
    format!("{} {}", sig(v, 3), UNITS[u])
}

/// A rate for progress bars: three significant digits and an SI prefix, `7.79k/s`, `1.07M/s`,
/// `12.5/s`; `-` while it is not yet known (not finite or negative).
pub fn rate(per_sec: f64) -> String {
    if !(per_sec.is_finite() && per_sec >= 0.0) {
        return "-/s".into();
    }
    const PREFIX: [&str; 5] = ["", "k", "M", "G", "T"];
    let mut v = per_sec;
    let mut u = 0;
    // round first: 999.7 at 3 digits is 1.00k
    while sig(v, 3).parse::<f64>().unwrap_or(v) >= 1000.0 && u + 1 < PREFIX.len() {
        v /= 1000.0;
        u += 1;
    }
    format!("{}{}/s", sig(v, 3), PREFIX[u])
}

/// `x`, or 0 when `|x|` is below the round-off of a sum whose terms are at most `scale` in size
/// (`ROUNDOFF_ULPS` units of 2^-52 of `scale`): a cooling rate of an elastic gas is a sum of
/// gains and losses of size `scale` that cancel exactly in exact arithmetic, so what is left
/// (`1.3e-16`) is rounding, not a rate.
pub fn zero_below_roundoff(x: f64, scale: f64) -> f64 {
    if x.abs() <= ROUNDOFF_ULPS * f64::EPSILON * scale.abs() {
        0.0
    } else {
        x
    }
}

/// Rounding units allowed by [`zero_below_roundoff`]: the cooling rate sums about 10 products
/// of up to 4 factors (eq. 3.10-3.11 of production-rates.md), each rounding to 1/2 ulp, so the
/// worst case is ~ 10 * 4 * 1/2 = 20 ulps of the largest term; 64 leaves a factor 3 while
/// staying 10^12 below any physical cooling rate of interest (1 - alpha^2 >= 1e-3).
pub const ROUNDOFF_ULPS: f64 = 64.0;

/// The shortest decimal of `x` as an exact integer mantissa and power of ten (`0.5375` ->
/// `(5375, -4)`), if `x` is finite.
pub fn decimal_parts(x: f64) -> Option<(i128, i32)> {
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

/// `x^3` as the float nearest to the exact cube of `x`'s shortest decimal: `0.5375^3` is
/// `0.155287109375`, not the `0.15528710937499998` of `x * x * x` (the equal-density mass law,
/// `m1/m2 = (sigma1/sigma2)^3`, of sweeps, batches and figures). Falls back to `x.powi(3)` for
/// decimals too long to cube in 128 bits.
pub fn exact_cube(x: f64) -> f64 {
    exact_power(x, 3)
}

/// `x^k` (k = 2 or 3: the equal-density mass law m1/m2 = (sigma1/sigma2)^d_t) as the float
/// nearest to the exact decimal power of the decimal `x` prints as, like [`exact_cube`].
pub fn exact_power(x: f64, k: i32) -> f64 {
    if k == 2 {
        let Some((m, e)) = decimal_parts(x) else {
            return x * x;
        };
        return match m.checked_mul(m) {
            Some(c) => format!("{c}e{}", 2 * e).parse().unwrap_or(x * x),
            None => x * x,
        };
    }
    exact_cube_of(x)
}

fn exact_cube_of(x: f64) -> f64 {
    let Some((m, e)) = decimal_parts(x) else {
        return x.powi(3);
    };
    match m.checked_mul(m).and_then(|mm| mm.checked_mul(m)) {
        Some(c) => format!("{c}e{}", 3 * e).parse().unwrap_or(x.powi(3)),
        None => x.powi(3),
    }
}

/// Point `k` of `n1 + 1` evenly spaced points from `from` to `to` (both ends exact), as the
/// float nearest to the exact decimal `(from (n1 - k) + to k) / n1` when that decimal is finite
/// (`-1 + 0.92 k/... ` gives `-0.08`, not `-0.08000000000000007`), else the float formula.
pub fn linear_point(from: f64, to: f64, n1: u64, k: u64) -> f64 {
    if k == 0 || n1 == 0 {
        return from;
    }
    if k == n1 {
        return to;
    }
    exact_linear_point(from, to, n1, k)
        .unwrap_or_else(|| (from * (n1 - k) as f64 + to * k as f64) / n1 as f64)
}

fn exact_linear_point(from: f64, to: f64, n1: u64, k: u64) -> Option<f64> {
    let (ma, ea) = decimal_parts(from)?;
    let (mb, eb) = decimal_parts(to)?;
    let exp = ea.min(eb);
    // mantissas have at most 17 digits; keep A n1 within i128 (about 1.7e38)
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
    // num / n1 is a finite decimal iff some num 10^j is divisible by n1
    let mut scaled = num;
    for j in 0..=24 {
        if scaled % n1 == 0 {
            // "M e E" parses to the correctly rounded float
            return format!("{}e{}", scaled / n1, exp - j).parse().ok();
        }
        scaled = scaled.checked_mul(10)?;
    }
    None
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_in_every_decade() {
        assert_eq!(num(1565426799004999676329984.0), "1.56543e24");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(-3.2e-9), "-3.2e-9");
        assert_eq!(num(0.325), "0.325");
        assert_eq!(num(0.123456789), "0.123457");
        assert_eq!(num(1.0), "1");
        assert_eq!(num(123456.7), "123457");
        assert_eq!(num(999999.7), "1e6");
        assert_eq!(num(0.0001), "0.0001");
        assert_eq!(num(0.00009999), "9.999e-5");
        assert_eq!(num(f64::NAN), "NaN");
        assert_eq!(num(f64::NEG_INFINITY), "-inf");
        assert_eq!(sig(2.0f64.sqrt(), 17), "1.4142135623730951");
        assert_eq!(opt(None), "-");
        assert_eq!(pm(0.3251434, 0.0012345), "0.325143 +- 0.00123");
        assert_eq!(pm(f64::NAN, 0.1), "n/a");
        assert_eq!(pm(1.0, f64::INFINITY), "n/a");
        assert_eq!(or_na(Some(f64::NAN)), "n/a");
        assert_eq!(or_na(Some(-0.0)), "0");
        assert_eq!(bytes(1_600_000_000), "1.6 GB");
        assert_eq!(bytes(12), "12 B");
    }

    #[test]
    fn rates_have_three_digits_and_a_prefix() {
        assert_eq!(rate(7794.1583), "7.79k/s");
        assert_eq!(rate(1.07e7), "10.7M/s");
        assert_eq!(rate(12.5), "12.5/s");
        assert_eq!(rate(999.7), "1k/s");
        assert_eq!(rate(f64::NAN), "-/s");
    }

    #[test]
    fn grid_points_and_cubes_are_the_intended_decimals() {
        assert_eq!(exact_cube(0.5375).to_string(), "0.155287109375");
        assert_eq!(exact_cube(1.25), 1.953125);
        assert_eq!(exact_cube(2.0), 8.0);
        assert_eq!(exact_power(1.25, 2), 1.5625);
        assert_eq!(exact_power(0.3, 2).to_string(), "0.09");
        assert_eq!(exact_power(1.1, 3), exact_cube(1.1));
        assert_eq!(linear_point(-1.0, 1.0, 25, 12).to_string(), "-0.04");
        assert_eq!(linear_point(-1.0, 0.84, 23, 11).to_string(), "-0.12");
        assert_eq!(linear_point(0.6, 1.0, 10, 6).to_string(), "0.84");
        assert_eq!(linear_point(0.0, 1.0, 3, 1), 1.0 / 3.0);
        assert_eq!(zero_below_roundoff(1.31188e-16, 7.09), 0.0);
        assert_eq!(zero_below_roundoff(1e-12, 7.09), 1e-12);
    }
}
