//! The dimension of the particles: hard disks (d_t = 2, d_r = 1) or hard spheres (d_t = d_r = 3)
//! (derivations/production-rates.md §2.10, conventions.md).
//!
//! One descriptor for the whole toolkit: the collision rule, the theory, DSMC and MD are written
//! once and read the dimension from here. Vectors stay three-dimensional in both cases: a disk
//! lives in the plane z = 0 with `v = (v_x, v_y, 0)` and `omega = (0, 0, omega_z)`, a subspace the
//! one collision rule maps into itself exactly (eq. 2.10), so no 2D copy of any formula exists.
//!
//! | | disks | spheres |
//! |---|---|---|
//! | d_t (translational degrees of freedom) | 2 | 3 |
//! | d_r (rotational degrees of freedom) | 1 | 3 |
//! | kappa = 4I/(m sigma^2) | (0, 1], default 1/2 (uniform disk) | (0, 2/3], default 2/5 (uniform sphere) |
//! | equal density (`--mass-law equal-density`) | m1/m2 = (sigma1/sigma2)^2 | m1/m2 = (sigma1/sigma2)^3 |
//! | pair collision frequency | ∝ sigma_ij | ∝ sigma_ij^2 |

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Hard disks (`Two`) or hard spheres (`Three`, the default). Serialised as the integer 2 or 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(into = "u32", try_from = "u32")]
pub enum Dimension {
    /// Hard disks in the plane: d_t = 2, d_r = 1 (spin along z).
    Two,
    /// Hard spheres: d_t = d_r = 3.
    #[default]
    Three,
}

impl Dimension {
    /// From the number the user gives (`--dimension`, `physics.dimension`); errors name `name`.
    pub fn parse(name: &str, d: f64) -> Result<Self> {
        if d == 2.0 {
            Ok(Dimension::Two)
        } else if d == 3.0 {
            Ok(Dimension::Three)
        } else {
            Err(Error::invalid(name, d, "2 (disks) or 3 (spheres)"))
        }
    }

    /// The number 2 or 3 (= d_t).
    #[inline]
    pub const fn number(self) -> u32 {
        match self {
            Dimension::Two => 2,
            Dimension::Three => 3,
        }
    }

    /// Translational degrees of freedom d_t: `T^tr = m <v^2>/d_t`.
    #[inline]
    pub const fn d_t(self) -> u32 {
        self.number()
    }

    /// Rotational degrees of freedom d_r: `T^rot = I <omega^2>/d_r`.
    #[inline]
    pub const fn d_r(self) -> u32 {
        match self {
            Dimension::Two => 1,
            Dimension::Three => 3,
        }
    }

    /// True for spheres.
    #[inline]
    pub const fn is_three(self) -> bool {
        matches!(self, Dimension::Three)
    }

    /// The largest reduced moment of inertia: 1 for disks (a ring), 2/3 for spheres (a shell).
    #[inline]
    pub fn kappa_max(self) -> f64 {
        match self {
            Dimension::Two => 1.0,
            Dimension::Three => 2.0 / 3.0,
        }
    }

    /// The allowed range of kappa as text.
    pub const fn kappa_range(self) -> &'static str {
        match self {
            Dimension::Two => "(0, 1]",
            Dimension::Three => "(0, 2/3]",
        }
    }

    /// The default kappa: a uniform disk (1/2) or a uniform sphere (2/5).
    #[inline]
    pub fn kappa_default(self) -> f64 {
        match self {
            Dimension::Two => 0.5,
            Dimension::Three => 0.4,
        }
    }

    /// `disks` or `spheres`.
    pub const fn particles(self) -> &'static str {
        match self {
            Dimension::Two => "disks",
            Dimension::Three => "spheres",
        }
    }

    /// The exponent of the equal-density mass law m1/m2 = (sigma1/sigma2)^d_t.
    #[inline]
    pub const fn equal_density_exponent(self) -> i32 {
        self.number() as i32
    }

    /// The equal-density mass law as figures label it: `m1/m2 = (σ1/σ2)³` for spheres,
    /// `m1/m2 = (σ1/σ2)²` for disks (exponent [`Dimension::equal_density_exponent`]).
    pub const fn equal_density_label(self) -> &'static str {
        match self {
            Dimension::Two => "m1/m2 = (σ1/σ2)²",
            Dimension::Three => "m1/m2 = (σ1/σ2)³",
        }
    }

    /// Refuse disks in a module that does not support them yet (an error naming `dimension`).
    pub fn require_three(self, what: &str) -> Result<()> {
        match self {
            Dimension::Three => Ok(()),
            Dimension::Two => Err(Error::invalid(
                "dimension",
                2,
                format!("3 ({what} is not available for disks yet)"),
            )),
        }
    }
}

impl From<Dimension> for u32 {
    fn from(d: Dimension) -> u32 {
        d.number()
    }
}

impl TryFrom<u32> for Dimension {
    type Error = String;
    fn try_from(d: u32) -> std::result::Result<Self, String> {
        match d {
            2 => Ok(Dimension::Two),
            3 => Ok(Dimension::Three),
            other => Err(format!(
                "dimension {other}: allowed 2 (disks) or 3 (spheres)"
            )),
        }
    }
}

impl std::fmt::Display for Dimension {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.number())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_of_freedom_follow_conventions() {
        assert_eq!((Dimension::Two.d_t(), Dimension::Two.d_r()), (2, 1));
        assert_eq!((Dimension::Three.d_t(), Dimension::Three.d_r()), (3, 3));
        assert_eq!(Dimension::default(), Dimension::Three);
    }

    #[test]
    fn parse_refuses_other_numbers_naming_the_parameter() {
        assert_eq!(
            Dimension::parse("--dimension", 2.0).unwrap(),
            Dimension::Two
        );
        let e = Dimension::parse("--dimension", 4.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--dimension") && e.contains("2 (disks) or 3"),
            "{e}"
        );
        assert!(Dimension::parse("d", 2.5).is_err());
    }

    #[test]
    fn serialises_as_the_number() {
        assert_eq!(serde_json::to_string(&Dimension::Two).unwrap(), "2");
        let d: Dimension = serde_json::from_str("3").unwrap();
        assert_eq!(d, Dimension::Three);
        assert!(serde_json::from_str::<Dimension>("1").is_err());
    }
}
