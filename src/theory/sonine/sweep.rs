//! One Sonine point of a sweep from cached pieces (derivations/sonine.md §9): the host's table and
//! solution when the host stays fixed, the pair's table when it stays fixed (a size sweep at fixed
//! mass, eq. 3.12), or the pair's table symbolic in the mass ratio (§9.1, eq. 9.10) when the mass
//! changes — contracted with the fixed host straight from its node values (eqs. 9.12-9.14) —
//! and the impurity solved by the reduced route (eqs. 9.6-9.8). Same outcome as
//! [`super::sonine_hcs`] per point (tests/sonine_fast.rs, tests/sonine_mass_symbolic.rs,
//! tests/sonine_sweep_mass.rs). The reduced route and the mass-symbolic tables are written for
//! spheres; for disks a point takes the general route (cached host and pair tables, the solver
//! of §6; sonine.md §11).

use super::contracted::HostContracted;
use super::engine::{Level, MomentTable};
use super::host::{host_table, sonine_host_with_table, SonineHostState};
use super::impurity::{impurity_table, sonine_impurity_with_table, SonineHcs, SonineImpurityState};
use super::impurity_fast::{sonine_impurity_contracted, sonine_impurity_reduced};
use super::mass_contracted::MassContracted;
use super::mass_symbolic::MassSymbolicTable;
use crate::model::ImpurityProblem;

/// What a sweep keeps between its points.
#[derive(Debug, Clone)]
pub struct SweepCache {
    level: Level,
    /// The sweep's first point.
    base: ImpurityProblem,
    /// The host's solution, with the problem it belongs to.
    host: Option<(ImpurityProblem, SonineHostState)>,
    /// The pair's table when the sweep leaves it unchanged (any diameters, eq. 3.12).
    pair: Option<MomentTable>,
    /// The pair's table symbolic in the mass ratio (eq. 3.12 and §9.1).
    mass_symbolic: Option<MassSymbolicTable>,
    /// The pair's table contracted with the cached host (eq. 9.4), when both are fixed: a point
    /// then only rescales it to its diameters (eq. 3.12).
    contracted: Option<HostContracted>,
    /// The mass-symbolic table contracted with the cached host (eqs. 9.12-9.14), when the host
    /// is fixed and the mass changes: a point interpolates the contracted coefficients.
    mass_contracted: Option<MassContracted>,
}

impl SweepCache {
    /// Cache for a sweep from `base`: the host (table and solution) if `host_fixed`, the pair's
    /// table if `pair_fixed`, else, if `mass_varies`, the mass-symbolic table (which is derived
    /// only if its check of eq. 9.11 passes; otherwise every point derives its own) and, with a
    /// fixed host, its contraction with the host (only if the check of eq. 9.14 passes).
    pub fn new(
        base: &ImpurityProblem,
        level: Level,
        host_fixed: bool,
        pair_fixed: bool,
        mass_varies: bool,
    ) -> Self {
        let host = host_fixed.then(|| {
            let t = host_table(base);
            (*base, sonine_host_with_table(base, &t, level))
        });
        let pair = pair_fixed.then(|| impurity_table(base));
        let spheres = base.dimension.is_three();
        let mass_symbolic = (spheres && !pair_fixed && mass_varies)
            .then(|| MassSymbolicTable::derive(&base.impurity, &base.host, &base.pair12))
            .flatten();
        let contracted = match (&host, &pair) {
            (Some((_, h)), Some(t)) if spheres => h.hcs().map(|h| HostContracted::new(t, h, level)),
            _ => None,
        };
        let mass_contracted = match (&host, &mass_symbolic) {
            (Some((_, h)), Some(s)) => h
                .hcs()
                .and_then(|h| MassContracted::new(s, h, &base.host, level)),
            _ => None,
        };
        SweepCache {
            level,
            base: *base,
            host,
            pair,
            mass_symbolic,
            contracted,
            mass_contracted,
        }
    }

    /// The Sonine host and impurity at `p` (a point of the sweep; pieces that do not belong to
    /// `p` are not used).
    pub fn point(&self, p: &ImpurityProblem) -> SonineHcs {
        let owned;
        // the pair's table serves every diameter (eq. 3.12), not another mass, kappa or pair
        let (b, q) = (&self.base.impurity, &p.impurity);
        let same_pair = b.mass / self.base.host.mass == q.mass / p.host.mass
            && b.kappa == q.kappa
            && self.base.host.kappa == p.host.kappa
            && self.base.pair12 == p.pair12;
        let same_host = matches!(&self.host, Some((b, _)) if b.host == p.host && b.pair22 == p.pair22 && b.dimension == p.dimension);
        let same_pair = same_pair && self.base.dimension == p.dimension;
        if let (true, true, Some(ct), Some((_, h))) =
            (same_host, same_pair, &self.contracted, &self.host)
        {
            let ct = ct.for_sizes(p.impurity.sigma, p.host.sigma, 1.0);
            return SonineHcs {
                level: self.level,
                host: *h,
                impurity: sonine_impurity_contracted(p, &ct, None),
            };
        }
        if let (true, Some(mc), Some(s), Some((_, h))) = (
            same_host,
            &self.mass_contracted,
            &self.mass_symbolic,
            &self.host,
        ) {
            if s.serves(&p.impurity, &p.host, &p.pair12) {
                let ct = mc.at(&p.impurity, &p.host, 1.0);
                // the general route (eq. 9.8) from the interpolated full table, as below
                let impurity = sonine_impurity_reduced(p, &ct, None).unwrap_or_else(|| {
                    let table = s.table_for(&p.impurity, &p.host, 1.0);
                    sonine_impurity_with_table(p, mc.host(), &table, self.level)
                });
                return SonineHcs {
                    level: self.level,
                    host: *h,
                    impurity,
                };
            }
        }
        let host = match &self.host {
            Some((_, h)) if same_host => *h,
            _ => {
                owned = host_table(p);
                sonine_host_with_table(p, &owned, self.level)
            }
        };
        let impurity = match host.hcs() {
            Some(h) => {
                let table = match (&self.pair, &self.mass_symbolic) {
                    (Some(t), _) if same_pair => t.for_sizes(p.impurity.sigma, p.host.sigma, 1.0),
                    (_, Some(s)) if s.serves(&p.impurity, &p.host, &p.pair12) => {
                        s.table_for(&p.impurity, &p.host, 1.0)
                    }
                    _ => impurity_table(p),
                };
                if p.dimension.is_three() {
                    let ct = HostContracted::new(&table, h, self.level);
                    sonine_impurity_contracted(p, &ct, None)
                } else {
                    sonine_impurity_with_table(p, h, &table, self.level)
                }
            }
            None => SonineImpurityState::NoHostHcs,
        };
        SonineHcs {
            level: self.level,
            host,
            impurity,
        }
    }
}
