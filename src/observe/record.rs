//! The binary record of one species' moments in a checkpoint (DSMC's `dsmc/checkpoint.rs` and
//! MD's `md/checkpoint.rs`, framing `io/checkpoint_file`): the count, then T^tr, T^rot and the
//! cumulants a20, a02, a11, b as bit patterns, so a resumed series is bit-identical.

use super::moments::{Cumulants, SpeciesMoments};
use crate::io::checkpoint_file::{Reader, Writer};
use crate::Result;

/// Append `m` to a checkpoint body.
pub fn put_moments(w: &mut Writer, m: &SpeciesMoments) {
    w.u64(m.n as u64);
    for x in [
        m.t_tr,
        m.t_rot,
        m.cumulants.a20,
        m.cumulants.a02,
        m.cumulants.a11,
        m.cumulants.b,
    ] {
        w.f64(x);
    }
}

/// Read what [`put_moments`] wrote.
pub fn get_moments(r: &mut Reader) -> Result<SpeciesMoments> {
    Ok(SpeciesMoments {
        n: r.u64()? as usize,
        t_tr: r.f64()?,
        t_rot: r.f64()?,
        cumulants: Cumulants {
            a20: r.f64()?,
            a02: r.f64()?,
            a11: r.f64()?,
            b: r.f64()?,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// A record reads back bit for bit, NaN and signed zero included.
    #[test]
    fn moments_round_trip_bit_for_bit() {
        let m = SpeciesMoments {
            n: 7,
            t_tr: 1.25,
            t_rot: -0.0,
            cumulants: Cumulants {
                a20: f64::NAN,
                a02: 0.1,
                a11: -3e-300,
                b: 2.0,
            },
        };
        let mut w = Writer::default();
        put_moments(&mut w, &m);
        let mut r = Reader::new(&w.0, Path::new("t"));
        let back = get_moments(&mut r).unwrap();
        r.finish().unwrap();
        assert_eq!(back.n, 7);
        let bits = |m: &SpeciesMoments| {
            [
                m.t_tr,
                m.t_rot,
                m.cumulants.a20,
                m.cumulants.a02,
                m.cumulants.a11,
                m.cumulants.b,
            ]
            .map(f64::to_bits)
        };
        assert_eq!(bits(&back), bits(&m));
    }
}
