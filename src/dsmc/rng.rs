//! Random numbers for the collision loop (derivations/dsmc.md §4): per-replica seeds, exact
//! bounded integers, uniform and cosine-weighted unit vectors.

use crate::collision::Vec3;
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Per-replica seeds (eq. 4.1), shared with MD's replicas.
pub use crate::util::seed::{replica_seed, splitmix64};

/// Xoshiro256++ with the few draws the collision loop needs.
#[derive(Debug, Clone)]
pub struct FastRng(Xoshiro256PlusPlus);

impl FastRng {
    /// Generator seeded from one 64-bit word.
    pub fn new(seed: u64) -> Self {
        FastRng(Xoshiro256PlusPlus::seed_from_u64(seed))
    }

    /// The generator's full state (checkpoints, dsmc.md §5.2), through the crate's serde
    /// representation (`{"s": [u64; 4]}`): integers, so exact.
    pub fn state(&self) -> [u64; 4] {
        let v = serde_json::to_value(&self.0).unwrap_or_default();
        let mut s = [0u64; 4];
        if let Some(a) = v.get("s").and_then(|a| a.as_array()) {
            for (k, x) in a.iter().enumerate().take(4) {
                s[k] = x.as_u64().unwrap_or(0);
            }
        }
        s
    }

    /// The generator in state `s` ([`FastRng::state`]); `None` for the all-zero state, which
    /// xoshiro never reaches.
    pub fn from_state(s: [u64; 4]) -> Option<Self> {
        if s == [0; 4] {
            return None;
        }
        serde_json::from_value(serde_json::json!({ "s": s }))
            .ok()
            .map(FastRng)
    }

