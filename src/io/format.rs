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

/// A count and its noun for messages: `1 point`, `0 points`, `3 points` (`batch` said
/// "1 points"). `noun` is the singular; the plural adds `s`.
pub fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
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

// the exact decimal grid arithmetic lives in `io::decimal`; these names stay here too
pub use super::decimal::{decimal_parts, exact_cube, exact_power, linear_point};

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