    /// Raw 64 random bits.
    #[inline(always)]
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Standard normal deviate (initial Maxwellians).
    pub fn standard_normal(&mut self) -> f64 {
        rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut self.0)
    }

    /// Uniform in (0, 1] with 53 random bits (never 0, so `u * G < g` rejects `g = 0`).
    #[inline(always)]
    pub fn open01(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// [`FastRng::open01`] times `2^53`: an integer in `[1, 2^53]` as `f64` (callers fold the
    /// exact factor `2^-53` into a constant).
    #[inline(always)]
    pub fn open01_times_2_53(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64
    }

    /// Uniform integer in `[0, n)` for `1 <= n < 2^32`: Lemire's multiply-shift with the
    /// rejection step that makes it exactly uniform (eq. 4.2), from 32 random bits `x`
    /// (redrawn only with probability < n/2^32).
    #[inline(always)]
    fn bounded32(&mut self, mut x: u32, n: u32) -> u32 {
        let mut m = x as u64 * n as u64;
        if (m as u32) < n {
            let threshold = n.wrapping_neg() % n;
            while (m as u32) < threshold {
                x = self.next_u64() as u32;
                m = x as u64 * n as u64;
            }
        }
        (m >> 32) as u32
    }

    /// Uniform integer in `[0, n)`, `1 <= n`, from the 32 random bits `x` (eq. 4.2; redraws
    /// only with probability < n/2^32).
    #[inline(always)]
    pub fn below(&mut self, x: u32, n: u32) -> u32 {
        self.bounded32(x, n)
    }

    /// Uniform in [0, 1) with 53 random bits.
    #[inline(always)]
    pub fn uniform01(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Independent uniform indices in `[0, n)` and `[0, k)` from one 64-bit draw.
    #[inline(always)]
    pub fn two_indices(&mut self, n: u32, k: u32) -> (usize, usize) {
        let r = self.next_u64();
        let a = self.bounded32(r as u32, n);
        let b = self.bounded32((r >> 32) as u32, k);
        (a as usize, b as usize)
    }

    /// A uniformly chosen unordered pair of distinct indices in `[0, n)`, `n >= 2`, returned
    /// as an ordered (i, j) with both orders equally likely.
    #[inline(always)]
    pub fn distinct_pair(&mut self, n: u32) -> (usize, usize) {
        // with n < 2 the result would be out of [0, n) (callers index with it unchecked)
        assert!(n >= 2, "distinct_pair needs n >= 2, got {n}");
        let (i, j) = self.two_indices(n, n - 1);
        (i, j + (j >= i) as usize)
    }

    /// Uniform unit vector on the sphere (Marsaglia 1972, eq. 4.3): `(x1, x2)` uniform in the
    /// unit disk, `s = x1^2 + x2^2`, `n = (2 x1 sqrt(1-s), 2 x2 sqrt(1-s), 1 - 2 s)`.
    #[inline(always)]
    pub fn unit_vector(&mut self) -> Vec3 {
        const SCALE: f64 = 1.0 / (1u64 << 31) as f64;
        loop {
            let r = self.next_u64();
            // 32-bit signed halves, shifted by 1/2 so the disk is sampled symmetrically.
            let x1 = ((r as u32 as i32) as f64 + 0.5) * SCALE;
            let x2 = (((r >> 32) as u32 as i32) as f64 + 0.5) * SCALE;
            let s = x1 * x1 + x2 * x2;
            if s < 1.0 {
                let f = 2.0 * (1.0 - s).sqrt();
                return Vec3::new(x1 * f, x2 * f, 1.0 - 2.0 * s);
            }
        }
    }

    /// Uniform unit vector on the circle in the plane z = 0 (von Neumann 1951, dsmc.md eq. 9.3):
    /// `(x1, x2)` uniform in the unit disk, `s = (x1^2 - x2^2, 2 x1 x2)/(x1^2 + x2^2)` (the angle
    /// doubled, so uniform), `s_z = 0` exactly.
    #[inline(always)]
    pub fn unit_circle(&mut self) -> Vec3 {
        const SCALE: f64 = 1.0 / (1u64 << 31) as f64;
        loop {
            let r = self.next_u64();
            let x1 = ((r as u32 as i32) as f64 + 0.5) * SCALE;
            let x2 = (((r >> 32) as u32 as i32) as f64 + 0.5) * SCALE;
            let q = x1 * x1 + x2 * x2;
            if q < 1.0 && q > 1e-12 {
                return Vec3::new((x1 * x1 - x2 * x2) / q, 2.0 * x1 * x2 / q, 0.0);
            }
        }
    }

    /// The disks' analogue of [`FastRng::cosine_weighted_unnormalised`] (dsmc.md eq. 9.2): for
    /// `g` in the plane z = 0 with `gn = |g| > 0`, `sigma_hat` on the half circle around `g`
    /// with density `cos(phi)/2` (`phi` its angle from `g`): `x = sin(phi)` uniform in (-1, 1),
    /// `m = sqrt(1 - x^2) g + x (z_hat x g)` (so `|m| = |g|`, no rejection). Returns `m` and
    /// `1/|m|`.
    #[inline(always)]
    pub fn cosine_weighted_circle(&mut self, g: &Vec3, gn: f64) -> (Vec3, f64) {
        // x in (-1, 1): 2 (k + 1/2) 2^-53 - 1, k in [0, 2^53)
        let x = ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 52) as f64) - 1.0;
        let c = (1.0 - x * x).sqrt();
        let m = Vec3::new(c * g.x - x * g.y, c * g.y + x * g.x, 0.0);
        let m2 = m.norm_squared();
        let r = if m2 > 0.0 { 1.0 / m2.sqrt() } else { 1.0 / gn };
        (m, r)
    }

    /// As [`FastRng::cosine_weighted`] around `g/|g|`, given `g` and `gn = |g| > 0`:
    /// `s = normalise(g + gn p)` (no division by `gn`).
    #[inline(always)]
    pub fn cosine_weighted_scaled(&mut self, g: &Vec3, gn: f64) -> Vec3 {
        let (m, r) = self.cosine_weighted_unnormalised(g, gn);
        m * r
    }

    /// As [`FastRng::cosine_weighted_scaled`], unnormalised: returns `m = g + gn p` and
    /// `1/|m|`, so that `sigma_hat = m/|m|` (for [`crate::collision::PairRule::collide_scaled`]).
    #[inline(always)]
    pub fn cosine_weighted_unnormalised(&mut self, g: &Vec3, gn: f64) -> (Vec3, f64) {
        loop {
            let m = g + self.unit_vector() * gn;
            let m2 = m.norm_squared();
            if m2 > 1e-20 * gn * gn {
                return (m, 1.0 / m2.sqrt());
            }
        }
    }

    /// Unit vector with density `(n_hat . s)/pi` on the hemisphere around the unit vector
    /// `n_hat` (eq. 2.5): `s = normalise(n_hat + p)` with `p` uniform on the sphere.
    #[inline(always)]
    pub fn cosine_weighted(&mut self, n_hat: &Vec3) -> Vec3 {
        loop {
            let m = n_hat + self.unit_vector();
            let m2 = m.norm_squared();
            if m2 > 1e-20 {
                return m * (1.0 / m2.sqrt());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_round_trips_and_continues_the_same_stream() {
        let mut a = FastRng::new(9);
        a.next_u64();
        let mut b = FastRng::from_state(a.state()).unwrap();
        assert_ne!(a.state(), [0; 4]);
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        assert!(FastRng::from_state([0; 4]).is_none());
    }

    #[test]
    fn replica_seeds_differ_and_are_stable() {
        let a: Vec<u64> = (0..64).map(|r| replica_seed(7, r)).collect();
        let mut b = a.clone();
        b.sort_unstable();
        b.dedup();
        assert_eq!(b.len(), 64);
        assert_ne!(replica_seed(7, 0), replica_seed(8, 0));
        assert_eq!(replica_seed(7, 3), a[3]);
    }

    #[test]
    fn bounded_integers_are_uniform() {
        // n = 3 with 3*10^5 draws: each count within 5 sd of 10^5.
        let mut rng = FastRng::new(1);
        let mut c = [0usize; 3];
        for _ in 0..300_000 {
            c[rng.two_indices(3, 1).0] += 1;
        }
        let sd = (300_000.0f64 * (1.0 / 3.0) * (2.0 / 3.0)).sqrt();
        for k in c {
            assert!((k as f64 - 1e5).abs() < 5.0 * sd, "{c:?}");
        }
        for _ in 0..10_000 {
            let (i, j) = rng.distinct_pair(2);
            assert!(i < 2 && j < 2 && i != j);
        }
    }

    /// dsmc.md eqs. 9.2-9.3: circle draws stay in the plane; the uniform one has
    /// `<s_x^2> = 1/2` (sd `sqrt(1/8/n)`, as `s_x^2 = cos^2` has variance 1/8) and mean 0; the
    /// cosine-weighted one (density `cos(phi)/2`) has `<cos> = pi/4` (variance
    /// `2/3 - pi^2/16`), `<cos^2> = 2/3` (variance `8/15 - 4/9`), zero mean of `sin`, unit length,
    /// `g.s > 0`. 5 sd bands; a 2 % error in `<cos>` is 28 sd at this n.
    #[test]
    fn circle_draws_have_the_disk_laws() {
        let mut rng = FastRng::new(3);
        let n = 400_000;
        let nf = n as f64;
        let (mut m, mut xx) = (Vec3::zeros(), 0.0);
        for _ in 0..n {
            let s = rng.unit_circle();
            assert!(s.z == 0.0 && (s.norm() - 1.0).abs() < 1e-12);
            m += s;
            xx += s.x * s.x;
        }
        assert!(m.norm() / nf < 5.0 * (0.5 / nf).sqrt() * 1.5, "{m}");
        assert!(
            (xx / nf - 0.5).abs() < 5.0 * (0.125 / nf).sqrt(),
            "{}",
            xx / nf
        );
        let g = Vec3::new(0.3, -1.7, 0.0);
        let (gn, gh) = (g.norm(), g.normalize());
        let t = Vec3::new(-gh.y, gh.x, 0.0);
        let (mut c1, mut c2, mut sn) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let (mm, r) = rng.cosine_weighted_circle(&g, gn);
            let s = mm * r;
            assert!(s.z == 0.0 && (s.norm() - 1.0).abs() < 1e-12);
            let c = s.dot(&gh);
            assert!(c > 0.0);
            c1 += c;
            c2 += c * c;
            sn += s.dot(&t);
        }
        let pi = std::f64::consts::PI;
        let v1 = 2.0 / 3.0 - pi * pi / 16.0;
        assert!(
            (c1 / nf - pi / 4.0).abs() < 5.0 * (v1 / nf).sqrt(),
            "{}",
            c1 / nf
        );
        let v2 = 8.0 / 15.0 - 4.0 / 9.0;
        assert!(
            (c2 / nf - 2.0 / 3.0).abs() < 5.0 * (v2 / nf).sqrt(),
            "{}",
            c2 / nf
        );
        assert!(
            (sn / nf).abs() < 5.0 * (1.0 / 3.0 / nf).sqrt(),
            "{}",
            sn / nf
        );
    }

    #[test]
    fn unit_vectors_are_isotropic_and_cosine_weighted_ones_have_the_right_moments() {
        let mut rng = FastRng::new(2);
        let n = 400_000;
        let (mut m, mut zz) = (Vec3::zeros(), 0.0);
        for _ in 0..n {
            let s = rng.unit_vector();
            assert!((s.norm() - 1.0).abs() < 1e-12);
            m += s;
            zz += s.z * s.z;
        }
        let nf = n as f64;
        // <s> = 0 (sd 1/sqrt(3n)), <s_z^2> = 1/3 (sd sqrt(4/45/n))
        assert!(m.norm() / nf < 5.0 * (1.0 / (3.0 * nf)).sqrt() * 1.8);
        assert!((zz / nf - 1.0 / 3.0).abs() < 5.0 * (4.0 / 45.0 / nf).sqrt());
        // density cos(t)/pi on the hemisphere: <c> = 2/3, <c^2> = 1/2, transverse mean 0.
        let nh = Vec3::new(0.3, -0.4, 0.2).normalize();
        let (mut c1, mut c2, mut tr) = (0.0, 0.0, Vec3::zeros());
        for _ in 0..n {
            let s = rng.cosine_weighted(&nh);
            let c = s.dot(&nh);
            assert!(c > 0.0);
            c1 += c;
            c2 += c * c;
            tr += s - nh * c;
        }
        assert!(
            (c1 / nf - 2.0 / 3.0).abs() < 5.0 * (1.0f64 / 18.0 / nf).sqrt(),
            "{}",
            c1 / nf
        );
        assert!(
            (c2 / nf - 0.5).abs() < 5.0 * (1.0f64 / 12.0 / nf).sqrt(),
            "{}",
            c2 / nf
        );
        assert!(tr.norm() / nf < 0.005);
    }
}
